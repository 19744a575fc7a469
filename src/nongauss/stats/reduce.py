"""Reductions over realisations (paper §4.1-4.2): means and scatters per band."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd

from nongauss.blas import one_blas_thread
from nongauss.datasets import TWIN_OF, group_path, split_group, twin_group
from nongauss.registry import COMPONENTS, product_pairs
from nongauss.seeds import bootstrap_generator
from nongauss.sims.mixtures import string_tension

__all__ = [
    "add_group_column",
    "holds_strings",
    "kurtosis_products",
    "normalised_kurtosis",
    "study_tables",
    "summarise",
]

_KEYS = ["group", "transform", "band"]


def add_group_column(per_map: pd.DataFrame) -> pd.DataFrame:
    """A copy of a per-map table with its HDF5 ``group`` (dataset, and α where it matters)."""
    frame = per_map.copy()
    frame["group"] = [
        group_path(dataset, None if np.isnan(alpha) else alpha)
        for dataset, alpha in zip(frame["dataset"], frame["alpha"], strict=True)
    ]
    return frame


def _defined_scatter(values: pd.Series) -> float:
    """Sample standard deviation (ddof = 1) of the defined (finite) values; NaN if < 2."""
    defined = values.to_numpy(dtype=np.float64)
    defined = defined[np.isfinite(defined)]
    return float(np.std(defined, ddof=1)) if defined.size > 1 else np.nan


def summarise(per_map: pd.DataFrame) -> pd.DataFrame:
    """Mean and standard deviation over realisations of kurtosis and skewness.

    One row per (group, transform, band), in the order they first appear.
    The scatter is the sample standard deviation (ddof = 1), as the spread of
    one realisation's value; the standard error of the mean is it / sqrt(n).
    Both run over the realisations where the band's moments are defined (NaN: an
    empty band, e.g. a KSZ map without any cluster), and ``n_realisations`` counts
    those. Duplicated realisations are an error, not silently averaged.
    """
    frame = per_map if "group" in per_map else add_group_column(per_map)
    duplicated = frame.duplicated([*_KEYS, "realisation"])
    if duplicated.any():
        first = frame[duplicated].iloc[0]
        raise ValueError(
            f"realisation {first['realisation']} of {first['group']}/"
            f"{first['transform']}/{first['band']} appears more than once"
        )
    grouped = frame.groupby(_KEYS, sort=False)
    summary = grouped.agg(
        kurtosis_mean=("kurtosis", "mean"),
        kurtosis_std=("kurtosis", _defined_scatter),
        skewness_mean=("skewness", "mean"),
        skewness_std=("skewness", _defined_scatter),
        n_realisations=("kurtosis", "count"),
    )
    return summary.reset_index()


def kurtosis_matrix(per_map: pd.DataFrame, group: str) -> tuple[pd.DataFrame, np.ndarray]:
    """(bands, K) of one group: the (transform, band) rows in order and K[realisation, band]."""
    rows = per_map[per_map["group"] == group]
    if rows.empty:
        raise ValueError(f"no statistics for group {group!r}")
    # Bands in their first order, realisations ascending; a band undefined in some or
    # all realisations (an empty map) keeps its NaN (pivot_table drops all-NaN bands).
    bands = rows[["transform", "band"]].drop_duplicates().reset_index(drop=True)
    column = pd.MultiIndex.from_frame(bands).get_indexer(
        pd.MultiIndex.from_frame(rows[["transform", "band"]])
    )
    realisations, row = np.unique(rows["realisation"].to_numpy(), return_inverse=True)
    kurtosis = np.full((realisations.size, len(bands)), np.nan)
    kurtosis[row, column] = rows["kurtosis"].to_numpy(dtype=np.float64)
    return bands, kurtosis


def bootstrap_indices(
    n_realisations: int,
    n_bootstrap: int,
    rng: np.random.Generator,
    clusters: np.ndarray | None = None,
) -> np.ndarray:
    """(n_bootstrap, n) realisation indices drawn with replacement.

    With ``clusters`` (one label per realisation: the string map it shares with others),
    a cluster bootstrap: each resample draws as many clusters as there are, with
    replacement, then its n realisations from within the drawn clusters. Realisations
    that share a string map are not independent (3 string maps for 100 realisations):
    resampling them one by one would take the 3 maps' scatter for 100 maps'.
    """
    if clusters is None:
        return rng.integers(0, n_realisations, size=(n_bootstrap, n_realisations))
    labels, members = np.unique(np.asarray(clusters), return_inverse=True)
    if members.size != n_realisations:
        raise ValueError(f"{members.size} cluster labels for {n_realisations} realisations")
    order = np.argsort(members, kind="stable")  # realisations grouped by cluster
    sizes = np.bincount(members, minlength=labels.size)
    offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    drawn = rng.integers(0, labels.size, size=(n_bootstrap, labels.size))  # clusters
    slot = rng.integers(0, labels.size, size=(n_bootstrap, n_realisations))
    cluster = np.take_along_axis(drawn, slot, axis=1)
    within = (rng.random((n_bootstrap, n_realisations)) * sizes[cluster]).astype(np.int64)
    return order[offsets[cluster] + within]


#: Bootstrap resamples evaluated together by :func:`normalised_kurtosis`.
_RESAMPLES_PER_BLOCK = 1000


@one_blas_thread()
def normalised_kurtosis(
    kurtosis: np.ndarray, twin_kurtosis: np.ndarray, resamples: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray | None]:
    """𝒦(b) = (K̄_D(b) − K̄_G(b)) / σ_K,G(b) (paper §4.2), and its bootstrap replicates.

    ``kurtosis`` and ``twin_kurtosis`` are (n_realisations, n_bands), row i of both
    from realisation i (a map and its own twin). ``resamples`` (n_bootstrap, n)
    resamples the realisations jointly; the replicates are (n_bootstrap, n_bands).
    """
    if kurtosis.shape != twin_kurtosis.shape:
        raise ValueError(
            f"maps and twins must have the same realisations and bands: {kurtosis.shape} "
            f"against {twin_kurtosis.shape}"
        )
    defined = ~(np.isnan(kurtosis) | np.isnan(twin_kurtosis))
    mean, std = np.mean, np.std
    if not defined.all():
        # Empty maps have no moments: each band over the realisations where both the map
        # and its twin have them (NaN where fewer than two do).
        kurtosis = np.where(defined, kurtosis, np.nan)
        twin_kurtosis = np.where(defined, twin_kurtosis, np.nan)
        mean, std = np.nanmean, np.nanstd
    with warnings.catch_warnings(), np.errstate(divide="ignore", invalid="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)  # bands with < 2 defined values
        value = (mean(kurtosis, axis=0) - mean(twin_kurtosis, axis=0)) / std(
            twin_kurtosis, axis=0, ddof=1
        )
        if resamples is None:
            return value, None
        replicates = np.empty((len(resamples), kurtosis.shape[1]))
        # The resampled values are (resamples, realisations, bands): a block of resamples
        # at a time keeps them to ~40 MB whatever statistics.n_bootstrap is.
        for start in range(0, len(resamples), _RESAMPLES_PER_BLOCK):
            block = resamples[start : start + _RESAMPLES_PER_BLOCK]
            drawn, drawn_twin = kurtosis[block], twin_kurtosis[block]
            scatter = std(drawn_twin, axis=1, ddof=1)
            replicate = (mean(drawn, axis=1) - mean(drawn_twin, axis=1)) / scatter
            # A resample that repeats one realisation has no scatter: its std is 0 or a
            # rounding residue (the mean of three equal values need not be that value).
            replicate[(scatter == 0) | (_distinct_defined(block, defined) < 2)] = np.nan
            replicates[start : start + len(block)] = replicate
    return value, replicates


def _distinct_defined(resamples: np.ndarray, defined: np.ndarray) -> np.ndarray:
    """(n_bootstrap, n_bands): how many distinct realisations of a resample define a band."""
    drawn = np.zeros(resamples.shape, dtype=np.float64)
    drawn[np.arange(resamples.shape[0])[:, None], resamples] = 1.0
    return drawn @ defined.astype(np.float64)


def replicate_scatter(replicates: np.ndarray) -> np.ndarray:
    """Bootstrap error: the scatter of the finite replicates along axis 0 (NaN if < 2)."""
    finite = np.isfinite(replicates)
    count = finite.sum(axis=0)
    values = np.where(finite, replicates, 0.0)
    mean = values.sum(axis=0) / np.maximum(count, 1)
    squares = np.where(finite, (replicates - mean) ** 2, 0.0).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 1, np.sqrt(squares / (count - 1)), np.nan)


def band_scale(label: str) -> int:
    """The scale j of a band label: "3" → 3, "1,3" → 1."""
    return int(label.split(",")[0])


def kurtosis_products(
    bands: pd.DataFrame, value: np.ndarray, replicates: np.ndarray | None = None
) -> pd.DataFrame:
    """Products 𝒦_A(j)·𝒦_B(j, ·) of every pair of transforms present (paper §4.3).

    The pairs are :func:`nongauss.registry.product_pairs` of the table names in
    ``bands``: each wavelet (à trous, OWT) band of scale j times every band of scale j
    of each directional transform (curvelets, ridgelets).

    Signed values; ``error`` is the bootstrap scatter of the product (NaN without
    replicates). Columns: product, band_a, band_b, value, error.
    """

    rows = []
    index = {(t, b): i for i, (t, b) in enumerate(bands.itertuples(index=False))}
    for first, second in product_pairs(list(dict.fromkeys(bands["transform"]))):
        for (ta, ba), ia in index.items():
            if ta != first:
                continue
            for (tb, bb), ib in index.items():
                if tb != second or band_scale(bb) != band_scale(ba):
                    continue
                product = value[ia] * value[ib]
                error = (
                    float(replicate_scatter(replicates[:, ia] * replicates[:, ib]))
                    if replicates is not None
                    else np.nan
                )
                rows.append((f"{first}_x_{second}", ba, bb, product, error))
    return pd.DataFrame(rows, columns=["product", "band_a", "band_b", "value", "error"])


def add_string_tension(table: pd.DataFrame, factor: float, g_mu: float) -> pd.DataFrame:
    """``table`` with a ``g_mu`` column: the Gμ of the strings of each row's α.

    α comes from an ``alpha`` column, or else from the ``group`` names
    (``d2/alpha_0.82``); rows without an α (D1, the components) get NaN. ``factor``
    and ``g_mu`` are the string normalisation and ``strings.g_mu``
    (:func:`nongauss.sims.mixtures.string_tension`).
    """

    if "alpha" in table:
        alpha = table["alpha"].to_numpy(dtype=np.float64)
    else:
        alpha = np.array(
            [np.nan if a is None else float(a) for _, a in map(split_group, table["group"])]
        )
    out = table.copy()
    out["g_mu"] = string_tension(alpha, factor, g_mu)
    return out


def holds_strings(dataset: str, alpha: str | None) -> bool:
    """Whether a group's maps hold the string ensemble (so share its few maps).

    >>> holds_strings("d2", "0.82"), holds_strings("d2", "1"), holds_strings("d1", None)
    (True, False, False)
    """
    if dataset in {"cs", "cs_twin"}:
        return True
    return dataset in {"d2", "d3"} and alpha is not None and float(alpha) < 1.0


def _paired_differences(summary: pd.DataFrame, kept: dict) -> None:
    """``paired_d2_difference_error`` of each D3 row: 𝒦(D3) − 𝒦(D2), one bootstrap."""
    summary["paired_d2_difference_error"] = np.nan
    for group, (bands, kurtosis, twin_kurtosis, _, _, rows) in kept.items():
        dataset, alpha = split_group(group)
        partner = group.replace("d3/", "d2/", 1)
        if dataset != "d3" or partner not in kept:
            continue
        d2_bands, _, _, d2_resamples, d2_replicates, _ = kept[partner]
        if not bands.equals(d2_bands) or len(kurtosis) != d2_resamples.shape[1]:
            continue
        _, paired = normalised_kurtosis(kurtosis, twin_kurtosis, d2_resamples)
        summary.loc[rows, "paired_d2_difference_error"] = replicate_scatter(paired - d2_replicates)


@one_blas_thread()
def study_tables(
    per_map: pd.DataFrame,
    root_seed: int,
    n_bootstrap: int = 1000,
    string_tension: tuple[float, float] | None = None,
    n_string_maps: int | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The paper's numbers from the per-map statistics of a study.

    Returns ``(summary, products)``. ``summary`` is :func:`summarise` plus
    ``normalised_kurtosis`` and ``normalised_kurtosis_error`` (bootstrap over
    realisations, resampled by :func:`nongauss.seeds.bootstrap_generator` of the group and
    ``root_seed``) for every group that has twins in the table, and, for the
    components, ``kurtosis_over_sigma_gaussian`` = K̄/σ_K of the same band in the
    Gaussian CMB set (the paper's Tables 1-3). ``products`` has a ``group`` column
    and the rows of :func:`kurtosis_products` for every mixture. With
    ``string_tension`` = (string normalisation factor, ``strings.g_mu``) the summary
    also has the ``g_mu`` column of :func:`add_string_tension`. With
    ``n_string_maps``, groups holding strings (D2, D3 at α < 1, component twins of the
    strings) are resampled by string map (:func:`bootstrap_indices` with clusters:
    realisation i uses map i mod n), and each D3 row gets
    ``paired_d2_difference_error``: the bootstrap error of 𝒦(D3) − 𝒦(D2) at the same α
    with both resampled by the same realisations (they share CMB and strings).
    """
    frame = per_map if "group" in per_map else add_group_column(per_map)
    summary = summarise(frame)
    summary["normalised_kurtosis"] = np.nan
    summary["normalised_kurtosis_error"] = np.nan
    groups = list(dict.fromkeys(summary["group"]))
    key = summary.set_index(["group", "transform", "band"]).index
    products, kept = [], {}
    for group in groups:
        dataset, alpha = split_group(group)
        if dataset not in TWIN_OF or twin_group(group) not in groups:
            continue
        bands, kurtosis = kurtosis_matrix(frame, group)
        twin_bands, twin_kurtosis = kurtosis_matrix(frame, twin_group(group))
        if not bands.equals(twin_bands):
            raise ValueError(f"{group} and its twins have different bands")
        rng = bootstrap_generator(root_seed, dataset, alpha)
        clusters = None
        if n_string_maps and holds_strings(dataset, alpha):
            realisations = np.unique(frame.loc[frame["group"] == group, "realisation"])
            clusters = realisations % n_string_maps
        resamples = bootstrap_indices(len(kurtosis), n_bootstrap, rng, clusters)
        value, replicates = normalised_kurtosis(kurtosis, twin_kurtosis, resamples)
        rows = key.get_indexer(
            pd.MultiIndex.from_arrays([[group] * len(bands), bands["transform"], bands["band"]])
        )
        summary.loc[rows, "normalised_kurtosis"] = value
        summary.loc[rows, "normalised_kurtosis_error"] = replicate_scatter(replicates)
        kept[group] = (bands, kurtosis, twin_kurtosis, resamples, replicates, rows)
        if dataset.startswith("d"):
            products.append(kurtosis_products(bands, value, replicates).assign(group=group))
    if n_string_maps:
        _paired_differences(summary, kept)
    summary["kurtosis_over_sigma_gaussian"] = np.nan
    if "cmb" in groups:
        gaussian = summary[summary["group"] == "cmb"].set_index(["transform", "band"])

        for component in COMPONENTS:
            rows = summary["group"] == component
            sigma = gaussian["kurtosis_std"].reindex(
                pd.MultiIndex.from_frame(summary.loc[rows, ["transform", "band"]])
            )
            summary.loc[rows, "kurtosis_over_sigma_gaussian"] = (
                summary.loc[rows, "kurtosis_mean"].to_numpy() / sigma.to_numpy()
            )
    if string_tension is not None:
        summary = add_string_tension(summary, *string_tension)
    columns = ["group", "product", "band_a", "band_b", "value", "error"]
    products_frame = (
        pd.concat(products, ignore_index=True)[columns]
        if products
        else pd.DataFrame(columns=columns)
    )
    return summary, products_frame
