"""Kinetic Sunyaev-Zel'dovich effect of galaxy clusters (docs/simulations.md).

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

import nongauss.sims.cosmo as constants
from nongauss.parameters import Cosmology, KSZParameters
from nongauss.sims.cosmo import colossus_cosmology

__all__ = [
    "ClusterCatalogue",
    "ClusterModel",
    "KSZParameters",
    "cluster_model",
    "map_solid_angle",
    "draw_clusters",
    "cluster_profiles",
    "one_halo_spectrum",
    "paint_clusters",
    "paint_profiles",
    "profile_transform",
    "synthesise_ksz",
    "synthesise_tsz",
    "tsz_spectral_factor",
    "virial_temperature_kev",
]

_MASS_FUNCTION_MODELS = {"press_schechter": "press74", "sheth_tormen": "sheth99"}
_ELECTRON_MU = 1.14  # mean mass per electron, in proton masses (spec §2)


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

    core_radius, tau_integral = cluster_profiles(model, parameters, mass, z)
    return ClusterCatalogue(
        mass=mass,
        z=z,
        x=x,
        y=y,
        core_radius=core_radius,
        tau_integral=tau_integral,
        velocity=velocity,
    )


def cluster_profiles(
    model: ClusterModel, parameters: KSZParameters, mass: np.ndarray, z: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Angular core radius θ_c (rad) and ∫τ dΩ = σ_T N_e / D_A² (sr) of clusters.

    Bryan-Norman virial radius, r_c = R_vir/p, N_e = f_gas·M/(μ_e m_p) (section 3 of
    the paper; Aghanim et al. 2001).
    """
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
    return r_vir / parameters.core_ratio / angular_distance, tau_integral


def beta_profile(x: np.ndarray, core_ratio: float) -> np.ndarray:
    """Projected β = 2/3 optical depth at x = b/r_c, truncated at x = p, up to a factor.

    τ(x) ∝ arctan(sqrt((p² − x²)/(1 + x²))) / sqrt(1 + x²) (spec §2).
    """
    p2 = core_ratio**2
    inside = x * x < p2
    ratio = np.where(inside, (p2 - x * x) / (1 + x * x), 0.0)
    return np.arctan(np.sqrt(ratio)) / np.sqrt(1 + x * x)


_OFFSETS_MAX = 16  # sub-pixel offsets per axis for small stamps (position to 1/32 pixel)
_OFFSETS_MIN = 4  # ... and for the largest, whose power lies far below the pixel scale
_OFFSET_STAMP_SIDE = 640  # offsets × stamp side at most: a bin's stamps stay a few MB
_FINE_PER_PIXEL_MAX = 128  # fine samples per pixel side when integrating a stamp
_POINT_RADIUS = 0.05  # truncation radius (pixels) below which a cluster is a point
_MAX_PATCH_ELEMENTS = 2_000_000  # patch pixels per bincount: bounded temporaries


def _offset_count(side: int) -> int:
    """Sub-pixel offsets per axis for stamps of ``side`` pixels (16, 8 or 4)."""
    count = _OFFSETS_MAX
    while count > _OFFSETS_MIN and count * side > _OFFSET_STAMP_SIDE:
        count //= 2
    return count


@cache
def _offset_stamps(core_pixels: float, core_ratio: float, max_reach: int) -> np.ndarray:
    """Pixel integrals of a unit β profile centred at each of S × S sub-pixel offsets.

    Returns ``(S, S, m, m)``, m = 2·reach + 1: entry ``[u, v]`` is the profile of core
    radius ``core_pixels`` (truncated at ``core_ratio`` cores) centred at
    ``((u + ½)/S − ½, (v + ½)/S − ½)`` pixels from the middle pixel's centre,
    integrated over every pixel of the stamp and normalised to unit sum. The integrals
    are box sums of one fine grid of F = S·q samples per pixel (its summed-area table):
    with q even, every pixel edge of every offset falls on a fine-cell edge. The reach
    is capped at ``max_reach`` (half the map: such a profile wraps and is cut there).
    """
    reach = min(max(1, math.ceil(core_ratio * core_pixels)), max_reach)
    side = 2 * reach + 1
    offsets = _offset_count(side)
    # At least 4 fine samples across a core, at most _FINE_PER_PIXEL_MAX per pixel.
    q = 2 * math.ceil(2.0 / (core_pixels * offsets))
    q = int(np.clip(q, 2, max(2, 2 * (_FINE_PER_PIXEL_MAX // (2 * offsets)))))
    fine = offsets * q
    half = (reach + 1) * fine  # fine cells on each side of the profile centre
    centres = (np.arange(-half, half) + 0.5) / (fine * core_pixels)
    profile = beta_profile(np.hypot(centres[:, None], centres[None, :]), core_ratio)
    table = np.zeros((2 * half + 1, 2 * half + 1))
    np.cumsum(np.cumsum(profile, axis=0), axis=1, out=table[1:, 1:])
    # Seen from the profile centre, pixel k spans [k − (u + ½)/S, k + 1 − (u + ½)/S)
    # pixels: fine indices from half + k·F − (u·q + q/2).
    shift = np.arange(offsets) * q + q // 2
    edges = half + np.arange(-reach, reach + 2)[None, :] * fine - shift[:, None]
    corners = table[edges[:, :, None, None], edges[None, None, :, :]]  # (S, m+1, S, m+1)
    boxes = corners[:, 1:, :, 1:] - corners[:, :-1, :, 1:] - corners[:, 1:, :, :-1]
    boxes += corners[:, :-1, :, :-1]
    stamps = np.ascontiguousarray(boxes.transpose(0, 2, 1, 3))
    stamps /= stamps.sum(axis=(2, 3), keepdims=True)
    stamps.flags.writeable = False
    return stamps


def _nearest_pixel(coordinate: np.ndarray, offsets: int) -> tuple[np.ndarray, np.ndarray]:
    """The pixel holding each position (pixel i spans [i − ½, i + ½)) and its offset bin."""
    pixel = np.floor(coordinate + 0.5)
    offset = np.minimum(((coordinate - pixel + 0.5) * offsets).astype(np.int64), offsets - 1)
    return pixel.astype(np.int64), offset


def _paint_stamps(
    flat: np.ndarray,
    shape: tuple[int, int],
    x: np.ndarray,
    y: np.ndarray,
    weights: np.ndarray,
    stamps: np.ndarray,
) -> None:
    """Add each cluster's stamp for its sub-pixel offset, times its weight, to ``flat``."""
    offsets, side = stamps.shape[0], stamps.shape[2]
    reach = side // 2
    steps = np.arange(-reach, reach + 1)
    per_batch = max(1, _MAX_PATCH_ELEMENTS // (side * side))
    for start in range(0, x.size, per_batch):
        batch = slice(start, start + per_batch)
        row, u = _nearest_pixel(x[batch], offsets)
        col, v = _nearest_pixel(y[batch], offsets)
        patch = stamps[u, v] * weights[batch][:, None, None]  # (n, m, m)
        rows = (row[:, None] + steps) % shape[0]
        cols = (col[:, None] + steps) % shape[1]
        index = rows[:, :, None] * shape[1] + cols[:, None, :]
        flat += np.bincount(index.ravel(), weights=patch.ravel(), minlength=flat.size)


def paint_profiles(
    shape: tuple[int, int],
    x: np.ndarray,
    y: np.ndarray,
    core_pixels: np.ndarray,
    weights: np.ndarray,
    core_ratio: float,
    bin_ratio: float = 1.1,
) -> np.ndarray:
    """Sum of truncated β profiles of total ``weights`` at (x, y) on a periodic grid.

    Positions are in pixels, pixel i spanning [i − ½, i + ½). Each profile is
    integrated over the pixels at its own sub-pixel position, to 1/32 pixel for
    stamps up to 40 pixels wide (1/8 for the largest): clusters are grouped in
    logarithmic bins of core radius (width ``bin_ratio``, anchored at one pixel, so a
    bin has the same profile in every map) and each bin's S × S offset stamps are
    computed once (:func:`_offset_stamps`). A profile truncated within
    ``_POINT_RADIUS`` of its centre is a point: all of it in the pixel that holds it.
    Nothing is interpolated between pixels (cloud-in-cell deposits are a second
    low-pass filter that cost 10–48 % of the power at ℓ = 2000–7000).
    ``painted.sum() == weights.sum()`` to rounding.
    """
    flat = np.zeros(shape[0] * shape[1])
    points = core_ratio * core_pixels < _POINT_RADIUS
    if points.any():
        row = np.floor(x[points] + 0.5).astype(np.int64) % shape[0]
        col = np.floor(y[points] + 0.5).astype(np.int64) % shape[1]
        flat += np.bincount(row * shape[1] + col, weights[points], minlength=flat.size)
    resolved = np.flatnonzero(~points)
    step = math.log(bin_ratio)
    bins = np.floor(np.log(core_pixels[resolved]) / step).astype(np.int64)
    order = np.argsort(bins, kind="stable")
    boundaries = np.flatnonzero(np.diff(bins[order])) + 1
    max_reach = (min(shape) - 1) // 2
    # One batch of patches per occupied bin (a few dozen), never a loop over clusters.
    for chunk in np.split(resolved[order], boundaries) if resolved.size else []:
        core = math.exp((math.floor(math.log(core_pixels[chunk[0]]) / step) + 0.5) * step)
        stamps = _offset_stamps(core, core_ratio, max_reach)
        _paint_stamps(flat, shape, x[chunk], y[chunk], weights[chunk], stamps)
    return flat.reshape(shape)


@cache
def _profile_transform_table(core_ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """ln q and u(q) of :func:`profile_transform` on a grid (Hankel transforms by quadrature)."""
    from scipy.special import j0

    x = np.linspace(0.0, core_ratio, 40_001)
    weight = x * beta_profile(x, core_ratio)
    ln_q = np.linspace(math.log(1e-3), math.log(3e3), 400)
    # 8 or more samples per period of J0 up to q = 3000 (a loop-free matrix of 1.6e7).
    kernel = j0(np.exp(ln_q)[:, None] * x[None, :]) * weight[None, :]
    values = np.trapezoid(kernel, x, axis=1) / np.trapezoid(weight, x)
    return ln_q, values


def profile_transform(q: np.ndarray, core_ratio: float) -> np.ndarray:
    """Normalised 2-D Fourier transform u(q) of the truncated projected β profile.

    u(q) = ∫₀^p 2πx J₀(qx) τ(x) dx / ∫₀^p 2πx τ(x) dx with q = ℓ·θ_c (u(0) = 1); zero
    beyond q = 3000, where it has fallen below 10⁻⁵.
    """
    ln_q, values = _profile_transform_table(float(core_ratio))
    with np.errstate(divide="ignore"):
        log_q = np.log(np.asarray(q, dtype=np.float64))
    return np.interp(log_q, ln_q, values, left=1.0, right=0.0)


def one_halo_spectrum(
    model: ClusterModel,
    parameters: KSZParameters,
    ell: np.ndarray,
    map_solid_angle: float,
    points_per_cell: int = 3,
) -> np.ndarray:
    """The KSZ power C_ℓ of the sky (μK², before any pixel window) of this cluster model.

    Poisson-placed clusters with independent Gaussian velocities: only the one-halo
    term, C_ℓ = (1/Ω) Σ λ (T_CMB/c)² σ_v² (∫τ dΩ)² u²(ℓθ_c), a Limber sum over the
    model's (z, ln M) cells, each cell's expected count λ spread uniformly over
    ``points_per_cell``² midpoints as :func:`draw_clusters` spreads its clusters.
    ``model`` is :func:`cluster_model` for a map of ``map_solid_angle`` sr.
    """
    fractions = (np.arange(points_per_cell) + 0.5) / points_per_cell
    z_low, z_width = model.z_edges[:-1], np.diff(model.z_edges)
    m_low, m_width = model.ln_mass_edges[:-1], np.diff(model.ln_mass_edges)
    z = (z_low[:, None] + fractions[None, :] * z_width[:, None]).ravel()  # (n_z·k,)
    ln_mass = (m_low[:, None] + fractions[None, :] * m_width[:, None]).ravel()  # (n_m·k,)
    z_points = np.repeat(z, ln_mass.size)
    mass_points = np.exp(np.tile(ln_mass, z.size))
    counts = np.repeat(np.repeat(model.expected_counts, points_per_cell, axis=0), points_per_cell)
    counts = counts / points_per_cell**2
    core_radius, tau_integral = cluster_profiles(model, parameters, mass_points, z_points)
    sigma_v = velocity_dispersion(model, mass_points, z_points)
    amplitude = counts * (model.t_cmb_uk * sigma_v / constants.C_KM_S * tau_integral) ** 2
    ell = np.asarray(ell, dtype=np.float64)
    profile = profile_transform(ell.reshape(-1, 1) * core_radius[None, :], parameters.core_ratio)
    return ((profile**2) @ amplitude / map_solid_angle).reshape(ell.shape)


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
    return paint_clusters(clusters, weights / dx**2, n_pixels, dx, parameters.core_ratio)


def paint_clusters(
    clusters: ClusterCatalogue, weights: np.ndarray, n_pixels: int, dx: float, core_ratio: float
) -> np.ndarray:
    """The β profiles of ``clusters``, each of total ``weights`` (μK × pixels), on an
    ``n_pixels`` square map of pixel side ``dx`` radians (:func:`paint_profiles`)."""
    return paint_profiles(
        (n_pixels, n_pixels),
        clusters.x,
        clusters.y,
        clusters.core_radius / dx,
        weights,
        core_ratio,
    )


#: Mean particle mass of the ionised intracluster gas, in proton masses.
_GAS_MU = 0.59
_ELECTRON_REST_KEV = 510.99895
_KEV_J = 1.602176634e-16


def virial_temperature_kev(
    model: ClusterModel, parameters: KSZParameters, mass: np.ndarray, z: np.ndarray
) -> np.ndarray:
    """The isothermal gas temperature kT = μ m_p G M / (2 R_vir) in keV (the singular
    isothermal sphere's; 5.6 keV for 10¹⁵ M⊙/h at z = 0 in the default cosmology), with
    the virial radius of :func:`cluster_profiles`."""
    core_radius, _ = cluster_profiles(model, parameters, mass, z)
    z_at = _uniform_grid_position(z, model.z_table)
    angular_distance = _lerp(model.comoving_distance, *z_at) / model.h / (1 + z)
    r_vir = core_radius * angular_distance * parameters.core_ratio  # physical Mpc
    velocity_squared = constants.G_MPC_KMS2_MSUN * (mass / model.h) / r_vir  # (km/s)²
    energy = _GAS_MU * constants.PROTON_MASS_KG * velocity_squared * 1e6 / 2  # J
    return energy / _KEV_J


def tsz_spectral_factor(frequency_ghz: float, t_cmb: float) -> float:
    """g(x) = x·coth(x/2) − 4, x = hν/kT_CMB: ΔT/T_CMB = g·y (−0.95 at 150 GHz)."""
    x = 6.62607015e-34 * frequency_ghz * 1e9 / (1.380649e-23 * t_cmb)
    return x / math.tanh(x / 2) - 4


def synthesise_tsz(
    cosmology: Cosmology,
    parameters: KSZParameters,
    n_pixels: int,
    pixel_arcmin: float,
    rng: np.random.Generator,
    residual: float,
    frequency_ghz: float,
    model: ClusterModel | None = None,
) -> np.ndarray:
    """The thermal SZ left after component separation (``residual`` of it, μK) of the
    clusters that ``rng`` draws: given the KSZ's generator of a realisation, the very
    clusters of its KSZ map (the same catalogue, the same β profiles).

    ΔT = T_CMB·g(ν)·y, y = τ·kT/(m_e c²) with the isothermal virial temperature
    (:func:`virial_temperature_kev`).
    """
    if not 0 <= residual <= 1:
        raise ValueError(f"tsz.residual must lie in [0, 1], got {residual!r}")
    dx = math.radians(pixel_arcmin / 60)
    if model is None:
        model = cluster_model(cosmology, parameters, map_solid_angle(n_pixels, pixel_arcmin))
    clusters = draw_clusters(model, parameters, n_pixels, rng)
    temperature = virial_temperature_kev(model, parameters, clusters.mass, clusters.z)
    g = tsz_spectral_factor(frequency_ghz, cosmology.t_cmb)
    weights = residual * model.t_cmb_uk * g * temperature / _ELECTRON_REST_KEV
    weights = weights * clusters.tau_integral / dx**2
    return paint_clusters(clusters, weights, n_pixels, dx, parameters.core_ratio)
