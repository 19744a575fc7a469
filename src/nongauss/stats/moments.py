"""Population moments of transform coefficients (docs/transforms.md).

Excess kurtosis m4/m2² − 3 and skewness m3/m2^1.5 with central moments of
divisor n, accumulated in float64. For n Gaussian samples their standard
errors are about sqrt(24/n) and sqrt(6/n).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from nongauss.blas import one_blas_thread

__all__ = [
    "CONSTANT_BAND",
    "STATISTICS_COLUMNS",
    "TOO_FEW_COEFFICIENTS",
    "ConstantSampleError",
    "band_moments",
    "excess_kurtosis",
    "moments",
    "skewness",
]

#: Columns of :func:`band_moments` (and of :func:`nongauss.analyse_map`'s table).
STATISTICS_COLUMNS: tuple[str, ...] = (
    "transform",
    "band",
    "kurtosis",
    "skewness",
    "n_coefficients",
    "note",
)

#: Notes of :func:`band_moments`: why a band's statistics are NaN ("" when they are not).
CONSTANT_BAND = "constant band: zero variance"
TOO_FEW_COEFFICIENTS = "fewer than 2 coefficients"


class ConstantSampleError(ValueError):
    """The sample has no variance: its skewness and kurtosis are undefined."""


#: Values per piece of the power sums (at most): the work buffers of a piece stay in the
#: L2 cache (whole-band temporaries of millions do not: 1.7x slower), and OpenBLAS
#: computes a dot product of at most 10,000 values in one thread: so the moments are the
#: same bits with any number of BLAS threads, and wake none.
_CHUNK = 10_000

#: The moments are summed unscaled while the mean squared deviation m2 lies in this
#: range (float64 work; float32: the second): then no d⁴ of a finite sample overflows and
#: none that matters underflows. Outside it (maps of 10⁻¹⁵⁰ or 10¹⁵⁰) the deviations are
#: divided by the largest first, in float64.
_UNSCALED_M2 = {np.float64: (1e-100, 1e100), np.float32: (1e-12, 1e12)}

#: The power sums are taken about a point p near the mean (the first piece's mean: no
#: pass over the sample for the mean), and again about the mean when p is further than
#: this many standard deviations from it: the terms that p's offset δ adds to the sums
#: about p (6δ²·m2 + δ⁴ in m4, ≤ 1.5 % of it here) cancel exactly in the central moments'
#: algebra, and at this size amplify no rounding of the float32 work.
_SHIFT_TOLERANCE = 0.05


def _pieces(x: np.ndarray, limit: int = _CHUNK) -> list[np.ndarray]:
    """``x`` in C order as views of at most ``limit`` values: slices of a contiguous
    array, else groups along the first axis of a strided one (a ridgelet band's interior
    blocks), split further where one entry of that axis is larger than ``limit``."""
    if x.ndim <= 1 or x.flags.c_contiguous:
        flat = x.reshape(-1)
        return [flat[start : start + limit] for start in range(0, flat.size, limit)]
    inner = x[0].size
    if inner > limit:
        return [piece for entry in x for piece in _pieces(entry, limit)]
    group = limit // inner
    return [x[start : start + group] for start in range(0, x.shape[0], group)]


def _power_sums(
    pieces: list[np.ndarray], centre: float, scale: float, dtype: type
) -> tuple[float, float, float, float]:
    """Σd, Σd², Σd³, Σd⁴ of d = (x − centre)/scale over the pieces of x: each piece in
    ``dtype`` work buffers (Σd² pairwise, the others dot products), the pieces' sums
    added in float64."""
    length = max(piece.size for piece in pieces)
    deviation, square = np.empty(length, dtype), np.empty(length, dtype)
    ones = np.ones(length, dtype)
    # operands of the work's precision; a divisor, as 1/scale overflows for scales below
    # 10⁻³⁰⁸ (the deviations of a map of 10⁻³⁰⁰)
    centre, divisor = dtype(centre), dtype(scale)
    s1 = s2 = s3 = s4 = 0.0
    for piece in pieces:
        d, d2 = deviation[: piece.size], square[: piece.size]
        np.subtract(piece, centre, out=d.reshape(piece.shape))
        if scale != 1.0:
            d /= divisor
        np.multiply(d, d, out=d2)
        s1 += float(np.dot(d, ones[: piece.size]))
        s2 += float(np.add.reduce(d2))  # pairwise: dot(d, d) biases m2 by ~3e-7 in float32
        s3 += float(np.dot(d2, d))
        s4 += float(np.dot(d2, d2))
    return s1, s2, s3, s4


def _central(sums: tuple[float, float, float, float], n: int) -> tuple[float, float, float]:
    """m2, m3, m4 about the mean from the power sums about a point near it (exact algebra:
    the point's offset from the mean, μ, is small against the spread, so nothing cancels)."""
    mu, p2, p3, p4 = (np.float64(total) / n for total in sums)  # inf, not OverflowError
    m2 = p2 - mu * mu
    m3 = p3 - 3 * mu * p2 + 2 * mu**3
    m4 = p4 - 4 * mu * p3 + 6 * mu * mu * p2 - 3 * mu**4
    return m2, m3, m4


def _about_the_mean(
    pieces: list[np.ndarray], n: int, point: float, dtype: type
) -> tuple[float, float, float, float]:
    """(m2, m3, m4, the mean): the power sums about ``point``, taken again about the mean
    they give when ``point`` is too far from it (:data:`_SHIFT_TOLERANCE`)."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):  # the caller checks
        sums = _power_sums(pieces, point, 1.0, dtype)
        m2, m3, m4 = _central(sums, n)
        offset = float(np.float64(sums[0]) / n)
        if not offset * offset <= _SHIFT_TOLERANCE**2 * m2:  # also when m2 is NaN
            point += offset
            sums = _power_sums(pieces, point, 1.0, dtype)
            m2, m3, m4 = _central(sums, n)
            point += float(np.float64(sums[0]) / n)
    return m2, m3, m4, point


@one_blas_thread()
def moments(values: np.ndarray) -> tuple[float, float]:
    """(skewness, excess kurtosis) of ``values`` (any shape) with population moments.

    Power sums of the deviations from a point near the mean, piece by piece
    (:func:`_pieces`: a strided view is read without a whole copy), added in float64.
    A float64 sample is worked on in float64; a float32 one (the ridgelet and curvelet
    bands) in float32 within each piece of at most :data:`_CHUNK` values, at half the memory
    traffic: the kurtosis of the study's bands moves by ≤ 5·10⁻⁷ against float64 work
    (tests/stats/test_moments.py). Where the squared deviations are too small or too
    large for their squares (values of 10⁻¹⁵⁰ or 10¹⁵⁰) the deviations are divided by
    the largest one first, in float64: both moments are scale-free, so no finite sample
    under- or overflows.
    """
    x = np.asarray(values)
    if x.size < 2:
        raise ValueError(f"moments need at least 2 values, got {x.size}")
    pieces = _pieces(x)
    first = pieces[0]
    point = float(np.add.reduce(first, axis=None, dtype=np.float64)) / first.size
    m2 = m3 = m4 = float("nan")
    for dtype in (np.float32, np.float64) if x.dtype == np.float32 else (np.float64,):
        m2, m3, m4, mean = _about_the_mean(pieces, x.size, point, dtype)
        low, high = _UNSCALED_M2[dtype]
        if low < m2 < high and np.isfinite(m4):
            break
    else:
        # a constant sample has deviations of 0 (or of the mean's rounding): no spread
        largest_value, smallest_value = float(x.max()), float(x.min())
        if largest_value == smallest_value:
            raise ConstantSampleError("moments of a constant sample are undefined (zero variance)")
        if not np.isfinite(mean):  # the sums overflowed: the mean from float64 sums
            mean = float(np.add.reduce(x, axis=None, dtype=np.float64)) / x.size
        largest = max(abs(largest_value - mean), abs(smallest_value - mean))
        m2, m3, m4 = _central(_power_sums(pieces, mean, largest, np.float64), x.size)
        # one scaled deviation is ±1, so m2 >= 1/n: never 0 here
    return float(m3 / m2**1.5), float(m4 / m2**2 - 3.0)


def excess_kurtosis(values: np.ndarray) -> float:
    """Excess kurtosis m4/m2² − 3 (population moments, float64)."""
    return moments(values)[1]


def skewness(values: np.ndarray) -> float:
    """Skewness m3/m2^1.5 (population moments, float64)."""
    return moments(values)[0]


@one_blas_thread()
def band_moments(bands: Mapping[str, Sequence[Any]]) -> dict[str, list]:
    """:data:`STATISTICS_COLUMNS` of every band of ``{table name: bands}`` (plain lists).

    A band whose coefficients are all equal (an empty KSZ map, a constant map) or that
    has fewer than 2 has no defined skewness or kurtosis: NaN, not an error, and its
    ``note`` says why (:data:`CONSTANT_BAND`, :data:`TOO_FEW_COEFFICIENTS`).
    """
    columns: dict[str, list] = {name: [] for name in STATISTICS_COLUMNS}
    for name, table_bands in bands.items():
        for band in table_bands:
            note = ""
            skew = kurt = float("nan")
            if band.size < 2:
                note = TOO_FEW_COEFFICIENTS
            else:
                try:
                    skew, kurt = moments(band.values)
                except ConstantSampleError:
                    note = CONSTANT_BAND
            row = (name, band.label, kurt, skew, band.size, note)
            for column, value in zip(STATISTICS_COLUMNS, row, strict=True):
                columns[column].append(value)
    return columns
