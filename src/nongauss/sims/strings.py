"""Cosmic strings: the Kaiser-Stebbins segment model (docs/simulations.md).

Time slices double in time from last scattering to today. In each slice the number
of straight string segments is Poisson with mean N_H ∫ dV/ℓ_H³ over the map's
light-cone shell of the slice, ℓ_H = c·t·(1+z) the comoving Hubble length; every
segment of a slice takes ℓ_H and the comoving distance D at the slice's middle in
ln t (one consistent point).
Each segment has an isotropic direction ŝ, a velocity v along a direction v̂
uniform in the plane ⊥ ŝ, and imprints a step of height
A = 8πGμ·γv·ẑ·(v̂ × ŝ)·T_CMB across its projection (half-length ½ℓ_H|ŝ_⊥|/D,
half-width ½ℓ_H/D), tapered linearly to zero at the half-width (a tent) with a
one-pixel ramp across the step. Maps are periodic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

import nongauss.sims.cosmo as constants
from nongauss.parameters import Cosmology, StringParameters
from nongauss.sims.cosmo import colossus_cosmology

__all__ = ["StringParameters", "StringSlices", "string_slices", "synthesise_strings"]

_MAX_STAMP_ELEMENTS = 500_000  # stamp pixels per batch: temporaries stay in cache


@dataclass(frozen=True)
class StringSlices:
    """Per time slice: its mid-time (in ln t) geometry and its mean segment count.

    ``time_gyr``, ``redshift``, ``distance`` (comoving, Mpc) and ``hubble_length``
    (comoving ℓ_H = c·t·(1+z), Mpc) are taken at one point of the slice, its middle
    in ln t, and set every segment's size (ℓ_H/D); ``mean_count`` is the model's
    integral of N_H dV/ℓ_H³ over the slice's light-cone shell.
    """

    time_gyr: np.ndarray
    redshift: np.ndarray
    distance: np.ndarray
    hubble_length: np.ndarray
    mean_count: np.ndarray
    edges_gyr: np.ndarray  # slice boundaries in time, last scattering to today


_STEPS_PER_SLICE = 64  # quadrature nodes in ln t within a slice (a doubling of t)


@cache
def string_slices(
    cosmology: Cosmology, parameters: StringParameters, map_solid_angle: float
) -> StringSlices:
    """Time slices [t_k, t_{k+1}), t_k = 2^k t_ls up to today, and the strings in each.

    The mean count is N_H ∫ dV/ℓ_H(t)³ over the shell of comoving volume
    dV = Ω D² dD that the slice's times cover (a quadrature in ln t). Taking ℓ_H at a
    slice's start and D at its far edge, as the first version did, gave 50 % more
    segments (10,651 a map instead of the model's 7,100).
    """
    cosmo = colossus_cosmology(cosmology, interpolation=False)
    z_grid = np.concatenate([[0.0], np.geomspace(1e-4, parameters.z_last_scattering, 400)])
    age = cosmo.age(z_grid)  # Gyr, decreasing with z
    distance_grid = cosmo.comovingDistance(z_min=0.0, z_max=z_grid) / cosmology.h  # Mpc
    t_ls, t_0 = age[-1], age[0]
    n_slices = int(math.floor(math.log2(t_0 / t_ls))) + 1
    edges = np.append(t_ls * 2.0 ** np.arange(n_slices), t_0)
    # ln t nodes: the edges of each slice and _STEPS_PER_SLICE - 1 points between.
    fractions = np.linspace(0.0, 1.0, _STEPS_PER_SLICE + 1)
    ln_t = np.log(edges[:-1])[:, None] + fractions[None, :] * np.diff(np.log(edges))[:, None]
    times = np.exp(ln_t)  # (n_slices, steps + 1)
    ln_age = np.log(age[::-1])  # increasing
    redshift = np.interp(ln_t, ln_age, z_grid[::-1])
    distance = np.interp(ln_t, ln_age, distance_grid[::-1])
    hubble_length = constants.MPC_PER_GYR_C * times * (1 + redshift)
    # dN = N_H Ω D² |dD| / ℓ_H³, by the trapezoidal rule in D along each slice.
    density = parameters.per_hubble_volume * map_solid_angle * distance**2 / hubble_length**3
    counts = np.sum(0.5 * (density[:, 1:] + density[:, :-1]) * -np.diff(distance, axis=1), axis=1)
    middle = _STEPS_PER_SLICE // 2
    return StringSlices(
        time_gyr=times[:, middle],
        redshift=redshift[:, middle],
        distance=distance[:, middle],
        hubble_length=hubble_length[:, middle],
        mean_count=counts,
        edges_gyr=edges,
    )


def _draw_segments(
    slices: StringSlices,
    parameters: StringParameters,
    n_pixels: int,
    dx: float,
    t_cmb_uk: float,
    rng: np.random.Generator,
):
    counts = rng.poisson(slices.mean_count)
    slice_of = np.repeat(np.arange(counts.size), counts)
    n = slice_of.size
    # Isotropic direction ŝ, velocity direction uniform in the plane ⊥ ŝ.
    s = rng.standard_normal((n, 3))
    s /= np.linalg.norm(s, axis=1, keepdims=True)
    helper = np.where(np.abs(s[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]])
    e1 = np.cross(s, helper)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(s, e1)
    phase = rng.random(n) * 2 * np.pi
    v = np.cos(phase)[:, None] * e1 + np.sin(phase)[:, None] * e2
    amplitude = 8 * np.pi * parameters.g_mu * parameters.gamma_v * np.cross(v, s)[:, 2] * t_cmb_uk
    s_perp = np.hypot(s[:, 0], s[:, 1])
    along = s[:, :2] / np.maximum(s_perp, 1e-12)[:, None]
    scale = slices.hubble_length[slice_of] / slices.distance[slice_of] / dx  # ℓ_H/D, pixels
    half_length = 0.5 * scale * s_perp
    half_width = 0.5 * scale
    # Shrink a segment whose extent would not fit on the torus.
    shrink = np.minimum(1.0, 0.5 * n_pixels / (half_length + half_width))
    centre = rng.random((n, 2)) * n_pixels
    return slice_of, centre, along, half_length * shrink, half_width * shrink, amplitude


def _paint_batch(image, centre, along, half_length, half_width, amplitude, reach, ramp_pixels):
    """Add the stamps of one batch of segments (all of side 2·reach + 1) to ``image``.

    Stamp values are computed in float32 (positions to ~1e-4 pixel) and added into
    the float64 map with ``np.add.at``, whose cost is per stamp pixel: a bincount
    would also cost a whole map per batch, a term that grows as N⁴.
    """
    n_pixels = image.shape[0]
    dtype = np.float32
    offsets = np.arange(-reach, reach + 1, dtype=dtype)
    base = np.floor(centre).astype(np.int64)
    frac = (centre - base).astype(dtype)
    a0 = along[:, 0, None].astype(dtype)
    a1 = along[:, 1, None].astype(dtype)
    # Offsets of each stamp pixel from the exact centre: d0 down the rows, d1 along
    # the columns, (n, m) each; u along the segment, w across it, (n, m, m).
    d0 = offsets[None, :] - frac[:, 0, None]
    d1 = offsets[None, :] - frac[:, 1, None]
    u = (d0 * a0)[:, :, None] + (d1 * a1)[:, None, :]
    w = (d1 * a0)[:, None, :] - (d0 * a1)[:, :, None]
    inside = np.abs(u, out=u) <= half_length[:, None, None].astype(dtype)
    del u
    tent = np.abs(w)
    tent *= (-1 / half_width[:, None, None]).astype(dtype)
    tent += 1
    np.maximum(tent, 0, out=tent)
    w *= dtype(2 / ramp_pixels)  # the anti-aliasing ramp across the step
    np.clip(w, -1, 1, out=w)
    w *= tent
    del tent
    w *= (0.5 * amplitude[:, None, None]).astype(dtype)
    w *= inside
    rows = (base[:, 0, None] + np.arange(-reach, reach + 1)) % n_pixels
    cols = (base[:, 1, None] + np.arange(-reach, reach + 1)) % n_pixels
    index = rows[:, :, None] * n_pixels + cols[:, None, :]
    # float64 values: add.at has no fast path for a float32 operand into float64.
    np.add.at(image.reshape(-1), index.reshape(-1), w.reshape(-1).astype(np.float64))


def synthesise_strings(
    cosmology: Cosmology,
    parameters: StringParameters,
    n_pixels: int,
    pixel_arcmin: float,
    rng: np.random.Generator,
) -> np.ndarray:
    """One cosmic-string map in μK for the configured Gμ (float64, periodic)."""
    dx = math.radians(pixel_arcmin / 60)
    slices = string_slices(cosmology, parameters, (n_pixels * dx) ** 2)
    slice_of, centre, along, half_length, half_width, amplitude = _draw_segments(
        slices, parameters, n_pixels, dx, cosmology.t_cmb * 1e6, rng
    )
    image = np.zeros((n_pixels, n_pixels))
    if slice_of.size == 0:  # a sparse network (small strings.per_hubble_volume): no string
        return image
    # Stamps are squares of side 2·reach + 1; segments are grouped by slice and by
    # reach (steps of 25 %) and painted in batches of bounded size: a loop over a few
    # dozen groups, never over segments. Within a group, segments go in row order, so
    # the stamps of one batch touch a band of the map, not all of it (cache).
    extent = np.maximum(
        np.abs(along[:, 0]) * half_length + np.abs(along[:, 1]) * half_width,
        np.abs(along[:, 1]) * half_length + np.abs(along[:, 0]) * half_width,
    )
    reach = np.minimum(np.ceil(extent).astype(np.int64) + 1, (n_pixels - 1) // 2)
    group = slice_of * 1000 + np.ceil(np.log(reach) / np.log(1.25)).astype(np.int64)
    order = np.lexsort((centre[:, 0], group))
    boundaries = np.flatnonzero(np.diff(group[order])) + 1
    for members in np.split(order, boundaries):
        group_reach = int(reach[members].max())
        per_batch = max(1, _MAX_STAMP_ELEMENTS // (2 * group_reach + 1) ** 2)
        for start in range(0, members.size, per_batch):
            batch = members[start : start + per_batch]
            _paint_batch(
                image,
                centre[batch],
                along[batch],
                half_length[batch],
                half_width[batch],
                amplitude[batch],
                group_reach,
                parameters.ramp_pixels,
            )
    return image
