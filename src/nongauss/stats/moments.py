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


def moments(values: np.ndarray) -> tuple[float, float]:
    """(skewness, excess kurtosis) of ``values`` with population moments, float64.

    The mean first, then the central sums chunk by chunk, in float64 whatever the
    input's precision, of the deviations divided by the largest one: both moments are
    scale-free, and so no finite sample under- or overflows (values of 10⁻¹⁵⁰ or 10¹⁵⁰).
    """
    x = np.asarray(values).ravel()
    if x.size < 2:
        raise ValueError(f"moments need at least 2 values, got {x.size}")
    mean = np.add.reduce(x, dtype=np.float64) / x.size
    largest = max(abs(float(x.max()) - mean), abs(float(x.min()) - mean))
    if largest == 0:
        raise ConstantSampleError("moments of a constant sample are undefined (zero variance)")
    m2 = m3 = m4 = 0.0
    for start in range(0, x.size, _CHUNK):
        d = x[start : start + _CHUNK].astype(np.float64)
        d -= mean
        d /= largest
        d2 = d * d
        m2 += float(d2.sum())
        m3 += float(np.dot(d2, d))
        m4 += float(np.dot(d2, d2))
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
