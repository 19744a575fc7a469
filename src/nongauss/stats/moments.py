"""Population moments of transform coefficients (transforms.md, conventions).

Excess kurtosis m4/m2² − 3 and skewness m3/m2^1.5 with central moments of
divisor n, accumulated in float64. For n Gaussian samples their standard
errors are about sqrt(24/n) and sqrt(6/n).
"""

from __future__ import annotations

import numpy as np

__all__ = ["excess_kurtosis", "moments", "skewness"]


def moments(values: np.ndarray) -> tuple[float, float]:
    """(skewness, excess kurtosis) of ``values`` with population moments, float64."""
    x = np.asarray(values, dtype=np.float64).ravel()
    if x.size < 2:
        raise ValueError(f"moments need at least 2 values, got {x.size}")
    d = x - x.mean()
    d2 = d * d
    m2 = d2.mean()
    if m2 == 0:
        raise ValueError("moments of a constant sample are undefined (zero variance)")
    m3 = np.dot(d2, d) / x.size
    m4 = np.dot(d2, d2) / x.size
    return float(m3 / m2**1.5), float(m4 / m2**2 - 3.0)


def excess_kurtosis(values: np.ndarray) -> float:
    """Excess kurtosis m4/m2² − 3 (population moments, float64)."""
    return moments(values)[1]


def skewness(values: np.ndarray) -> float:
    """Skewness m3/m2^1.5 (population moments, float64)."""
    return moments(values)[0]
