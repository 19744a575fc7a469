"""The paper's findings a-g, judged from a study's own tables (paper §4-5).

Each :class:`Finding` states the claim, the numbers behind it and whether this run
reproduces it. The rules, and their thresholds, are spelt out here once:

- "compatible with 0": |𝒦| ≤ ``COMPATIBLE_SIGMA`` bootstrap errors;
- "clearly non-zero": |𝒦| > ``COMPATIBLE_SIGMA`` errors;
- "about the same": the two 𝒦 agree within ``SAME_SIGMA`` combined errors or
  within ``SAME_FRACTION`` of each other;
- "much smaller": at least ``MUCH_SMALLER`` times smaller;
- "orders of magnitude": a ratio of at least ``ORDERS_OF_MAGNITUDE``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from nongauss.markdown import markdown_table
from nongauss.stats.reduce import band_scale

__all__ = ["Finding", "judge_findings", "render_summary"]

COMPATIBLE_SIGMA = 3.0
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

    def __post_init__(self) -> None:
        object.__setattr__(self, "holds", bool(self.holds))  # never a numpy bool


def _rows(summary: pd.DataFrame, group: str, transform: str | None = None) -> pd.DataFrame:
    rows = summary[summary["group"] == group]
    if transform is not None:
        rows = rows[rows["transform"] == transform]
    if rows.empty:
        raise ValueError(f"the kurtosis table has no {group}/{transform or '*'} rows")
    return rows


def _best_transform_by_kurtosis(summary: pd.DataFrame, group: str) -> tuple[str | None, str]:
    rows = _rows(summary, group)
    if rows["kurtosis_mean"].isna().all():
        return None, f"no defined K̄: every {group} map is empty"
    best = rows.loc[rows["kurtosis_mean"].idxmax()]
    per_transform = rows.groupby("transform", sort=False)["kurtosis_mean"].max()
    listing = ", ".join(f"{t} {v:.3g}" for t, v in per_transform.items())
    return best["transform"], f"largest K̄ per transform: {listing}; largest: {best['transform']}"


def _best_band(rows: pd.DataFrame, column: str = "normalised_kurtosis") -> pd.Series:
    return rows.loc[rows[column].idxmax()]


def _best_normalised(summary: pd.DataFrame, group: str, transform: str) -> pd.Series:
    return _best_band(_rows(summary, group, transform))


def _tables_of(summary: pd.DataFrame, transform: str) -> list[str]:
    """The table names of a registered transform in ``summary`` ("ridgelet16", ...)."""
    from nongauss.registry import transform_of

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
    """Judge findings a-g for the mixtures at α = ``alpha_label`` ("0.82")."""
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
        )
    )
    best, evidence = _best_transform_by_kurtosis(summary, "cs")
    findings.append(
        Finding(
            "b",
            "For strings alone the bi-orthogonal wavelet gives the largest kurtosis.",
            evidence,
            best == "owt",
        )
    )

    first_scale, notes = True, []
    for name, group in mixtures.items():
        for transform, rows in _rows(summary, group).groupby("transform", sort=False):
            band = _best_band(rows)["band"]
            notes.append(f"{name} {transform} {band}")
            first_scale &= band_scale(band) == 1
    findings.append(
        Finding(
            "c",
            "In D1-D3 every transform detects best at its first scale.",
            "band of largest 𝒦: " + "; ".join(notes),
            first_scale,
        )
    )

    diagonal, notes = 0, []
    for name, group in mixtures.items():
        band = _best_normalised(summary, group, "owt")["band"]
        notes.append(f"{name} {band}")
        diagonal += band == "1,3"
    findings.append(
        Finding(
            "d",
            "The OWT diagonal band (1,3) is the most sensitive in the mixtures.",
            f"OWT band of largest 𝒦: {', '.join(notes)} ({diagonal} of 3 are 1,3)",
            diagonal >= 2,
        )
    )

    ridgelet = {}
    blocks = _tables_of(summary, "ridgelet")
    for name, group in mixtures.items():
        for block in blocks:
            row = _rows(summary, group, block)
            row = row[row["band"] == "1"].iloc[0]
            ridgelet[name, block] = (row["normalised_kurtosis"], row["normalised_kurtosis_error"])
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
    same = all(
        abs(ridgelet["D2", b][0] - ridgelet["D3", b][0])
        <= max(
            SAME_SIGMA * np.hypot(ridgelet["D2", b][1], ridgelet["D3", b][1]),
            SAME_FRACTION * abs(ridgelet["D2", b][0]),
        )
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
            f"{evidence} (compatible with 0 for D1: {compatible}; non-zero for D2: "
            f"{nonzero}; D3 as D2: {same})",
            compatible and nonzero and same,
        )
    )

    curvelet = {
        name: _best_normalised(summary, group, "curvelet") for name, group in mixtures.items()
    }
    values = {name: row["normalised_kurtosis"] for name, row in curvelet.items()}
    ratios = [values[n] / values["D1"] if values["D1"] > 0 else np.inf for n in ("D2", "D3")]
    findings.append(
        Finding(
            "f",
            "The curvelet 𝒦 is much smaller for D1 than for D2 and D3 (the paper: about 20 times).",
            "largest curvelet 𝒦: "
            + ", ".join(f"{n} {values[n]:.3g} (band {curvelet[n]['band']})" for n in mixtures)
            + f"; D2/D1 = {ratios[0]:.3g}, D3/D1 = {ratios[1]:.3g}",
            min(ratios) >= MUCH_SMALLER,
        )
    )

    separated, notes = True, []
    for j in (1, 2):
        best = {}
        for name in ("D1", "D3"):
            rows = products[
                (products["group"] == mixtures[name])
                & (products["product"] == "atrous_x_curvelet")
                & (products["band_a"] == str(j))
            ]
            best[name] = rows["value"].abs().max()
        ratio = best["D3"] / best["D1"] if best["D1"] > 0 else np.inf
        notes.append(
            f"scale {j}: max |𝒦_AT·𝒦_CUR| D3 {best['D3']:.3g}, D1 {best['D1']:.3g}, "
            f"ratio {ratio:.3g}"
        )
        separated &= ratio >= ORDERS_OF_MAGNITUDE
    findings.append(
        Finding(
            "g",
            "𝒦_AT·𝒦_CUR separates D1 from D3 by orders of magnitude at scales 1 and 2.",
            "; ".join(notes),
            separated,
        )
    )
    return findings


def render_summary(findings: list[Finding], alpha_label: str, provenance: str) -> str:
    """``results/summary.md``: each finding, its numbers and whether this run reproduces it."""
    held = sum(f.holds for f in findings)
    lines = [
        "# Summary of findings",
        "",
        f"The paper's findings (Starck, Aghanim & Forni 2004, §4-5), judged from this run's "
        f"tables for α = {alpha_label}. {held} of {len(findings)} reproduced. {provenance}",
        "",
        "Rules: compatible with 0 = |𝒦| ≤ "
        f"{COMPATIBLE_SIGMA:g} bootstrap errors; much smaller = ≥ {MUCH_SMALLER:g}×; "
        f"orders of magnitude = ratio ≥ {ORDERS_OF_MAGNITUDE:g}.",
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
    return "\n".join(lines)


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
        cells = []
        for row in limits.itertuples(index=False):
            fraction = row.smallest_detected_fraction
            shown = "none in the sweep" if fraction != fraction else f"{fraction:.3g}"
            g_mu = row.smallest_detected_g_mu if with_tension else float("nan")
            shown_g_mu = "–" if g_mu != g_mu else f"{g_mu:.3g}"
            cells.append(
                [row.estimator, row.band, shown, shown_g_mu, f"{row.null_significance:.2f}"]
            )
        headers = ["estimator", "band", "smallest detected 1 − α", "its Gμ"]
        lines += [
            f"## Smallest string power fraction 1 − α detected at 3σ, {title}",
            "",
            *markdown_table([*headers, "significance at α = 1 (null)"], cells),
            "",
        ]
    lines += [
        f"## Single-map detection rates, α = {alpha_label}",
        "",
        "One observed sky: a map is detected when its statistic exceeds the twins' "
        "(1 − rate) quantile.",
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
                f"{row.detected_at_5pc:.2f}",
                f"{row.detected_at_1pc:.2f}",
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
    text = render_summary(findings, alpha_label, provenance)
    return text + "\n" + render_detection(detection, alpha_label)
