"""The rendered tables have the paper's rows and columns."""

import numpy as np
import pandas as pd
import pytest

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


def test_every_paper_table_has_its_title_and_the_table_of_its_own_group():
    from nongauss.tables import full_table

    summary = fake_summary()
    summary = pd.concat(
        [
            summary,
            summary[summary["group"].str.contains("0.82")].replace(r"0\.82", "0.5", regex=True),
        ]
    ).reset_index(drop=True)
    products = fake_products()
    products = pd.concat([products, products.replace(r"0\.82", "0.5", regex=True)])
    tables = paper_tables(summary, products, ["0.82", "0.5"])
    maxima = {
        "table1_cmb": ("Table 1: maxima, CMB", "cmb"),
        "table2_ksz": ("Table 2: maxima, KSZ", "ksz"),
        "table3_cs": ("Table 3: maxima, CS", "cs"),
        "table4_d1": ("Table 4: maxima, D1 = CMB+KSZ", "d1"),
        "table5_d2_alpha_0.5": ("Table 5: maxima, D2 = CMB+CS, α = 0.5", "d2/alpha_0.5"),
        "table6_d3_alpha_0.82": ("Table 6: maxima, D3 = CMB+KSZ+CS, α = 0.82", "d3/alpha_0.82"),
    }
    every_band = {
        "tableA1_d1": ("Table A1: every band, D1 = CMB+KSZ", "d1"),
        "tableA2_d2_alpha_0.82": ("Table A2: every band, D2 = CMB+CS, α = 0.82", "d2/alpha_0.82"),
        "tableA3_d3_alpha_0.5": ("Table A3: every band, D3 = CMB+KSZ+CS, α = 0.5", "d3/alpha_0.5"),
    }
    for name, (title, group) in maxima.items():
        assert tables[name][0] == title
        pd.testing.assert_frame_equal(tables[name][1], maxima_table(summary, group))
    for name, (title, group) in every_band.items():
        assert tables[name][0] == title
        pd.testing.assert_frame_equal(tables[name][1], full_table(summary, group))
    for alpha, mixtures in (("0.82", ["d2/alpha_0.82", "d1"]), ("0.5", ["d2/alpha_0.5", "d1"])):
        columns = {"CMB+CS": mixtures[0], "CMB+SZ": mixtures[1], "CMB+SZ+CS": f"d3/alpha_{alpha}"}
        atrous = products[products["product"].str.startswith("atrous_")]
        owt = products[products["product"] == "owt_x_curvelet"]
        expected = {
            f"table7_products_alpha_{alpha}": (
                f"Table 7: products of normalised kurtosis, α = {alpha}",
                products_table(atrous, columns, subset=True),
            ),
            f"tableA4_products_alpha_{alpha}": (
                f"Table A4: products of normalised kurtosis, α = {alpha}",
                products_table(atrous, columns),
            ),
            f"owt_products_alpha_{alpha}": (
                f"Products of normalised kurtosis with the OWT bands, α = {alpha}",
                products_table(owt, columns),
            ),
        }
        for name, (title, table) in expected.items():
            assert tables[name][0] == title
            pd.testing.assert_frame_equal(tables[name][1], table)
            assert len(table) > 0 and table.notna().all().all()


def test_table7_keeps_every_atrous_product_whatever_comes_before_it():
    from nongauss.tables import table7_rows

    products = pd.DataFrame(
        [
            ("owt_x_curvelet", "1,3", "1,1"),
            ("atrous_x_ridgelet16", "1", "1"),
            ("atrous_x_ridgelet16", "2", "2"),
            ("atrous_x_curvelet", "1", "1,1"),
            ("atrous_x_curvelet", "3", "3,1"),
        ],
        columns=["product", "band_a", "band_b"],
    )
    keys = table7_rows(products)
    assert [tuple(k) for k in keys.itertuples(index=False)] == [
        ("atrous_x_ridgelet16", "1", "1"),
        ("atrous_x_ridgelet16", "2", "2"),
        ("atrous_x_curvelet", "1", "1,1"),
        ("atrous_x_curvelet", "1", "1,2"),
        ("atrous_x_curvelet", "2", "2,2"),
        ("atrous_x_curvelet", "2", "2,3"),
    ]


def _one_group(group: str, rows: list[tuple[str, str, float, float]]) -> pd.DataFrame:
    """A summary of one group: (transform, band, K̄, 𝒦) rows, the rest derived."""
    return pd.DataFrame(
        [
            {
                "group": group,
                "transform": transform,
                "band": band,
                "kurtosis_mean": mean,
                "kurtosis_std": mean / 10,
                "normalised_kurtosis": normalised,
                "normalised_kurtosis_error": 0.5 + normalised / 100,
                "kurtosis_over_sigma_gaussian": np.nan,
            }
            for transform, band, mean, normalised in rows
        ]
    )


def test_the_full_table_is_the_groups_bands_in_order_with_their_titles():
    from nongauss.tables import full_table

    summary = pd.concat(
        [
            _one_group("d1", [("owt", "1,1", 1.0, 2.0)]),
            _one_group("d2/alpha_0.82", [("owt", "1,1", 3.0, 4.0), ("atrous", "1", 5.0, 6.0)]),
        ]
    )
    table = full_table(summary, "d2/alpha_0.82")
    assert list(table.columns) == [
        "method",
        "transform",
        "band",
        "kurtosis_mean",
        "kurtosis_std",
        "normalised_kurtosis",
        "normalised_kurtosis_error",
    ]
    assert list(table.index) == [0, 1]
    assert list(table["method"]) == ["Bi-orthogonal Wavelet", "à trous WT"]
    assert list(table["normalised_kurtosis"]) == [4.0, 6.0]
    assert list(table["normalised_kurtosis_error"]) == [0.54, 0.56]


def test_a_group_missing_from_the_summary_is_named_in_the_error():
    from nongauss.tables import full_table

    summary = _one_group("d1", [("owt", "1,1", 1.0, 2.0)])
    for make in (full_table, maxima_table):
        with pytest.raises(ValueError, match=r"no rows for group 'd9' in the kurtosis table"):
            make(summary, "d9")


def test_maxima_keep_the_summarys_transform_order_and_a_mixtures_own_column():
    # Curvelets before the OWT: the paper's order is the summary's, not the alphabet's.
    summary = _one_group(
        "d1", [("curvelet", "1,1", 1.0, 2.0), ("owt", "1,1", 3.0, 4.0), ("atrous", "2", 0.5, 1.0)]
    )
    table = maxima_table(summary, "d1")
    assert list(table["transform"]) == ["curvelet", "owt", "atrous"]
    # A mixture whose 𝒦 are all undefined keeps its 𝒦 column (blank), not K̄/σ_KG.
    undefined = summary.assign(normalised_kurtosis=np.nan)
    table = maxima_table(undefined, "d1")
    assert "normalised_kurtosis" not in table.columns
    assert "kurtosis_over_sigma_gaussian" not in table.columns
    from nongauss.tables import full_table

    assert "normalised_kurtosis" in full_table(undefined, "d1").columns
    # A component with twins (𝒦 defined) is read by its 𝒦.
    component = summary.assign(group="cs")
    assert "normalised_kurtosis" in maxima_table(component, "cs").columns


def test_markdown_cells_have_fixed_decimals_small_numbers_in_exponent_and_blank_nan():
    table = pd.DataFrame(
        {
            "method": ["a", "b", "c", "d", "e"],
            "transform": ["owt"] * 5,
            "kurtosis_mean": [1.23456, 0.001, 0.0009999, 0.0, float("nan")],
            "other column": [-2.5, -0.0005, 12.0, 1.0, 3.0],
        }
    )
    assert to_markdown(table, "T") == (
        "### T\n"
        "\n"
        "| Multi-scale method | K̄ | other column |\n"
        "|---|---|---|\n"
        "| a | 1.235 | -2.500 |\n"
        "| b | 0.001 | -5.00e-04 |\n"
        "| c | 1.00e-03 | 12.000 |\n"
        "| d | 0.000 | 1.000 |\n"
        "| e |  | 3.000 |\n"
    )
    assert "| a | 1.23 | -2.50 |" in to_markdown(table, "T", digits=2)
    assert "| b | 1.00e-03 | -5.00e-04 |" in to_markdown(table, "T", digits=2)


def test_the_mask_comparison_follows_the_unmasked_best_band_into_the_masked_study():
    from nongauss.tables import mask_comparison

    unmasked = pd.concat(
        [
            _one_group("d1", [("owt", "1,1", 9.0, 10.0), ("owt", "1,2", 9.0, 30.0)]),
            _one_group("d1", [("atrous", "1", 9.0, 8.0), ("atrous", "2", 9.0, 4.0)]),
            _one_group("d2/alpha_0.82", [("owt", "1,1", 9.0, 50.0)]),
        ]
    )
    masked = pd.concat(
        [
            # The OWT's best band keeps 12 of its 30; the masked study's own best is 1,1.
            _one_group("d1", [("owt", "1,1", 9.0, 20.0), ("owt", "1,2", 9.0, 12.0)]),
            # The à trous band 1 is gone under the mask (no row); band 2 is undefined.
            _one_group("d1", [("atrous", "2", 9.0, np.nan)]),
            _one_group("d2/alpha_0.82", [("owt", "1,1", 9.0, 25.0)]),
        ]
    )
    table = mask_comparison(unmasked, masked, ["d2/alpha_0.82", "d1"])
    assert list(table.columns) == [
        "group",
        "transform",
        "band",
        "unmasked",
        "unmasked_error",
        "masked",
        "masked_error",
        "masked_best_band",
        "masked_best",
        "kept",
    ]
    d2, owt, atrous = (row._asdict() for row in table.itertuples(index=False))
    assert d2 == {
        "group": "d2/alpha_0.82",
        "transform": "owt",
        "band": "1,1",
        "unmasked": 50.0,
        "unmasked_error": 1.0,
        "masked": 25.0,
        "masked_error": 0.75,
        "masked_best_band": "1,1",
        "masked_best": 25.0,
        "kept": 0.5,
    }
    assert owt["band"] == "1,2" and (owt["unmasked"], owt["unmasked_error"]) == (30.0, 0.8)
    assert (owt["masked"], owt["masked_error"]) == (12.0, 0.62)
    assert (owt["masked_best_band"], owt["masked_best"]) == ("1,1", 20.0)
    assert owt["kept"] == pytest.approx(0.4, rel=1e-12)
    assert atrous["band"] == "1" and atrous["unmasked"] == 8.0
    assert np.isnan(atrous["masked"]) and np.isnan(atrous["masked_error"])
    assert np.isnan(atrous["kept"])
    assert atrous["masked_best_band"] == "" and np.isnan(atrous["masked_best"])
