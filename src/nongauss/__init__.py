"""nongauss: detect and tell apart non-Gaussian signatures in CMB maps.

A reproduction and extension of Starck, Aghanim & Forni (2004, A&A 416, 9).
``analyse_map`` runs the study's transforms on one map; ``nongauss.transforms``
has the transforms themselves, ``nongauss.sims`` the simulated skies.
Heavy modules load on first use, so ``import nongauss`` stays cheap.
"""

from __future__ import annotations

from importlib import import_module
from typing import Any

__version__ = "0.1.0"

__all__ = ["__version__", "analyse_map"]


def __getattr__(name: str) -> Any:
    if name == "analyse_map":
        return import_module("nongauss.analysis").analyse_map
    if name in {
        "analysis",
        "cli",
        "config",
        "markdown",
        "registry",
        "study",
        "geometry",
        "plots",
        "tables",
        "sims",
        "transforms",
        "stats",
        "settings",
        "io",
        "seeds",
        "flatsky",
        "datasets",
    }:
        return import_module(f"nongauss.{name}")
    raise AttributeError(f"module 'nongauss' has no attribute {name!r}")
