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
    from nongauss.stats.detection import compare_limits, render_comparison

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
