"""Write tests/data/golden_summary.md: the summary.md of a synthetic study, pinned.

    python tests/data/make_golden_summary.py

A fixed synthetic per-map table (every group of a study with α = 0.82, 0.9 and 1; each
band's kurtosis Gaussian noise with a signal where the paper finds one) goes through the
whole statistics layer: study_tables, detection_study and summary_document. Every number
and every word of the verdicts lands in the text, so tests/stats/test_golden_summary.py
sees any change of the reduction, the verdicts or their wording. Rerun this only when
such a change is intended (and say so in the commit).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from nongauss.config import default_config
from nongauss.registry import transform_instances
from nongauss.report import render_study_comparison as render_comparison
from nongauss.report import summary_document
from nongauss.stats.detection import compare_limits, detection_groups, detection_study
from nongauss.stats.reduce import add_group_column, study_tables

HERE = Path(__file__).resolve().parent
ALPHAS = ("0.82", "0.9", "1")
REALISATIONS = 20


def _signal(dataset: str, alpha: float, transform: str, band: str) -> float:
    """Mean kurtosis of a band: clusters (D1, KSZ) in the OWT's and the curvelets' finest
    bands, strings (CS, D2, D3) growing with 1 − α in the à trous' and curvelets'."""
    fine = band in {"1", "1,1", "1,2", "1,3"}
    strings = {"cs": 1.0, "d2": 1.0 - alpha, "d3": 1.0 - alpha}.get(dataset, 0.0)
    clusters = 1.0 if dataset in {"ksz", "d1", "d3"} else 0.0
    value = 0.0
    if fine and transform in {"owt", "curvelet"}:
        value += 2.0 * clusters
    if fine and transform in {"atrous", "curvelet"}:
        value += 8.0 * strings
    if transform.startswith("ridgelet") and band == "1":
        value += 3.0 * strings
    return value


def per_map_table(seed: int = 20040109) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    bands = [
        (i.table_name, label)
        for i in transform_instances(default_config()["transforms"])
        for label in i.band_labels
    ]
    datasets = [("cmb", np.nan), ("ksz", np.nan), ("cs", np.nan), ("d1", np.nan), ("g1", np.nan)]
    datasets += [(f"{d}{k}", float(a)) for a in ALPHAS for k in ("2", "3") for d in ("d", "g")]
    rows = []
    for dataset, alpha in datasets:
        for realisation in range(REALISATIONS):
            for transform, band in bands:
                mean = _signal(dataset, 1.0 if np.isnan(alpha) else alpha, transform, band)
                rows.append(
                    {
                        "dataset": dataset,
                        "alpha": alpha,
                        "realisation": realisation,
                        "transform": transform,
                        "band": band,
                        "kurtosis": mean + 0.05 * rng.standard_normal(),
                        "skewness": 0.05 * rng.standard_normal(),
                        "n_coefficients": 1000,
                    }
                )
    return add_group_column(pd.DataFrame(rows))


def golden_text() -> str:
    per_map = per_map_table()
    tension = (4701.0, 1e-6)
    summary, products = study_tables(per_map, 7, 200, tension, 3)
    groups = detection_groups(ALPHAS)
    long = per_map[per_map["group"].isin(groups)][
        ["group", "transform", "band", "realisation", "kurtosis"]
    ]
    study = detection_study(summary, products, long, ALPHAS, *tension, 7, 200, 3)
    text = summary_document(summary, products, study.frames, "0.82", "golden")
    studies = {"this": study.frames, "again": study.frames}
    comparison = render_comparison(
        compare_limits(studies), {"this": "results", "again": "results/again"}
    )
    return text + "\n" + comparison


if __name__ == "__main__":
    (HERE / "golden_summary.md").write_text(golden_text())
    print(f"wrote {HERE / 'golden_summary.md'}")
