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
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

import nongauss.sims.cosmo as constants
from nongauss.parameters import Cosmology, StringParameters
from nongauss.sims.cosmo import colossus_cosmology

__all__ = [
    "Segments",
    "StringParameters",
    "StringSlices",
    "paint_segments",
    "string_slices",
    "synthesise_strings",
]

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
    t_0 = age[0]
    # The earliest slice starts at last scattering, or at strings.z_start.
    t_ls = age[-1] if parameters.z_start is None else float(cosmo.age(parameters.z_start))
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


@dataclass(frozen=True)
class Segments:
    """The segments of one map: per segment its slice, centre (pixels, rows then
    columns), unit direction on the sky ``along``, half-length and half-width (pixels),
    step height (μK) and whether it wraps on the torus (else it is clipped at the map's
    edges: a segment too large for the torus, drawn over the map and its reach)."""

    slice_of: np.ndarray
    centre: np.ndarray
    along: np.ndarray
    half_length: np.ndarray
    half_width: np.ndarray
    amplitude: np.ndarray
    wraps: np.ndarray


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
    extent = _extent(segments)
    touches = segments.wraps | np.all(
        (centre + extent[:, None] > -1) & (centre - extent[:, None] < n_pixels), axis=1
    )
    return Segments(*(getattr(segments, f)[touches] for f in Segments.__dataclass_fields__))


def _extent(segments: Segments) -> np.ndarray:
    """Half the side of the square that holds a segment's support (pixels)."""
    a0, a1 = np.abs(segments.along[:, 0]), np.abs(segments.along[:, 1])
    hl, hw = segments.half_length, segments.half_width
    return np.maximum(a0 * hl + a1 * hw, a1 * hl + a0 * hw)


def _ramp_moments(x: np.ndarray, h1: np.ndarray, h2: np.ndarray, ab: np.ndarray):
    """(C, R) at ``x``: the CDF of the trapezoid a pixel's coordinate across a line of
    direction (a, b) spreads over (widths a and b), and its integral (the smoothed ramp),
    as second differences of r²/2 and r³/6 (r = max(·, 0)); exact, stable for
    |x| ≤ h1 = (a + b)/2, where alone they are used."""
    c = np.zeros_like(x)
    r = np.zeros_like(x)
    for shift, sign in ((h1, 1.0), (h2, -1.0), (-h2, -1.0), (-h1, 1.0)):
        t = np.maximum(x + shift, 0.0)
        c += sign * t * t / 2
        r += sign * t * t * t / 6
    return c / ab, r / ab


def _smoothed_heaviside(x, h1, h2, ab):
    """The pixel average of H(x): 0 or 1 beyond h1, the trapezoid's CDF within."""
    near = np.abs(x) < h1
    value = (x > 0).astype(np.float64)
    value[near] = _ramp_moments(x[near], h1[near], h2[near], ab[near])[0]
    return value


def _smoothed_ramp(x, h1, h2, ab):
    """The pixel average of max(x, 0)."""
    near = np.abs(x) < h1
    value = np.maximum(x, 0.0)
    value[near] = _ramp_moments(x[near], h1[near], h2[near], ab[near])[1]
    return value


def _pixel_profile(u, w, half_length, half_width, a, b):
    """The pixel average of step(w)·tent(w)·box(u) (amplitude ±1): the profile across,
    sign(w) − w/W + [r(w − W) − r(−w − W)]/W, and along, H(u + L) − H(u − L), each
    averaged over the pixel (the product of the two averages: exact but at the few
    pixels of a segment's corners). Float64, 1-D arrays of equal length."""
    b = np.maximum(b, 1e-3)  # a line along an axis: a box of width 1 (the limit, to 1e-3)
    h1, h2, ab = 0.5 * (a + b), 0.5 * np.abs(a - b), a * b
    across = (
        2 * _smoothed_heaviside(w, h1, h2, ab)
        - 1
        - w / half_width
        + (_smoothed_ramp(w - half_width, h1, h2, ab) - _smoothed_ramp(-w - half_width, h1, h2, ab))
        / half_width
    )
    along = _smoothed_heaviside(u + half_length, h1, h2, ab) - _smoothed_heaviside(
        u - half_length, h1, h2, ab
    )
    return across * along


def _paint_batch(image, segments: Segments, start: np.ndarray, side: int) -> None:
    """Add the pixel averages of one batch of segments to ``image``, each over a window
    of ``side``² pixels from ``start`` (rows, columns; wrapped on the torus).

    The profile is linear in the pixel away from its lines (the step, the tent's edges,
    the ends), where its pixel average is its value at the pixel's centre (float32,
    positions to ~1e-4 pixel); the pixels those lines cross get the exact average
    (float64). ``np.add.at`` costs per window pixel: a bincount would also cost a whole
    map per batch, a term that grows as N⁴.
    """
    n_pixels = image.shape[0]
    dtype = np.float32
    offsets = np.arange(side)
    rows = (start[:, 0, None] + offsets) % n_pixels
    cols = (start[:, 1, None] + offsets) % n_pixels
    # Offsets of each window pixel's centre from the segment's centre, unwrapped: d0
    # down the rows, d1 along the columns, (n, m) each; u along, w across, (n, m, m).
    d0 = (start[:, 0, None] + offsets - segments.centre[:, 0, None]).astype(dtype)
    d1 = (start[:, 1, None] + offsets - segments.centre[:, 1, None]).astype(dtype)
    a0 = segments.along[:, 0, None].astype(dtype)
    a1 = segments.along[:, 1, None].astype(dtype)
    u = (d0 * a0)[:, :, None] + (d1 * a1)[:, None, :]
    w = (d1 * a0)[:, None, :] - (d0 * a1)[:, :, None]
    length = segments.half_length[:, None, None].astype(dtype)
    width = segments.half_width[:, None, None].astype(dtype)
    a = np.maximum(np.abs(segments.along[:, 0]), np.abs(segments.along[:, 1]))
    b = np.minimum(np.abs(segments.along[:, 0]), np.abs(segments.along[:, 1]))
    h1 = (0.5 * (a + b))[:, None, None].astype(dtype)
    absolute_u, absolute_w = np.abs(u), np.abs(w)
    value = np.sign(w) - w / width
    value *= (absolute_w < width) & (absolute_u <= length)
    near = (absolute_w < h1) | (np.abs(absolute_w - width) < h1)
    near |= np.abs(absolute_u - length) < h1
    near &= (absolute_u < length + h1) & (absolute_w < width + h1)
    which, i, j = np.nonzero(near)
    value[which, i, j] = _pixel_profile(
        u[which, i, j].astype(np.float64),
        w[which, i, j].astype(np.float64),
        segments.half_length[which],
        segments.half_width[which],
        a[which],
        b[which],
    )
    value *= (0.5 * segments.amplitude[:, None, None]).astype(dtype)
    index = rows[:, :, None] * n_pixels + cols[:, None, :]
    # float64 values: add.at has no fast path for a float32 operand into float64.
    np.add.at(image.reshape(-1), index.reshape(-1), value.reshape(-1).astype(np.float64))


def paint_segments(segments: Segments, n_pixels: int) -> np.ndarray:
    """The map (float64, μK) of ``segments``: each the pixel average of its tent-step.

    Windows are squares: a wrapping segment's of side 2·reach + 1 around its centre, a
    clipped one's of the longer side of its square's overlap with the map. Segments are
    grouped by slice and by window (steps of 25 %) and painted in batches of bounded
    size: a loop over a few
    dozen groups, never over segments; within a group in row order, so that a batch
    touches a band of the map (cache).
    """
    image = np.zeros((n_pixels, n_pixels))
    if segments.slice_of.size == 0:  # a sparse network: no string
        return image
    reach = np.ceil(_extent(segments)).astype(np.int64) + 1
    base = np.floor(segments.centre).astype(np.int64)
    # a clipped segment's window: the longer side of its square's overlap with the map
    low = np.clip(base - reach[:, None], 0, n_pixels)
    high = np.clip(base + reach[:, None] + 1, 0, n_pixels)
    overlap = np.maximum((high - low).max(axis=1), 1)
    side = np.where(segments.wraps, 2 * reach + 1, overlap)
    start = np.where(
        segments.wraps[:, None],
        base - reach[:, None],
        np.clip(low, 0, n_pixels - side[:, None]),
    )
    group = segments.slice_of * 1000 + np.ceil(np.log(side) / np.log(1.25)).astype(np.int64)
    order = np.lexsort((segments.centre[:, 0], group))
    boundaries = np.flatnonzero(np.diff(group[order])) + 1
    fields = Segments.__dataclass_fields__
    for members in np.split(order, boundaries):
        group_side = int(side[members].max())
        per_batch = max(1, _MAX_STAMP_ELEMENTS // group_side**2)
        for first in range(0, members.size, per_batch):
            batch = members[first : first + per_batch]
            # a window of the group's side, still inside the map for a clipped segment
            corner = np.where(
                segments.wraps[batch, None],
                start[batch] - (group_side - side[batch, None]) // 2,
                np.clip(start[batch], 0, n_pixels - group_side),
            )
            chosen = Segments(*(getattr(segments, f)[batch] for f in fields))
            _paint_batch(image, chosen, corner, group_side)
    return image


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
