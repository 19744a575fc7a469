"""The paper's findings a-g: verdicts follow the numbers, and flip when they do."""

import pandas as pd
import pytest

from nongauss.report import render_summary
from nongauss.stats.findings import judge_findings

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
            value = (60000.0 if j == "1" else 2000.0) if strings else (600.0 if j == "1" else 12.0)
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


# Each verdict at its boundary: a table that meets the condition by the smallest margin
# and one that misses it by the smallest; each quantifier on its own.

ERROR = 0.3  # every 𝒦's bootstrap error in paper_like()


def _judge(edit):
    summary, products = paper_like()
    edit(summary, products)
    return {f.key: f for f in judge_findings(summary, products, ALPHA)}


@pytest.mark.parametrize(("sigmas", "holds"), [(2.99, True), (3.01, False)])
def test_c_counts_a_best_band_only_where_it_detects(sigmas, holds):
    # D1's ridgelets: every band below 3σ but band 2 at the largest 𝒦. Below 3σ the best
    # band is "no detection" (not a failure of the first scale); above, it fails (c).
    def edit(summary, products):
        for band, value in (("1", 0.1), ("2", sigmas * ERROR)):
            _set(summary, "d1", "ridgelet16", band, "normalised_kurtosis", value)

    finding = _judge(edit)["c"]
    assert finding.holds is holds
    assert ("D1 ridgelet16: no detection" in finding.evidence) is holds


@pytest.mark.parametrize(("moved", "holds"), [(("d1",), True), (("d1", "d2"), False)])
def test_d_needs_the_diagonal_band_in_two_of_three_mixtures(moved, holds):
    def edit(summary, products):
        for mixture in moved:
            _set(summary, MIX[mixture], "owt", "1,1", "normalised_kurtosis", 1900.0)

    assert _judge(edit)["d"].holds is holds


@pytest.mark.parametrize(("beaten", "holds"), [(("d2",), True), (("d2", "d3"), False)])
def test_d_needs_the_owt_to_lead_the_transforms_in_two_of_three(beaten, holds):
    # The paper's conclusion compares transforms: a curvelet above the OWT's best band
    # in two of three mixtures fails (d) even with the OWT's diagonal band on top.
    def edit(summary, products):
        for mixture in beaten:
            _set(summary, MIX[mixture], "curvelet", "1,1", "normalised_kurtosis", 1800.1)

    finding = _judge(edit)["d"]
    assert finding.holds is holds
    assert "transform of largest 𝒦" in finding.evidence


@pytest.mark.parametrize(("d1_sigmas", "holds"), [(3.01, True), (2.99, False)])
def test_f_needs_a_measured_d1(d1_sigmas, holds):
    # A D1 compatible with 0: the ratio is to noise, not the paper's separation.
    def edit(summary, products):
        _set(summary, "d1", "curvelet", "1,1", "normalised_kurtosis", d1_sigmas * ERROR)
        _set(summary, "d1", "curvelet", "2,1", "normalised_kurtosis", 0.1)

    finding = _judge(edit)["f"]
    assert finding.holds is holds
    assert ("compatible with 0" in finding.evidence) is (not holds)


@pytest.mark.parametrize(("d3_ratio", "holds"), [(5.0, True), (4.99, False)])
def test_f_takes_the_smaller_of_the_two_ratios(d3_ratio, holds):
    # D2/D1 stays 20; D3/D1 sets the verdict: the minimum, not the maximum, decides.
    def edit(summary, products):
        _set(summary, "d1", "curvelet", "1,1", "normalised_kurtosis", 10.0)
        _set(summary, MIX["d2"], "curvelet", "1,1", "normalised_kurtosis", 200.0)
        _set(summary, MIX["d3"], "curvelet", "1,1", "normalised_kurtosis", 10.0 * d3_ratio)

    assert _judge(edit)["f"].holds is holds


def _set_product(products, group, j, value):
    mask = (products["group"] == group) & (products["band_a"] == j)
    products.loc[mask, "value"] = value


@pytest.mark.parametrize(("d1_value", "holds"), [(3.01, True), (2.99, False)])
def test_g_needs_a_measured_d1_product(d1_value, holds):
    # Products carry error 1: a D1 product of 2.99 is compatible with 0.
    def edit(summary, products):
        _set_product(products, "d1", "2", d1_value)
        _set_product(products, MIX["d3"], "2", 10.0 * d1_value)

    finding = _judge(edit)["g"]
    assert finding.holds is holds
    assert ("compatible with 0" in finding.evidence) is (not holds)


@pytest.mark.parametrize(("ratio", "holds"), [(10.0, True), (9.99, False)])
def test_g_needs_orders_of_magnitude_at_both_scales(ratio, holds):
    def edit(summary, products):
        _set_product(products, "d1", "2", 12.0)
        _set_product(products, MIX["d3"], "2", 12.0 * ratio)

    assert _judge(edit)["g"].holds is holds


@pytest.mark.parametrize(
    ("group", "sigmas", "holds"),
    [("d1", 3.0, True), ("d1", 3.01, False), ("d2", 3.01, True), ("d2", 3.0, False)],
)
def test_e_boundaries_of_compatible_and_non_zero(group, sigmas, holds):
    def edit(summary, products):
        _set(summary, MIX[group], "ridgelet16", "1", "normalised_kurtosis", sigmas * ERROR)
        if group == "d2":  # keep D3 as D2
            _set(summary, MIX["d3"], "ridgelet16", "1", "normalised_kurtosis", sigmas * ERROR)

    assert _judge(edit)["e"].holds is holds


def test_a_d1_compatible_with_zero_table_fails_f_and_g_whatever_the_ratios():
    # Our run's situation: D1's à trous and curvelet 𝒦 are noise (≈ 0 ± 0.15), so the
    # ratios are huge; the paper's findings (f), (g) are about a measured D1.
    def edit(summary, products):
        for transform in ("atrous", "curvelet"):
            rows = (summary["group"] == "d1") & (summary["transform"] == transform)
            summary.loc[rows, "normalised_kurtosis"] = 0.05
            summary.loc[rows, "normalised_kurtosis_error"] = 0.15
        products.loc[products["group"] == "d1", "value"] = 0.003
        products.loc[products["group"] == "d1", "error"] = 0.03

    findings = _judge(edit)
    assert findings["f"].holds is False and findings["g"].holds is False
    assert "lower bound" in findings["f"].evidence


def test_the_findings_range_over_the_papers_transforms_whatever_plugins_add():
    # issue 30: a toy transform entered finding (a)'s ranking and changed the golden
    # summary by 245 lines
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parents[1] / "workflow" / "plugins"))
    import toy_laplacian  # noqa: F401 - registers "laplacian"

    summary, products = paper_like()
    plain = judge_findings(summary, products, ALPHA)
    toy = summary[summary["transform"] == "atrous"].assign(transform="laplacian")
    toy["kurtosis_mean"] *= 100.0  # it would win (a), (c), (d) by far
    toy["normalised_kurtosis"] *= 100.0
    with_toy = judge_findings(pd.concat([summary, toy]), products, ALPHA)
    assert with_toy == plain


# The quantifiers: which mixtures and blocks a finding ranges over, all against any.


@pytest.mark.parametrize("mixture", ["d1", "d2", "d3"])
def test_c_needs_a_detection_in_every_mixture(mixture):
    # Every transform of one mixture below 3σ: no detected band fails the first-scale
    # rule, but that mixture has no detection at all, which (c) needs.
    def edit(summary, products):
        summary.loc[summary["group"] == MIX[mixture], "normalised_kurtosis"] = 0.1

    finding = _judge(edit)["c"]
    assert finding.holds is False
    assert "a detection in every mixture: False" in finding.evidence


@pytest.mark.parametrize("mixture", ["d1", "d2", "d3"])
def test_c_asks_the_first_scale_of_every_mixture(mixture):
    def edit(summary, products):
        _set(summary, MIX[mixture], "atrous", "2", "normalised_kurtosis", 900.0)

    assert _judge(edit)["c"].holds is False


@pytest.mark.parametrize(
    ("moved", "holds"),
    [(("d2", "d3"), False), (("d1", "d3"), False), (("d3",), True), (("d2",), True)],
)
def test_d_counts_the_diagonal_band_over_all_three_mixtures(moved, holds):
    def edit(summary, products):
        for mixture in moved:
            _set(summary, MIX[mixture], "owt", "1,1", "normalised_kurtosis", 1900.0)

    assert _judge(edit)["d"].holds is holds


@pytest.mark.parametrize("block", ["ridgelet16", "ridgelet32"])
@pytest.mark.parametrize(("group", "value"), [("d1", 5.0), ("d2", 0.1)])
def test_e_asks_every_block_size(block, group, value):
    # One block of D1 non-zero (or one of D2 compatible with 0) fails (e): all, not any.
    def edit(summary, products):
        _set(summary, MIX[group], block, "1", "normalised_kurtosis", value)
        if group == "d2":
            _set(summary, MIX["d3"], block, "1", "normalised_kurtosis", value)

    assert _judge(edit)["e"].holds is False


@pytest.mark.parametrize(("paired_error", "holds"), [(None, True), (0.1, False), (0.34, True)])
def test_e_judges_d3_as_d2_with_the_paired_error_where_the_table_has_it(paired_error, holds):
    # D2 = 2.0 ± 0.3 and D3 = 3.0 ± 0.3 in both blocks: a difference of 1.0 is within 3
    # errors in quadrature (1.27) but not within 3 paired errors of 0.1 (0.3) nor a
    # quarter of D2 (0.5); a paired error of 0.34 (1.02) takes it back.
    def edit(summary, products):
        for block in ("ridgelet16", "ridgelet32"):
            _set(summary, MIX["d2"], block, "1", "normalised_kurtosis", 2.0)
            _set(summary, MIX["d3"], block, "1", "normalised_kurtosis", 3.0)
        if paired_error is not None:  # the D3 rows carry it (D3 − D2, paired bootstrap)
            summary["paired_d2_difference_error"] = float("nan")
            rows = summary["group"] == MIX["d3"]
            summary.loc[rows, "paired_d2_difference_error"] = paired_error

    finding = _judge(edit)["e"]
    assert finding.holds is holds
    shown = 0.42 if paired_error is None else paired_error
    assert f"D3 − D2 ridgelet16: 1 ± {shown:.2g}" in finding.evidence


@pytest.mark.parametrize(("band", "holds"), [("2,1", True), ("1,1", False)])
def test_a_is_judged_at_the_first_scale(band, holds):
    # Issue 31: our à trous maximum sat at band 5 (a few nearby clusters) while the
    # paper's is at band 1. A curvelet K̄ above the à trous band 1 fails (a) at scale 1
    # only; the same K̄ at scale 2 leaves (a) to the first scale.
    def edit(summary, products):
        _set(summary, "ksz", "curvelet", band, "kurtosis_mean", 90.0)

    finding = _judge(edit)["a"]
    assert finding.holds is holds
    assert "at scale 1, largest K̄ per transform" in finding.evidence
    assert "over every scale, largest K̄ per transform" in finding.evidence


def test_the_findings_of_two_studies_stand_side_by_side():
    from nongauss.report import render_findings_side_by_side

    physical = judge_findings(*paper_like(), ALPHA)
    regime = _judge(lambda s, p: _set(s, "ksz", "curvelet", "1,1", "kurtosis_mean", 500.0))
    text = render_findings_side_by_side(
        {"physical": physical, "paper regime": list(regime.values())},
        {"physical": "results", "paper regime": "results/paper_regime"},
    )
    assert "| finding | physical | paper regime |" in text
    row_a = next(line for line in text.splitlines() if line.startswith("| (a)"))
    assert row_a.endswith("| ✓ | ✗ |")
    assert text.count("- paper regime: ") == 7
