"""The rendered tables have the paper's rows and columns."""

import numpy as np
import pandas as pd

from nongauss.datasets import paper_table_names
from nongauss.tables import maxima_table, paper_tables, products_table, to_markdown

TRANSFORMS = {
    "owt": ["1,1", "1,2", "1,3", "2,1"],
    "atrous": ["1", "2"],
    "ridgelet16": ["1", "2"],
    "ridgelet32": ["1", "2", "3"],
    "curvelet": ["1,1", "1,2", "2,1"],
}
GROUPS = [
    "cmb",
    "ksz",
    "cs",
    "d1",
    "g1",
    "d2/alpha_0.82",
    "g2/alpha_0.82",
    "d3/alpha_0.82",
    "g3/alpha_0.82",
]
PAPER_ROWS = [
    "Bi-orthogonal Wavelet",
    "à trous WT",
    "Local ridgelets (B = 16)",
    "Local ridgelets (B = 32)",
    "Curvelets",
]


def fake_summary() -> pd.DataFrame:
    rng = np.random.default_rng(0)
    rows = []
    for group in GROUPS:
        for transform, bands in TRANSFORMS.items():
            for band in bands:
                normalised = rng.normal() if group.startswith("d") else np.nan
                over_sigma = rng.normal() if group in {"cmb", "ksz", "cs"} else np.nan
                rows.append(
                    {
                        "group": group,
                        "transform": transform,
                        "band": band,
                        "kurtosis_mean": rng.normal(),
                        "kurtosis_std": 0.1,
                        "normalised_kurtosis": normalised,
                        "normalised_kurtosis_error": 0.5,
                        "kurtosis_over_sigma_gaussian": over_sigma,
                    }
                )
    return pd.DataFrame(rows)


def fake_products() -> pd.DataFrame:
    rows = []
    for group in ("d1", "d2/alpha_0.82", "d3/alpha_0.82"):
        for j in ("1", "2"):
            rows.append((group, "atrous_x_curvelet", j, f"{j},1", 3.0, 1.0))
            rows.append((group, "atrous_x_ridgelet16", j, j, 2.0, 1.0))
        rows.append((group, "owt_x_curvelet", "1,3", "1,1", 5.0, 1.0))
    return pd.DataFrame(rows, columns=["group", "product", "band_a", "band_b", "value", "error"])


def test_maxima_tables_have_the_papers_rows_and_columns():
    summary = fake_summary()
    table = maxima_table(summary, "d1")
    assert list(table["method"]) == PAPER_ROWS
    assert {
        "kurtosis_mean",
        "kurtosis_std",
        "scale",
        "normalised_kurtosis",
        "significance_scale",
    } <= set(table.columns)
    d1 = summary[(summary["group"] == "d1") & (summary["transform"] == "owt")]
    top = d1.loc[d1["kurtosis_mean"].idxmax()]
    assert table.loc[0, "scale"] == top["band"]
    assert table.loc[0, "kurtosis_mean"] == top["kurtosis_mean"]
    components = maxima_table(summary, "ksz")
    assert "kurtosis_over_sigma_gaussian" in components.columns  # Tables 1-3


def test_every_named_table_renders_with_markdown_headers():
    tables = paper_tables(fake_summary(), fake_products(), ["0.82"])
    assert list(tables) == paper_table_names(["0.82"])
    title, table7 = tables["table7_products_alpha_0.82"]
    assert list(table7.columns[:5]) == ["product", "bands", "CMB+CS", "CMB+CS error", "CMB+SZ"]
    assert list(table7["bands"]) == ["1 - 1,1", "1 - 1", "2 - 2"]
    markdown = to_markdown(*reversed(tables["table4_d1"]))
    assert "| Multi-scale method | K̄ | σ_K | Scale | 𝒦 |" in markdown
    assert markdown.count("\n|") == 2 + len(PAPER_ROWS)


def test_products_table_puts_the_mixtures_side_by_side():
    table = products_table(fake_products(), {"CMB+SZ": "d1", "CMB+CS": "d2/alpha_0.82"})
    assert list(table.columns) == [
        "product",
        "bands",
        "CMB+SZ",
        "CMB+SZ error",
        "CMB+CS",
        "CMB+CS error",
    ]
    assert table.loc[0, "product"] == "𝒦_AT × 𝒦_CUR"


def test_maxima_of_empty_maps_are_blank_not_an_error():
    summary = fake_summary()
    empty = summary["group"] == "ksz"
    summary.loc[empty, ["kurtosis_mean", "kurtosis_over_sigma_gaussian"]] = np.nan
    table = maxima_table(summary, "ksz")
    assert list(table["method"]) == PAPER_ROWS
    assert table["kurtosis_mean"].isna().all() and (table["scale"] == "").all()
    assert "| Curvelets |  |  |  |" in to_markdown(table, "Table 2")


def test_the_comparison_with_the_paper_survives_empty_maps():
    # A study whose KSZ maps are all empty has n_realisations 0 in its KSZ bands: no
    # error, NaN, not a ZeroDivisionError in the paper's tables job.
    from nongauss.paper import paper_comparison

    summary = fake_summary().assign(n_realisations=3)
    summary.loc[summary["group"] == "ksz", ["n_realisations", "kurtosis_mean"]] = [0, np.nan]
    comparison = paper_comparison(summary, fake_products(), "0.82")
    ksz = comparison[(comparison["dataset"] == "ksz") & (comparison["quantity"] == "kurtosis_mean")]
    assert ksz["error"].isna().all()
    assert np.isfinite(comparison.loc[comparison["dataset"] == "d1", "ratio"]).any()
