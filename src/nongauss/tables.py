"""The paper's tables (Tables 1-7, Annex A1-A4) from the study's reduced statistics.

Inputs are the DataFrames of :func:`nongauss.io.read_kurtosis_table` (one row per
group, transform and band) and :func:`nongauss.io.read_products_table`. Values are
signed: where the paper's Annex prints only positive 𝒦 and products (it seems to
list magnitudes), ours keep the sign, so a band whose kurtosis falls below its
twins' shows a negative 𝒦.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from nongauss.datasets import TITLES, paper_table_names, split_group
from nongauss.markdown import markdown_table
from nongauss.registry import COMPONENTS, transform_of

__all__ = [
    "mask_comparison",
    "full_table",
    "maxima_table",
    "paper_tables",
    "products_table",
    "to_markdown",
]

#: Table 7 of the paper: the illustrative subset of Annex A4. The à trous × curvelet
#: rows it prints; with every ridgelet block size, all its bands.
TABLE7_CURVELET_ROWS: tuple[tuple[str, str], ...] = (
    ("1", "1,1"),
    ("1", "1,2"),
    ("2", "2,2"),
    ("2", "2,3"),
)


def table7_rows(products: pd.DataFrame) -> pd.DataFrame:
    """The (product, band_a, band_b) keys of Table 7 among ``products``' à trous rows."""

    keys = []
    for product in dict.fromkeys(products["product"]):
        first, _, second = product.partition("_x_")
        if first != "atrous":
            continue
        rows = products[products["product"] == product]
        if second == "curvelet":
            keys += [(product, a, b) for a, b in TABLE7_CURVELET_ROWS]
        elif transform_of(second).name == "ridgelet":
            keys += [(product, a, b) for a, b in zip(rows["band_a"], rows["band_b"], strict=True)]
    return pd.DataFrame(keys, columns=["product", "band_a", "band_b"]).drop_duplicates()


def transform_title(name: str) -> str:
    """The paper's row name of a table ("Local ridgelets (B = 16)"), from the registry."""

    try:
        return transform_of(name).title(name)
    except ValueError:
        return name


def _significance_column(rows: pd.DataFrame) -> str:

    dataset, _ = split_group(rows["group"].iloc[0])
    if dataset in COMPONENTS and rows["normalised_kurtosis"].isna().all():
        return "kurtosis_over_sigma_gaussian"
    return "normalised_kurtosis"


def maxima_table(summary: pd.DataFrame, group: str) -> pd.DataFrame:
    """Tables 1-6: per transform, the band of largest K̄ (with σ_K) and of largest 𝒦.

    For the components without twins the second pair is K̄/σ_KG (σ_KG from the
    Gaussian CMB set), as in the paper's Tables 1-3; otherwise 𝒦 against twins.
    """
    rows = summary[summary["group"] == group]
    if rows.empty:
        raise ValueError(f"no rows for group {group!r} in the kurtosis table")
    column = _significance_column(rows)
    out = []
    for transform, bands in rows.groupby("transform", sort=False):
        entry = {
            "method": transform_title(transform),
            "transform": transform,
            "kurtosis_mean": np.nan,  # stays so for empty maps (KSZ without clusters)
            "kurtosis_std": np.nan,
            "scale": "",
        }
        if bands["kurtosis_mean"].notna().any():
            top = bands.loc[bands["kurtosis_mean"].idxmax()]
            entry |= {
                "kurtosis_mean": top["kurtosis_mean"],
                "kurtosis_std": top["kurtosis_std"],
                "scale": top["band"],
            }
        significance = bands[column]
        if significance.notna().any():
            best = bands.loc[significance.idxmax()]
            entry |= {column: best[column], "significance_scale": best["band"]}
            if column == "normalised_kurtosis":
                entry["normalised_kurtosis_error"] = best["normalised_kurtosis_error"]
        out.append(entry)
    return pd.DataFrame(out)


def full_table(summary: pd.DataFrame, group: str) -> pd.DataFrame:
    """Annex A1-A3: every band of every transform, K̄, σ_K and 𝒦 (with its error)."""
    rows = summary[summary["group"] == group]
    if rows.empty:
        raise ValueError(f"no rows for group {group!r} in the kurtosis table")
    table = rows[["transform", "band", "kurtosis_mean", "kurtosis_std"]].copy()
    column = _significance_column(rows)
    table[column] = rows[column].to_numpy()
    if column == "normalised_kurtosis":
        table["normalised_kurtosis_error"] = rows["normalised_kurtosis_error"].to_numpy()
    table.insert(0, "method", [transform_title(t) for t in table["transform"]])
    return table.reset_index(drop=True)


def products_table(
    products: pd.DataFrame, groups: dict[str, str], subset: bool = False
) -> pd.DataFrame:
    """Annex A4 (or Table 7 with ``subset``): products with one column per mixture.

    ``groups`` maps a column title to a products group, in the paper's order
    ({"CMB+CS": "d2/alpha_0.82", "CMB+SZ": "d1", "CMB+SZ+CS": "d3/alpha_0.82"}).
    """
    wide = None
    for title, group in groups.items():
        rows = products[products["group"] == group][
            ["product", "band_a", "band_b", "value", "error"]
        ]
        rows = rows.rename(columns={"value": title, "error": f"{title} error"})
        wide = rows if wide is None else wide.merge(rows, on=["product", "band_a", "band_b"])
    if wide is None:
        return pd.DataFrame()
    if subset:
        keys = table7_rows(wide)
        wide = keys.merge(wide, on=["product", "band_a", "band_b"], how="inner")
    wide.insert(
        0,
        "product",
        wide.pop("product").map(
            lambda p: "𝒦_{} × 𝒦_{}".format(*(_short(t) for t in p.split("_x_")))
        ),
    )
    wide.insert(1, "bands", wide.pop("band_a") + " - " + wide.pop("band_b"))
    return wide.reset_index(drop=True)


def _short(transform: str) -> str:

    try:
        return transform_of(transform).short(transform)
    except ValueError:
        return transform


#: Column headers of the Markdown tables, in the paper's notation.
HEADERS: dict[str, str] = {
    "method": "Multi-scale method",
    "band": "Scale",
    "scale": "Scale",
    "kurtosis_mean": "K̄",
    "kurtosis_std": "σ_K",
    "kurtosis_over_sigma_gaussian": "K̄/σ_KG",
    "normalised_kurtosis": "𝒦",
    "normalised_kurtosis_error": "± (bootstrap)",
    "significance_scale": "Scale",
    "product": "Kurtosis product",
}


def to_markdown(table: pd.DataFrame, title: str, digits: int = 3) -> str:
    """A Markdown table with a title line; numbers to ``digits`` decimals (or 4 significant)."""

    def cell(value: object) -> str:
        if isinstance(value, float):
            if value != value:  # NaN
                return ""
            return (
                f"{value:.{digits}f}" if abs(value) >= 10**-digits or value == 0 else f"{value:.2e}"
            )
        return str(value)

    columns = [c for c in table.columns if c != "transform"]
    headers = [HEADERS.get(c, c) for c in columns]
    rows = ([cell(v) for v in row] for row in table[columns].itertuples(index=False))
    return "\n".join([f"### {title}", "", *markdown_table(headers, rows)]) + "\n"


def paper_tables(
    summary: pd.DataFrame, products: pd.DataFrame, alpha_labels: list[str]
) -> dict[str, tuple[str, pd.DataFrame]]:
    """Every rendered table: {base name: (title, table)}, names from ``paper_table_names``."""

    tables: dict[str, tuple[str, pd.DataFrame]] = {}
    for name in paper_table_names(alpha_labels):
        kind, _, rest = name.partition("_")
        if "products" in name:
            alpha = name.rsplit("alpha_", 1)[1]
            columns = {
                "CMB+CS": f"d2/alpha_{alpha}",
                "CMB+SZ": "d1",
                "CMB+SZ+CS": f"d3/alpha_{alpha}",
            }
            if kind == "owt":
                rows = products[products["product"].str.startswith("owt_")]
                title = f"Products of normalised kurtosis with the OWT bands, α = {alpha}"
                tables[name] = (title, products_table(rows, columns))
            else:
                rows = products[products["product"].str.startswith("atrous_")]
                subset = kind == "table7"
                title = (
                    "Table 7" if subset else "Table A4"
                ) + f": products of normalised kurtosis, α = {alpha}"
                tables[name] = (title, products_table(rows, columns, subset=subset))
            continue
        dataset, _, alpha = rest.partition("_alpha_")
        group = dataset + (f"/alpha_{alpha}" if alpha else "")
        label = TITLES[dataset] + (f", α = {alpha}" if alpha else "")
        if kind.startswith("tableA"):
            tables[name] = (f"Table {kind[5:]}: every band, {label}", full_table(summary, group))
        else:
            tables[name] = (f"Table {kind[5:]}: maxima, {label}", maxima_table(summary, group))
    return tables


def mask_comparison(
    unmasked: pd.DataFrame, masked: pd.DataFrame, groups: Sequence[str]
) -> pd.DataFrame:
    """The same study without and with a mask, per group and transform (docs/masks.md).

    For each transform, the unmasked study's best band (largest normalised kurtosis 𝒦)
    with its 𝒦 ± error in both studies, the masked study's own best band and 𝒦, and the
    share of the unmasked best 𝒦 that the mask keeps. A band the masked study lacks (or
    leaves undefined) is NaN, a masked study with no defined band has best band "".
    """
    rows = []
    for group in groups:
        plain = unmasked[unmasked["group"] == group]
        seen = masked[masked["group"] == group]
        for transform in dict.fromkeys(plain["transform"]):
            mine = plain[plain["transform"] == transform]
            theirs = seen[seen["transform"] == transform]
            best = mine.loc[mine["normalised_kurtosis"].idxmax()]
            same = theirs[theirs["band"] == best["band"]]
            value = float(same["normalised_kurtosis"].iloc[0]) if len(same) else float("nan")
            error = float(same["normalised_kurtosis_error"].iloc[0]) if len(same) else float("nan")
            defined = theirs.dropna(subset=["normalised_kurtosis"])
            top = defined.loc[defined["normalised_kurtosis"].idxmax()] if len(defined) else None
            rows.append(
                {
                    "group": group,
                    "transform": transform,
                    "band": best["band"],
                    "unmasked": float(best["normalised_kurtosis"]),
                    "unmasked_error": float(best["normalised_kurtosis_error"]),
                    "masked": value,
                    "masked_error": error,
                    # "" where the mask leaves no defined band (pandas would read None as NaN)
                    "masked_best_band": "" if top is None else top["band"],
                    "masked_best": float("nan")
                    if top is None
                    else float(top["normalised_kurtosis"]),
                    "kept": value / float(best["normalised_kurtosis"]),
                }
            )
    return pd.DataFrame(rows)
