"""Per-map analysis: every transform of a map and each band's statistics (paper §4.1)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from nongauss.flatsky import check_map
from nongauss.settings import Settings, settings_from_config
from nongauss.stats.moments import moments
from nongauss.transforms.atrous import atrous

__all__ = ["TRANSFORM_NAMES", "analyse_map", "analyse_with_twin", "transform_bands"]

#: The transforms of the study, in the paper's order of tables.
TRANSFORM_NAMES: tuple[str, ...] = ("atrous",)


def transform_bands(image: Any, settings: Settings | None = None) -> dict[str, list]:
    """Every transform of the study on ``image``: {transform name: list of Band}."""
    settings = settings or settings_from_config()
    image = check_map(image)
    return {"atrous": atrous(image, n_scales=settings.atrous_scales, boundary=settings.boundary)}


def analyse_map(image: Any, settings: Settings | dict | None = None) -> pd.DataFrame:
    """Kurtosis and skewness of every band of every transform of one map.

    Parameters
    ----------
    image : 2-D array, any real dtype (computed in float64)
    settings : a :class:`~nongauss.settings.Settings`, a config dict (completed
        with the study's defaults), or None for the paper's settings

    Returns
    -------
    DataFrame with columns ``transform``, ``band``, ``kurtosis``, ``skewness``,
    ``n_coefficients``, one row per band in the paper's order.
    """
    if not isinstance(settings, Settings):
        settings = settings_from_config(settings)
    rows = []
    for name, bands in transform_bands(image, settings).items():
        for band in bands:
            skew, kurt = moments(band.coefficients)
            rows.append(
                {
                    "transform": name,
                    "band": band.label,
                    "kurtosis": kurt,
                    "skewness": skew,
                    "n_coefficients": band.coefficients.size,
                }
            )
    return pd.DataFrame(rows)


def analyse_with_twin(
    image: Any, rng: np.random.Generator, settings: Settings | dict | None = None
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """:func:`analyse_map` of ``image`` and of its Gaussian twin drawn with ``rng``.

    The twin (:func:`nongauss.sims.mixtures.gaussian_twin`) has exactly the map's
    2-D power spectrum and goes through the same transforms and boundary mode
    (paper §4.2).
    """
    from nongauss.sims.mixtures import gaussian_twin

    if not isinstance(settings, Settings):
        settings = settings_from_config(settings)
    image = check_map(image)
    return analyse_map(image, settings), analyse_map(gaussian_twin(image, rng), settings)
