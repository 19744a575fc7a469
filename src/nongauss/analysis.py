"""Analyse your own map: the study's transforms and each band's statistics (paper §4).

Three entry points: :func:`analyse_map` (every band of one map),
:func:`analyse_against_twins` (one observed sky against Gaussian twins of its own,
the paper's normalised kurtosis for a single map) and :func:`analyse_against_null`
(against simulated string-free skies: lensing, sources, noise). The workflow's per-map jobs are
in :mod:`nongauss.study`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

import numpy as np

from nongauss.blas import one_blas_thread
from nongauss.flatsky import check_map
from nongauss.geometry import min_pixels_atrous
from nongauss.limits import Estimate, analysis_estimate, check_memory
from nongauss.masks import MIN_COEFFICIENTS, MaskRule, fill_masked, observed_pixels
from nongauss.registry import transform_cost, transform_instances
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.mixtures import gaussian_twin
from nongauss.skies import NullSimulations, simulate_null_map
from nongauss.stats.moments import band_moments
from nongauss.stats.reduce import kurtosis_products
from nongauss.transforms import Band, starlet_planes
from nongauss.transforms.bands import centre
from nongauss.transforms.workspace import thread_workspace
from nongauss.workers import WorkerPool, resolve_function

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "analyse_against_null",
    "analyse_against_twins",
    "analyse_map",
    "estimate_cost",
    "largest_finite",
    "leave_one_out_normalised",
    "run_transforms",
]


@one_blas_thread()
def run_transforms(
    image: np.ndarray,
    sections: Mapping[str, Mapping[str, Any]],
    boundary: str = "mirror",
    names: Sequence[str] | None = None,
    mask: Any = None,
    workspace: Any = None,
) -> dict[str, list[Band]]:
    """Every registered transform of ``image``: {table name: its bands}, tables' order.

    ``sections`` is the config's ``transforms`` mapping (each transform's keyword
    arguments); ``names`` picks some table names (default: all). The à trous planes
    are made once and shared by the transforms that start from them (à trous and
    curvelets), when their numbers of scales agree. ``mask``, a
    :class:`~nongauss.masks.MaskRule`, goes to every transform (the map already filled).
    ``workspace`` (:mod:`nongauss.transforms.workspace`) goes to the transforms that take
    one: their bands are then views of its arrays, valid until its next use.

    >>> import numpy as np
    >>> from nongauss.settings import settings_from_config
    >>> settings = settings_from_config()
    >>> image = np.random.default_rng(1).standard_normal((256, 256))
    >>> bands = run_transforms(image, settings.transforms, settings.boundary, ["atrous"])
    >>> list(bands), len(bands["atrous"])
    (['atrous'], 5)
    """
    instances = transform_instances(sections, names)
    sharing = [i for i in instances if i.transform.shares_planes]
    n_planes = {i.options.get("n_scales") for i in sharing}
    planes = None
    if len(sharing) > 1 and len(n_planes) == 1:
        (count,) = n_planes
        image = centre(check_map(image, min_shape=min_pixels_atrous(count)))
        planes = starlet_planes(image, count, boundary)
    bands = {}
    for instance in instances:
        extra = {"planes": planes} if instance.transform.shares_planes else {}
        if mask is not None:
            extra["mask"] = mask
        if workspace is not None and instance.transform.takes_workspace:
            extra["workspace"] = workspace
        bands[instance.table_name] = instance.transform.function(
            image, boundary=boundary, **instance.options, **extra
        )
    return bands


def _settings(settings: Settings | dict | None) -> Settings:
    if isinstance(settings, Settings):
        return settings
    return settings_from_config(settings, check_map_size=False)


#: A band whose rms is below this many rounding units (float eps of its dtype) of the
#: map's largest deviation holds only the transforms' rounding error: a smooth map, a
#: pure gradient, a beam far wider than the band's scale, with no noise.
ROUNDING_FLOOR = 1e3
ROUNDING_NOTE = "rounding noise only: rms {ratio:.1e} of the map's largest deviation"


@one_blas_thread()
def band_columns(
    image: np.ndarray,
    settings: Settings,
    transforms: Sequence[str] | None = None,
    observed: np.ndarray | None = None,
    note_rounding: bool = False,
) -> dict[str, list]:
    """The columns of :func:`analyse_map` as plain lists (no pandas: cheap for jobs).

    With ``observed`` (booleans, True where observed) the masked pixels are filled and
    each band keeps its valid coefficients (:mod:`nongauss.masks`, ``settings.mask``).
    With ``note_rounding`` a band of rounding noise only (:data:`ROUNDING_FLOOR`) keeps
    its numbers and gets a note saying so (the study's skies have none).
    """
    image = check_map(image)
    # The bands live only until their moments are taken: their coefficients can be this
    # thread's work arrays, reused map after map (no fresh ~100 MB a map to fault in).
    workspace = thread_workspace()
    rule = None
    if observed is not None:
        rule = MaskRule(
            observed, settings.mask.max_masked_weight, settings.mask.min_observed_fraction
        )
        image = fill_masked(image, observed, settings.mask.fill)
    bands = run_transforms(
        image, settings.transforms, settings.boundary, transforms, rule, workspace=workspace
    )
    columns = band_moments(bands)
    every_band = [band for table in bands.values() for band in table]
    if observed is not None:
        for row, count in enumerate(columns["n_coefficients"]):
            if every_band[row].masked_out and count < MIN_COEFFICIENTS:  # left too small
                columns["kurtosis"][row] = columns["skewness"][row] = float("nan")
                columns["note"][row] = f"fewer than {MIN_COEFFICIENTS} unmasked coefficients"
    if note_rounding:
        _note_rounding_noise(columns, every_band, image)
    return columns


def _note_rounding_noise(columns: dict[str, list], bands: list[Band], image: np.ndarray) -> None:
    """Note the bands in the map's units (float64: the OWT's, the à trous'; the ridgelet
    and curvelet bands are renormalised by their MAD, which hides their scale) that hold
    rounding noise only."""
    deviation = float(np.max(np.abs(image - image.mean())))
    for row, band in enumerate(bands):
        if columns["note"][row] or band.size < 2 or band.values.dtype != np.float64:
            continue
        with np.errstate(all="ignore"):  # a map of 1e-300: only the ratio counts
            ratio = float(np.std(band.values)) / deviation if deviation > 0 else np.inf
        if ratio < ROUNDING_FLOOR * np.finfo(np.float64).eps:
            columns["note"][row] = ROUNDING_NOTE.format(ratio=ratio)


def estimate_cost(
    shape: tuple[int, ...],
    settings: Settings | dict | None = None,
    transforms: Sequence[str] | None = None,
    n_maps: int = 1,
) -> Estimate:
    """Peak memory and one-core time of analysing ``n_maps`` maps of ``shape``
    (:mod:`nongauss.limits`).

    >>> estimate_cost((500, 500), transforms=["owt"]).bytes
    13500000.0
    """

    instances = transform_instances(_settings(settings).transforms, transforms)
    return analysis_estimate(shape, [transform_cost(i.transform) for i in instances], n_maps)


def check_cost(
    shape: tuple[int, ...],
    settings: Settings,
    transforms: Sequence[str] | None,
    remedy: str = "pass ignore_memory_limit=True to go on anyway",
    n_jobs: int = 1,
) -> Estimate:
    """The cost of analysing a map of ``shape`` (in each of ``n_jobs`` processes at once),
    refused above the available memory."""
    estimate = estimate_cost(shape, settings, transforms)
    what = f"analysing a {shape[0]}×{shape[1]} map"
    remedy = f"cut it into patches, run fewer transforms, or {remedy}"
    check_memory(estimate.bytes, what, remedy, in_parallel=n_jobs)
    return estimate


def twin_kurtosis(rng: np.random.Generator, work: tuple) -> list[float]:
    """The kurtosis column of one Gaussian twin of the map of ``work`` = (filled map,
    settings, transforms, observed pixels or None)."""

    image, settings, transforms, observed = work
    twin = gaussian_twin(image, rng)
    return band_columns(twin, settings, transforms, observed)["kurtosis"]


@contextmanager
def _runner(function: str, work: tuple, jobs: int):
    """A function from items (the twins' generators, null maps) to the kurtosis columns
    that ``function`` ("twin_kurtosis", "null_kurtosis" of this module, or any
    "module:function") makes of them, in order: in this process, or over ``jobs``
    worker processes (:mod:`nongauss.workers`)."""
    target = function if ":" in function else f"nongauss.analysis:{function}"
    if jobs <= 1:
        local = resolve_function(target)
        yield lambda items: (local(item, work) for item in items)
        return

    with WorkerPool(jobs) as pool:
        yield lambda items: pool.map(target, items, work)


def _kurtosis_of_ensemble(
    function: str, items: list, work: tuple, jobs: int, progress, n_bands: int
) -> np.ndarray:
    """The (items × bands) kurtosis of an ensemble (twins, null maps), over ``jobs``."""
    with _runner(function, work, min(int(jobs), max(len(items), 1))) as run:
        results: Iterable[list[float]] = run(items)
        if progress is not None:
            results = progress(results, len(items))
        columns = list(results)
    return np.array(columns, dtype=np.float64).reshape(len(items), n_bands)


def analyse_map(
    image: Any,
    settings: Settings | dict | None = None,
    transforms: Sequence[str] | None = None,
    ignore_memory_limit: bool = False,
    mask: Any = None,
) -> pd.DataFrame:
    """Kurtosis and skewness of every band of every transform of one map.

    Parameters
    ----------
    image : 2-D array, any real dtype (computed in float64)
    settings : a :class:`~nongauss.settings.Settings`, a config dict (completed
        with the study's defaults), or None for the paper's settings
    transforms : table names to run (default: all those of the settings)
    ignore_memory_limit : go on when the estimated peak memory (:func:`estimate_cost`)
        exceeds the machine's available memory, which is otherwise refused before any
        work (:class:`~nongauss.limits.MemoryLimitError`)
    mask : 1 where observed, 0 where not (an array of the map's shape), or "unseen" (the
        map's own NaN and HEALPix UNSEEN pixels); a numpy masked array's mask is used
        too. The masked pixels are filled and each band keeps the coefficients the fill
        cannot reach (:mod:`nongauss.masks`; the rules: ``settings.mask``)

    Returns
    -------
    DataFrame with columns ``transform`` (the table names of
    :mod:`nongauss.registry`: "owt", "atrous", "ridgelet16", "ridgelet32",
    "curvelet" by default), ``band`` (the paper's label), ``kurtosis``, ``skewness``,
    ``n_coefficients``, ``note``, one row per band in the paper's order. A band whose
    coefficients are all equal has no defined skewness or kurtosis: NaN, and its
    ``note`` says why (empty otherwise).

    >>> import numpy as np, nongauss
    >>> image = np.random.default_rng(0).standard_normal((256, 256))
    >>> table = nongauss.analyse_map(image, transforms=["atrous"])
    >>> list(table["band"]), bool(abs(table["kurtosis"]).max() < 0.2)
    (['1', '2', '3', '4', '5'], True)
    """
    import pandas as pd

    image, observed = observed_pixels(image, mask)
    image, settings = check_map(image), _settings(settings)
    if not ignore_memory_limit:
        check_cost(image.shape, settings, transforms)
    return pd.DataFrame(band_columns(image, settings, transforms, observed, note_rounding=True))


def analyse_against_twins(
    image: Any,
    n_twins: int,
    rng: np.random.Generator,
    settings: Settings | dict | None = None,
    transforms: Sequence[str] | None = None,
    progress: Callable[[Iterable, int], Iterable] | None = None,
    ignore_memory_limit: bool = False,
    mask: Any = None,
    jobs: int = 1,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """One observed map against ``n_twins`` Gaussian twins of its own (paper §4.2 for one sky).

    Returns ``(bands, products)``. ``bands`` has the columns of :func:`analyse_map` and
    ``twin_kurtosis_mean``, ``twin_kurtosis_std`` and ``normalised_kurtosis`` =
    (K − mean of the twins)/scatter of the twins (NaN with fewer than 2 twins);
    ``products`` the paper's products of those normalised values (Table 7 / A4).
    Each twin has exactly the map's 2-D power spectrum
    (:func:`nongauss.sims.mixtures.gaussian_twin`). ``ignore_memory_limit`` and
    ``mask`` as in :func:`analyse_map`: with a mask the twins have the 2-D spectrum of
    the filled map, and each goes through the map's mask, fill and band validity.

    Twin i is drawn from the i-th of ``rng.spawn(n_twins)``, so the result is the same
    whatever ``jobs``: the number of processes that analyse the twins (each with one
    BLAS thread, :mod:`nongauss.runtime`).

    >>> import numpy as np
    >>> image = np.random.default_rng(1).standard_normal((256, 256))
    >>> bands, products = analyse_against_twins(
    ...     image, 3, np.random.default_rng(0), transforms=["atrous"]
    ... )
    >>> list(bands.columns[-3:]), bands.attrs["n_twins"]
    (['twin_kurtosis_mean', 'twin_kurtosis_std', 'normalised_kurtosis'], 3)
    """
    import pandas as pd

    settings = _settings(settings)
    if int(jobs) != jobs or jobs < 1:
        raise ValueError(f"jobs must be a whole number >= 1, got {jobs!r}")
    image, observed = observed_pixels(image, mask)
    image = check_map(image)
    if not ignore_memory_limit:
        check_cost(image.shape, settings, transforms, n_jobs=min(int(jobs), max(n_twins, 1)))
    table = pd.DataFrame(band_columns(image, settings, transforms, observed, note_rounding=True))
    if observed is not None:  # the twins' spectrum: the observed sky's, through the fill
        image = fill_masked(image, observed, settings.mask.fill)
    twin_generators = rng.spawn(n_twins) if n_twins else []
    work = (image, settings, transforms, observed)
    kurtosis = _kurtosis_of_ensemble(
        "twin_kurtosis", twin_generators, work, jobs, progress, len(table)
    )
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
    table.attrs["n_twins"] = n_twins  # for nongauss.reading
    return table, products.drop(columns="error")


def null_kurtosis(item: Any, work: tuple) -> list[float]:
    """The kurtosis column of one null map: ``item`` is the index of a simulation of
    ``work[0]`` (a :class:`~nongauss.skies.NullSky`) or a map given as an array;
    ``work`` = (null sky or None, settings, transforms, observed pixels or None)."""
    null, settings, transforms, observed = work
    given = null is None
    # given maps were checked (check_map) by analyse_against_null before any work
    image = item if given else simulate_null_map(null, int(item))
    # its masked pixels are filled from its observed ones in band_columns, as the map's
    return band_columns(image, settings, transforms, observed)["kurtosis"]


def leave_one_out_normalised(kurtosis: np.ndarray) -> np.ndarray:
    """(K_j − mean of the others)/(their scatter, n − 2 dof) for every null map j and
    band: how each null map reads against the rest of its own ensemble (n ≥ 3)."""
    kurtosis = np.asarray(kurtosis, dtype=np.float64)
    n = kurtosis.shape[0]
    if n < 3:
        raise ValueError(f"leave-one-out needs at least 3 null maps, got {n}")
    total, squares = kurtosis.sum(axis=0), (kurtosis**2).sum(axis=0)
    others_mean = (total - kurtosis) / (n - 1)
    others_squares = squares - kurtosis**2
    others_var = (others_squares - (n - 1) * others_mean**2) / (n - 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (kurtosis - others_mean) / np.sqrt(others_var)


def largest_finite(values: np.ndarray) -> np.ndarray:
    """The largest finite value of each row of ``values`` (NaN for a row with none: null
    maps all alike leave no scatter, so no finite 𝒦), without numpy's All-NaN warning.

    >>> largest_finite(np.array([[1.0, np.nan, 3.0], [np.nan, np.inf, np.nan]]))
    array([ 3., nan])
    """
    finite = np.isfinite(values)
    peak = np.max(np.where(finite, values, -np.inf), axis=1)
    return np.where(finite.any(axis=1), peak, np.nan)


def analyse_against_null(
    image: Any,
    null_maps: NullSimulations | Sequence[np.ndarray],
    settings: Settings | dict | None = None,
    transforms: Sequence[str] | None = None,
    mask: Any = None,
    jobs: int = 1,
    progress: Callable[[Iterable, int], Iterable] | None = None,
    threshold: float = 3.0,
    ignore_memory_limit: bool = False,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """One map against a null ensemble: simulated string-free skies, not Gaussian twins.

    ``null_maps`` is a :class:`~nongauss.skies.NullSimulations` (N maps of a
    :class:`~nongauss.skies.NullSky`: lensed CMB, KSZ, sources below the cut, the
    instrument's beam and noise) or a sequence of maps of the image's shape. Every null
    map goes through the image's ``mask`` (its fill and band validity) and the same
    transforms. Returns ``(bands, products)``: ``bands`` has the columns of
    :func:`analyse_map` and ``null_kurtosis_mean``, ``null_kurtosis_std``,
    ``null_normalised_kurtosis`` = (K − null mean)/null scatter, and ``null_tail``: the
    fraction of the null's own maps beyond ±``threshold`` when each is read against the
    others (:func:`leave_one_out_normalised`), the band's false-alarm rate under this
    null. ``bands.attrs`` holds ``null`` (the recipe in words), ``n_null`` and
    ``null_false_alarm_rate``: the fraction of null maps with any band beyond the
    threshold (the look-elsewhere effect over every band, counted on the null itself).

    >>> import numpy as np
    >>> rng = np.random.default_rng(2)
    >>> image, *null = (rng.standard_normal((256, 256)) for _ in range(5))
    >>> bands, products = analyse_against_null(image, null, transforms=["atrous"])
    >>> bands.attrs["n_null"], list(bands.columns[-2:])
    (4, ['null_normalised_kurtosis', 'null_tail'])
    """
    import pandas as pd

    settings = _settings(settings)
    if int(jobs) != jobs or jobs < 1:
        raise ValueError(f"jobs must be a whole number >= 1, got {jobs!r}")
    image, observed = observed_pixels(image, mask)
    image = check_map(image)
    simulated = isinstance(null_maps, NullSimulations)
    if simulated:
        null = null_maps.sky
        if (null.settings.map.n_pixels,) * 2 != image.shape:
            raise ValueError(
                f"the null's maps are {null.settings.map.n_pixels}² pixels, the image "
                f"{image.shape}: make the null for the image's geometry"
            )
        items: list[Any] = list(range(null_maps.count))
        description = null.describe()
    else:
        null = None
        items = [check_map(m, "null map") for m in null_maps]
        for index, given in enumerate(items):
            if given.shape != image.shape:
                raise ValueError(
                    f"null map {index} has shape {given.shape}, the image {image.shape}"
                )
        description = f"{len(items)} maps given"
    n_null = len(items)
    if n_null < 3:
        raise ValueError(f"a null ensemble needs at least 3 maps, got {n_null}")
    if not ignore_memory_limit:
        check_cost(image.shape, settings, transforms, n_jobs=min(int(jobs), n_null))
    table = pd.DataFrame(band_columns(image, settings, transforms, observed, note_rounding=True))
    # the null's settings draw its sky; the bands are always the map's settings'
    work = (null, settings, transforms, observed)
    kurtosis = _kurtosis_of_ensemble("null_kurtosis", items, work, jobs, progress, len(table))
    table["null_kurtosis_mean"] = kurtosis.mean(axis=0)
    table["null_kurtosis_std"] = kurtosis.std(axis=0, ddof=1)
    table["null_normalised_kurtosis"] = (table["kurtosis"] - table["null_kurtosis_mean"]) / table[
        "null_kurtosis_std"
    ]
    own_values = np.abs(leave_one_out_normalised(kurtosis))
    own = own_values > threshold
    table["null_tail"] = own.mean(axis=0)
    largest = largest_finite(own_values)  # each null map's: the map-level null
    products = kurtosis_products(
        table[["transform", "band"]], table["null_normalised_kurtosis"].to_numpy()
    ).drop(columns="error")
    table.attrs.update(
        null=description,
        n_null=n_null,
        null_threshold=threshold,
        null_false_alarm_rate=float(own.any(axis=1).mean()),
        null_largest=[float(v) for v in largest],
    )
    return table, products
