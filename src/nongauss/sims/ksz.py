"""Kinetic Sunyaev-Zel'dovich effect of galaxy clusters (simulations.md §2).

The model of Aghanim et al. (2001) in its standard form: Press-Schechter (or
Sheth-Tormen) halo counts per (z, ln M) cell, Poisson-drawn, uniform positions on
the torus; isothermal β = 2/3 gas truncated at the Bryan-Norman virial radius with
core radius R_vir/p; a Gaussian line-of-sight velocity of linear-theory scatter;
ΔT = −T_CMB τ v_r/c. Clusters are painted in bins of angular core size: each
bin's clusters are deposited by cloud-in-cell and convolved with the bin's
profile (by FFT for a crowded bin, patch by patch for a sparse one: the same sum),
so the map conserves every cluster's integrated optical depth.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cache

import numpy as np
import scipy.fft

from nongauss.settings import Cosmology, KSZParameters
from nongauss.sims import cosmo as constants
from nongauss.sims.cosmo import colossus_cosmology

__all__ = [
    "ClusterCatalogue",
    "ClusterModel",
    "KSZParameters",
    "cluster_model",
    "map_solid_angle",
    "draw_clusters",
    "paint_profiles",
    "synthesise_ksz",
]

_MASS_FUNCTION_MODELS = {"press_schechter": "press74", "sheth_tormen": "sheth99"}
_ELECTRON_MU = 1.14  # mean mass per electron, in proton masses (spec §2)
_MAX_STAMP_ELEMENTS = 500_000  # patch pixels per batch: temporaries stay in cache


@dataclass(frozen=True)
class ClusterModel:
    """Expected counts per (z, ln M) cell of one map and the tables to build clusters.

    Masses in M⊙/h, distances in Mpc/h (comoving unless said), velocities km/s.
    """

    z_edges: np.ndarray
    ln_mass_edges: np.ndarray
    expected_counts: np.ndarray  # (n_z, n_mass) for the whole map
    z_table: np.ndarray  # fine grid for the per-cluster interpolations below
    comoving_distance: np.ndarray  # Mpc/h
    hubble: np.ndarray  # H(z), km/s/Mpc
    omega_m: np.ndarray  # Ω_m(z)
    velocity_factor: np.ndarray  # a·H·f·D / (h √3), km/s per Mpc/h of σ_{-1}
    ln_mass_table: np.ndarray
    sigma_minus1: np.ndarray  # σ_{-1}(R_L(M)) at z = 0, Mpc/h
    h: float
    t_cmb_uk: float

    @property
    def mean_count(self) -> float:
        return float(self.expected_counts.sum())


def _sigma_minus1(cosmo, radii: np.ndarray) -> np.ndarray:
    """σ_{-1}(R) = sqrt(∫ P(k) W²(kR) dk / 2π²), top-hat W, z = 0 (Mpc/h).

    colossus's ``sigma(R, j=-1)`` silently returns σ_0 (spec §2), so we integrate.
    """
    ln_k = np.linspace(math.log(1e-5), math.log(1e2), 4000)
    k = np.exp(ln_k)
    power = cosmo.matterPowerSpectrum(k, 0.0)
    x = k[None, :] * radii[:, None]
    window = 3.0 * (np.sin(x) - x * np.cos(x)) / x**3
    integrand = power[None, :] * window**2 * k[None, :]  # dk = k dln k
    return np.sqrt(np.trapezoid(integrand, ln_k, axis=1) / (2 * np.pi**2))


def map_solid_angle(n_pixels: int, pixel_arcmin: float) -> float:
    """Solid angle of a square map of ``n_pixels`` pixels of ``pixel_arcmin``, in sr."""
    return (n_pixels * math.radians(pixel_arcmin / 60)) ** 2


@cache
def cluster_model(
    cosmology: Cosmology, parameters: KSZParameters, map_solid_angle: float
) -> ClusterModel:
    """The deterministic part of the cluster population of a map of ``map_solid_angle`` sr."""
    from colossus.cosmology import cosmology as colossus
    from colossus.lss import mass_function

    cosmo = colossus_cosmology(cosmology)
    colossus.setCurrent(cosmo)
    h = cosmology.h
    z_edges = np.linspace(parameters.z_min, parameters.z_max, parameters.n_z + 1)
    ln_mass_edges = np.linspace(
        math.log(parameters.mass_min), math.log(parameters.mass_max), parameters.n_mass + 1
    )
    z_mid = 0.5 * (z_edges[1:] + z_edges[:-1])
    mass_mid = np.exp(0.5 * (ln_mass_edges[1:] + ln_mass_edges[:-1]))
    model = _MASS_FUNCTION_MODELS[parameters.mass_function]
    dn_dlnm = np.array(
        [
            mass_function.massFunction(mass_mid, z, mdef="fof", model=model, q_out="dndlnM")
            for z in z_mid
        ]
    )  # (Mpc/h)^-3; a loop over redshift cells, not clusters
    distance = cosmo.comovingDistance(z_max=z_mid)  # Mpc/h
    volume_per_z_sr = distance**2 * constants.C_KM_S / cosmo.Hz(z_mid) * h  # (Mpc/h)^3
    expected = (
        map_solid_angle
        * dn_dlnm
        * volume_per_z_sr[:, None]
        * np.diff(z_edges)[:, None]
        * np.diff(ln_mass_edges)[None, :]
    )

    z_table = np.linspace(parameters.z_min, parameters.z_max, 2000)
    growth = cosmo.growthFactor(z_table)
    growth_rate = -(1 + z_table) * cosmo.growthFactor(z_table, derivative=1) / growth
    hubble = cosmo.Hz(z_table)
    velocity_factor = hubble * growth_rate * growth / (1 + z_table) / h / math.sqrt(3.0)

    ln_mass_table = np.linspace(ln_mass_edges[0], ln_mass_edges[-1], 200)
    rho_m0 = cosmo.rho_m(0.0) * 1e9  # (M⊙/h)/(Mpc/h)^3; colossus gives per kpc^3
    lagrangian_radius = (3 * np.exp(ln_mass_table) / (4 * np.pi * rho_m0)) ** (1 / 3)
    return ClusterModel(
        z_edges=z_edges,
        ln_mass_edges=ln_mass_edges,
        expected_counts=expected,
        z_table=z_table,
        comoving_distance=cosmo.comovingDistance(z_max=z_table),
        hubble=hubble,
        omega_m=cosmo.Om(z_table),
        velocity_factor=velocity_factor,
        ln_mass_table=ln_mass_table,
        sigma_minus1=_sigma_minus1(cosmo, lagrangian_radius),
        h=h,
        t_cmb_uk=cosmology.t_cmb * 1e6,
    )


def _uniform_grid_position(values: np.ndarray, grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cell index and fraction of ``values`` on the uniform ``grid`` (clamped to its ends).

    One position serves every table on the grid, at a few operations per value (np.interp
    searches the grid again for each table).
    """
    step = (grid[-1] - grid[0]) / (grid.size - 1)
    if not np.allclose(np.diff(grid), step, rtol=1e-9, atol=0.0):
        raise ValueError("the cluster model's z and ln M tables must be uniform grids")
    position = np.clip((values - grid[0]) / step, 0.0, grid.size - 1)
    index = np.minimum(position.astype(np.int64), grid.size - 2)
    return index, position - index


def _lerp(table: np.ndarray, index: np.ndarray, fraction: np.ndarray) -> np.ndarray:
    return table[index] + fraction * (table[index + 1] - table[index])


def velocity_dispersion(model: ClusterModel, mass: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Linear-theory line-of-sight velocity scatter σ_v(M, z) in km/s (spec §2)."""
    sigma = _lerp(model.sigma_minus1, *_uniform_grid_position(np.log(mass), model.ln_mass_table))
    return _lerp(model.velocity_factor, *_uniform_grid_position(z, model.z_table)) * sigma


@dataclass(frozen=True)
class ClusterCatalogue:
    """The clusters of one map: positions in pixels, angular core radius, signal."""

    mass: np.ndarray  # M⊙/h
    z: np.ndarray
    x: np.ndarray  # pixel coordinates along axis 0 and 1, in [0, N)
    y: np.ndarray
    core_radius: np.ndarray  # angular core radius θ_c, radians
    tau_integral: np.ndarray  # ∫τ dΩ = σ_T N_e / D_A², sr
    velocity: np.ndarray  # line-of-sight velocity, km/s (positive: receding)


def draw_clusters(
    model: ClusterModel,
    parameters: KSZParameters,
    n_pixels: int,
    rng: np.random.Generator,
) -> ClusterCatalogue:
    """Poisson counts per cell, uniform (z, ln M) within a cell and on the map."""
    counts = rng.poisson(model.expected_counts).ravel()
    cells = np.repeat(np.arange(counts.size), counts)
    iz, im = np.divmod(cells, model.expected_counts.shape[1])
    n = cells.size
    z = model.z_edges[iz] + rng.random(n) * np.diff(model.z_edges)[iz]
    ln_mass = model.ln_mass_edges[im] + rng.random(n) * np.diff(model.ln_mass_edges)[im]
    mass = np.exp(ln_mass)
    x = rng.random(n) * n_pixels
    y = rng.random(n) * n_pixels
    velocity = rng.standard_normal(n) * velocity_dispersion(model, mass, z)

    h = model.h
    z_at = _uniform_grid_position(z, model.z_table)  # one position for every z table
    hubble = _lerp(model.hubble, *z_at)
    omega_m_minus_1 = _lerp(model.omega_m, *z_at) - 1
    delta_vir = 18 * np.pi**2 + (82 - 39 * omega_m_minus_1) * omega_m_minus_1  # Bryan-Norman
    rho_crit = 3 / (8 * np.pi * constants.G_MPC_KMS2_MSUN) * hubble * hubble  # M⊙/Mpc^3
    mass_msun = mass / h
    r_vir = np.cbrt(3 * mass_msun / (4 * np.pi * delta_vir * rho_crit))  # physical Mpc
    angular_distance = _lerp(model.comoving_distance, *z_at) / h / (1 + z)
    n_electrons = (
        parameters.gas_fraction
        * mass_msun
        * constants.MSUN_KG
        / (_ELECTRON_MU * constants.PROTON_MASS_KG)
    )
    tau_integral = constants.SIGMA_T_M2 * n_electrons / (angular_distance * constants.MPC_M) ** 2
    return ClusterCatalogue(
        mass=mass,
        z=z,
        x=x,
        y=y,
        core_radius=r_vir / parameters.core_ratio / angular_distance,
        tau_integral=tau_integral,
        velocity=velocity,
    )


def beta_profile(x: np.ndarray, core_ratio: float) -> np.ndarray:
    """Projected β = 2/3 optical depth at x = b/r_c, truncated at x = p, up to a factor.

    τ(x) ∝ arctan(sqrt((p² − x²)/(1 + x²))) / sqrt(1 + x²) (spec §2).
    """
    p2 = core_ratio**2
    inside = x * x < p2
    ratio = np.where(inside, (p2 - x * x) / (1 + x * x), 0.0)
    return np.arctan(np.sqrt(ratio)) / np.sqrt(1 + x * x)


@cache
def _profile_stamp(core_pixels: float, core_ratio: float, max_reach: int) -> np.ndarray:
    """Unit-sum pixelised profile of core radius ``core_pixels``, side 2·reach + 1.

    Centred on the middle pixel; sub-pixel sampling resolves cores smaller than a
    pixel; the reach is capped at ``max_reach`` (half the map: the profile then wraps).
    """
    reach = min(int(math.ceil(core_ratio * core_pixels)) + 1, max_reach)
    sub = int(np.clip(math.ceil(4.0 / core_pixels), 1, 16))
    offsets = (np.arange(sub) + 0.5) / sub - 0.5
    grid = np.arange(-reach, reach + 1)
    fine = (grid[:, None] + offsets[None, :]).ravel()
    radius = np.hypot(fine[:, None], fine[None, :]) / core_pixels
    values = beta_profile(radius, core_ratio)
    size = grid.size
    stamp = values.reshape(size, sub, size, sub).sum(axis=(1, 3))
    return stamp / stamp.sum()


@cache
def _profile_fourier(shape: tuple[int, int], core_pixels: float, core_ratio: float) -> np.ndarray:
    """rfft2 of :func:`_profile_stamp` centred at pixel (0, 0) of a map of ``shape``."""
    stamp = _profile_stamp(core_pixels, core_ratio, max(shape) // 2)
    reach = stamp.shape[0] // 2
    grid = np.arange(-reach, reach + 1)
    kernel = np.zeros(shape)
    np.add.at(kernel, (np.mod(grid, shape[0])[:, None], np.mod(grid, shape[1])[None, :]), stamp)
    return scipy.fft.rfft2(kernel)


def _cloud_in_cell(
    shape: tuple[int, int], x: np.ndarray, y: np.ndarray, weights: np.ndarray
) -> np.ndarray:
    """Deposit weights at continuous pixel positions on the torus; the sum is conserved."""
    x0 = np.floor(x)
    y0 = np.floor(y)
    fx = x - x0
    fy = y - y0
    i0 = x0.astype(np.int64) % shape[0]
    k0 = y0.astype(np.int64) % shape[1]
    i1 = (i0 + 1) % shape[0]
    k1 = (k0 + 1) % shape[1]
    index = np.concatenate(
        [i0 * shape[1] + k0, i1 * shape[1] + k0, i0 * shape[1] + k1, i1 * shape[1] + k1]
    )
    share = np.concatenate([(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy]) * np.tile(
        weights, 4
    )
    deposit = np.bincount(index, weights=share, minlength=shape[0] * shape[1])
    # Without any weight numpy counts in int64: the patches added later would be cut to
    # integers (a map with no point-like cluster lost every cluster).
    return deposit.astype(np.float64, copy=False).reshape(shape)


def _paint_direct(
    image: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    weights: np.ndarray,
    stamp: np.ndarray,
) -> None:
    """Add, for each cluster, its cloud-in-cell deposit convolved with ``stamp``.

    The same sum as :func:`_cloud_in_cell` followed by a circular convolution with
    the stamp, written out pixel by pixel: each cluster adds a (m + 1)² patch, its
    stamp shifted by the four cloud-in-cell weights. Batched to bound memory.
    """
    shape = image.shape
    reach = stamp.shape[0] // 2
    padded = np.zeros((stamp.shape[0] + 1, stamp.shape[1] + 1))
    padded[:-1, :-1] = stamp
    below = np.roll(padded, 1, axis=0)  # the stamp one row down
    flat = image.reshape(-1)
    offsets = np.arange(-reach, reach + 2)
    per_batch = max(1, _MAX_STAMP_ELEMENTS // padded.size)
    for start in range(0, x.size, per_batch):
        batch = slice(start, start + per_batch)
        x0 = np.floor(x[batch])
        y0 = np.floor(y[batch])
        fx = (x[batch] - x0)[:, None, None]
        fy = (y[batch] - y0)[:, None, None]
        rows_shifted = (1 - fx) * padded + fx * below  # (n, m + 1, m + 1)
        patch = (1 - fy) * rows_shifted
        patch[:, :, 1:] += fy * rows_shifted[:, :, :-1]
        patch *= weights[batch][:, None, None]
        rows = (x0.astype(np.int64)[:, None] + offsets) % shape[0]
        cols = (y0.astype(np.int64)[:, None] + offsets) % shape[1]
        index = rows[:, :, None] * shape[1] + cols[:, None, :]
        np.add.at(flat, index.reshape(-1), patch.reshape(-1))


def paint_profiles(
    shape: tuple[int, int],
    x: np.ndarray,
    y: np.ndarray,
    core_pixels: np.ndarray,
    weights: np.ndarray,
    core_ratio: float,
    bin_ratio: float = 1.1,
    direct_fraction: float = 1.0,
) -> np.ndarray:
    """Sum of truncated β profiles of total ``weights`` at (x, y) on a periodic grid.

    Profiles whose truncation radius is below half a pixel are deposited as points;
    the others are grouped in logarithmic bins of core radius (width ``bin_ratio``),
    each bin deposited by cloud-in-cell and convolved with the profile of the bin's
    geometric-mean core radius. A bin whose patches would cover fewer pixels than
    ``direct_fraction`` maps is painted patch by patch (cost per cluster); the others
    by one FFT each (cost per map): the same sum either way, to rounding, and a cost
    that grows as the number of clusters, N² (0 forces the FFT everywhere, ``inf``
    the patches). ``painted.sum() == weights.sum()`` to rounding.
    """
    points = core_ratio * core_pixels < 0.5
    total = _cloud_in_cell(shape, x[points], y[points], weights[points])
    resolved = ~points
    if not resolved.any():
        return total
    log_core = np.log(core_pixels[resolved])
    step = math.log(bin_ratio)
    # Bins anchored at one pixel, so the same bin has the same profile in every map.
    bins = np.floor(log_core / step).astype(np.int64)
    fourier = None
    xr, yr, wr = x[resolved], y[resolved], weights[resolved]
    order = np.argsort(bins, kind="stable")
    bins_sorted = bins[order]
    boundaries = np.flatnonzero(np.diff(bins_sorted)) + 1
    max_reach = max(shape) // 2
    # One patch batch or one FFT per occupied bin (a few tens), never one per cluster.
    for chunk in np.split(order, boundaries):
        core = math.exp((bins[chunk[0]] + 0.5) * step)
        stamp = _profile_stamp(core, core_ratio, max_reach)
        if chunk.size * (stamp.shape[0] + 1) ** 2 <= direct_fraction * total.size:
            _paint_direct(total, xr[chunk], yr[chunk], wr[chunk], stamp)
            continue
        term = scipy.fft.rfft2(_cloud_in_cell(shape, xr[chunk], yr[chunk], wr[chunk]))
        term *= _profile_fourier(shape, core, core_ratio)
        if fourier is None:
            fourier = term
        else:
            fourier += term
    if fourier is None:
        return total
    return total + scipy.fft.irfft2(fourier, s=shape)


def synthesise_ksz(
    cosmology: Cosmology,
    parameters: KSZParameters,
    n_pixels: int,
    pixel_arcmin: float,
    rng: np.random.Generator,
    model: ClusterModel | None = None,
) -> np.ndarray:
    """One KSZ map in μK (float64, ``n_pixels`` square, periodic).

    ``model`` is :func:`cluster_model` of these settings, if already at hand (the
    workflow computes it once and caches it as a file); otherwise it is computed.
    """
    dx = math.radians(pixel_arcmin / 60)
    if model is None:
        model = cluster_model(cosmology, parameters, map_solid_angle(n_pixels, pixel_arcmin))
    clusters = draw_clusters(model, parameters, n_pixels, rng)
    if clusters.x.size == 0:
        # Valid (few massive clusters on a small map) but worth saying: every band of
        # this map is empty and its moments undefined (NaN in the tables).
        warnings.warn(
            f"a KSZ map without any cluster ({model.mean_count:.3g} expected per map "
            f"for ksz.mass_min = {parameters.mass_min:g}): an empty map",
            stacklevel=2,
        )
    # ΔT summed over a cluster's pixels: −T_CMB (v/c) ∫τ dΩ / Ω_pixel.
    weights = -model.t_cmb_uk * clusters.velocity / constants.C_KM_S * clusters.tau_integral
    weights /= dx**2
    return paint_profiles(
        (n_pixels, n_pixels),
        clusters.x,
        clusters.y,
        clusters.core_radius / dx,
        weights,
        parameters.core_ratio,
    )
