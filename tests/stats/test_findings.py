"""The paper's findings a-g: verdicts follow the numbers, and flip when they do."""

import pandas as pd
import pytest

from nongauss.stats.findings import judge_findings, render_summary

ALPHA = "0.82"
MIX = {"d1": "d1", "d2": f"d2/alpha_{ALPHA}", "d3": f"d3/alpha_{ALPHA}"}
BANDS = {
    "owt": ["1,1", "1,2", "1,3", "2,3"],
    "atrous": ["1", "2"],
    "ridgelet16": ["1", "2"],
    "ridgelet32": ["1", "2"],
    "curvelet": ["1,1", "2,1"],
}


def paper_like() -> tuple[pd.DataFrame, pd.DataFrame]:
    """Numbers shaped like the paper's Tables 1-7: every finding holds."""
    rows = []

    def add(group, transform, band, mean, normalised=float("nan"), error=float("nan")):
        rows.append(
            {
                "group": group,
                "transform": transform,
                "band": band,
                "kurtosis_mean": mean,
                "normalised_kurtosis": normalised,
                "normalised_kurtosis_error": error,
            }
        )

    for transform, bands in BANDS.items():
        for i, band in enumerate(bands):
            add("ksz", transform, band, (80 if transform == "atrous" else 20) / (i + 1))
            add("cs", transform, band, (50 if transform == "owt" else 10) / (i + 1))
            for name, group in MIX.items():
                strings = name != "d1"
                first = band.split(",")[0] == "1"
                if transform.startswith("ridgelet"):
                    value = (5.0 if strings else 0.1) if first else 0.05
                elif transform == "curvelet":
                    value = (200.0 if strings else 10.0) if first else 1.0
                elif transform == "owt":
                    value = 1800.0 if band == "1,3" else (100.0 if first else 1.0)
                else:
                    value = 400.0 if first else 10.0
                add(group, transform, band, 1.0, value, 0.3)
    products = []
    for name, group in MIX.items():
        strings = name != "d1"
        for j in ("1", "2"):
            value = (60000.0 if j == "1" else 60.0) if strings else (600.0 if j == "1" else 0.01)
            products.append((group, "atrous_x_curvelet", j, f"{j},1", value, 1.0))
    return pd.DataFrame(rows), pd.DataFrame(
        products, columns=["group", "product", "band_a", "band_b", "value", "error"]
    )


def verdicts(summary, products):
    return {f.key: f.holds for f in judge_findings(summary, products, ALPHA)}


def test_paper_like_numbers_reproduce_every_finding():
    assert verdicts(*paper_like()) == dict.fromkeys("abcdefg", True)


def _set(summary, group, transform, band, column, value):
    mask = (
        (summary["group"] == group)
        & (summary["transform"] == transform)
        & (summary["band"] == band)
    )
    summary.loc[mask, column] = value


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda s, p: _set(s, "ksz", "curvelet", "1,1", "kurtosis_mean", 500.0), "a"),
        (lambda s, p: _set(s, "cs", "atrous", "1", "kurtosis_mean", 500.0), "b"),
        (lambda s, p: _set(s, "d1", "atrous", "2", "normalised_kurtosis", 900.0), "c"),
        (
            lambda s, p: [
                _set(s, MIX[m], "owt", "1,1", "normalised_kurtosis", 5000.0) for m in ("d1", "d2")
            ],
            "d",
        ),
        (lambda s, p: _set(s, "d1", "ridgelet16", "1", "normalised_kurtosis", 5.0), "e"),
        (lambda s, p: _set(s, MIX["d3"], "ridgelet32", "1", "normalised_kurtosis", 0.2), "e"),
        (lambda s, p: _set(s, "d1", "curvelet", "1,1", "normalised_kurtosis", 150.0), "f"),
        (lambda s, p: p.__setitem__("value", p["value"].where(p["group"] != "d1", 1e5)), "g"),
    ],
)
def test_verdict_flips_when_its_numbers_do(edit, key):
    summary, products = paper_like()
    edit(summary, products)
    result = verdicts(summary, products)
    assert result[key] is False


def test_summary_markdown_states_each_verdict():
    findings = judge_findings(*paper_like(), ALPHA)
    text = render_summary(findings, ALPHA, "2 realisations.")
    assert text.count("**reproduced**") == 7
    assert "(g) 𝒦_AT·𝒦_CUR separates D1 from D3" in text


def test_empty_ksz_maps_leave_finding_a_unjudged_and_say_why():
    summary, products = paper_like()
    summary.loc[summary["group"] == "ksz", "kurtosis_mean"] = float("nan")
    findings = {f.key: f for f in judge_findings(summary, products, ALPHA)}
    assert findings["a"].holds is False
    assert findings["a"].evidence == "no defined K̄: every ksz map is empty"
    assert all(findings[key].holds for key in "bcdefg")


def test_other_ridgelet_block_sizes_flow_through_findings_and_tables():
    # transforms.ridgelet.block_sizes: [20] is valid; the findings, the paper's tables and
    # the products once named ridgelet16/32 literally and crashed after every job ran.
    from nongauss.stats.reduce import kurtosis_products
    from nongauss.tables import paper_tables

    summary, products = paper_like()
    summary = summary[summary["transform"] != "ridgelet32"].replace("ridgelet16", "ridgelet20")
    held = {f.key: f for f in judge_findings(summary, products, ALPHA)}
    assert held["e"].holds
    assert "ridgelet20" in held["e"].evidence and "ridgelet16" not in held["e"].evidence
    d1 = summary[summary["group"] == "d1"]
    value = d1["normalised_kurtosis"].to_numpy()
    made = kurtosis_products(d1[["transform", "band"]].reset_index(drop=True), value)
    assert "atrous_x_ridgelet20" in set(made["product"])
    made = pd.concat([made.assign(group=g) for g in MIX.values()], ignore_index=True)
    cmb = summary[summary["group"] == "ksz"].assign(group="cmb")
    full = pd.concat([summary, cmb], ignore_index=True).assign(
        kurtosis_std=0.1, kurtosis_over_sigma_gaussian=1.0
    )
    tables = paper_tables(full, made, [ALPHA])
    assert "Local ridgelets (B = 20)" in set(tables["table4_d1"][1]["method"])
    table7 = tables[f"table7_products_alpha_{ALPHA}"][1]
    assert "𝒦_AT × 𝒦_R20" in set(table7["product"])
