"""Statistics of transform coefficients and their reduction over realisations."""

from nongauss.stats.moments import excess_kurtosis, moments, skewness
from nongauss.stats.reduce import summarise

__all__ = ["excess_kurtosis", "moments", "skewness", "summarise"]
