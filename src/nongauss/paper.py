"""The paper's numbers as data, and ours beside them.

``data/paper_tables.csv`` holds every value of the paper's Tables 1-7 and Annex
A1-A4 (Starck, Aghanim & Forni 2004), transcribed once: ``table``, ``dataset``
(cmb, ksz, cs, d1, d2, d3), ``transform`` (our table names; products as
``atrous_x_curvelet``), ``band`` (as printed), ``quantity`` (kurtosis_mean,
kurtosis_std, kurtosis_over_sigma_gaussian, normalised_kurtosis, product), ``value``
and a ``note`` where the printed table needs one (the Annex prints 𝒦 and products
unsigned; Table A2 prints its fifth OWT level as a second "4,d").

:func:`paper_comparison` sets our value beside each, with its error, the ratio and the
pull (ours − paper)/error.
"""

from __future__ import annotations

import math
from functools import cache
from importlib import resources

import numpy as np
import pandas as pd

from nongauss.markdown import markdown_table

__all__ = [
    "KEY_COLUMNS",
    "PAPER_ALPHA",
    "paper_comparison",
    "paper_values",
    "render_comparison",
]

#: The paper's mixtures at the α of its study.
PAPER_ALPHA = "0.82"
#: What names a value of the paper: its table, dataset, transform, band and quantity.
KEY_COLUMNS: tuple[str, ...] = ("table", "dataset", "transform", "band", "quantity")


@cache
def _paper_csv() -> pd.DataFrame:
    with resources.files("nongauss").joinpath("data/paper_tables.csv").open() as handle:
        return pd.read_csv(handle, dtype={"table": str, "band": str, "note": str})


def paper_values() -> pd.DataFrame:
    """Every value of the paper's tables, one row each (a copy)."""
    table = _paper_csv().copy()
    table["note"] = table["note"].fillna("")
    return table


def _group(dataset: str, alpha_label: str) -> str:
    return f"{dataset}/alpha_{alpha_label}" if dataset in {"d2", "d3"} else dataset


def _ours(
    row: pd.Series, summary: pd.DataFrame, products: pd.DataFrame, alpha_label: str
) -> tuple[float, float]:
    """Our value of a paper row and its error (NaN, NaN where we have none)."""
    group = _group(row["dataset"], alpha_label)
    if row["quantity"] == "product":
        band_a, _, band_b = row["band"].partition(" - ")
        hit = products[
            (products["group"] == group)
            & (products["product"] == row["transform"])
            & (products["band_a"] == band_a)
            & (products["band_b"] == band_b)
        ]
        if hit.empty:
            return math.nan, math.nan
        return float(hit["value"].iloc[0]), float(hit["error"].iloc[0])
    hit = summary[
        (summary["group"] == group)
        & (summary["transform"] == row["transform"])
        & (summary["band"] == row["band"])
    ]
    if hit.empty:
        return math.nan, math.nan
    band = hit.iloc[0]
    n = float(band["n_realisations"])
    quantity = row["quantity"]
    if quantity in {"kurtosis_mean", "kurtosis_std", "kurtosis_over_sigma_gaussian"} and n < 2:
        # One map or none (a KSZ without clusters): no scatter, so no error.
        return float(band[quantity]), math.nan
    if quantity == "kurtosis_mean":
        return float(band["kurtosis_mean"]), float(band["kurtosis_std"]) / math.sqrt(n)
    if quantity == "kurtosis_std":
        return float(band["kurtosis_std"]), float(band["kurtosis_std"]) / math.sqrt(2 * (n - 1))
    if quantity == "normalised_kurtosis":
        return float(band["normalised_kurtosis"]), float(band["normalised_kurtosis_error"])
    value = float(band["kurtosis_over_sigma_gaussian"])
    # K̄/σ_KG: the error of K̄ (σ_K/√n) over σ_KG, i.e. the value's own scale.
    scale = value / float(band["kurtosis_mean"]) if band["kurtosis_mean"] else math.nan
    return value, float(band["kurtosis_std"]) / math.sqrt(n) * scale


def paper_comparison(
    summary: pd.DataFrame, products: pd.DataFrame, alpha_label: str = PAPER_ALPHA
) -> pd.DataFrame:
    """Each value of the paper beside ours: ``ours``, ``error``, ``ratio``, ``pull``.

    ``summary`` and ``products`` are the study's tables
    (:func:`nongauss.io.read_kurtosis_table`, :func:`nongauss.io.read_products_table`);
    the paper's D2 and D3 are compared with our ``alpha_label``. Where the paper prints
    a magnitude (its note says so) we compare |ours|. The maxima tables (1-6) are
    compared at the band the paper printed, which need not be our own maximum.
    """
    table = paper_values()
    values = [_ours(row, summary, products, alpha_label) for _, row in table.iterrows()]
    ours, error = np.array(values, dtype=float).reshape(-1, 2).T
    unsigned = table["note"].str.contains("unsigned").to_numpy()
    ours = np.where(unsigned, np.abs(ours), ours)
    paper = table["value"].to_numpy(dtype=float)
    table["ours"] = ours
    table["error"] = error
    # The paper's zeros have no ratio, a value without an error no pull: NaN, not inf.
    table["ratio"] = np.divide(ours, paper, out=np.full(len(table), np.nan), where=paper != 0)
    table["pull"] = np.divide(ours - paper, error, out=np.full(len(table), np.nan), where=error > 0)
    columns = [*KEY_COLUMNS, "paper", "ours", "error", "ratio", "pull", "note"]
    return table.rename(columns={"value": "paper"})[columns]


def render_comparison(comparison: pd.DataFrame, alpha_label: str) -> str:
    """``paper_comparison.md``: one table per paper table, ours beside each value."""

    def number(value: float, digits: str = ".4g") -> str:
        return "" if value != value else format(value, digits)

    lines = [
        "# The paper's numbers beside ours",
        "",
        f"Every value of Starck, Aghanim & Forni (2004), Tables 1-7 and A1-A4, beside this "
        f"run's (D2, D3 at α = {alpha_label}): our value, its error (K̄: σ_K/√n; σ_K: "
        "σ_K/√(2(n−1)); 𝒦 and products: bootstrap), ours/paper and the pull "
        "(ours − paper)/error. The maxima tables are compared at the band the paper printed.",
        "",
    ]
    for table, rows in comparison.groupby("table", sort=False):
        cells = [
            [
                r.dataset.upper(),
                r.transform,
                r.band,
                r.quantity,
                number(r.paper),
                number(r.ours),
                number(r.error, ".2g"),
                number(r.ratio, ".3g"),
                number(r.pull, ".3g"),
                r.note,
            ]
            for r in rows.itertuples(index=False)
        ]
        headers = ["dataset", "transform", "band", "quantity", "paper", "ours", "error"]
        lines += [f"## Table {table}", ""]
        lines += markdown_table([*headers, "ours/paper", "pull", "note"], cells)
        lines.append("")
    return "\n".join(lines)
