"""Detection power beyond the paper: string fraction limits and single-map detection rates.

- :func:`detection_curves`: for each estimator (the best band of each transform, and
  the best band pair of each product) its 𝒦 against the string power fraction 1 − α,
  with the bootstrap error, and the smallest fraction detected at ``threshold`` σ.
- :func:`single_map_rates`: with one observed sky, the per-map p-value of D's kurtosis
  against the distribution of the twins' kurtosis, the fraction of maps detected at
  fixed false-alarm rates, and the ROC curve.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from nongauss.datasets import TITLES, alpha_label, group_path, split_group, twin_group
from nongauss.seeds import bootstrap_generator
from nongauss.stats.reduce import (
    add_string_tension,
    bootstrap_indices,
    holds_strings,
    replicate_scatter,
)

__all__ = [
    "DETECTION_SIGMA",
    "paired_null_curves",
    "significance",
    "wilson_interval",
    "DetectionStudy",
    "detection_groups",
    "detection_study",
    "compare_limits",
    "single_map_by_fraction",
    "detection_curves",
    "detection_limits",
    "roc_curve",
    "single_map_rates",
    "single_map_table",
]

#: "Detected": 𝒦 (or a product) above this many bootstrap errors.
DETECTION_SIGMA = 3.0


def significance(value: np.ndarray | pd.Series, error: np.ndarray | pd.Series) -> np.ndarray:
    """value/error where the error is a positive finite number, else NaN (never ±inf).

    An error of 0 comes from a statistic that cannot be estimated (resamples of one
    realisation, a group identical to its null): its significance is undefined.
    """
    value = np.asarray(value, dtype=np.float64)
    error = np.asarray(error, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(np.isfinite(error) & (error > 0), value / error, np.nan)


def wilson_interval(successes: int, trials: int, z: float = 1.959964) -> tuple[float, float]:
    """The Wilson score interval (95 % by default) of a fraction ``successes/trials``.

    >>> [round(x, 3) for x in wilson_interval(0, 50)]
    [0.0, 0.071]
    """
    if trials <= 0:
        return math.nan, math.nan
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z / (1 + z * z / trials) * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials**2))
    return max(0.0, centre - half), min(1.0, centre + half)


def _mixture_rows(summary: pd.DataFrame, mixture: str) -> pd.DataFrame:
    rows = summary[summary["group"].str.startswith(f"{mixture}/alpha_")].copy()
    rows["alpha"] = [float(split_group(g)[1]) for g in rows["group"]]
    return rows


def detection_curves(
    summary: pd.DataFrame, products: pd.DataFrame, mixture: str = "d2"
) -> pd.DataFrame:
    """𝒦 of the best band of each estimator against 1 − α, for ``mixture`` (d2 or d3).

    The best band of a transform (or band pair of a product) is the one of largest
    significance 𝒦/error at the largest string fraction of the sweep. Columns: estimator, band,
    alpha, string_fraction, value, error, significance.
    """
    rows = _mixture_rows(summary, mixture)
    if rows.empty:
        raise ValueError(f"the kurtosis table has no {mixture}/alpha_* groups")
    rows["significance"] = significance(
        rows["normalised_kurtosis"], rows["normalised_kurtosis_error"]
    )
    rows = rows.rename(
        columns={
            "transform": "estimator",
            "normalised_kurtosis": "value",
            "normalised_kurtosis_error": "error",
        }
    )
    strongest = rows["alpha"].min()  # the largest string fraction picks the band
    frames = [rows]
    prods = products[products["group"].str.startswith(f"{mixture}/alpha_")].copy()
    if not prods.empty:
        prods["alpha"] = [float(split_group(g)[1]) for g in prods["group"]]
        prods["band"] = prods["band_a"] + " - " + prods["band_b"]
        prods["significance"] = significance(prods["value"], prods["error"])
        frames.append(prods.rename(columns={"product": "estimator"}))
    curves = []
    for frame in frames:
        for _, bands in frame.groupby("estimator", sort=False):
            at_strongest = bands[bands["alpha"] == strongest]
            # By significance; where no band has one (errors of 0), by value.
            ranked = at_strongest["significance"]
            if ranked.isna().all():
                ranked = at_strongest["value"]
            best = at_strongest.loc[ranked.idxmax(), "band"]
            chosen = bands[bands["band"] == best].sort_values("alpha")
            curves.append(chosen[["estimator", "band", "alpha", "value", "error"]])
    table = pd.concat(curves, ignore_index=True)
    table.insert(3, "string_fraction", 1.0 - table["alpha"])
    table["significance"] = significance(table["value"], table["error"])
    return table


def detection_limits(
    curves: pd.DataFrame, threshold: float = DETECTION_SIGMA, paired: pd.DataFrame | None = None
) -> pd.DataFrame:
    """Per estimator, the smallest string fraction 1 − α detected at ``threshold`` σ.

    With a ``g_mu`` column in ``curves`` (:func:`nongauss.stats.reduce.add_string_tension`),
    also the Gμ of that fraction. NaN when no fraction of the sweep is detected. Also
    reports whether the null (α = 1, no strings) is detected, which would be a false alarm.
    """
    out = []
    for (estimator, band), rows in curves.groupby(["estimator", "band"], sort=False):
        positive = rows[rows["string_fraction"] > 0]
        detected = positive[positive["significance"] > threshold]
        null = rows[rows["string_fraction"] == 0]
        smallest = detected.loc[detected["string_fraction"].idxmin()] if len(detected) else None
        limit = {
            "estimator": estimator,
            "band": band,
            "smallest_detected_fraction": np.nan
            if smallest is None
            else smallest["string_fraction"],
            "null_significance": float(null["significance"].iloc[0]) if not null.empty else np.nan,
        }
        if "g_mu" in rows:  # the same limit as a string tension
            limit["smallest_detected_g_mu"] = np.nan if smallest is None else smallest["g_mu"]
        if paired is not None:  # against the same mixture at α = 1 (strings, not clusters)
            mine = paired[(paired["estimator"] == estimator) & (paired["band"] == band)]
            hits = mine[(mine["string_fraction"] > 0) & (mine["paired_significance"] > threshold)]
            limit["smallest_detected_fraction_paired"] = (
                hits["string_fraction"].min() if len(hits) else np.nan
            )
        out.append(limit)
    return pd.DataFrame(out)


def roc_curve(signal: np.ndarray, null: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(false-alarm rate, detection rate) of the test "statistic > t" over all thresholds t."""
    thresholds = np.unique(np.concatenate([signal, null]))[::-1]
    false_alarm = (null[None, :] >= thresholds[:, None]).mean(axis=1)
    detection = (signal[None, :] >= thresholds[:, None]).mean(axis=1)
    return np.concatenate([[0.0], false_alarm, [1.0]]), np.concatenate([[0.0], detection, [1.0]])


def single_map_rates(
    kurtosis: np.ndarray,
    twin_kurtosis: np.ndarray,
    false_alarm_rates: tuple[float, ...] = (0.05, 0.01),
) -> dict[str, float]:
    """Fraction of single maps detected at each false-alarm rate, and the ROC area.

    ``kurtosis`` are the per-map values of D for one band, ``twin_kurtosis`` those of
    the twins (the null distribution). A map is detected at rate f when its kurtosis
    exceeds the (1 − f) quantile of the twins' (one-sided p-value < f); each rate has
    its 95 % Wilson interval (``_low``, ``_high``). With n twins the smallest attainable
    false-alarm rate is 1/(n + 1): "1 %" with 50 twins is "above every twin" (≈ 2 %).
    """
    null = np.sort(np.asarray(twin_kurtosis, dtype=np.float64))
    signal = np.asarray(kurtosis, dtype=np.float64)
    # p-value of each map: the fraction of twins at least as large.
    p_values = 1.0 - np.searchsorted(null, signal, side="left") / null.size
    rates: dict[str, float] = {}
    for f in false_alarm_rates:
        key = f"detected_at_{100 * f:g}pc"
        detected = int(np.sum(p_values < f))
        rates[key] = detected / signal.size
        rates[f"{key}_low"], rates[f"{key}_high"] = wilson_interval(detected, signal.size)
    false_alarm, detection = roc_curve(signal, null)
    rates["roc_auc"] = float(np.trapezoid(detection, false_alarm))
    rates["n_maps"], rates["n_twins"] = signal.size, null.size
    return rates


def single_map_table(
    per_map: pd.DataFrame,
    summary: pd.DataFrame,
    group: str,
    twin: str,
    n_string_maps: int | None = None,
) -> tuple[pd.DataFrame, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """Single-map detection rates of ``group`` against its twins, per estimator.

    Estimators: for each transform, the band of largest 𝒦 *chosen on held-out
    realisations* (the even ones: 𝒦 of their maps against their twins) and scored on the
    others (odd: their maps against their own twins), so that the choice cannot flatter
    the score; and the paper's product at the first scale, 𝒦_AT(1)·𝒦_CUR(1,1), per map
    (z = (K − K̄_G)/σ_K,G of each factor, from the scored twins). Returns the table of
    rates (with Wilson intervals and the numbers of maps and twins scored) and the ROC
    curve of each estimator. ``summary`` is not used for the choice. With
    ``n_string_maps`` (a group holding strings shared by realisations) the halves are
    those of even and odd string maps, so that no string map is in both.
    """
    rows, curves = [], {}
    maps = per_map[per_map["group"] == group]
    twins = per_map[per_map["group"] == twin]

    def held_out(realisation: pd.Series) -> pd.Series:
        # realisation i takes string map i mod n: the split follows the string maps
        return (realisation % n_string_maps if n_string_maps else realisation) % 2 == 0

    chosen_on = held_out(maps["realisation"])
    twins_chosen_on = held_out(twins["realisation"])

    def values(frame: pd.DataFrame, transform: str, band: str) -> np.ndarray:
        picked = frame[(frame["transform"] == transform) & (frame["band"] == band)]
        return picked.sort_values("realisation")["kurtosis"].to_numpy()

    scored_maps, scored_twins = maps[~chosen_on], twins[~twins_chosen_on]
    selection_maps, selection_twins = maps[chosen_on], twins[twins_chosen_on]
    for transform in dict.fromkeys(maps["transform"]):
        bands = list(dict.fromkeys(maps.loc[maps["transform"] == transform, "band"]))
        score = []
        for band in bands:
            signal = values(selection_maps, transform, band)
            null = values(selection_twins, transform, band)
            spread = np.nanstd(null, ddof=1) if null.size > 1 else np.nan
            score.append((np.nanmean(signal) - np.nanmean(null)) / spread if spread else np.nan)
        score = np.asarray(score, dtype=float)
        band = bands[int(np.nanargmax(score))] if np.isfinite(score).any() else bands[0]
        signal, null = values(scored_maps, transform, band), values(scored_twins, transform, band)
        rates = single_map_rates(signal, null)
        rows.append({"estimator": transform, "band": band, **rates})
        curves[transform] = roc_curve(signal, null)

    def z(frame, transform, band):
        null = values(scored_twins, transform, band)
        return (values(frame, transform, band) - null.mean()) / null.std(ddof=1)

    product_signal = z(scored_maps, "atrous", "1") * z(scored_maps, "curvelet", "1,1")
    product_null = z(scored_twins, "atrous", "1") * z(scored_twins, "curvelet", "1,1")
    rows.append(
        {
            "estimator": "atrous_x_curvelet",
            "band": "1 - 1,1",
            **single_map_rates(product_signal, product_null),
        }
    )
    curves["atrous_x_curvelet"] = roc_curve(product_signal, product_null)
    return pd.DataFrame(rows), curves


def paired_null_curves(
    per_map: pd.DataFrame,
    curves: pd.DataFrame,
    mixture: str,
    root_seed: int,
    n_bootstrap: int,
    n_string_maps: int | None = None,
) -> pd.DataFrame:
    """Each transform's curve against the paired null: the same mixture at α = 1.

    For mixtures with clusters the twins' null answers "is anything non-Gaussian?" (the
    OWT "detects" D3 at α = 1 by its clusters); the question is whether strings are
    there. Realisation by realisation, D(α) is set against D(α = 1) — the same CMB and
    KSZ, no strings: value = mean_i[K_D(α),i − K_D(1),i] / σ_K of D(α)'s twins, with a
    bootstrap error over realisations resampled jointly (string maps as clusters, keyed
    as the group's own bootstrap). At α = 1 the value is 0 and its error 0: the
    significance is NaN there (a group identical to its null). Bands are the curves'.
    Columns: estimator, band, alpha, string_fraction, paired_value, paired_error,
    paired_significance. Empty when the sweep has no α = 1.
    """

    columns = [
        "estimator",
        "band",
        "alpha",
        "string_fraction",
        "paired_value",
        "paired_error",
        "paired_significance",
    ]
    if not (curves["alpha"] == 1.0).any():
        return pd.DataFrame(columns=columns)
    null_group = group_path(mixture, 1.0)
    transforms = set(per_map.loc[per_map["group"] == null_group, "transform"])

    def matrix(group: str, transform: str, band: str) -> tuple[np.ndarray, np.ndarray]:
        rows = per_map[
            (per_map["group"] == group)
            & (per_map["transform"] == transform)
            & (per_map["band"] == band)
        ].sort_values("realisation")
        return rows["realisation"].to_numpy(), rows["kurtosis"].to_numpy(dtype=float)

    out = []
    for row in curves.itertuples(index=False):
        if row.estimator not in transforms:
            continue  # products: their per-map statistic needs both factors' twins
        group = group_path(mixture, row.alpha)
        realisations, signal = matrix(group, row.estimator, row.band)
        _, null = matrix(null_group, row.estimator, row.band)
        _, twins = matrix(twin_group(group), row.estimator, row.band)
        difference = signal - null
        scale = np.std(twins, ddof=1)
        value = float(np.mean(difference) / scale)
        clusters = realisations % n_string_maps if n_string_maps and row.alpha < 1 else None
        rng = bootstrap_generator(root_seed, mixture, alpha_label(row.alpha))
        resamples = bootstrap_indices(difference.size, n_bootstrap, rng, clusters)
        with np.errstate(divide="ignore", invalid="ignore"):
            replicates = difference[resamples].mean(axis=1) / np.std(
                twins[resamples], axis=1, ddof=1
            )
        error = float(replicate_scatter(replicates[:, None])[0])
        out.append(
            (
                row.estimator,
                row.band,
                row.alpha,
                1.0 - row.alpha,
                value,
                error,
                float(significance(value, error)),
            )
        )
    return pd.DataFrame(out, columns=columns)


def single_map_by_fraction(tables: Mapping[str, pd.DataFrame], mixture: str) -> pd.DataFrame:
    """Single-map detection rates of ``mixture`` (d2, d3) against the string fraction.

    ``tables`` maps groups ("d2/alpha_0.9", ...) to :func:`single_map_table` results;
    the rows of ``mixture``'s groups are stacked with ``alpha`` and
    ``string_fraction`` columns, sorted by estimator then fraction.
    """
    frames = []
    for group, table in tables.items():
        name, alpha = split_group(group)
        if name == mixture and alpha is not None:
            frame = table.copy()
            frame.insert(2, "alpha", float(alpha))
            frame.insert(3, "string_fraction", 1.0 - float(alpha))
            frames.append(frame)
    if not frames:
        raise ValueError(f"no single-map tables of {mixture}/alpha_* groups")
    stacked = pd.concat(frames, ignore_index=True)
    order = {name: i for i, name in enumerate(dict.fromkeys(stacked["estimator"]))}
    return stacked.sort_values(
        ["estimator", "string_fraction"], key=lambda c: c.map(order) if c.name == "estimator" else c
    ).reset_index(drop=True)


def compare_limits(studies: Mapping[str, Mapping[str, pd.DataFrame]]) -> pd.DataFrame:
    """The smallest string fraction detected at 3σ by each estimator, study by study.

    ``studies[label]`` are the frames of a study's ``tables/detection.h5``
    (:func:`nongauss.io.read_frames`). One row per (mixture, estimator), one column per
    study (NaN: nothing detected in that study's sweep), in the order given.
    """
    rows: dict[tuple[str, str], dict[str, float]] = {}
    for label, frames in studies.items():
        for mixture in ("d2", "d3"):
            limits = frames.get(f"limits/{mixture}")
            if limits is None:
                raise ValueError(f"study {label!r} has no limits/{mixture} table")
            for row in limits.itertuples(index=False):
                key = (mixture, row.estimator)
                rows.setdefault(key, {})[label] = row.smallest_detected_fraction
    table = pd.DataFrame(
        [{"mixture": m, "estimator": e, **values} for (m, e), values in rows.items()]
    )
    return table.reindex(columns=["mixture", "estimator", *studies])


@dataclass(frozen=True)
class DetectionStudy:
    """Everything the detection rule writes: the tables and the three figures' data."""

    frames: dict[str, pd.DataFrame]  # the detection table, one frame per name
    curves: dict[str, pd.DataFrame]  # 𝒦 against 1 − α per mixture title
    rocs: dict[str, tuple[np.ndarray, np.ndarray]]  # single-map ROC curves (first α)
    rates: dict[str, pd.DataFrame]  # single maps detected against 1 − α


def detection_study(
    summary: pd.DataFrame,
    products: pd.DataFrame,
    per_map: pd.DataFrame,
    alpha_labels: Sequence[str],
    string_factor: float,
    g_mu: float,
    root_seed: int = 0,
    n_bootstrap: int = 1000,
    n_string_maps: int | None = None,
) -> DetectionStudy:
    """String-fraction curves and limits (with Gμ), single-map rates and ROC curves.

    ``per_map`` holds the per-realisation kurtosis of D1, of D2 and D3 at every α and
    of their twins (:func:`nongauss.io.read_per_map_kurtosis`). With α = 1 in the sweep,
    every curve is also judged against the paired null (:func:`paired_null_curves`,
    frames ``paired_null/<mixture>``; limits ``smallest_detected_fraction_paired``).
    """

    frames, curves, rocs, rates = {}, {}, {}, {}
    for mixture in ("d2", "d3"):
        curve = add_string_tension(
            detection_curves(summary, products, mixture), string_factor, g_mu
        )
        curves[TITLES[mixture]] = frames[f"curves/{mixture}"] = curve
        paired = paired_null_curves(per_map, curve, mixture, root_seed, n_bootstrap, n_string_maps)
        limits = detection_limits(curve, paired=paired if len(paired) else None)
        frames[f"limits/{mixture}"] = limits
        if len(paired):
            frames[f"paired_null/{mixture}"] = paired
    groups = ["d1"] + [group_path(m, float(a)) for m in ("d2", "d3") for a in alpha_labels]
    first = {
        "d1",
        group_path("d2", float(alpha_labels[0])),
        group_path("d3", float(alpha_labels[0])),
    }
    tables = {}
    for group in groups:
        strings = n_string_maps if holds_strings(*split_group(group)) else None
        tables[group], roc = single_map_table(per_map, summary, group, twin_group(group), strings)
        frames[f"single_map/{group}"] = tables[group]
        mixture = group.split("/")[0]
        if group in first:
            title = (
                TITLES[mixture] if mixture == "d1" else f"{TITLES[mixture]}, α = {alpha_labels[0]}"
            )
            rocs[title] = roc
    for mixture in ("d2", "d3"):
        rate = single_map_by_fraction(tables, mixture)
        rates[TITLES[mixture]] = frames[f"single_map_by_fraction/{mixture}"] = rate
    return DetectionStudy(frames, curves, rocs, rates)


def detection_groups(alpha_labels: Sequence[str]) -> list[str]:
    """The groups whose per-map kurtosis :func:`detection_study` needs, twins included."""

    groups = ["d1"] + [group_path(m, float(a)) for m in ("d2", "d3") for a in alpha_labels]
    return [*groups, *map(twin_group, groups)]
