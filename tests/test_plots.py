"""The figures draw what a run has: a row of panels per family of estimators, and a
note instead of a curve when a run cannot make one (issue 30)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from nongauss import plots


def _curves(fractions):
    rows = [
        (estimator, band, fraction, 10.0 * fraction, 1.0)
        for estimator, band in [
            ("owt", "1,3"),
            ("curvelet", "1,1"),
            ("atrous_x_curvelet", "1 - 1,1"),
        ]
        for fraction in fractions
    ]
    return pd.DataFrame(rows, columns=["estimator", "band", "string_fraction", "value", "error"])


def test_detection_curves_get_a_row_per_family_and_one_fraction_a_note(tmp_path, monkeypatch):
    made = []
    real = plots._note_figure
    monkeypatch.setattr(plots, "_note_figure", lambda *a: made.append(a) or real(*a))
    plots.plot_detection({"D2": _curves([0.0, 0.1, 0.18])}, tmp_path / "sweep.png")
    assert (tmp_path / "sweep.png").read_bytes()[:4] == b"\x89PNG" and made == []
    assert [plots._family(e) for e in ("owt", "atrous_x_curvelet")] == [
        "bands",
        "atrous products",
    ]
    plots.plot_detection({"D2": _curves([0.18])}, tmp_path / "one.png")
    assert len(made) == 1 and "one string fraction, 1 − α = 0.18" in made[0][2]


def test_a_roc_of_too_few_held_out_maps_is_a_note(tmp_path, monkeypatch):
    made = []
    monkeypatch.setattr(plots, "_note_figure", lambda *a: made.append(a))
    one_map = (np.array([0.0, 0.5, 1.0]), np.array([0.0, 1.0, 1.0]))
    plots.plot_roc({"D1": {"owt": one_map}}, tmp_path / "roc.png")
    assert len(made) == 1 and "scores 1 held-out map(s)" in made[0][2]
    ten_maps = (np.linspace(0, 1, 11), np.linspace(0, 1, 11))
    plots.plot_roc({"D1": {"owt": ten_maps}}, tmp_path / "roc10.png")
    assert len(made) == 1 and (tmp_path / "roc10.png").exists()
