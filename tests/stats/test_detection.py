"""Detection power: string-fraction limits and single-map rates on known answers."""

import math

import numpy as np
import pandas as pd
import pytest

from nongauss.stats.detection import detection_curves, detection_limits, roc_curve, single_map_rates


def test_single_map_rates_of_a_shifted_gaussian():
    rng = np.random.default_rng(0)
    null = rng.standard_normal(20000)
    signal = rng.standard_normal(20000) + 2.0
    rates = single_map_rates(signal, null)
    # P(X + 2 > z_0.95) with z_0.95 = 1.645: 0.639; with z_0.99 = 2.326: 0.372.
    assert rates["detected_at_5pc"] == pytest.approx(0.639, abs=0.02)
    assert rates["detected_at_1pc"] == pytest.approx(0.372, abs=0.02)
    # ROC area of a shift d between unit Gaussians: Phi(d / sqrt 2).
    assert rates["roc_auc"] == pytest.approx(0.5 * (1 + math.erf(2 / 2)), abs=0.01)


def test_no_signal_gives_the_false_alarm_rate():
    rng = np.random.default_rng(1)
    rates = single_map_rates(rng.standard_normal(20000), rng.standard_normal(20000))
    assert rates["detected_at_5pc"] == pytest.approx(0.05, abs=0.01)
    assert rates["roc_auc"] == pytest.approx(0.5, abs=0.01)


def test_roc_runs_from_0_to_1():
    false_alarm, detection = roc_curve(np.array([1.0, 2.0]), np.array([0.0, 1.5]))
    assert (false_alarm[0], detection[0], false_alarm[-1], detection[-1]) == (0, 0, 1, 1)
    assert np.all(np.diff(false_alarm) >= 0) and np.all(np.diff(detection) >= 0)


def test_smallest_detected_fraction():
    alphas = [0.8, 0.9, 0.99, 1.0]
    rows = []
    for alpha in alphas:
        for transform, scale in (("curvelet", 100.0), ("atrous", 10.0)):
            value = scale * (1 - alpha)
            rows.append(
                {
                    "group": f"d2/alpha_{alpha:g}",
                    "transform": transform,
                    "band": "1",
                    "normalised_kurtosis": value,
                    "normalised_kurtosis_error": 0.1,
                }
            )
    summary = pd.DataFrame(rows)
    products = pd.DataFrame(columns=["group", "product", "band_a", "band_b", "value", "error"])
    curves = detection_curves(summary, products, "d2")
    limits = detection_limits(curves).set_index("estimator")
    # curvelet: 100(1 - alpha) > 0.3 already at 1 - alpha = 0.01; atrous needs 0.1.
    assert limits.loc["curvelet", "smallest_detected_fraction"] == pytest.approx(0.01)
    assert limits.loc["atrous", "smallest_detected_fraction"] == pytest.approx(0.1)
    assert limits.loc["atrous", "null_significance"] == 0.0


def _limits(values):
    return pd.DataFrame(
        {
            "estimator": ["owt", "curvelet"],
            "band": ["1,3", "1,1"],
            "smallest_detected_fraction": values,
            "null_significance": [0.1, -0.4],
        }
    )


def test_studies_are_compared_estimator_by_estimator():
    from nongauss.report import render_study_comparison as render_comparison
    from nongauss.stats.detection import compare_limits

    studies = {
        "no instrument": {"limits/d2": _limits([0.02, 0.05]), "limits/d3": _limits([0.02, 0.1])},
        "Planck-like": {"limits/d2": _limits([0.1, np.nan]), "limits/d3": _limits([0.18, np.nan])},
    }
    table = compare_limits(studies)
    assert list(table.columns) == ["mixture", "estimator", "no instrument", "Planck-like"]
    row = table[(table["mixture"] == "d2") & (table["estimator"] == "owt")].iloc[0]
    assert (row["no instrument"], row["Planck-like"]) == (0.02, 0.1)
    assert np.isnan(table.iloc[1]["Planck-like"])  # d2 curvelet: not detected with the beam
    text = render_comparison(table, {"no instrument": "results", "Planck-like": "results/planck"})
    assert "| owt | 0.02 | 0.1 |" in text and "| curvelet | 0.05 | — |" in text
    assert "Planck-like (results/planck)" in text
    with pytest.raises(ValueError, match="'broken' has no limits/d2"):
        compare_limits({"broken": {}})


def test_single_map_rates_are_stacked_by_string_fraction():
    from nongauss.stats.detection import single_map_by_fraction

    def table(rate):
        return pd.DataFrame(
            {"estimator": ["owt", "atrous"], "band": ["1,3", "1"], "detected_at_1pc": rate}
        )

    tables = {
        "d1": table([0.5, 0.5]),
        "d2/alpha_1": table([0.01, 0.02]),
        "d2/alpha_0.9": table([0.9, 0.4]),
        "d3/alpha_0.9": table([1.0, 1.0]),
    }
    stacked = single_map_by_fraction(tables, "d2")
    assert list(stacked["estimator"]) == ["owt", "owt", "atrous", "atrous"]
    np.testing.assert_allclose(stacked["string_fraction"], [0.0, 0.1, 0.0, 0.1])
    assert list(stacked["detected_at_1pc"]) == [0.01, 0.9, 0.02, 0.4]
    with pytest.raises(ValueError, match="d4"):
        single_map_by_fraction(tables, "d4")


# Detection done right (the paired null, held-out bands, intervals, undefined errors).

from nongauss.stats.detection import (  # noqa: E402
    paired_null_curves,
    significance,
    single_map_table,
    wilson_interval,
)


def _per_map_rows(group, transform, band, values):
    return [
        {"group": group, "transform": transform, "band": band, "realisation": i, "kurtosis": v}
        for i, v in enumerate(values)
    ]


def _clusters_only_sweep(n=60, seed=0):
    """D3 whose clusters are non-Gaussian at every α and whose strings add nothing."""
    rng = np.random.default_rng(seed)
    clusters = 5.0 + rng.normal(0, 1, n)  # per realisation: the same KSZ at every α
    rows = []
    for alpha in (0.9, 1.0):
        label = f"{alpha:g}"
        rows += _per_map_rows(f"d3/alpha_{label}", "owt", "1,3", clusters + rng.normal(0, 0.05, n))
        rows += _per_map_rows(f"g3/alpha_{label}", "owt", "1,3", rng.normal(0, 1, n))
    return pd.DataFrame(rows)


def _owt_curves(values):
    """The OWT band 1,3's curve at α = 0.9 and 1 (what detection_curves would give)."""
    return pd.DataFrame(
        {"estimator": "owt", "band": "1,3", "alpha": [0.9, 1.0], "value": values, "error": 0.2}
    )


def test_d3_at_alpha_1_is_consistent_with_zero_against_the_paired_null():
    # Against its twins, D3 without strings "detects" (its clusters); against the same
    # mixture at α = 1, realisation by realisation, it does not.
    per_map = _clusters_only_sweep()
    curves = _owt_curves(values=[5.0, 5.0])
    paired = paired_null_curves(per_map, curves, "d3", root_seed=1, n_bootstrap=500)
    at_one = paired[paired["alpha"] == 1.0].iloc[0]
    assert at_one["paired_value"] == 0.0 and np.isnan(at_one["paired_significance"])
    below = paired[paired["alpha"] == 0.9].iloc[0]
    assert abs(below["paired_value"]) <= 3 * below["paired_error"]  # no strings: no detection
    assert below["paired_error"] > 0
    twins_significance = curves["value"] / curves["error"]
    assert (twins_significance > 3).all()  # the twin-based test flags the clusters


def test_the_paired_null_detects_strings_added_to_the_clusters():
    per_map = _clusters_only_sweep()
    strings = per_map["group"] == "d3/alpha_0.9"
    per_map.loc[strings, "kurtosis"] += 1.0  # the strings' own excess kurtosis
    curves = _owt_curves(values=[6.0, 5.0])
    paired = paired_null_curves(per_map, curves, "d3", root_seed=1, n_bootstrap=500)
    below = paired[paired["alpha"] == 0.9].iloc[0]
    assert below["paired_significance"] > 10


def test_an_error_of_zero_gives_no_significance():
    # Two realisations used to give errors of 0 and significances of ±1e14 or inf.
    assert np.isnan(significance(np.array([1.0]), np.array([0.0]))[0])
    assert np.isnan(significance(np.array([1.0]), np.array([np.nan]))[0])
    assert significance(np.array([3.0]), np.array([1.5]))[0] == 2.0


def test_wilson_interval_matches_its_formula_and_covers():
    low, high = wilson_interval(10, 100)
    assert (round(low, 4), round(high, 4)) == (0.0552, 0.1744)  # the textbook values
    assert wilson_interval(100, 100)[1] == 1.0 and wilson_interval(0, 100)[0] == 0.0
    rng = np.random.default_rng(3)
    covered = [
        (lambda lo, hi: lo <= 0.2 <= hi)(*wilson_interval(int(rng.binomial(80, 0.2)), 80))
        for _ in range(2000)
    ]
    assert np.mean(covered) == pytest.approx(0.95, abs=0.02)


def _noise_study(rng, n, bands):
    rows = []
    for band in bands:
        rows += _per_map_rows("d2/alpha_0.82", "ridgelet16", band, rng.normal(0, 1, n))
        rows += _per_map_rows("g2/alpha_0.82", "ridgelet16", band, rng.normal(0, 1, n))
    for transform, band in (("atrous", "1"), ("curvelet", "1,1")):
        rows += _per_map_rows("d2/alpha_0.82", transform, band, rng.normal(0, 1, n))
        rows += _per_map_rows("g2/alpha_0.82", transform, band, rng.normal(0, 1, n))
    return pd.DataFrame(rows)


def test_the_single_map_band_is_chosen_on_held_out_realisations():
    # Pure noise in twelve bands, 40 maps as in a small study, 60 repetitions: choosing
    # the band on the maps it then scores picks the luckiest (≈ 9 % "detected" at a
    # nominal 5 %); chosen on the even realisations and scored on the odd ones, the
    # false-alarm rate is the nominal one. Its standard error here is ≈ 0.63 % (0.4 %
    # with 150 repetitions): ±3 of them keep the 9 % of the biased choice 3.3 errors out.
    rng = np.random.default_rng(4)
    bands = [str(b) for b in range(1, 13)]
    rates = []
    for _ in range(60):
        table, _ = single_map_table(
            _noise_study(rng, 40, bands), None, "d2/alpha_0.82", "g2/alpha_0.82"
        )
        row = table[table["estimator"] == "ridgelet16"].iloc[0]
        assert row["n_maps"] == 20 and row["n_twins"] == 20
        rates.append(row["detected_at_5pc"])
    assert np.mean(rates) == pytest.approx(0.05, abs=0.019)


@pytest.mark.parametrize(("n_string_maps", "scored"), [(None, 6), (3, 4), (12, 6)])
def test_the_held_out_band_choice_separates_the_string_maps(n_string_maps, scored):
    # Issue 31: three string maps shared by 12 realisations, split even/odd by
    # realisation, put every string map in both halves. Split by string map (i mod 3:
    # maps 0 and 2 choose, map 1 scores), the scored maps are realisations 1, 4, 7, 10.
    rng = np.random.default_rng(2)
    table, _ = single_map_table(
        _noise_study(rng, 12, ["1", "2"]), None, "d2/alpha_0.82", "g2/alpha_0.82", n_string_maps
    )
    assert (table["n_maps"] == scored).all() and (table["n_twins"] == scored).all()


def test_a_sweep_with_alpha_1_is_judged_against_the_paired_null_too():
    # The detection study writes the paired null's curves and limits whenever the sweep
    # holds α = 1 (a first version computed them and dropped them).
    from nongauss.io import STATS_COLUMNS
    from nongauss.stats.detection import detection_groups, detection_study
    from nongauss.stats.reduce import study_tables

    rng = np.random.default_rng(8)
    rows = []
    bands = {"owt": ["1,3"], "atrous": ["1"], "curvelet": ["1,1"]}
    groups = [("d1", np.nan, 2.0), ("g1", np.nan, 0.0)]
    for alpha, strength in ((0.9, 3.0), (1.0, 2.0)):
        groups += [("d2", alpha, strength - 2), ("g2", alpha, 0.0)]
        groups += [("d3", alpha, strength), ("g3", alpha, 0.0)]
    for dataset, alpha, shift in groups:
        for transform, labels in bands.items():
            for band in labels:
                for i in range(40):
                    value = shift + rng.normal()
                    rows.append((dataset, alpha, i, transform, band, value, 0.0, 100))
    per_map = pd.DataFrame(rows, columns=list(STATS_COLUMNS))
    summary, products = study_tables(per_map, root_seed=3, n_bootstrap=100)
    kurtosis = per_map.assign(
        group=[
            g if np.isnan(a) else f"{g}/alpha_{a:g}"
            for g, a in zip(per_map["dataset"], per_map["alpha"], strict=True)
        ]
    )[["group", "transform", "band", "realisation", "kurtosis"]]
    study = detection_study(summary, products, kurtosis, ["0.9", "1"], 1.0, 1e-6, 3, 100, 3)
    assert {"paired_null/d2", "paired_null/d3"} <= set(study.frames)
    limits = study.frames["limits/d3"]
    assert "smallest_detected_fraction_paired" in limits
    owt = limits[limits["estimator"] == "owt"].iloc[0]
    assert owt["smallest_detected_fraction_paired"] == pytest.approx(0.1)  # D3(0.9) − D3(1)
    assert kurtosis["group"].isin(detection_groups(["0.9", "1"])).any()


def _summary(values: dict[tuple[str, str], list[tuple[float, float]]], alphas) -> pd.DataFrame:
    """A d2 sweep: {(transform, band): [(𝒦, error) at each α]}."""
    rows = [
        {
            "group": f"d2/alpha_{alpha:g}",
            "transform": transform,
            "band": band,
            "normalised_kurtosis": value,
            "normalised_kurtosis_error": error,
        }
        for (transform, band), series in values.items()
        for alpha, (value, error) in zip(alphas, series, strict=True)
    ]
    return pd.DataFrame(rows)


NO_PRODUCTS = pd.DataFrame(columns=["group", "product", "band_a", "band_b", "value", "error"])


def test_the_best_band_is_the_most_significant_at_the_strongest_fraction():
    alphas = [0.8, 0.9, 0.99]
    summary = _summary(
        {
            # the largest value everywhere, but the largest errors: 5σ at α = 0.8
            ("atrous", "1"): [(50.0, 10.0), (30.0, 10.0), (20.0, 10.0)],
            # the most significant at α = 0.8 (8σ), the least at the weaker fractions
            ("atrous", "2"): [(8.0, 1.0), (0.5, 1.0), (0.1, 1.0)],
            # the most significant at the weakest fractions only
            ("atrous", "3"): [(6.0, 1.0), (5.0, 1.0), (4.0, 1.0)],
        },
        alphas,
    )
    curves = detection_curves(summary, NO_PRODUCTS, "d2")
    assert set(curves["band"]) == {"2"}
    assert list(curves["alpha"]) == sorted(alphas)  # the whole curve of that one band
    assert list(curves["value"]) == [8.0, 0.5, 0.1]


def test_the_weakest_fraction_does_not_pick_the_band():
    # the strongest fraction is the smallest α, wherever it stands in the table
    alphas = [0.99, 0.8, 0.9]
    summary = _summary(
        {
            ("owt", "1,1"): [(9.0, 1.0), (2.0, 1.0), (5.0, 1.0)],
            ("owt", "2,1"): [(1.0, 1.0), (7.0, 1.0), (3.0, 1.0)],
        },
        alphas,
    )
    curves = detection_curves(summary, NO_PRODUCTS, "d2")
    assert set(curves["band"]) == {"2,1"}


def test_without_errors_the_band_of_largest_value_is_chosen():
    summary = _summary(
        {
            ("curvelet", "1,1"): [(3.0, 0.0), (1.0, 0.0)],
            ("curvelet", "1,2"): [(4.0, 0.0), (0.5, 0.0)],
            ("curvelet", "2,1"): [(-9.0, 0.0), (2.0, 0.0)],
        },
        [0.8, 0.9],
    )
    curves = detection_curves(summary, NO_PRODUCTS, "d2")
    assert set(curves["band"]) == {"1,2"}


def test_the_best_band_pair_of_a_product_is_chosen_the_same_way():
    summary = _summary({("atrous", "1"): [(1.0, 1.0), (1.0, 1.0)]}, [0.8, 0.9])
    products = pd.DataFrame(
        [
            {
                "group": f"d2/alpha_{a:g}",
                "product": "atrous_x_curvelet",
                "band_a": ba,
                "band_b": bb,
                "value": v,
                "error": e,
            }
            for a, ba, bb, v, e in [
                (0.8, "1", "1,1", 20.0, 5.0),  # 4σ
                (0.9, "1", "1,1", 10.0, 5.0),
                (0.8, "2", "2,1", 12.0, 2.0),  # 6σ: the pair
                (0.9, "2", "2,1", 1.0, 2.0),
            ]
        ]
    )
    curves = detection_curves(summary, products, "d2")
    pair = curves[curves["estimator"] == "atrous_x_curvelet"]
    assert set(pair["band"]) == {"2 - 2,1"}
    assert list(pair["value"]) == [12.0, 1.0]


def test_each_estimator_keeps_its_own_best_band():
    summary = _summary(
        {
            ("atrous", "1"): [(9.0, 1.0), (1.0, 1.0)],
            ("atrous", "2"): [(2.0, 1.0), (1.0, 1.0)],
            ("owt", "1,1"): [(2.0, 1.0), (1.0, 1.0)],
            ("owt", "3,3"): [(7.0, 1.0), (1.0, 1.0)],
        },
        [0.8, 0.9],
    )
    curves = detection_curves(summary, NO_PRODUCTS, "d2")
    chosen = curves.groupby("estimator")["band"].unique().to_dict()
    assert {k: list(v) for k, v in chosen.items()} == {"atrous": ["1"], "owt": ["3,3"]}
