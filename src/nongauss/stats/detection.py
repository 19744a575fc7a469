"""Detection power beyond the paper: string fraction limits and single-map detection rates.

- :func:`detection_curves`: for each estimator (the best band of each transform, and
  the best band pair of each product) its 𝒦 against the string power fraction 1 − α,
  with the bootstrap error, and the smallest fraction detected at ``threshold`` σ.
- :func:`single_map_rates`: with one observed sky, the per-map p-value of D's kurtosis
  against the distribution of the twins' kurtosis, the fraction of maps detected at
  fixed false-alarm rates, and the ROC curve.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from nongauss.datasets import split_group

__all__ = [
    "DETECTION_SIGMA",
    "DetectionStudy",
    "detection_groups",
    "detection_study",
    "compare_limits",
    "render_comparison",
    "single_map_by_fraction",
    "detection_curves",
    "detection_limits",
    "roc_curve",
    "single_map_rates",
    "single_map_table",
]

#: "Detected": 𝒦 (or a product) above this many bootstrap errors.
DETECTION_SIGMA = 3.0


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
    rows["significance"] = rows["normalised_kurtosis"] / rows["normalised_kurtosis_error"]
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
        prods["significance"] = prods["value"] / prods["error"]
        frames.append(prods.rename(columns={"product": "estimator"}))
    curves = []
    for frame in frames:
        for _, bands in frame.groupby("estimator", sort=False):
            at_strongest = bands[bands["alpha"] == strongest]
            best = at_strongest.loc[at_strongest["significance"].idxmax(), "band"]
            chosen = bands[bands["band"] == best].sort_values("alpha")
            curves.append(chosen[["estimator", "band", "alpha", "value", "error"]])
    table = pd.concat(curves, ignore_index=True)
    table.insert(3, "string_fraction", 1.0 - table["alpha"])
    table["significance"] = table["value"] / table["error"]
    return table


def detection_limits(curves: pd.DataFrame, threshold: float = DETECTION_SIGMA) -> pd.DataFrame:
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
    exceeds the (1 − f) quantile of the twins' (one-sided p-value < f).
    """
    null = np.sort(np.asarray(twin_kurtosis, dtype=np.float64))
    signal = np.asarray(kurtosis, dtype=np.float64)
    # p-value of each map: the fraction of twins at least as large.
    p_values = 1.0 - np.searchsorted(null, signal, side="left") / null.size
    rates = {f"detected_at_{100 * f:g}pc": float(np.mean(p_values < f)) for f in false_alarm_rates}
    false_alarm, detection = roc_curve(signal, null)
    rates["roc_auc"] = float(np.trapezoid(detection, false_alarm))
    return rates


def single_map_table(
    per_map: pd.DataFrame, summary: pd.DataFrame, group: str, twin: str
) -> tuple[pd.DataFrame, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """Single-map detection rates of ``group`` against its twins, per estimator.

    Estimators: the band of largest ensemble 𝒦 of each transform (statistic: the
    band's kurtosis of one map) and the paper's product at the first scale,
    𝒦_AT(1)·𝒦_CUR(1,1), per map (z = (K − K̄_G)/σ_K,G of each factor). Returns the
    table of rates and the ROC curve of each estimator.
    """
    rows, curves = [], {}
    ensemble = summary[summary["group"] == group]
    maps = per_map[per_map["group"] == group]
    twins = per_map[per_map["group"] == twin]

    def values(frame: pd.DataFrame, transform: str, band: str) -> np.ndarray:
        picked = frame[(frame["transform"] == transform) & (frame["band"] == band)]
        return picked.sort_values("realisation")["kurtosis"].to_numpy()

    for transform, bands in ensemble.groupby("transform", sort=False):
        band = bands.loc[bands["normalised_kurtosis"].idxmax(), "band"]
        signal, null = values(maps, transform, band), values(twins, transform, band)
        rates = single_map_rates(signal, null)
        rows.append({"estimator": transform, "band": band, **rates})
        curves[transform] = roc_curve(signal, null)

    def z(frame, transform, band):
        null = values(twins, transform, band)
        return (values(frame, transform, band) - null.mean()) / null.std(ddof=1)

    product_signal = z(maps, "atrous", "1") * z(maps, "curvelet", "1,1")
    product_null = z(twins, "atrous", "1") * z(twins, "curvelet", "1,1")
    rows.append(
        {
            "estimator": "atrous_x_curvelet",
            "band": "1 - 1,1",
            **single_map_rates(product_signal, product_null),
        }
    )
    curves["atrous_x_curvelet"] = roc_curve(product_signal, product_null)
    return pd.DataFrame(rows), curves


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


def render_comparison(limits: pd.DataFrame, folders: Mapping[str, str]) -> str:
    """Markdown of :func:`compare_limits`: one table per mixture, a column per study."""
    labels = list(folders)
    lines = [
        "# Smallest string power fraction 1 − α detected at 3σ, study by study",
        "",
        "Studies: " + "; ".join(f"{label} ({folders[label]})" for label in labels) + ".",
        "A dash: no fraction of that study's sweep is detected.",
        "",
    ]
    from nongauss.markdown import markdown_table

    for mixture, title in (("d2", "D2 = CMB+CS"), ("d3", "D3 = CMB+KSZ+CS")):
        rows = limits[limits["mixture"] == mixture]
        cells = [
            [row["estimator"], *("—" if row[x] != row[x] else f"{row[x]:.3g}" for x in labels)]
            for _, row in rows.iterrows()
        ]
        lines += [f"## {title}", "", *markdown_table(["estimator", *labels], cells), ""]
    return "\n".join(lines)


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
) -> DetectionStudy:
    """String-fraction curves and limits (with Gμ), single-map rates and ROC curves.

    ``per_map`` holds the per-realisation kurtosis of D1, of D2 and D3 at every α and
    of their twins (:func:`nongauss.io.read_per_map_kurtosis`).
    """
    from nongauss.datasets import TITLES, group_path, twin_group
    from nongauss.stats.reduce import add_string_tension

    frames, curves, rocs, rates = {}, {}, {}, {}
    for mixture in ("d2", "d3"):
        curve = add_string_tension(
            detection_curves(summary, products, mixture), string_factor, g_mu
        )
        curves[TITLES[mixture]] = frames[f"curves/{mixture}"] = curve
        frames[f"limits/{mixture}"] = detection_limits(curve)
    groups = ["d1"] + [group_path(m, float(a)) for m in ("d2", "d3") for a in alpha_labels]
    first = {
        "d1",
        group_path("d2", float(alpha_labels[0])),
        group_path("d3", float(alpha_labels[0])),
    }
    tables = {}
    for group in groups:
        tables[group], roc = single_map_table(per_map, summary, group, twin_group(group))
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
    from nongauss.datasets import group_path, twin_group

    groups = ["d1"] + [group_path(m, float(a)) for m in ("d2", "d3") for a in alpha_labels]
    return [*groups, *map(twin_group, groups)]
