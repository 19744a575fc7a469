"""Per-map analysis: every transform of a map and each band's statistics (paper §4.1)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from nongauss.flatsky import check_map
from nongauss.settings import Settings, settings_from_config
from nongauss.stats.moments import moments
from nongauss.transforms import Band, atrous, curvelet, owt, ridgelet

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "STATISTICS_COLUMNS",
    "analyse_map",
    "analyse_with_twin",
    "band_statistics",
    "transform_bands",
    "transform_names",
]

#: Columns of :func:`band_statistics` and of :func:`analyse_map`'s table.
STATISTICS_COLUMNS: tuple[str, ...] = (
    "transform",
    "band",
    "kurtosis",
    "skewness",
    "n_coefficients",
)

#: The transforms of the study, in the order of the paper's tables; the ridgelet
#: appears once per block size as "ridgelet<B>".
TRANSFORM_ORDER: tuple[str, ...] = ("owt", "atrous", "ridgelet", "curvelet")


def transform_names(settings: Settings | None = None) -> list[str]:
    """Table names of the configured transforms: owt, atrous, ridgelet16, ridgelet32, curvelet."""
    settings = settings or settings_from_config()
    block_sizes = settings.transforms["ridgelet"]["block_sizes"]
    return ["owt", "atrous", *(f"ridgelet{b}" for b in block_sizes), "curvelet"]


def transform_bands(image: Any, settings: Settings | None = None) -> dict[str, list[Band]]:
    """Every transform of the study on ``image``: {table name: list of Band}.

    The keyword arguments of each transform are its config section
    (``settings.transforms``), the boundary mode is ``settings.boundary``.
    """
    settings = settings or settings_from_config()
    image = check_map(image)
    options = settings.transforms
    boundary = settings.boundary
    ridgelet_options = {k: v for k, v in options["ridgelet"].items() if k != "block_sizes"}
    bands = {
        "owt": owt(image, **options["owt"], boundary=boundary),
        "atrous": atrous(image, **options["atrous"], boundary=boundary),
    }
    for block_size in options["ridgelet"]["block_sizes"]:
        bands[f"ridgelet{block_size}"] = ridgelet(
            image, block_size=block_size, **ridgelet_options, boundary=boundary
        )
    bands["curvelet"] = curvelet(image, **options["curvelet"], boundary=boundary)
    return bands


def band_statistics(image: Any, settings: Settings | dict | None = None) -> dict[str, list]:
    """The columns of :func:`analyse_map` as plain lists (no pandas: cheap for jobs)."""
    if not isinstance(settings, Settings):
        settings = settings_from_config(settings)
    columns: dict[str, list] = {name: [] for name in STATISTICS_COLUMNS}
    for name, bands in transform_bands(image, settings).items():
        for band in bands:
            skew, kurt = moments(band.coefficients)
            for column, value in zip(
                STATISTICS_COLUMNS,
                (name, band.label, kurt, skew, band.coefficients.size),
                strict=True,
            ):
                columns[column].append(value)
    return columns


def analyse_map(image: Any, settings: Settings | dict | None = None) -> pd.DataFrame:
    """Kurtosis and skewness of every band of every transform of one map.

    Parameters
    ----------
    image : 2-D array, any real dtype (computed in float64)
    settings : a :class:`~nongauss.settings.Settings`, a config dict (completed
        with the study's defaults), or None for the paper's settings

    Returns
    -------
    DataFrame with columns ``transform`` ("owt", "atrous", "ridgelet16",
    "ridgelet32", "curvelet"), ``band`` (the paper's label), ``kurtosis``,
    ``skewness``, ``n_coefficients``, one row per band in the paper's order.
    """
    import pandas as pd

    return pd.DataFrame(band_statistics(image, settings))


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


def statistics_with_twin(
    image: Any, rng: np.random.Generator, settings: Settings
) -> tuple[dict[str, list], dict[str, list]]:
    """:func:`band_statistics` of ``image`` and of its Gaussian twin (for workflow jobs)."""
    from nongauss.sims.mixtures import gaussian_twin

    image = check_map(image)
    return band_statistics(image, settings), band_statistics(gaussian_twin(image, rng), settings)
