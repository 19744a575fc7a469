"""summary.md and the comparison of studies as Markdown: the judged findings and the
detection study rendered (paper §4-5). The numbers come from :mod:`nongauss.stats`;
this module only lays them out.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd

from nongauss.markdown import markdown_table
from nongauss.paper import KEY_COLUMNS, paper_comparison
from nongauss.stats.findings import (
    COMPATIBLE_SIGMA,
    DETECTION_SIGMA,
    MUCH_SMALLER,
    ORDERS_OF_MAGNITUDE,
    Finding,
    judge_findings,
)

__all__ = [
    "render_detection",
    "render_findings_side_by_side",
    "render_study_comparison",
    "render_summary",
    "summary_document",
]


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
        "the rates measured on the odd ones (maps against their own twins; with strings, "
        "even and odd string maps, so that no string map is in both), with 95 % "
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


def _studies_line(folders: Mapping[str, str]) -> str:
    """ "Studies: label (folder); …." — the compared studies, in their order."""
    return "Studies: " + "; ".join(f"{label} ({folder})" for label, folder in folders.items()) + "."


def render_study_comparison(limits: pd.DataFrame, folders: Mapping[str, str]) -> str:
    """Markdown of :func:`compare_limits`: one table per mixture, a column per study."""
    labels = list(folders)
    lines = [
        "# Smallest string power fraction 1 − α detected at 3σ, study by study",
        "",
        _studies_line(folders),
        "A dash: no fraction of that study's sweep is detected.",
        "",
    ]

    for mixture, title in (("d2", "D2 = CMB+CS"), ("d3", "D3 = CMB+KSZ+CS")):
        rows = limits[limits["mixture"] == mixture]
        cells = [
            [row["estimator"], *("—" if row[x] != row[x] else f"{row[x]:.3g}" for x in labels)]
            for _, row in rows.iterrows()
        ]
        lines += [f"## {title}", "", *markdown_table(["estimator", *labels], cells), ""]
    return "\n".join(lines)


def render_findings_side_by_side(
    findings: Mapping[str, Sequence[Finding]], folders: Mapping[str, str]
) -> str:
    """Markdown: the paper's findings a-g judged in each study, a column per study
    (e.g. the physical skies beside the paper's regime, config/paper_regime.yaml), each
    verdict with its evidence below the table."""
    labels = list(findings)
    first = findings[labels[0]]
    lines = [
        "# The paper's findings, study by study",
        "",
        _studies_line(folders),
        "Each judged by the rules of its summary.md; ✓ reproduced, ✗ not.",
        "",
    ]
    cells = [
        [f"({f.key}) {f.claim}", *("✓" if findings[x][i].holds else "✗" for x in labels)]
        for i, f in enumerate(first)
    ]
    lines += [*markdown_table(["finding", *labels], cells), ""]
    for i, finding in enumerate(first):
        lines += [f"## ({finding.key})", ""]
        lines += [f"- {label}: {findings[label][i].evidence}" for label in labels]
        lines.append("")
    return "\n".join(lines)
