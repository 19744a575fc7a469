"""The error columns of the paper's tables and of the comparison with the paper, each
against its definition evaluated row by row on a summary whose every number differs
(a column taken from the wrong band, group or formula shows)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from nongauss.paper import paper_comparison, paper_values
from nongauss.tables import full_table, maxima_table, products_table

ALPHA = "0.82"


def _group(dataset: str) -> str:
    return f"{dataset}/alpha_{ALPHA}" if dataset in {"d2", "d3", "g2", "g3"} else dataset


@pytest.fixture(scope="module")
def study() -> tuple[pd.DataFrame, pd.DataFrame]:
    """A summary and products holding every band and product the paper prints, each
    with numbers of its own (and n of its own)."""
    rng = np.random.default_rng(2004)
    paper = paper_values()
    bands = paper[paper["quantity"] != "product"][["dataset", "transform", "band"]]
    rows = []
    for dataset, transform, band in bands.drop_duplicates().itertuples(index=False):
        component = dataset in {"cmb", "ksz", "cs"}  # no twins: K̄/σ_KG, not 𝒦
        mean = rng.uniform(-2, 50)
        sigma_gaussian = rng.uniform(0.05, 2)  # σ_KG of the band, > 0
        rows.append(
            {
                "group": _group(dataset),
                "transform": transform,
                "band": band,
                "n_realisations": int(rng.integers(5, 60)),
                "kurtosis_mean": mean,
                "kurtosis_std": rng.uniform(0.1, 9),
                "normalised_kurtosis": np.nan if component else rng.uniform(-3, 40),
                "normalised_kurtosis_error": rng.uniform(0.2, 4),
                "kurtosis_over_sigma_gaussian": mean / sigma_gaussian if component else np.nan,
            }
        )
    products = paper[paper["quantity"] == "product"]
    product_rows = [
        (
            _group(p.dataset),
            p.transform,
            *p.band.split(" - "),
            rng.uniform(-10, 900),
            rng.uniform(1, 30),
        )
        for p in products.drop_duplicates(["dataset", "transform", "band"]).itertuples()
    ]
    columns = ["group", "product", "band_a", "band_b", "value", "error"]
    return pd.DataFrame(rows), pd.DataFrame(product_rows, columns=columns)


def _expected(row: pd.Series, summary: pd.DataFrame, products: pd.DataFrame) -> tuple[float, float]:
    group = _group(row["dataset"])
    if row["quantity"] == "product":
        band_a, band_b = row["band"].split(" - ")
        hit = products[
            (products["group"] == group)
            & (products["product"] == row["transform"])
            & (products["band_a"] == band_a)
            & (products["band_b"] == band_b)
        ].iloc[0]
        return hit["value"], hit["error"]
    band = summary[
        (summary["group"] == group)
        & (summary["transform"] == row["transform"])
        & (summary["band"] == row["band"])
    ].iloc[0]
    n, mean, std = band["n_realisations"], band["kurtosis_mean"], band["kurtosis_std"]
    if row["quantity"] == "kurtosis_mean":
        return mean, std / math.sqrt(n)  # the error of a mean of n maps
    if row["quantity"] == "kurtosis_std":
        return std, std / math.sqrt(2 * (n - 1))  # the error of a Gaussian sample's sd
    if row["quantity"] == "normalised_kurtosis":
        return band["normalised_kurtosis"], band["normalised_kurtosis_error"]
    # K̄/σ_KG: σ_KG = K̄ / value is a constant of the band, so the error is σ_K/√n over it.
    value = band["kurtosis_over_sigma_gaussian"]
    return value, std / math.sqrt(n) / (mean / value)


def test_every_comparison_row_has_its_quantitys_error_ratio_and_pull(study):
    summary, products = study
    comparison = paper_comparison(summary, products, ALPHA)
    assert len(comparison) == len(paper_values())
    for _, row in comparison.iterrows():
        value, error = _expected(row, summary, products)
        if "unsigned" in row["note"]:
            value = abs(value)
        where = f"{row['dataset']} {row['transform']} {row['band']} {row['quantity']}"
        assert row["ours"] == pytest.approx(value, rel=1e-12), where
        assert row["error"] == pytest.approx(error, rel=1e-12), where
        if row["paper"] != 0:  # the paper's zeros have no ratio (NaN)
            assert row["ratio"] == pytest.approx(value / row["paper"], rel=1e-12), where
        else:
            assert np.isnan(row["ratio"]), where
        assert row["pull"] == pytest.approx((value - row["paper"]) / error, rel=1e-12), where


def test_a_row_of_no_error_has_no_pull(study):
    summary, products = study
    products = products.assign(error=0.0)
    comparison = paper_comparison(summary, products, ALPHA)
    product_rows = comparison["quantity"] == "product"
    assert comparison.loc[product_rows, "pull"].isna().all()
    assert comparison.loc[~product_rows, "pull"].notna().all()


def test_maxima_tables_take_each_error_from_the_band_they_print(study):
    summary, _ = study
    for group in ("d1", f"d2/alpha_{ALPHA}", "cmb", "ksz"):
        table = maxima_table(summary, group)
        rows = summary[summary["group"] == group]
        significance = (
            "normalised_kurtosis" if group.startswith("d") else "kurtosis_over_sigma_gaussian"
        )
        for _, entry in table.iterrows():
            bands = rows[rows["transform"] == entry["transform"]]
            top = bands.loc[bands["kurtosis_mean"].idxmax()]
            assert (entry["scale"], entry["kurtosis_std"]) == (top["band"], top["kurtosis_std"])
            best = bands.loc[bands[significance].idxmax()]
            assert entry["significance_scale"] == best["band"]
            assert entry[significance] == best[significance]
            if significance == "normalised_kurtosis":
                assert entry["normalised_kurtosis_error"] == best["normalised_kurtosis_error"]
            else:
                assert "normalised_kurtosis_error" not in table.columns


def test_the_full_tables_keep_each_bands_own_error(study):
    summary, _ = study
    table = full_table(summary, "d1")
    rows = summary[summary["group"] == "d1"].reset_index(drop=True)
    assert list(table["normalised_kurtosis_error"]) == list(rows["normalised_kurtosis_error"])
    assert list(table["kurtosis_std"]) == list(rows["kurtosis_std"])


def test_the_products_tables_put_each_mixtures_error_beside_its_value(study):
    _, products = study
    groups = {"CMB+CS": f"d2/alpha_{ALPHA}", "CMB+SZ": "d1", "CMB+SZ+CS": f"d3/alpha_{ALPHA}"}
    table = products_table(products, groups)
    assert len(table) == len(products[products["group"] == "d1"])
    for title, group in groups.items():
        rows = products[products["group"] == group]
        for _, entry in table.iterrows():
            # Every value is a number of its own: it finds its row, whose error it must carry.
            (source,) = rows[rows["value"] == entry[title]].itertuples()
            assert entry["bands"] == f"{source.band_a} - {source.band_b}"
            assert entry[f"{title} error"] == source.error, (title, entry["bands"])


def test_the_papers_values_are_the_csv_as_written_with_empty_notes_blank():
    import csv
    from importlib import resources

    with resources.files("nongauss").joinpath("data/paper_tables.csv").open() as handle:
        written = list(csv.DictReader(handle))
    values = paper_values()
    assert len(values) == len(written)
    assert list(values["note"]) == [row["note"] for row in written]  # "" where none
    assert list(values["value"]) == [float(row["value"]) for row in written]
    assert list(values["band"]) == [row["band"] for row in written]


@pytest.mark.parametrize("n", [1, 2])
def test_a_band_of_one_map_has_no_error_and_of_two_maps_has_one(study, n):
    summary, products = study
    summary = summary.assign(n_realisations=n)
    comparison = paper_comparison(summary, products, ALPHA)
    moments = comparison["quantity"].isin(
        ["kurtosis_mean", "kurtosis_std", "kurtosis_over_sigma_gaussian"]
    )
    for _, row in comparison[moments].iterrows():
        with np.errstate(divide="ignore"):  # the definition's 1/0 at n = 1
            value, error = _expected(row, summary, products)
        value = abs(value) if "unsigned" in row["note"] else value
        assert row["ours"] == pytest.approx(value, rel=1e-12)  # the value stands either way
        if n == 1:
            assert np.isnan(row["error"]) and np.isnan(row["pull"])
        else:
            assert row["error"] == pytest.approx(error, rel=1e-12)


def test_a_component_of_zero_mean_kurtosis_has_no_error_on_its_ratio_to_sigma(study):
    # K̄/σ_KG's error is its scale (K̄/σ_KG)/K̄ times σ_K/√n: undefined at K̄ = 0.
    summary, products = study
    summary = summary.assign(kurtosis_mean=0.0)
    comparison = paper_comparison(summary, products, ALPHA)
    rows = comparison[comparison["quantity"] == "kurtosis_over_sigma_gaussian"]
    assert len(rows) > 0 and rows["error"].isna().all() and rows["pull"].isna().all()
    means = comparison[comparison["quantity"] == "kurtosis_mean"]
    assert (means["ours"] == 0).all() and (means["error"] > 0).all()


def test_the_comparisons_numbers_are_floats_with_nan_where_undefined(study):
    summary, products = study
    comparison = paper_comparison(summary, products.assign(error=0.0), ALPHA)
    for column in ("paper", "ours", "error", "ratio", "pull"):
        assert comparison[column].dtype == np.float64, column
    assert comparison["ratio"][comparison["paper"] == 0].isna().all()


def test_the_comparison_page_has_one_table_per_paper_table_with_its_numbers_formatted():
    from nongauss.paper import render_comparison

    # Table A1 first: the page keeps the comparison's order, not the tables' names'
    comparison = pd.DataFrame(
        [
            ("A1", "d2", "atrous_x_curvelet", "1 - 1,1", "product", 424.0, 123456.0, 12.0,
             2.5e-5, -30.666, "unsigned"),
            ("2", "ksz", "atrous", "1", "kurtosis_mean", 80.4, 61.23456, 3.21e-7, 0.7616,
             1.5e7, ""),
            ("2", "ksz", "owt", "1,3", "kurtosis_std", 7.0, np.nan, np.nan, np.nan, np.nan, ""),
        ],
        columns=["table", "dataset", "transform", "band", "quantity", "paper", "ours",
                 "error", "ratio", "pull", "note"],
    )  # fmt: skip
    header = (
        "| dataset | transform | band | quantity | paper | ours | error | ours/paper | pull "
        "| note |"
    )
    rule = "|" + "---|" * 10
    expected = [
        "# The paper's numbers beside ours",
        "",
        "Every value of Starck, Aghanim & Forni (2004), Tables 1-7 and A1-A4, beside this "
        "run's (D2, D3 at α = 0.5): our value, its error (K̄: σ_K/√n; σ_K: σ_K/√(2(n−1)); 𝒦 "
        "and products: bootstrap), ours/paper and the pull (ours − paper)/error. The maxima "
        "tables are compared at the band the paper printed.",
        "",
        "## Table A1",
        "",
        header,
        rule,
        "| D2 | atrous_x_curvelet | 1 - 1,1 | product | 424 | 1.235e+05 | 12 | 2.5e-05 | -30.7 "
        "| unsigned |",
        "",
        "## Table 2",
        "",
        header,
        rule,
        "| KSZ | atrous | 1 | kurtosis_mean | 80.4 | 61.23 | 3.2e-07 | 0.762 | 1.5e+07 |  |",
        "| KSZ | owt | 1,3 | kurtosis_std | 7 |  |  |  |  |  |",
        "",
    ]
    assert render_comparison(comparison, "0.5").split("\n") == expected
