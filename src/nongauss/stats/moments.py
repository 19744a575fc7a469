"""Population moments of transform coefficients (docs/transforms.md).

Excess kurtosis m4/m2² − 3 and skewness m3/m2^1.5 with central moments of
divisor n, accumulated in float64. For n Gaussian samples their standard
errors are about sqrt(24/n) and sqrt(6/n).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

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


#: Values per pass of the central moments: three float64 temporaries of this
#: length stay in the L2 cache (whole-band temporaries of millions do not: 1.7x slower),
#: and OpenBLAS computes a dot product of at most 10,000 values in one thread: so the
#: moments are the same bits with any number of BLAS threads, and wake none.
_CHUNK = 8192


#: The moments are summed unscaled while the mean squared deviation m2 lies in this
#: range (float64 work; float32: the second): then no d⁴ of a finite sample overflows and
#: none that matters underflows. Outside it (maps of 10⁻¹⁵⁰ or 10¹⁵⁰) the deviations are
#: divided by the largest first, in float64.
_UNSCALED_M2 = {np.float64: (1e-100, 1e100), np.float32: (1e-12, 1e12)}


def _power_sums(
    x: np.ndarray, centre: float, scale: float, dtype: type
) -> tuple[float, float, float, float]:
    """Σd, Σd², Σd³, Σd⁴ of d = (x − centre)/scale: each chunk in ``dtype`` work buffers,
    the chunks' sums added in float64."""
    length = min(_CHUNK, x.size)
    deviation, square = np.empty(length, dtype), np.empty(length, dtype)
    centre, factor = dtype(centre), dtype(1.0 / scale)  # operands of the work's precision
    s1 = s2 = s3 = s4 = 0.0
    for start in range(0, x.size, _CHUNK):
        chunk = x[start : start + _CHUNK]
        d, d2 = deviation[: chunk.size], square[: chunk.size]
        np.subtract(chunk, centre, out=d)
        if scale != 1.0:
            d *= factor
        np.multiply(d, d, out=d2)
        s1 += float(np.add.reduce(d))
        s2 += float(np.add.reduce(d2))
        s3 += float(np.dot(d2, d))
        s4 += float(np.dot(d2, d2))
    return s1, s2, s3, s4


def _central(sums: tuple[float, float, float, float], n: int) -> tuple[float, float, float]:
    """m2, m3, m4 about the mean from the power sums about a point near it (exact algebra:
    the point's offset from the mean, μ, is a rounding error, so nothing cancels)."""
    mu, p2, p3, p4 = (np.float64(total) / n for total in sums)  # inf, not OverflowError
    m2 = p2 - mu * mu
    m3 = p3 - 3 * mu * p2 + 2 * mu**3
    m4 = p4 - 4 * mu * p3 + 6 * mu * mu * p2 - 3 * mu**4
    return m2, m3, m4


def moments(values: np.ndarray) -> tuple[float, float]:
    """(skewness, excess kurtosis) of ``values`` with population moments.

    The mean first (float64), then the power sums of the deviations from it chunk by
    chunk, added in float64. A float64 sample is worked on in float64; a float32 one (the
    ridgelet and curvelet bands) in float32 within each chunk of 8,192, at half the
    memory traffic: the kurtosis of the study's bands moves by ≤ 5·10⁻⁷ (of 176 bands
    of four maps; tests/stats/test_moments.py). Where the
    squared deviations are too small or too large for their squares (values of 10⁻¹⁵⁰
    or 10¹⁵⁰) the deviations are divided by the largest one first, in float64: both
    moments are scale-free, so no finite sample under- or overflows.
    """
    x = np.asarray(values).ravel()
    if x.size < 2:
        raise ValueError(f"moments need at least 2 values, got {x.size}")
    mean = float(np.add.reduce(x, dtype=np.float64)) / x.size
    m2 = m3 = m4 = float("nan")
    for dtype in (np.float32, np.float64) if x.dtype == np.float32 else (np.float64,):
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):  # checked next
            m2, m3, m4 = _central(_power_sums(x, mean, 1.0, dtype), x.size)
        low, high = _UNSCALED_M2[dtype]
        if low < m2 < high and np.isfinite(m4):
            break
    else:
        # a constant sample has deviations of 0 (or of the mean's rounding): no spread
        if x.max() == x.min():
            raise ConstantSampleError("moments of a constant sample are undefined (zero variance)")
        largest = max(abs(float(x.max()) - mean), abs(float(x.min()) - mean))
        m2, m3, m4 = _central(_power_sums(x, mean, largest, np.float64), x.size)
        # one scaled deviation is ±1, so m2 >= 1/n: never 0 here
    return float(m3 / m2**1.5), float(m4 / m2**2 - 3.0)


def excess_kurtosis(values: np.ndarray) -> float:
    """Excess kurtosis m4/m2² − 3 (population moments, float64)."""
    return moments(values)[1]


def skewness(values: np.ndarray) -> float:
    """Skewness m3/m2^1.5 (population moments, float64)."""
    return moments(values)[0]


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
            if band.coefficients.size < 2:
                note = TOO_FEW_COEFFICIENTS
            else:
                try:
                    skew, kurt = moments(band.coefficients)
                except ConstantSampleError:
                    note = CONSTANT_BAND
            row = (name, band.label, kurt, skew, band.coefficients.size, note)
            for column, value in zip(STATISTICS_COLUMNS, row, strict=True):
                columns[column].append(value)
    return columns
