"""Simulated skies on the periodic flat-sky torus (shared/specs/simulations.md).

``simulate(component, seed)`` returns one map with the study's settings; the
workflow's simulation jobs call the same function.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from nongauss.seeds import generator
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.cmb import expected_pixel_variance, synthesise_cmb
from nongauss.sims.spectrum import CMBSpectrum, compute_cmb_spectrum

__all__ = [
    "SIMULATED_COMPONENTS",
    "CMBSpectrum",
    "compute_cmb_spectrum",
    "expected_pixel_variance",
    "simulate",
    "synthesise_cmb",
]

SIMULATED_COMPONENTS: tuple[str, ...] = ("cmb",)


def simulate(
    component: str,
    seed: int,
    config: Settings | dict[str, Any] | None = None,
    spectrum: CMBSpectrum | None = None,
) -> np.ndarray:
    """One map of ``component`` in μK (float64), realisation number ``seed``.

    The generator is ``SeedSequence(root_seed, spawn_key=(component, seed))``
    (see :mod:`nongauss.seeds`), so a map is fixed by the config and its number.
    ``config`` overrides the study's settings; ``spectrum`` reuses a computed
    CAMB spectrum (otherwise CAMB runs, ~3 s).
    """
    settings = config if isinstance(config, Settings) else settings_from_config(config)
    if component not in SIMULATED_COMPONENTS:
        raise ValueError(f"component must be one of {SIMULATED_COMPONENTS}, got {component!r}")
    rng = generator(settings.root_seed, component, seed)
    if spectrum is None:
        spectrum = compute_cmb_spectrum(settings.cosmology)
    return synthesise_cmb(spectrum, settings.map.n_pixels, settings.map.pixel_arcmin, rng)
