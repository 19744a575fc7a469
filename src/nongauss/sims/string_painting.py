"""Painting string segments into maps of pixel averages (docs/simulations.md).

A segment imprints a step of height A across its projection, tapered linearly to zero
at its half-width (a tent), over its length; each pixel holds the imprint's average
over the pixel. Two painters: by the segments' lines (``_paint_sparse``: the pixels a
line crosses and the 5-point Laplacian's jumps between pixel centres, inverted on the
torus; the work goes with the lines' length) and window by window (``_paint_windows``,
for segments narrower than two pixels across, and the second method of the tests).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache

import numpy as np

__all__ = ["Segments", "paint_segments", "segment_extent"]

_MAX_STAMP_ELEMENTS = 500_000  # stamp pixels per batch: temporaries stay in cache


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


def segment_extent(segments: Segments) -> np.ndarray:
    """Half the side of the square that holds a segment's support (pixels)."""
    a0, a1 = np.abs(segments.along[:, 0]), np.abs(segments.along[:, 1])
    hl, hw = segments.half_length, segments.half_width
    return np.maximum(a0 * hl + a1 * hw, a1 * hl + a0 * hw)


def _ramp_moments(x: np.ndarray, h1: np.ndarray, h2: np.ndarray, ab: np.ndarray):
    """(C, R) at ``x``: the CDF of the trapezoid a pixel's coordinate across a line of
    direction (a, b) spreads over (widths a and b), and its integral (the smoothed ramp),
    as second differences of r²/2 and r³/6 (r = max(·, 0)); exact, stable for
    |x| ≤ h1 = (a + b)/2, where alone they are used. A line along an axis (b < 10⁻⁶,
    where the differences lose their digits) spreads a box of width a: its own, exact
    to O(b), formulas."""
    c = np.zeros_like(x)
    r = np.zeros_like(x)
    for shift, sign in ((h1, 1.0), (h2, -1.0), (-h2, -1.0), (-h1, 1.0)):
        t = np.maximum(x + shift, 0.0)
        c += sign * t * t / 2
        r += sign * t * t * t / 6
    c /= np.maximum(ab, 1e-12)
    r /= np.maximum(ab, 1e-12)
    box = np.flatnonzero(h1 - h2 < 1e-6)
    if box.size:
        width = (h1 + h2)[box]
        inside = np.clip(x[box] + 0.5 * width, 0.0, width)
        c[box] = inside / width
        r[box] = inside * inside / (2 * width)
    return c, r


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

    Segments at least two pixels wide across (W ≥ 2: every one of a 1.5′ map) are
    painted by their lines (_paint_sparse: the work goes with their lengths); narrower
    ones window by window (_paint_windows: with their areas, which are then small).
    """
    image = np.zeros((n_pixels, n_pixels))
    if segments.slice_of.size == 0:  # a sparse network: no string
        return image
    wide = segments.half_width >= _MIN_SPARSE_WIDTH
    for chosen, painter in ((wide, _paint_sparse), (~wide, _paint_windows)):
        if chosen.any():
            fields = Segments.__dataclass_fields__
            image += painter(Segments(*(getattr(segments, f)[chosen] for f in fields)), n_pixels)
    return image


_MIN_SPARSE_WIDTH = 2.0  # pixels: the lines across then lie ≥ 2 apart (see _strips)


def _paint_windows(segments: Segments, n_pixels: int) -> np.ndarray:
    """The map of ``segments`` painted over square windows, each pixel's value its
    centre's where no line crosses it and the exact average where one does.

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
    reach = np.ceil(segment_extent(segments)).astype(np.int64) + 1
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


# --- The sparse painter: a segment's imprint is linear but on five lines ---------------
#
# Each pixel of a map is P = Λ + E: Λ the imprint's value at the pixel's centre, E the
# pixel average less that value. E is zero but in the pixels its lines cross (the step,
# the tent's two edges, the two ends), and the 5-point Laplacian of Λ is zero but at
# pixels whose neighbour lies in another linear piece (a jump of the piece across an
# edge between two pixel centres). So the map is E plus the inverse Laplacian (on the
# torus, by FFT) of those jumps, plus its mean, fixed by one pixel evaluated directly:
# the work goes with the segments' lengths, not their areas (docs/simulations.md).

_MARGIN = 0.01  # pixels: strips generated this much wider than the sources they own
_NO_CLIP = 1 << 40
_FAR = 1e15  # pixels: a bound that never binds, finite so that it floors to an int64


def _lattice_points(centre, tangent, half_length, half_width, offset, low, high, walk):
    """Lattice points x = (i, j) + ``offset`` within strips |(x − c)·t̂| ≤ ℓ,
    |(x − c)·n̂| ≤ η (n̂ = t̂ rotated by 90°), i and j within [low, high] (per strip,
    two columns each): (strip, i, j), each point of a strip once. Vectorised over
    strips; ``walk`` "rows" or "columns" walks those (an edge lattice: one edge a line
    crosses per row, or per column), "auto" the rows of strips along the rows and the
    columns of the others (pixels: a few a row)."""
    if walk == "auto":
        along_rows = np.abs(tangent[:, 0]) >= np.abs(tangent[:, 1])
    else:
        along_rows = np.full(centre.shape[0], walk == "rows")
    parts = []
    for rows_major in (True, False):
        chosen = np.flatnonzero(along_rows == rows_major)
        if chosen.size == 0:
            continue
        axes = slice(None) if rows_major else slice(None, None, -1)
        strip, first, second = _row_walk(
            centre[chosen][:, axes],
            tangent[chosen][:, axes],
            half_length[chosen],
            half_width[chosen],
            offset[axes],
            low[chosen][:, axes],
            high[chosen][:, axes],
        )
        i, j = (first, second) if rows_major else (second, first)
        parts.append((chosen[strip], i, j))
    if not parts:
        empty = np.zeros(0, np.int64)
        return empty, empty, empty
    return tuple(np.concatenate(p) for p in zip(*parts, strict=True))


def _expand(lower: np.ndarray, upper: np.ndarray):
    """(owner, value) of every integer in [lower_k, upper_k], each interval in turn."""
    counts = np.maximum(upper - lower + 1, 0)
    owner = np.repeat(np.arange(counts.size), counts)
    first_position = np.cumsum(counts) - counts - lower  # a value = its position − this
    return owner, np.arange(owner.size) - first_position[owner]


def _interval(alpha, beta, bound):
    """The z with |α + βz| ≤ bound: (low, high), every z or none when β is 0."""
    flat = np.flatnonzero(np.abs(beta) < 1e-12)
    if flat.size:
        beta = beta.copy()
        beta[flat] = 1.0
    z_a, z_b = (-bound - alpha) / beta, (bound - alpha) / beta
    low, high = np.minimum(z_a, z_b), np.maximum(z_a, z_b)
    if flat.size:
        inside = np.abs(alpha[flat]) <= bound[flat]
        low[flat] = np.where(inside, -np.inf, np.inf)
        high[flat] = np.where(inside, np.inf, -np.inf)
    return low, high


def _integers(low, high, first, last):
    """ceil(low) and floor(high), within [first, last], as int64 (infinities bounded)."""
    low = np.maximum(np.ceil(np.clip(low, -1e15, 1e15)), first)
    high = np.minimum(np.floor(np.clip(high, -1e15, 1e15)), last)
    return low.astype(np.int64), high.astype(np.int64)


def _row_walk(centre, tangent, half_length, half_width, offset, low, high):
    """_lattice_points walking rows: per row the interval of columns in the strip,
    z ∈ y·m ± h for each of the two constraints (slopes and half-widths per strip)."""
    t0, t1 = tangent[:, 0], tangent[:, 1]
    reach = half_length * np.abs(t0) + half_width * np.abs(t1)
    row_low, row_high = centre[:, 0] - reach - offset[0], centre[:, 0] + reach - offset[0]
    # across, |−y t₁ + z t₀| ≤ η, and along, |y t₀ + z t₁| ≤ ℓ; a constraint whose
    # z-coefficient is 0 bounds only y, which the rows' reach already does
    flat_across, flat_along = np.abs(t0) < 1e-12, np.abs(t1) < 1e-12
    slope_across = np.where(flat_across, 0.0, t1 / np.where(flat_across, 1.0, t0))
    half_across = np.where(flat_across, _FAR, half_width / np.maximum(np.abs(t0), 1e-300))
    slope_along = np.where(flat_along, 0.0, -t0 / np.where(flat_along, 1.0, t1))
    half_along = np.where(flat_along, _FAR, half_length / np.maximum(np.abs(t1), 1e-300))
    # only the rows where the strip's centre line is within reach of the allowed columns
    # (a clipped segment's strips run far beyond the map)
    shift = centre[:, 1] - offset[1]
    middle, half = 0.5 * (low[:, 1] + high[:, 1]) - shift, 0.5 * (high[:, 1] - low[:, 1])
    y_low, y_high = _interval(-middle, slope_across, half + 1 + half_across)
    row_low = np.maximum(row_low, y_low + centre[:, 0] - offset[0])
    row_high = np.minimum(row_high, y_high + centre[:, 0] - offset[0])
    strip, rows = _expand(*_integers(row_low, row_high, low[:, 0], high[:, 0]))
    y = rows + (offset[0] - centre[strip, 0])
    z_across, z_along = y * slope_across[strip], y * slope_along[strip]
    h_across, h_along, z_shift = half_across[strip], half_along[strip], shift[strip]
    z_low = np.maximum(z_across - h_across, z_along - h_along) + z_shift
    z_high = np.minimum(z_across + h_across, z_along + h_along) + z_shift
    first = np.maximum(np.ceil(z_low), low[strip, 1]).astype(np.int64)
    last = np.minimum(np.floor(z_high), high[strip, 1]).astype(np.int64)
    line, cols = _expand(first, last)
    return strip[line], rows[line], cols


def _frame(segments: Segments, index: np.ndarray):
    """Per point: its segment's centre and direction (gathered once for many uses)."""
    return (
        segments.centre[index, 0],
        segments.centre[index, 1],
        segments.along[index, 0],
        segments.along[index, 1],
    )


def _across_along(frame, rows, cols):
    """(u, w) of points (rows, cols) in their segments' frames, pixels, float64: one
    expression for every use, so that a pixel gets one piece wherever it is asked."""
    c0, c1, a0, a1 = frame
    d0 = rows - c0
    d1 = cols - c1
    return d0 * a0 + d1 * a1, d1 * a0 - d0 * a1


def _piece(u, w, half_length, half_width):
    """Which linear piece a point is in: +1 or −1 (the step's sides), 0 outside
    (−L < u ≤ L and |w| < W, the conventions of the pixel averages' steps)."""
    inside = (np.abs(w) < half_width) & (u > -half_length) & (u <= half_length)
    return inside * (2.0 * (w > 0) - 1.0)


def _piece_value(piece, w, half_width):
    """The unit imprint's linear piece ``piece`` extended to a point at ``w``."""
    return piece * (1.0 - piece * w / half_width)  # piece − w/W, or 0 outside


def _deviations(x, h1, h2, ab, ramp: bool):
    """A pixel average less the centre value, for a line at normal offset ``x``: of
    the step, C(x) − H(x) (odd), and if ``ramp`` of max(x, 0), R(x) − max(x, 0) (even);
    both exactly zero beyond h1 (x is clipped there, where they vanish)."""
    x = np.clip(x, -h1, h1)
    # |x| ≤ h1: of _ramp_moments' four ramps, max(x + h1, 0) is x + h1, max(x − h1, 0) 0
    outer = x + h1
    inner_low, inner_high = np.maximum(x + h2, 0.0), np.maximum(x - h2, 0.0)
    scale = 1.0 / np.maximum(ab, 1e-12)
    c = (outer * outer - inner_low * inner_low - inner_high * inner_high) * (0.5 * scale)
    r = None
    if ramp:
        r = outer * outer * outer
        r -= inner_low * inner_low * inner_low
        r -= inner_high * inner_high * inner_high
        r *= scale / 6
    box = np.flatnonzero(h1 - h2 < 1e-6)  # along an axis: a box (see _ramp_moments)
    if box.size:
        width = (h1 + h2)[box]
        inside = x[box] + 0.5 * width
        c[box] = inside / width
        if ramp:
            r[box] = inside * inside / (2 * width)
    c -= x > 0
    if ramp:
        r -= np.maximum(x, 0.0)
    return c, r


_LINES, _ENDS = (0, 1, 2), (3, 4)  # strip labels: w = −W, 0, W; the ends u ≥ 0, u < 0
_LATTICES = (  # (offset of the lattice from the pixel centres, step to an edge's far end)
    ((0.0, 0.0), None),
    ((0.0, 0.5), (0, 1)),
    ((0.5, 0.0), (1, 0)),
)


def _reaches(segments: Segments, step):
    """(ρ_u, ρ_w): how far in u and in w a source of a lattice lies from the line that
    makes it: a pixel's centre from a line crossing the pixel (its projection's
    half-width, (|a₀| + |a₁|)/2, on either axis), an edge's midpoint from a line
    crossing the edge (half the edge's length times its component on the axis)."""
    a0, a1 = np.abs(segments.along[:, 0]), np.abs(segments.along[:, 1])
    if step is None:
        h1 = 0.5 * (a0 + a1)
        return h1, h1
    return (0.5 * a1, 0.5 * a0) if step == (0, 1) else (0.5 * a0, 0.5 * a1)


@dataclass(frozen=True)
class _Strips:
    """Strips round a segment's five lines that together hold every source of a
    lattice, and the rule that gives each point one strip: the lines (labels 0-2)
    own |u| < τ, the ends (3: u ≥ 0, 4: u < 0) the rest. (The two end strips of a
    segment shorter than they are wide overlap; u's sign still parts them.)"""

    segment: np.ndarray
    label: np.ndarray
    centre: np.ndarray
    tangent: np.ndarray
    half_length: np.ndarray
    half_width: np.ndarray
    threshold: np.ndarray  # τ, per segment


def _strips(segments: Segments, reach_u, reach_w, labels) -> _Strips:
    """The strips of ``labels`` (see _Strips), with margins of _MARGIN."""
    centre, along = segments.centre, segments.along
    across = np.stack([-along[:, 1], along[:, 0]], axis=1)
    length, width = segments.half_length, segments.half_width
    thin_u, thin_w = reach_u + 2 * _MARGIN, reach_w + 2 * _MARGIN
    threshold = length - reach_u - _MARGIN
    every, lines = np.arange(length.size), np.flatnonzero(threshold > 0)
    shift = length[:, None] * along
    table = {  # label: (segments, centre, tangent, half-length, half-width)
        3: (every, centre + shift, across, width + thin_w, thin_u),
        4: (every, centre - shift, across, width + thin_w, thin_u),
    }
    for label in _LINES:
        offset = (label - 1) * width[lines, None] * across[lines]
        table[label] = (
            lines,
            centre[lines] + offset,
            along[lines],
            (threshold + _MARGIN)[lines],
            thin_w[lines],
        )
    chosen = [table[label] for label in labels]
    return _Strips(
        np.concatenate([c[0] for c in chosen]),
        np.concatenate(
            [np.full(c[0].size, label) for label, c in zip(labels, chosen, strict=True)]
        ),
        *(np.concatenate([c[k] for c in chosen]) for k in range(1, 5)),
        threshold,
    )


def _owned_points(segments: Segments, strips: _Strips, offset, step, n: int):
    """The lattice points of ``strips`` and whether their strip owns them: (segment,
    owned, i, j, points). ``points`` is ((u, w),) at a pixel's centre, or an edge's
    ((u, w) at (i, j), (u, w) at (i, j) + step), whose midpoint, the mean of the two,
    decides its owner: the same numbers whichever strip walks the edge."""
    wraps = segments.wraps[strips.segment]
    low = np.where(wraps[:, None], -_NO_CLIP, np.zeros((1, 2), np.int64))
    high = np.where(wraps[:, None], _NO_CLIP, np.full((1, 2), n - 1))
    if step is not None:  # a clipped segment's edges with one end in the map
        low = low - np.where(wraps[:, None], 0, np.array(step)[None, :])
    walk = "auto" if step is None else ("rows" if step == (0, 1) else "columns")
    strip, i, j = _lattice_points(
        strips.centre,
        strips.tangent,
        strips.half_length,
        strips.half_width,
        np.array(offset),
        low,
        high,
        walk,
    )
    k, label = strips.segment[strip], strips.label[strip]
    frame = _frame(segments, k)
    if step is None:
        points = (_across_along(frame, i.astype(np.float64), j.astype(np.float64)),)
        u, w = points[0]
    else:
        points = (
            _across_along(frame, i.astype(np.float64), j.astype(np.float64)),
            _across_along(
                frame, (i + step[0]).astype(np.float64), (j + step[1]).astype(np.float64)
            ),
        )
        u, w = 0.5 * (points[0][0] + points[1][0]), 0.5 * (points[0][1] + points[1][1])
    # the owner (labels of _Strips), in arithmetic: np.where is slow on random masks
    at_ends = np.abs(u) >= strips.threshold[k]
    end = 3 + (u < 0)
    half = 0.5 * segments.half_width[k]
    line = 1 + (w > half).view(np.int8) - (w < -half).view(np.int8)
    owner = line + at_ends * (end - line)
    return k, owner == label, i, j, points


def _pixel_excess(segments: Segments, strips: _Strips, kind: str, wraps: bool, n: int):
    """E, each pixel's average less its centre value, of the pixels the strips own:
    (flat indices, values). ``kind`` is the strips': "step" (the step's line, label 1:
    E = 2A·(C − H)), "edges" (the tent's edges, labels 0 and 2: E = ±A·(R − r)/W),
    "ends" (labels 3 and 4: across and along, E = A_c e_u + e_w (B_c + e_u))."""
    k, owned, i, j, ((u, w),) = _owned_points(segments, strips, (0.0, 0.0), None, n)
    along = np.abs(segments.along)
    a, b = along.max(axis=1), along.min(axis=1)
    h1, h2, ab = (0.5 * (a + b))[k], (0.5 * np.abs(a - b))[k], (a * b)[k]
    width = segments.half_width[k]
    if kind == "step":
        value = 2 * _deviations(w, h1, h2, ab, ramp=False)[0]
    elif kind == "edges":
        sign = 2.0 * (w > 0) - 1.0
        value = _deviations(w - sign * width, h1, h2, ab, ramp=True)[1] * sign / width
    else:
        length = segments.half_length[k]
        # e_u: the along average's deviation, from the nearer end (both where the
        # segment is shorter than a pixel's reach)
        end = 2.0 * (u >= 0) - 1.0
        deviation_u = -end * _deviations(u - end * length, h1, h2, ab, ramp=False)[0]
        short = np.flatnonzero(length < h1)
        if short.size:
            far = u[short] + end[short] * length[short]
            deviation_u[short] += (
                end[short] * _deviations(far, h1[short], h2[short], ab[short], ramp=False)[0]
            )
        across_centre = _piece_value((np.abs(w) < width) * (2.0 * (w > 0) - 1.0), w, width)
        box = (u > -length) & (u <= length)  # the centre's, as _piece has it
        value = across_centre * deviation_u
        # e_w, at the corners only: where the nearest line across is within reach
        sign = (w > 0.5 * width) * 1.0 - (w < -0.5 * width)
        offset = w - sign * width
        corner = np.flatnonzero(np.abs(offset) < h1)
        step_dev, ramp_dev = _deviations(
            offset[corner], h1[corner], h2[corner], ab[corner], ramp=True
        )
        s_c = sign[corner]
        deviation_w = (s_c == 0) * 2 * step_dev + ramp_dev * s_c / width[corner]
        value[corner] += deviation_w * (box[corner] + deviation_u[corner])
    value *= 0.5 * segments.amplitude[k] * owned
    return (_flat_index(n, i, j, wraps),), (value,)


def _edge_jumps(segments: Segments, strips: _Strips, offset, step, wraps: bool, n: int):
    """The 5-point Laplacian of the centre values from the edges (i, j)-(i, j) + ``step``
    the strips own: at each end, the far end's value less its own piece's value
    extended to the far end (zero but where the two ends lie in different pieces):
    (flat indices, values), each a pair of arrays (the near ends, the far ends)."""
    k, owned, i, j, ((u_near, w_near), (u_far, w_far)) = _owned_points(
        segments, strips, offset, step, n
    )
    i_far, j_far = i + step[0], j + step[1]
    length, width = segments.half_length[k], segments.half_width[k]
    near = _piece(u_near, w_near, length, width)
    far = _piece(u_far, w_far, length, width)
    jump = np.flatnonzero(owned & (near != far))
    k, near, far, width = k[jump], near[jump], far[jump], width[jump]
    w_near, w_far, scale = w_near[jump], w_far[jump], 0.5 * segments.amplitude[k]
    to_near = _piece_value(far, w_far, width) - _piece_value(near, w_far, width)
    to_far = _piece_value(near, w_near, width) - _piece_value(far, w_near, width)
    flat = (
        _flat_index(n, i[jump], j[jump], wraps),
        _flat_index(n, i_far[jump], j_far[jump], wraps),
    )
    return flat, (scale * to_near, scale * to_far)


_CHUNK = 1 << 18  # lattice points a chunk: its temporaries stay in cache
_PIXEL_GROUPS = {"step": (1,), "edges": (0, 2), "ends": _ENDS}  # see _pixel_excess


def _subset(strips: _Strips, chosen) -> _Strips:
    """The strips ``chosen`` (an index or a slice); τ stays per segment."""
    return replace(
        strips,
        segment=strips.segment[chosen],
        label=strips.label[chosen],
        centre=strips.centre[chosen],
        tangent=strips.tangent[chosen],
        half_length=strips.half_length[chosen],
        half_width=strips.half_width[chosen],
    )


def _chunks(strips: _Strips, n: int):
    """The strips in consecutive runs of about _CHUNK lattice points (estimated: a
    strip's area, its length bounded by the map's for a clipped segment's)."""
    length = np.minimum(strips.half_length, n)
    estimate = np.cumsum(4 * (length + 0.5) * (strips.half_width + 0.5))
    bounds = np.searchsorted(estimate, np.arange(_CHUNK, estimate[-1], _CHUNK))
    for start, stop in zip(
        np.concatenate([[0], bounds]), np.concatenate([bounds, [estimate.size]]), strict=True
    ):
        if stop > start:
            yield _subset(strips, slice(start, stop))


def _paint_sparse(segments: Segments, n_pixels: int) -> np.ndarray:
    """The map of segments whose lines lie at least two pixels apart across (W ≥ 2)."""
    n = n_pixels
    sources = {"excess": ([], []), "jumps": ([], [])}  # E; the Laplacian of Λ
    for offset, step in _LATTICES:
        reach_u, reach_w = _reaches(segments, step)
        groups = _PIXEL_GROUPS if step is None else {"all": _LINES + _ENDS}
        for kind, labels in groups.items():
            strips = _strips(segments, reach_u, reach_w, labels)
            for wraps in (True, False):  # chunks of one kind: see _flat_index
                chosen = np.flatnonzero(segments.wraps[strips.segment] == wraps)
                if chosen.size == 0:
                    continue
                for part in _chunks(_subset(strips, chosen), n):
                    if step is None:
                        flat, value = _pixel_excess(segments, part, kind, wraps, n)
                        target = sources["excess"]
                    else:
                        flat, value = _edge_jumps(segments, part, offset, step, wraps, n)
                        target = sources["jumps"]
                    target[0].extend(flat)
                    target[1].extend(value)
    flat, value = _clipped_edges(segments, n)
    sources["jumps"][0].append(flat)
    sources["jumps"][1].append(value)
    excess, jumps = (
        _summed_map(np.concatenate(flat), np.concatenate(value), n)
        for flat, value in sources.values()
    )
    image = excess + _inverse_laplacian(jumps)
    # the mean, which the Laplacian does not see: one pixel, (0, 0), evaluated directly
    image += _pixel_value(segments, n, 0, 0) - image[0, 0]
    return image


def _flat_index(n: int, rows, cols, wraps: bool) -> np.ndarray:
    """Flat indices into the n × n map: wrapped on the torus for wrapping segments (the
    few points beyond an edge, by a modulo on them alone), else n² (a bin dropped) for a
    point outside the map."""
    flat = rows * n + cols
    outside = np.flatnonzero((rows < 0) | (rows >= n) | (cols < 0) | (cols >= n))
    if outside.size:
        flat[outside] = (rows[outside] % n) * n + cols[outside] % n if wraps else n * n
    return flat


def _summed_map(flat: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    """The n × n map of values added at flat indices (_flat_index)."""
    return np.bincount(flat, weights=values, minlength=n * n + 1)[: n * n].reshape(n, n)


def _clipped_edges(segments: Segments, n: int):
    """A clipped segment is cut at the map's edges, which the torus joins: at an edge
    pixel the Laplacian takes the far side's centre value for the one beyond the edge
    (flat indices, values)."""
    clipped = np.flatnonzero(~segments.wraps)
    k = np.repeat(clipped, n)
    frame = _frame(segments, k)
    line = np.tile(np.arange(n), clipped.size)
    length, width = segments.half_length[k], segments.half_width[k]
    scale = 0.5 * segments.amplitude[k]

    def centre_value(position, transpose):
        rows, cols = (position, line) if transpose else (line, position)
        u, w = _across_along(frame, rows.astype(np.float64), cols.astype(np.float64))
        return scale * _piece_value(_piece(u, w, length, width), w, width)

    flat, values = [], []
    for edge, beyond, far_side in ((n - 1, n, 0), (0, -1, n - 1)):
        at_edge, at_beyond, at_far = (np.full(k.size, v) for v in (edge, beyond, far_side))
        for transpose in (False, True):
            values.append(centre_value(at_far, transpose) - centre_value(at_beyond, transpose))
            rows, cols = (at_edge, line) if transpose else (line, at_edge)
            flat.append(_flat_index(n, rows, cols, wraps=True))  # in the map
    return np.concatenate(flat), np.concatenate(values)


@cache
def _laplacian_symbol(n: int) -> np.ndarray:
    """The 5-point Laplacian's eigenvalues on the n×n torus (rfft2 layout); 1 at k = 0."""
    k0 = 2 * np.cos(2 * np.pi * np.fft.fftfreq(n))
    k1 = 2 * np.cos(2 * np.pi * np.fft.rfftfreq(n))
    symbol = k0[:, None] + k1[None, :] - 4.0
    symbol[0, 0] = 1.0
    return symbol


def _inverse_laplacian(jumps: np.ndarray) -> np.ndarray:
    """The zero-mean map whose 5-point Laplacian on the torus is ``jumps``."""
    n = jumps.shape[0]
    spectrum = np.fft.rfft2(jumps) / _laplacian_symbol(n)
    spectrum[0, 0] = 0.0
    return np.fft.irfft2(spectrum, s=jumps.shape)


def _pixel_value(segments: Segments, n: int, row: int, col: int) -> float:
    """The exact value of pixel (row, col): every segment's pixel average there."""
    d0 = row - segments.centre[:, 0]
    d1 = col - segments.centre[:, 1]
    d0 = np.where(segments.wraps, (d0 + n / 2) % n - n / 2, d0)
    d1 = np.where(segments.wraps, (d1 + n / 2) % n - n / 2, d1)
    a0, a1 = segments.along[:, 0], segments.along[:, 1]
    u, w = d0 * a0 + d1 * a1, d1 * a0 - d0 * a1
    a = np.maximum(np.abs(a0), np.abs(a1))
    b = np.minimum(np.abs(a0), np.abs(a1))
    unit = _pixel_profile(u, w, segments.half_length, segments.half_width, a, b)
    return float(np.sum(0.5 * segments.amplitude * unit))
