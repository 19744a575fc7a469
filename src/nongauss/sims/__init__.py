"""Simulated skies on the periodic flat-sky torus (docs/simulations.md).

``simulate(component, seed)`` returns one map with the study's settings; the
workflow's simulation jobs call the same function.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from nongauss.seeds import generator
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.cmb import expected_pixel_variance, synthesise_cmb
from nongauss.sims.ksz import ClusterModel, synthesise_ksz
from nongauss.sims.mixtures import (
    gaussian_twin,
    mix,
    string_map_index,
    string_normalisation,
    string_tension,
)
from nongauss.sims.spectrum import CMBSpectrum, compute_cmb_spectrum
from nongauss.sims.strings import synthesise_strings

__all__ = [
    "CMBSpectrum",
    "compute_cmb_spectrum",
    "expected_pixel_variance",
    "gaussian_twin",
    "mix",
    "simulate",
    "string_map_index",
    "string_normalisation",
    "string_tension",
    "synthesise_cmb",
    "synthesise_ksz",
    "synthesise_strings",
]


def simulate(
    component: str,
    seed: int,
    config: Settings | dict[str, Any] | None = None,
    spectrum: CMBSpectrum | None = None,
    cluster_model: ClusterModel | None = None,
) -> np.ndarray:
    """One map of ``component`` (a name of :data:`nongauss.registry.COMPONENTS`: "cmb",
    "ksz", "cs") in μK (float64), realisation ``seed``.

    The generator is ``SeedSequence(root_seed, spawn_key=(component, seed))``
    (see :mod:`nongauss.seeds`), so a map is fixed by the config and its number.
    ``config`` overrides the study's settings. For "cmb", ``spectrum`` is a CAMB
    spectrum to use (otherwise CAMB runs, ~5 s, once per cosmology in a process).
    A "cs" map is in μK for the configured ``strings.g_mu``; the study's default
    normalisation (one factor for the whole string ensemble,
    :func:`string_normalisation`) is applied when the mixtures are made. For "ksz",
    ``cluster_model`` reuses the cluster population model of these settings
    (:func:`nongauss.sims.ksz.cluster_model`, ~0.6 s to build).
    """
    from nongauss.registry import COMPONENTS

    if not isinstance(config, Settings):
        config = settings_from_config(config, check_map_size=False)
    settings = config
    if component not in COMPONENTS:
        raise ValueError(f"component must be one of {tuple(COMPONENTS)}, got {component!r}")
    rng = generator(settings.root_seed, component, seed)
    context = {"spectrum": spectrum, "cluster_model": cluster_model}
    return COMPONENTS[component].simulate(settings, rng, context)
