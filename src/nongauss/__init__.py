"""nongauss: detect and tell apart non-Gaussian signatures in CMB maps.

A reproduction and extension of Starck, Aghanim & Forni (2004, A&A 416, 9).

The public API is flat: ``nongauss.analyse_map`` (every band of one map),
``nongauss.analyse_against_twins`` (one map against Gaussian twins of its own),
``nongauss.reading`` (its verdict: Gaussian, string-like or cluster-like),
``nongauss.analyse_against_null`` with ``null_sky`` and ``NullSimulations`` (against
simulated string-free skies: lensing, sources, noise) and ``null_reading``,
``nongauss.limit_gmu`` (the strings' significance and a 95 % limit on Gμ),
``nongauss.simulate`` (one map of a sky component), the transforms (``owt``,
``atrous``, ``ridgelet``, ``curvelet``), ``Band`` and ``MapGeometry``; the
subpackages (``nongauss.sims``, ``nongauss.sky``, ``nongauss.masks``, …) hold the rest.
Each name loads its module on first use, so ``import nongauss`` stays cheap.

>>> import numpy as np, nongauss
>>> table = nongauss.analyse_map(np.zeros((256, 256)) + 1.0, transforms=["atrous"])
>>> list(table["note"].unique())
['constant band: zero variance']
"""

from __future__ import annotations

__version__ = "0.1.0"

#: The flat API: each public name and the module that defines it.
_API = {
    "analyse_map": "nongauss.analysis",
    "analyse_against_twins": "nongauss.analysis",
    "analyse_against_null": "nongauss.analysis",
    "null_sky": "nongauss.skies",
    "NullSimulations": "nongauss.skies",
    "null_reading": "nongauss.verdict",
    "limit_gmu": "nongauss.tension",
    "estimate_cost": "nongauss.analysis",
    "run_transforms": "nongauss.analysis",
    "simulate": "nongauss.study",
    "reading": "nongauss.verdict",
    "owt": "nongauss.transforms",
    "atrous": "nongauss.transforms",
    "ridgelet": "nongauss.transforms",
    "curvelet": "nongauss.transforms",
    "Band": "nongauss.transforms",
    "MapGeometry": "nongauss.geometry",
    "Registry": "nongauss.registry",
    "default_registry": "nongauss.registry",
    "Settings": "nongauss.parameters",
    "settings_from_config": "nongauss.settings",
}
#: The modules reachable as attributes (``nongauss.sky``), loaded on first use.
_MODULES = (
    "analysis",
    "blas",
    "cli",
    "config",
    "contaminants",
    "datasets",
    "flatsky",
    "geometry",
    "io",
    "limits",
    "markdown",
    "masks",
    "paper",
    "parameters",
    "plots",
    "registry",
    "report",
    "seeds",
    "settings",
    "sims",
    "skies",
    "sky",
    "stats",
    "study",
    "tables",
    "tension",
    "transforms",
    "verdict",
)

__all__ = ["__version__", *sorted(_API)]


def __getattr__(name: str) -> object:
    from importlib import import_module

    if name in _API:
        return getattr(import_module(_API[name]), name)
    if name in _MODULES:
        return import_module(f"nongauss.{name}")
    raise AttributeError(f"module 'nongauss' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*__all__, *_MODULES])
