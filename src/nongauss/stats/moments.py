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
#: range: then no d⁴ of a finite sample overflows and none that matters underflows.
#: Outside it (maps of 10⁻¹⁵⁰ or 10¹⁵⁰) the deviations are divided by the largest first.
_UNSCALED_M2 = (1e-100, 1e100)


def _central_sums(x: np.ndarray, mean: float, scale: float) -> tuple[float, float, float]:
    """Σd², Σd³, Σd⁴ of d = (x − mean)/scale, chunk by chunk in float64 work buffers."""
    length = min(_CHUNK, x.size)
    deviation, square = np.empty(length), np.empty(length)
    m2 = m3 = m4 = 0.0
    mean = np.float64(mean)  # a float64 operand: a float32 chunk is subtracted in float64
    for start in range(0, x.size, _CHUNK):
        chunk = x[start : start + _CHUNK]
        d, d2 = deviation[: chunk.size], square[: chunk.size]
        np.subtract(chunk, mean, out=d)
        if scale != 1.0:
            d /= scale
        np.multiply(d, d, out=d2)
        m2 += float(np.add.reduce(d2))
        m3 += float(np.dot(d2, d))
        m4 += float(np.dot(d2, d2))
    return m2, m3, m4


def moments(values: np.ndarray) -> tuple[float, float]:
    """(skewness, excess kurtosis) of ``values`` with population moments, float64.

    The mean first, then the central sums chunk by chunk, in float64 whatever the
    input's precision. Where the squared deviations are too small or too large for
    their squares to be summed (values of 10⁻¹⁵⁰ or 10¹⁵⁰) the deviations are divided
    by the largest one first: both moments are scale-free, so no finite sample under-
    or overflows.
    """
    x = np.asarray(values).ravel()
    if x.size < 2:
        raise ValueError(f"moments need at least 2 values, got {x.size}")
    mean = float(np.add.reduce(x, dtype=np.float64)) / x.size
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):  # checked next
        m2, m3, m4 = _central_sums(x, mean, 1.0)
    if not _UNSCALED_M2[0] < m2 / x.size < _UNSCALED_M2[1] or not np.isfinite(m4):
        # a constant sample has deviations of 0 (or of the mean's rounding): no spread
        if x.max() == x.min():
            raise ConstantSampleError("moments of a constant sample are undefined (zero variance)")
        largest = max(abs(float(x.max()) - mean), abs(float(x.min()) - mean))
        m2, m3, m4 = _central_sums(x, mean, largest)
        # one scaled deviation is ±1, so m2 >= 1/n: never 0 here
    m2, m3, m4 = m2 / x.size, m3 / x.size, m4 / x.size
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
