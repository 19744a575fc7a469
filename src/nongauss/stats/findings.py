"""The paper's findings a-g, judged from a study's own tables (paper §4-5).

Each :class:`Finding` states the claim, the numbers behind it and whether this run
reproduces it; one judge a finding (:data:`JUDGES`). :mod:`nongauss.report` renders
them into summary.md. The rules, and their thresholds, are spelt out here once:

- "compatible with 0": |𝒦| ≤ ``COMPATIBLE_SIGMA`` bootstrap errors;
- "clearly non-zero": |𝒦| > ``COMPATIBLE_SIGMA`` errors;
- "about the same": the two 𝒦 agree within ``SAME_SIGMA`` combined errors or
  within ``SAME_FRACTION`` of each other;
- "much smaller": at least ``MUCH_SMALLER`` times smaller;
- "orders of magnitude": a ratio of at least ``ORDERS_OF_MAGNITUDE``;
- "detects": 𝒦 > ``DETECTION_SIGMA`` errors; a best band that is no detection is
  reported as such and does not count for (c);
- a ratio to a D1 value compatible with 0 (f, g) is a lower bound, not a measured
  separation: those findings need D1's own value to be non-zero, as the paper's were.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from nongauss.registry import transform_of
from nongauss.stats.reduce import band_scale

__all__ = ["JUDGES", "PAPER_TRANSFORMS", "Finding", "judge_findings"]

COMPATIBLE_SIGMA = 3.0
#: A band "detects" where 𝒦 exceeds this many bootstrap errors.
DETECTION_SIGMA = 3.0
_MAXIMA_TABLES = (("4", "d1"), ("5", "d2"), ("6", "d3"))
_ANNEX_TABLES = (("A1", "d1"), ("A2", "d2"), ("A3", "d3"))
SAME_SIGMA = 3.0
SAME_FRACTION = 0.25
MUCH_SMALLER = 5.0
ORDERS_OF_MAGNITUDE = 10.0
#: {"D1": "d1", "D2": "d2/alpha_0.82", "D3": ...}: the mixtures' groups in the tables.
Mixtures = dict[str, str]


@dataclass(frozen=True)
class Finding:
    """One of the paper's findings: the claim, the evidence, and the verdict."""

    key: str
    claim: str
    evidence: str
    holds: bool
    #: The paper's values it rests on, quoted in summary.md beside ours: (table, dataset,
    #: quantity, transform prefix or "" for all) rows of :func:`nongauss.paper.paper_values`.
    paper_rows: tuple[tuple[str, str, str, str], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "holds", bool(self.holds))  # never a numpy bool


def _rows(summary: pd.DataFrame, group: str, transform: str | None = None) -> pd.DataFrame:
    rows = summary[summary["group"] == group]
    if transform is not None:
        rows = rows[rows["transform"] == transform]
    if rows.empty:
        raise ValueError(f"the kurtosis table has no {group}/{transform or '*'} rows")
    return rows


def _kurtosis_error(row: pd.Series) -> float:
    """Standard error of a band's K̄: its scatter over √(realisations)."""
    n = float(row.get("n_realisations", np.nan))
    return float(row["kurtosis_std"]) / np.sqrt(n) if n > 0 else np.nan


def _best_transform_by_kurtosis(summary: pd.DataFrame, group: str) -> tuple[str | None, str]:
    rows = _rows(summary, group)
    if rows["kurtosis_mean"].isna().all():
        return None, f"no defined K̄: every {group} map is empty"
    best = rows.loc[rows["kurtosis_mean"].idxmax()]
    listing = []
    for transform, bands in rows.groupby("transform", sort=False):
        top = bands.loc[bands["kurtosis_mean"].idxmax()]
        error = _kurtosis_error(top) if "kurtosis_std" in top else np.nan
        listing.append(f"{transform} {top['kurtosis_mean']:.3g} ± {error:.2g} (band {top['band']})")
    return best[
        "transform"
    ], f"largest K̄ per transform: {', '.join(listing)}; largest: {best['transform']}"


def _best_band(rows: pd.DataFrame, column: str = "normalised_kurtosis") -> pd.Series:
    return rows.loc[rows[column].idxmax()]


def _best_normalised(summary: pd.DataFrame, group: str, transform: str) -> pd.Series:
    return _best_band(_rows(summary, group, transform))


def _detected(row: pd.Series) -> bool:
    """𝒦 above ``DETECTION_SIGMA`` bootstrap errors (the study's 3σ)."""
    return bool(row["normalised_kurtosis"] > DETECTION_SIGMA * row["normalised_kurtosis_error"])


def _shown(row: pd.Series) -> str:
    return f"{row['normalised_kurtosis']:.3g} ± {row['normalised_kurtosis_error']:.2g}"


def _tables_of(summary: pd.DataFrame, transform: str) -> list[str]:
    """The table names of a registered transform in ``summary`` ("ridgelet16", ...)."""

    names = []
    for name in dict.fromkeys(summary["transform"]):
        try:
            if transform_of(name).name == transform:
                names.append(name)
        except ValueError:
            continue
    return names


#: The paper's transforms (registry names): the findings rank these, whatever plugins
#: a run adds (a toy transform must not win finding (a)).
PAPER_TRANSFORMS = ("owt", "atrous", "ridgelet", "curvelet")


def _paper_transforms_only(summary: pd.DataFrame) -> pd.DataFrame:
    def papers(name: str) -> bool:
        try:
            return transform_of(name).name in PAPER_TRANSFORMS
        except ValueError:  # a table of no registered transform
            return False

    keep = {name: papers(name) for name in dict.fromkeys(summary["transform"])}
    return summary[summary["transform"].map(keep)]


def _judge_a(summary: pd.DataFrame, products: pd.DataFrame, mixtures: Mixtures) -> Finding:
    # At the paper's scale, the first (its Table 2 has the à trous maximum at band 1);
    # each transform's largest K̄ over all its bands stands beside it.
    rows = _rows(summary, "ksz")
    first = rows[rows["band"].map(band_scale) == 1]
    claim = "For KSZ alone the à trous transform gives the largest kurtosis (at scale 1)."
    if first["kurtosis_mean"].isna().all():
        evidence = "no defined K̄: every ksz map is empty"
        return Finding("a", claim, evidence, False, (("2", "ksz", "kurtosis_mean", ""),))
    best, at_first = _best_transform_by_kurtosis(first, "ksz")
    _, over_all = _best_transform_by_kurtosis(rows, "ksz")
    evidence = f"at scale 1, {at_first}; over every scale, {over_all}"
    return Finding("a", claim, evidence, best == "atrous", (("2", "ksz", "kurtosis_mean", ""),))


def _judge_b(summary: pd.DataFrame, products: pd.DataFrame, mixtures: Mixtures) -> Finding:
    best, evidence = _best_transform_by_kurtosis(summary, "cs")
    claim = "For strings alone the bi-orthogonal wavelet gives the largest kurtosis."
    return Finding("b", claim, evidence, best == "owt", (("3", "cs", "kurtosis_mean", ""),))


def _judge_c(summary: pd.DataFrame, products: pd.DataFrame, mixtures: Mixtures) -> Finding:
    first_scale, detected_per_mixture, notes = True, dict.fromkeys(mixtures, 0), []
    for name, group in mixtures.items():
        for transform, rows in _rows(summary, group).groupby("transform", sort=False):
            row = _best_band(rows)
            if not _detected(row):
                notes.append(
                    f"{name} {transform}: no detection (best {row['band']}: {_shown(row)})"
                )
                continue
            detected_per_mixture[name] += 1
            notes.append(f"{name} {transform} {row['band']} ({_shown(row)})")
            first_scale &= band_scale(row["band"]) == 1
    every_mixture = all(count > 0 for count in detected_per_mixture.values())
    return Finding(
        "c",
        "In D1-D3 every transform detects best at its first scale.",
        "band of largest 𝒦 where it is a detection (> 3σ): "
        + "; ".join(notes)
        + f" (detected bands at the first scale: {first_scale}; a detection in every "
        f"mixture: {every_mixture})",
        first_scale and every_mixture,
        tuple((t, d, "normalised_kurtosis", "") for t, d in _MAXIMA_TABLES),
    )


def _judge_d(summary: pd.DataFrame, products: pd.DataFrame, mixtures: Mixtures) -> Finding:
    diagonal, leading, notes, across = 0, 0, [], []
    for name, group in mixtures.items():
        owt = _best_normalised(summary, group, "owt")
        notes.append(f"{name} {owt['band']} ({_shown(owt)})")
        diagonal += owt["band"] == "1,3"
        tops = {
            t: _best_band(rows)
            for t, rows in _rows(summary, group).groupby("transform", sort=False)
        }
        winner = max(tops, key=lambda t: tops[t]["normalised_kurtosis"])
        leading += winner == "owt"
        across.append(f"{name} {winner} ({_shown(tops[winner])})")
    return Finding(
        "d",
        "The OWT diagonal band (1,3) is the most sensitive in the mixtures, and the OWT "
        "the most powerful detector (the paper's conclusion).",
        f"OWT band of largest 𝒦: {', '.join(notes)} ({diagonal} of 3 are 1,3); transform "
        f"of largest 𝒦: {', '.join(across)} ({leading} of 3 are the OWT; both need 2 of 3)",
        diagonal >= 2 and leading >= 2,
        tuple((t, d, "normalised_kurtosis", "") for t, d in _MAXIMA_TABLES),
    )


def _ridgelet_first_bands(
    summary: pd.DataFrame, mixtures: Mixtures, blocks: list[str]
) -> tuple[dict[tuple[str, str], tuple[float, float]], dict[str, float]]:
    """({(mixture, block): (𝒦, error)} of ridgelet band 1, {block: D3 − D2 paired error})."""
    ridgelet, paired = {}, {}
    for name, group in mixtures.items():
        for block in blocks:
            row = _rows(summary, group, block)
            row = row[row["band"] == "1"].iloc[0]
            ridgelet[name, block] = (row["normalised_kurtosis"], row["normalised_kurtosis_error"])
            if name == "D3":
                paired[block] = row.get("paired_d2_difference_error", np.nan)
    return ridgelet, paired


def _judge_e(summary: pd.DataFrame, products: pd.DataFrame, mixtures: Mixtures) -> Finding:
    blocks = _tables_of(summary, "ridgelet")
    ridgelet, paired = _ridgelet_first_bands(summary, mixtures, blocks)
    of = {n: [v for (m, _), v in ridgelet.items() if m == n] for n in ("D1", "D2")}
    compatible = all(abs(value) <= COMPATIBLE_SIGMA * error for value, error in of["D1"])
    nonzero = all(abs(value) > COMPATIBLE_SIGMA * error for value, error in of["D2"])

    def difference_error(block: str) -> float:
        # D2 and D3 share their CMB and strings: the paired bootstrap's error of the
        # difference where the table has it, else the two errors in quadrature.
        if np.isfinite(paired.get(block, np.nan)):
            return float(paired[block])
        return float(np.hypot(ridgelet["D2", block][1], ridgelet["D3", block][1]))

    same = all(
        abs(ridgelet["D2", b][0] - ridgelet["D3", b][0])
        <= max(SAME_SIGMA * difference_error(b), SAME_FRACTION * abs(ridgelet["D2", b][0]))
        for b in blocks
    )
    differences = "; ".join(
        f"D3 − D2 {b}: {ridgelet['D3', b][0] - ridgelet['D2', b][0]:.3g} ± "
        f"{difference_error(b):.2g}"
        for b in blocks
    )
    evidence = "; ".join(
        f"{n} {b} band 1: 𝒦 = {v:.3g} ± {e:.2g}" for (n, b), (v, e) in ridgelet.items()
    )
    return Finding(
        "e",
        "The ridgelet 𝒦 is compatible with 0 for D1, clearly non-zero for D2, "
        "and about the same for D3 as for D2.",
        f"{evidence}; {differences} (compatible with 0 for D1: {compatible}; non-zero "
        f"for D2: {nonzero}; D3 as D2: {same})",
        compatible and nonzero and same,
        tuple((t, d, "normalised_kurtosis", "ridgelet") for t, d in _ANNEX_TABLES),
    )


def _judge_f(summary: pd.DataFrame, products: pd.DataFrame, mixtures: Mixtures) -> Finding:
    curvelet = {n: _best_normalised(summary, g, "curvelet") for n, g in mixtures.items()}
    values = {name: row["normalised_kurtosis"] for name, row in curvelet.items()}
    d1_error = curvelet["D1"]["normalised_kurtosis_error"]
    d1_measured = _detected(curvelet["D1"])
    ratios = [values[n] / values["D1"] if values["D1"] > 0 else np.inf for n in ("D2", "D3")]
    bound = min(values["D2"], values["D3"]) / (COMPATIBLE_SIGMA * d1_error)
    if d1_measured:
        judged = f"D2/D1 = {ratios[0]:.3g}, D3/D1 = {ratios[1]:.3g}"
    else:
        judged = (
            f"D1's curvelet 𝒦 is compatible with 0: the ratios ({ratios[0]:.3g}, "
            f"{ratios[1]:.3g}) measure noise; only a lower bound, > {bound:.3g}, is known"
        )
    return Finding(
        "f",
        "The curvelet 𝒦 is much smaller for D1 than for D2 and D3 (the paper: about 20 "
        "times), D1's own being non-zero.",
        "largest curvelet 𝒦: "
        + ", ".join(f"{n} {_shown(curvelet[n])} (band {curvelet[n]['band']})" for n in mixtures)
        + f"; {judged}",
        d1_measured and min(ratios) >= MUCH_SMALLER,
        tuple((t, d, "normalised_kurtosis", "curvelet") for t, d in _MAXIMA_TABLES),
    )


def _largest_product(products: pd.DataFrame, group: str, scale: int) -> pd.Series | None:
    """The atrous × curvelet product of largest |value| at ``scale``; None when none is
    defined (every band masked away)."""
    rows = products[
        (products["group"] == group)
        & (products["product"] == "atrous_x_curvelet")
        & (products["band_a"] == str(scale))
    ]
    if not np.isfinite(rows["value"]).any():
        return None
    return rows.loc[rows["value"].abs().idxmax()]


def _judge_g(summary: pd.DataFrame, products: pd.DataFrame, mixtures: Mixtures) -> Finding:
    separated, measured, notes = True, True, []
    for j in (1, 2):
        best = {name: _largest_product(products, mixtures[name], j) for name in ("D1", "D3")}
        if best["D1"] is None or best["D3"] is None:
            notes.append(f"scale {j}: no defined product (the bands are masked away)")
            separated = measured = False
            continue
        d1_value, d1_error = abs(best["D1"]["value"]), best["D1"]["error"]
        d1_known = d1_value > COMPATIBLE_SIGMA * d1_error
        ratio = abs(best["D3"]["value"]) / d1_value if d1_value > 0 else np.inf
        notes.append(
            f"scale {j}: max |𝒦_AT·𝒦_CUR| D3 {best['D3']['value']:.3g} "
            f"± {best['D3']['error']:.2g}, D1 {best['D1']['value']:.3g} ± {d1_error:.2g}"
            + (f", ratio {ratio:.3g}" if d1_known else ", D1 compatible with 0 (ratio to noise)")
        )
        separated &= ratio >= ORDERS_OF_MAGNITUDE
        measured &= d1_known
    return Finding(
        "g",
        "𝒦_AT·𝒦_CUR separates D1 from D3 by orders of magnitude at scales 1 and 2, "
        "D1's own being non-zero.",
        "; ".join(notes),
        separated and measured,
        (
            ("7", "d1", "product", "atrous_x_curvelet"),
            ("7", "d3", "product", "atrous_x_curvelet"),
        ),
    )


#: One judge a finding, in the paper's order: (summary, products, mixtures) → Finding.
JUDGES: tuple[Callable[[pd.DataFrame, pd.DataFrame, Mixtures], Finding], ...] = (
    _judge_a,
    _judge_b,
    _judge_c,
    _judge_d,
    _judge_e,
    _judge_f,
    _judge_g,
)


def judge_findings(
    summary: pd.DataFrame, products: pd.DataFrame, alpha_label: str
) -> list[Finding]:
    """Judge findings a-g for the mixtures at α = ``alpha_label`` ("0.82"), over the
    paper's transforms (:data:`PAPER_TRANSFORMS`) whatever others the run has.

    The rules (module docstring) are the decisions: a best band counts only where it is
    a detection (𝒦 > 3σ); (d) asks both the OWT's own bands and the transforms against
    each other; (f) and (g) count a separation only when D1's own value is measured
    (not compatible with 0): a ratio to noise is a lower bound, not the paper's finding.
    """
    mixtures = {"D1": "d1", "D2": f"d2/alpha_{alpha_label}", "D3": f"d3/alpha_{alpha_label}"}
    summary = _paper_transforms_only(summary)
    return [judge(summary, products, mixtures) for judge in JUDGES]
