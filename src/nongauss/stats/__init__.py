"""Statistics of transform coefficients and their reduction over realisations.

``moments`` is light; the reductions (``nongauss.stats.reduce``) and the paper's
findings (``nongauss.stats.findings``) need pandas and load on first use.
"""

from importlib import import_module
from typing import Any

from nongauss.stats.moments import ConstantSampleError, excess_kurtosis, moments, skewness

__all__ = [
    "ConstantSampleError",
    "excess_kurtosis",
    "moments",
    "skewness",
    "study_tables",
    "summarise",
]


def __getattr__(name: str) -> Any:
    if name in {"summarise", "study_tables"}:
        return getattr(import_module("nongauss.stats.reduce"), name)
    raise AttributeError(f"module 'nongauss.stats' has no attribute {name!r}")
