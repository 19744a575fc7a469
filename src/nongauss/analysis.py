"""Per-map analysis: every transform of a map and each band's statistics (paper §4.1)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from nongauss.flatsky import check_map
from nongauss.geometry import min_pixels_atrous
from nongauss.settings import Settings, settings_from_config
from nongauss.stats.moments import ConstantSampleError, moments
from nongauss.transforms import Band, atrous, curvelet, owt, ridgelet
from nongauss.transforms.atrous import starlet_planes

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "STATISTICS_COLUMNS",
    "analyse_against_twins",
    "analyse_map",
    "analyse_with_twin",
    "mixture_statistics",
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


def transform_bands(
    image: Any, settings: Settings | None = None, transforms: Sequence[str] | None = None
) -> dict[str, list[Band]]:
    """The study's transforms of ``image``: {table name: list of Band}.

    The keyword arguments of each transform are its config section
    (``settings.transforms``), the boundary mode is ``settings.boundary``;
    ``transforms`` picks some of :func:`transform_names` (default: all).
    """
    settings = settings or settings_from_config()
    image = check_map(image)
    names = transform_names(settings)
    chosen = list(names if transforms is None else transforms)
    unknown = [name for name in chosen if name not in names]
    if unknown:
        raise ValueError(f"unknown transforms {unknown}: expected some of {names}")
    options = settings.transforms
    boundary = settings.boundary
    ridgelet_options = {k: v for k, v in options["ridgelet"].items() if k != "block_sizes"}
    # The à trous and curvelet transforms start from the same starlet planes: made
    # once, by the first of them (after its own size check).
    n_planes = options["atrous"]["n_scales"]
    share_planes = {"atrous", "curvelet"} <= set(chosen)
    share_planes &= options["curvelet"]["n_scales"] == n_planes
    planes = None
    bands = {}
    for name in names:
        if name not in chosen:
            continue
        if name == "owt":
            bands[name] = owt(image, **options["owt"], boundary=boundary)
        elif name == "atrous":
            if share_planes:
                check_map(image, min_shape=min_pixels_atrous(n_planes))
                planes = starlet_planes(image, n_planes, boundary)
            bands[name] = atrous(image, **options["atrous"], boundary=boundary, planes=planes)
        elif name == "curvelet":
            bands[name] = curvelet(image, **options["curvelet"], boundary=boundary, planes=planes)
        else:
            block_size = int(name.removeprefix("ridgelet"))
            bands[name] = ridgelet(
                image, block_size=block_size, **ridgelet_options, boundary=boundary
            )
    return bands


def band_statistics(
    image: Any, settings: Settings | dict | None = None, transforms: Sequence[str] | None = None
) -> dict[str, list]:
    """The columns of :func:`analyse_map` as plain lists (no pandas: cheap for jobs)."""
    if not isinstance(settings, Settings):
        settings = settings_from_config(settings)
    columns: dict[str, list] = {name: [] for name in STATISTICS_COLUMNS}
    for name, bands in transform_bands(image, settings, transforms).items():
        for band in bands:
            try:
                skew, kurt = moments(band.coefficients)
            except ConstantSampleError:
                # An empty band (a KSZ map without any cluster): undefined, not an error.
                skew = kurt = float("nan")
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
    A band whose coefficients are all equal (an empty map: a KSZ map without any
    cluster) has no defined skewness or kurtosis: NaN.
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
    import pandas as pd

    if not isinstance(settings, Settings):
        settings = settings_from_config(settings)
    own, twin = statistics_with_twin(image, rng, settings)
    return pd.DataFrame(own), pd.DataFrame(twin)


def statistics_with_twin(
    image: Any, rng: np.random.Generator, settings: Settings
) -> tuple[dict[str, list], dict[str, list]]:
    """:func:`band_statistics` of ``image`` and of its Gaussian twin (for workflow jobs)."""
    from nongauss.sims.mixtures import gaussian_twin

    image = check_map(image)
    return band_statistics(image, settings), band_statistics(gaussian_twin(image, rng), settings)


def mixture_statistics(
    mixture: str,
    maps: Mapping[str, np.ndarray],
    alpha: float | None,
    realisation: int,
    settings: Settings,
) -> dict[str, list]:
    """Per-map statistics of mixture ``mixture`` (d1, d2, d3) of one realisation and its twin.

    ``maps`` holds the component maps as stored ("cmb", and "ksz" and/or the
    normalised string map "cs" as the mixture needs). D is mixed (paper §4.2), seen
    through the configured instrument (beam; white noise from the "noise" stream),
    given its Gaussian twin (the "twin" stream) and both go through every transform.
    Returns the columns of :func:`nongauss.io.write_stats`, D's rows then the twin's.
    """
    from nongauss.datasets import TWIN_OF
    from nongauss.io import concat_columns, stats_rows
    from nongauss.seeds import STREAM_CODES, generator
    from nongauss.sims.instrument import observe
    from nongauss.sims.mixtures import mix

    instrument = settings.config["instrument"]
    image = mix(mixture, maps["cmb"], maps.get("ksz"), maps.get("cs"), alpha)
    image = observe(
        image,
        settings.map.pixel_arcmin,
        instrument["beam_fwhm_arcmin"],
        instrument["noise_uk_arcmin"],
        generator(settings.root_seed, "noise", STREAM_CODES[mixture], realisation),
    )
    rng = generator(settings.root_seed, "twin", STREAM_CODES[mixture], realisation)
    statistics = statistics_with_twin(image, rng, settings)
    return concat_columns(
        *(
            stats_rows(dataset, alpha, realisation, columns)
            for dataset, columns in zip((mixture, TWIN_OF[mixture]), statistics, strict=True)
        )
    )


def analyse_against_twins(
    image: Any,
    n_twins: int,
    rng: np.random.Generator,
    settings: Settings | dict | None = None,
    transforms: Sequence[str] | None = None,
    progress: Callable[[Iterable, int], Iterable] | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """One observed map against ``n_twins`` Gaussian twins of its own (paper §4.2 for one sky).

    Returns ``(bands, products)``. ``bands`` has the columns of :func:`analyse_map` and
    ``twin_kurtosis_mean``, ``twin_kurtosis_std`` and ``normalised_kurtosis`` =
    (K − mean of the twins)/scatter of the twins (NaN with fewer than 2 twins);
    ``products`` the paper's products of those normalised values (Table 7 / A4).
    """
    import pandas as pd

    from nongauss.sims.mixtures import gaussian_twin
    from nongauss.stats.reduce import kurtosis_products

    if not isinstance(settings, Settings):
        settings = settings_from_config(settings, check_map_size=False)
    image = check_map(image)
    table = pd.DataFrame(band_statistics(image, settings, transforms))
    twins = []
    steps: Iterable[int] = range(n_twins)
    if progress is not None:
        steps = progress(steps, n_twins)
    for _ in steps:
        twin = gaussian_twin(image, rng)
        twins.append(band_statistics(twin, settings, transforms)["kurtosis"])
    kurtosis = np.array(twins, dtype=np.float64).reshape(n_twins, len(table))
    table["twin_kurtosis_mean"] = kurtosis.mean(axis=0) if n_twins else np.nan
    table["twin_kurtosis_std"] = kurtosis.std(axis=0, ddof=1) if n_twins > 1 else np.nan
    table["normalised_kurtosis"] = (table["kurtosis"] - table["twin_kurtosis_mean"]) / table[
        "twin_kurtosis_std"
    ]
    products = kurtosis_products(
        table[["transform", "band"]], table["normalised_kurtosis"].to_numpy()
    )
    if n_twins < 2:
        products = products.iloc[0:0]
    return table, products.drop(columns="error")
