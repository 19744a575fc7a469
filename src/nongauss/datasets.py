"""Names of the study's datasets and of their groups in the tables.

Components are simulated maps; mixtures D_l are built from them (paper §4.2)
and each has a Gaussian twin G_l. D2, D3 and their twins depend on the mixing
ratio α and live under an ``alpha_<α>`` group beside the other α.
"""

from __future__ import annotations

import math

__all__ = [
    "ALPHA_DEPENDENT",
    "COMPONENTS",
    "MIXTURES",
    "TWIN_OF",
    "alpha_label",
    "group_path",
    "paper_table_names",
    "split_group",
    "twin_group",
]

COMPONENTS: tuple[str, ...] = ("cmb", "ksz", "cs")
MIXTURES: tuple[str, ...] = ("d1", "d2", "d3")
TWIN_OF: dict[str, str] = {
    "d1": "g1",
    "d2": "g2",
    "d3": "g3",
    # Components get twins only when the config asks (statistics.component_twins).
    "cmb": "cmb_twin",
    "ksz": "ksz_twin",
    "cs": "cs_twin",
}
#: The paper's names of the datasets, for tables and plots.
TITLES: dict[str, str] = {
    "cmb": "CMB",
    "ksz": "KSZ",
    "cs": "CS",
    "d1": "D1 = CMB+KSZ",
    "d2": "D2 = CMB+CS",
    "d3": "D3 = CMB+KSZ+CS",
    "g1": "G1 (twin of D1)",
    "g2": "G2 (twin of D2)",
    "g3": "G3 (twin of D3)",
}
ALPHA_DEPENDENT: frozenset[str] = frozenset({"d2", "d3", "g2", "g3"})
TWINS: frozenset[str] = frozenset({"g1", "g2", "g3", "cmb_twin", "ksz_twin", "cs_twin"})


def alpha_label(alpha: float) -> str:
    """The text of α in paths and group names: up to 6 significant digits.

    >>> alpha_label(0.82), alpha_label(1)
    ('0.82', '1')
    """
    alpha = float(alpha)
    if not (0.0 <= alpha <= 1.0) or math.isnan(alpha):
        raise ValueError(f"alpha must lie in [0, 1], got {alpha!r}")
    return format(alpha, ".6g")


def paper_table_names(alpha_labels: list[str]) -> list[str]:
    """Base names of the rendered tables (each written as .csv and .md), paper's order."""
    names = ["table1_cmb", "table2_ksz", "table3_cs", "table4_d1"]
    for alpha in alpha_labels:
        names += [f"table5_d2_alpha_{alpha}", f"table6_d3_alpha_{alpha}"]
    names.append("tableA1_d1")
    for alpha in alpha_labels:
        names += [f"tableA2_d2_alpha_{alpha}", f"tableA3_d3_alpha_{alpha}"]
    for alpha in alpha_labels:
        names += [
            f"table7_products_alpha_{alpha}",
            f"tableA4_products_alpha_{alpha}",
            f"owt_products_alpha_{alpha}",
        ]
    return names


def split_group(group: str) -> tuple[str, str | None]:
    """("d2", "0.82") from "d2/alpha_0.82"; ("cmb", None) from "cmb"."""
    dataset, _, rest = group.partition("/")
    return dataset, (rest.removeprefix("alpha_") if rest else None)


def twin_group(group: str) -> str:
    """The group of the Gaussian twins of ``group``: "d2/alpha_0.82" → "g2/alpha_0.82"."""
    dataset, alpha = split_group(group)
    if dataset not in TWIN_OF:
        raise ValueError(f"group {group!r} has no Gaussian twins")
    return TWIN_OF[dataset] + (f"/alpha_{alpha}" if alpha is not None else "")


def group_path(dataset: str, alpha: float | None = None) -> str:
    """HDF5 group of ``dataset``: "cmb", "d1", or "d2/alpha_0.82" for α-dependent ones."""
    if dataset in ALPHA_DEPENDENT:
        if alpha is None:
            raise ValueError(f"dataset {dataset!r} depends on alpha: give alpha")
        return f"{dataset}/alpha_{alpha_label(alpha)}"
    if alpha is not None and not (isinstance(alpha, float) and math.isnan(alpha)):
        raise ValueError(f"dataset {dataset!r} does not depend on alpha, got alpha={alpha}")
    return dataset
