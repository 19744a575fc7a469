"""The paper's findings a-g, judged from a study's own tables (paper §4-5).

Each :class:`Finding` states the claim, the numbers behind it and whether this run
reproduces it. The rules, and their thresholds, are spelt out here once:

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

from dataclasses import dataclass

import numpy as np
import pandas as pd

from nongauss.markdown import markdown_table
from nongauss.paper import KEY_COLUMNS, paper_comparison
from nongauss.registry import transform_of
from nongauss.stats.reduce import band_scale

__all__ = ["Finding", "judge_findings", "render_summary"]

COMPATIBLE_SIGMA = 3.0
#: A band "detects" where 𝒦 exceeds this many bootstrap errors.
DETECTION_SIGMA = 3.0
_MAXIMA_TABLES = (("4", "d1"), ("5", "d2"), ("6", "d3"))
_ANNEX_TABLES = (("A1", "d1"), ("A2", "d2"), ("A3", "d3"))
SAME_SIGMA = 3.0
SAME_FRACTION = 0.25
MUCH_SMALLER = 5.0
ORDERS_OF_MAGNITUDE = 10.0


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


def judge_findings(
    summary: pd.DataFrame, products: pd.DataFrame, alpha_label: str
) -> list[Finding]:
    """Judge findings a-g for the mixtures at α = ``alpha_label`` ("0.82").

    The rules (module docstring) are the decisions: a best band counts only where it is
    a detection (𝒦 > 3σ); (d) asks both the OWT's own bands and the transforms against
    each other; (f) and (g) count a separation only when D1's own value is measured
    (not compatible with 0): a ratio to noise is a lower bound, not the paper's finding.
    """
    d1, d2, d3 = "d1", f"d2/alpha_{alpha_label}", f"d3/alpha_{alpha_label}"
    mixtures = {"D1": d1, "D2": d2, "D3": d3}
    findings = []

    best, evidence = _best_transform_by_kurtosis(summary, "ksz")
    findings.append(
        Finding(
            "a",
            "For KSZ alone the à trous transform gives the largest kurtosis.",
            evidence,
            best == "atrous",
            (("2", "ksz", "kurtosis_mean", ""),),
        )
    )
    best, evidence = _best_transform_by_kurtosis(summary, "cs")
    findings.append(
        Finding(
            "b",
            "For strings alone the bi-orthogonal wavelet gives the largest kurtosis.",
            evidence,
            best == "owt",
            (("3", "cs", "kurtosis_mean", ""),),
        )
    )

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
    findings.append(
        Finding(
            "c",
            "In D1-D3 every transform detects best at its first scale.",
            "band of largest 𝒦 where it is a detection (> 3σ): "
            + "; ".join(notes)
            + f" (detected bands at the first scale: {first_scale}; a detection in every "
            f"mixture: {every_mixture})",
            first_scale and every_mixture,
            tuple((t, d, "normalised_kurtosis", "") for t, d in _MAXIMA_TABLES),
        )
    )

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
    findings.append(
        Finding(
            "d",
            "The OWT diagonal band (1,3) is the most sensitive in the mixtures, and the OWT "
            "the most powerful detector (the paper's conclusion).",
            f"OWT band of largest 𝒦: {', '.join(notes)} ({diagonal} of 3 are 1,3); transform "
            f"of largest 𝒦: {', '.join(across)} ({leading} of 3 are the OWT; both need 2 of 3)",
            diagonal >= 2 and leading >= 2,
            tuple((t, d, "normalised_kurtosis", "") for t, d in _MAXIMA_TABLES),
        )
    )

    ridgelet, paired = {}, {}
    blocks = _tables_of(summary, "ridgelet")
    for name, group in mixtures.items():
        for block in blocks:
            row = _rows(summary, group, block)
            row = row[row["band"] == "1"].iloc[0]
            ridgelet[name, block] = (row["normalised_kurtosis"], row["normalised_kurtosis_error"])
            if name == "D3":
                paired[block] = row.get("paired_d2_difference_error", np.nan)
    compatible = all(
        abs(value) <= COMPATIBLE_SIGMA * error
        for (name, _), (value, error) in ridgelet.items()
        if name == "D1"
    )
    nonzero = all(
        abs(value) > COMPATIBLE_SIGMA * error
        for (name, _), (value, error) in ridgelet.items()
        if name == "D2"
    )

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
    findings.append(
        Finding(
            "e",
            "The ridgelet 𝒦 is compatible with 0 for D1, clearly non-zero for D2, "
            "and about the same for D3 as for D2.",
            f"{evidence}; {differences} (compatible with 0 for D1: {compatible}; non-zero "
            f"for D2: {nonzero}; D3 as D2: {same})",
            compatible and nonzero and same,
            tuple((t, d, "normalised_kurtosis", "ridgelet") for t, d in _ANNEX_TABLES),
        )
    )

    curvelet = {
        name: _best_normalised(summary, group, "curvelet") for name, group in mixtures.items()
    }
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
    findings.append(
        Finding(
            "f",
            "The curvelet 𝒦 is much smaller for D1 than for D2 and D3 (the paper: about 20 "
            "times), D1's own being non-zero.",
            "largest curvelet 𝒦: "
            + ", ".join(f"{n} {_shown(curvelet[n])} (band {curvelet[n]['band']})" for n in mixtures)
            + f"; {judged}",
            d1_measured and min(ratios) >= MUCH_SMALLER,
            tuple((t, d, "normalised_kurtosis", "curvelet") for t, d in _MAXIMA_TABLES),
        )
    )

    separated, measured, notes = True, True, []
    for j in (1, 2):
        best = {}
        for name in ("D1", "D3"):
            rows = products[
                (products["group"] == mixtures[name])
                & (products["product"] == "atrous_x_curvelet")
                & (products["band_a"] == str(j))
            ]
            best[name] = rows.loc[rows["value"].abs().idxmax()]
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
    findings.append(
        Finding(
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
    )
    return findings


def _quoted_lines(finding: Finding, comparison: pd.DataFrame) -> list[str]:
    """The paper's values a finding rests on, ours beside them (a Markdown table)."""

    picked = []
    for table, dataset, quantity, transform in finding.paper_rows:
        rows = comparison[
            (comparison["table"] == table)
            & (comparison["dataset"] == dataset)
            & (comparison["quantity"] == quantity)
            & comparison["transform"].str.startswith(transform)
        ]
        if transform == "ridgelet":
            rows = rows[rows["band"] == "1"]
        picked.append(rows)
    rows = pd.concat(picked) if picked else comparison.iloc[0:0]
    if rows.empty:
        return []
    cells = [
        [
            f"Table {r.table}",
            r.dataset.upper(),
            r.transform,
            r.band,
            r.quantity,
            f"{r.paper:.4g}",
            "" if r.ours != r.ours else f"{r.ours:.4g} ± {r.error:.2g}",
            "" if r.ratio != r.ratio else f"{r.ratio:.3g}",
        ]
        for r in rows.itertuples(index=False)
    ]
    headers = ["paper's table", *KEY_COLUMNS[1:], "paper", "ours", "ours/paper"]
    return [
        "The paper's values it rests on, ours beside them:",
        "",
        *markdown_table(headers, cells),
        "",
    ]


def render_summary(
    findings: list[Finding],
    alpha_label: str,
    provenance: str,
    comparison: pd.DataFrame | None = None,
) -> str:
    """``results/summary.md``: each finding, its numbers and whether this run reproduces it.

    With ``comparison`` (:func:`nongauss.paper.paper_comparison`) each finding also
    quotes the paper's values it rests on, ours beside them.
    """
    held = sum(f.holds for f in findings)
    lines = [
        "# Summary of findings",
        "",
        f"The paper's findings (Starck, Aghanim & Forni 2004, §4-5), judged from this run's "
        f"tables for α = {alpha_label}. {held} of {len(findings)} reproduced. {provenance}",
        "",
        "Rules: compatible with 0 = |𝒦| ≤ "
        f"{COMPATIBLE_SIGMA:g} bootstrap errors; a detection = 𝒦 > {DETECTION_SIGMA:g} errors "
        f"(a best band that is none does not count); much smaller = ≥ {MUCH_SMALLER:g}×; "
        f"orders of magnitude = ratio ≥ {ORDERS_OF_MAGNITUDE:g}; a ratio to a D1 value "
        "compatible with 0 is a lower bound, not a separation. The paper's values are "
        "compared at the band it printed; its Annex prints magnitudes (compared with |ours|).",
        "",
    ]
    for finding in findings:
        verdict = "reproduced" if finding.holds else "not reproduced"
        lines += [
            f"## ({finding.key}) {finding.claim}",
            "",
            f"**{verdict}** — {finding.evidence}",
            "",
        ]
        if comparison is not None:
            lines += _quoted_lines(finding, comparison)
    return "\n".join(lines)


def _rate(row: object, key: str) -> str:
    """A detection fraction with its Wilson interval, where the table has one."""
    value = getattr(row, key)
    low, high = getattr(row, f"{key}_low", None), getattr(row, f"{key}_high", None)
    if low is None or low != low:
        return f"{value:.2f}"
    return f"{value:.2f} [{low:.2f}, {high:.2f}]"


def render_detection(frames: dict[str, pd.DataFrame], alpha_label: str) -> str:
    """The summary's section beyond the paper: string-fraction limits and single-map rates."""
    lines = ["# Beyond the paper: detection power", ""]
    curves = frames.get("curves/d2")
    if curves is not None and "g_mu" in curves:
        tension = curves.drop_duplicates("alpha").sort_values("alpha")
        lines += [
            "## The string tension of each α",
            "",
            "The normalised string maps of a mixture of ratio α are those of "
            "Gμ = √(1 − α)·factor·strings.g_mu, to set beside published limits on Gμ.",
            "",
            *markdown_table(
                ["α", "1 − α", "Gμ"],
                [
                    [f"{row.alpha:g}", f"{row.string_fraction:.3g}", f"{row.g_mu:.3g}"]
                    for row in tension.itertuples(index=False)
                ],
            ),
            "",
        ]
    for mixture, title in (("d2", "D2 = CMB+CS"), ("d3", "D3 = CMB+KSZ+CS")):
        limits = frames.get(f"limits/{mixture}")
        if limits is None:
            continue
        with_tension = "smallest_detected_g_mu" in limits
        with_paired = "smallest_detected_fraction_paired" in limits
        cells = []
        for row in limits.itertuples(index=False):
            fraction = row.smallest_detected_fraction
            shown = "none in the sweep" if fraction != fraction else f"{fraction:.3g}"
            g_mu = row.smallest_detected_g_mu if with_tension else float("nan")
            shown_g_mu = "–" if g_mu != g_mu else f"{g_mu:.3g}"
            paired = row.smallest_detected_fraction_paired if with_paired else float("nan")
            shown_paired = "–" if paired != paired else f"{paired:.3g}"
            null = row.null_significance
            cells.append(
                [
                    row.estimator,
                    row.band,
                    shown,
                    shown_g_mu,
                    shown_paired if with_paired else "(no α = 1 in the sweep)",
                    "–" if null != null else f"{null:.2f}",
                ]
            )
        headers = ["estimator", "band", "smallest detected 1 − α (twins)", "its Gμ"]
        headers += ["… against D at α = 1 (paired)", "significance at α = 1 (twins)"]
        lines += [
            f"## Smallest string power fraction 1 − α detected at 3σ, {title}",
            "",
            "Against the twins (is anything non-Gaussian?) and against the same mixture at "
            "α = 1, realisation by realisation (are strings there?): "
            + (
                "for D3 only the second asks the question, the clusters pass the first."
                if mixture == "d3"
                else "in D2, whose only non-Gaussian component is the strings, both do."
            ),
            "",
            *markdown_table(headers, cells),
            "",
        ]
    scored = [
        frame for name, frame in frames.items() if name.startswith("single_map/") and len(frame)
    ]
    n_twins = min((int(frame["n_twins"].min()) for frame in scored), default=0)
    floor = (
        f"with {n_twins} scored twins a rate below 1/{n_twins + 1} ≈ {1 / (n_twins + 1):.1%} "
        'is "above every twin"'
        if n_twins
        else "no twins were scored"
    )
    lines += [
        f"## Single-map detection rates, α = {alpha_label}",
        "",
        "One observed sky: a map is detected when its statistic exceeds the twins' "
        "(1 − rate) quantile. Each transform's band is chosen on the even realisations and "
        "the rates measured on the odd ones (maps against their own twins), with 95 % "
        f"Wilson intervals; {floor}.",
        "",
    ]
    cells = []
    for mixture in ("d1", "d2", "d3"):
        group = mixture if mixture == "d1" else f"{mixture}/alpha_{alpha_label}"
        table = frames.get(f"single_map/{group}")
        if table is None:
            continue
        cells += [
            [
                mixture.upper(),
                row.estimator,
                row.band,
                _rate(row, "detected_at_5pc"),
                _rate(row, "detected_at_1pc"),
                f"{row.roc_auc:.3f}",
            ]
            for row in table.itertuples(index=False)
        ]
    headers = ["mixture", "estimator", "band", "detected at 5 %", "detected at 1 %", "ROC area"]
    lines += markdown_table(headers, cells)
    for mixture, title in (("d2", "D2 = CMB+CS"), ("d3", "D3 = CMB+KSZ+CS")):
        rates = frames.get(f"single_map_by_fraction/{mixture}")
        if rates is None or rates["alpha"].nunique() < 2:
            continue
        fractions = sorted(rates["string_fraction"].unique())
        cells = []
        for estimator, rows in rates.groupby("estimator", sort=False):
            by_fraction = dict(zip(rows["string_fraction"], rows["detected_at_1pc"], strict=True))
            cells.append(
                [
                    estimator,
                    *(f"{by_fraction[f]:.2f}" if f in by_fraction else "—" for f in fractions),
                ]
            )
        lines += [
            "",
            f"## Single maps of {title} detected at 1 % false alarm, against 1 − α",
            "",
            *markdown_table(["estimator", *(f"1 − α = {f:.3g}" for f in fractions)], cells),
        ]
    return "\n".join(lines) + "\n"


def summary_document(
    summary: pd.DataFrame,
    products: pd.DataFrame,
    detection: dict[str, pd.DataFrame],
    alpha_label: str,
    config_digest: str,
) -> str:
    """The whole ``summary.md``: the findings (:func:`render_summary`) and the detection
    power (:func:`render_detection`), with the run's provenance."""
    d1 = summary[(summary["group"] == "d1") & (summary["transform"] == "atrous")]
    n_realisations = int(d1["n_realisations"].iloc[0])
    provenance = f"{n_realisations} realisations; config digest {config_digest}."

    findings = judge_findings(summary, products, alpha_label)
    comparison = paper_comparison(summary, products, alpha_label)
    text = render_summary(findings, alpha_label, provenance, comparison)
    return text + "\n" + render_detection(detection, alpha_label)
