"""Cosmic strings: the Kaiser-Stebbins segment model (docs/simulations.md).

Time slices double in time from last scattering (or ``strings.z_start``) to today. In
each slice the number of straight string segments is Poisson with mean
N_H ∫ dV/ℓ_H³ over the map's light-cone shell of the slice, ℓ_H = c·t·(1+z) the
comoving Hubble length; every segment of a slice takes ℓ_H and the comoving distance
D at the slice's middle in ln t (one consistent point).
Each segment has an isotropic direction ŝ, a velocity v along a direction v̂
uniform in the plane ⊥ ŝ, and imprints a step of height
A = 8πGμ·γv·ẑ·(v̂ × ŝ)·T_CMB across its projection (half-length ½ξℓ_H|ŝ_⊥|/D, ξ =
``strings.segment_length``, half-width ½ℓ_H/D), tapered linearly to zero at the
half-width (a tent). Each pixel holds the imprint's average over the pixel, as the
CMB's and the KSZ's do. Segments are never shrunk: those that fit wrap on the torus,
larger ones are drawn over the map and their reach and clipped at its edges.

The painters are in ``nongauss.sims.string_painting``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

import nongauss.sims.cosmo as constants
from nongauss.parameters import Cosmology, StringParameters
from nongauss.sims.cosmo import age_gyr, comoving_distance_mpc
from nongauss.sims.string_painting import Segments, paint_segments, segment_extent

__all__ = [
    "Segments",
    "StringParameters",
    "StringSlices",
    "paint_segments",
    "string_slices",
    "synthesise_strings",
]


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
    z_grid = np.concatenate([[0.0], np.geomspace(1e-4, parameters.z_last_scattering, 400)])
    age = age_gyr(cosmology, z_grid)  # Gyr, decreasing with z
    distance_grid = comoving_distance_mpc(cosmology, z_grid)  # Mpc
    t_0 = age[0]
    # The earliest slice starts at last scattering, or at strings.z_start.
    t_ls = age[-1] if parameters.z_start is None else float(age_gyr(cosmology, parameters.z_start))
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
) -> Segments:
    """The segments of one map, none shrunk (docs/simulations.md).

    A slice whose segments reach at most (n − 1)/2 pixels from their centre wraps them
    on the torus, centres uniform over the map; a slice of larger ones draws them with
    centres uniform over the map widened by that reach on every side (the Poisson mean
    scaled by its area) and clips them at the map's edges: either way each point of the
    sky gets the model's mean density of segments, so the map's mean square is the
    model's integral.
    """
    scale = slices.hubble_length / slices.distance / dx  # ℓ_H/D, pixels
    # at least half-length + half-width (½ℓ_H/D·(ξ|ŝ_⊥| + 1)) and a pixel
    reach = np.ceil(0.5 * scale * (parameters.segment_length + 1)).astype(np.int64) + 2
    margin = np.where(2 * reach + 1 <= n_pixels, 0, reach)
    widened = ((n_pixels + 2.0 * margin) / n_pixels) ** 2
    counts = rng.poisson(slices.mean_count * widened)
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
    length = parameters.segment_length * scale[slice_of]
    half_length = 0.5 * length * s_perp
    half_width = 0.5 * scale[slice_of]
    side = n_pixels + 2.0 * margin[slice_of]
    centre = rng.random((n, 2)) * side[:, None] - margin[slice_of, None]
    segments = Segments(
        slice_of, centre, along, half_length, half_width, amplitude, margin[slice_of] == 0
    )
    # A clipped segment whose stamp misses the map paints nothing: dropped.
    extent = segment_extent(segments)
    touches = segments.wraps | np.all(
        (centre + extent[:, None] > -1) & (centre - extent[:, None] < n_pixels), axis=1
    )
    return Segments(*(getattr(segments, f)[touches] for f in Segments.__dataclass_fields__))


def synthesise_strings(
    cosmology: Cosmology,
    parameters: StringParameters,
    n_pixels: int,
    pixel_arcmin: float,
    rng: np.random.Generator,
) -> np.ndarray:
    """One cosmic-string map in μK for the configured Gμ (float64): every segment's
    tent-step averaged over the pixels, as the CMB and the KSZ are."""
    dx = math.radians(pixel_arcmin / 60)
    slices = string_slices(cosmology, parameters, (n_pixels * dx) ** 2)
    segments = _draw_segments(slices, parameters, n_pixels, dx, cosmology.t_cmb * 1e6, rng)
    return paint_segments(segments, n_pixels)
