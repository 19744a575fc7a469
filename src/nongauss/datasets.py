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
]

COMPONENTS: tuple[str, ...] = ("cmb", "ksz", "cs")
MIXTURES: tuple[str, ...] = ("d1", "d2", "d3")
TWIN_OF: dict[str, str] = {"d1": "g1", "d2": "g2", "d3": "g3"}
ALPHA_DEPENDENT: frozenset[str] = frozenset({"d2", "d3", "g2", "g3"})


def alpha_label(alpha: float) -> str:
    """The text of α in paths and group names: up to 6 significant digits.

    >>> alpha_label(0.82), alpha_label(1)
    ('0.82', '1')
    """
    alpha = float(alpha)
    if not (0.0 <= alpha <= 1.0) or math.isnan(alpha):
        raise ValueError(f"alpha must lie in [0, 1], got {alpha!r}")
    return format(alpha, ".6g")


def group_path(dataset: str, alpha: float | None = None) -> str:
    """HDF5 group of ``dataset``: "cmb", "d1", or "d2/alpha_0.82" for α-dependent ones."""
    if dataset in ALPHA_DEPENDENT:
        if alpha is None:
            raise ValueError(f"dataset {dataset!r} depends on alpha: give alpha")
        return f"{dataset}/alpha_{alpha_label(alpha)}"
    if alpha is not None and not (isinstance(alpha, float) and math.isnan(alpha)):
        raise ValueError(f"dataset {dataset!r} does not depend on alpha, got alpha={alpha}")
    return dataset
