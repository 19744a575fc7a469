"""Simulated skies on the periodic flat-sky torus (docs/simulations.md).

The simulators of each component; :func:`nongauss.simulate` (in
:mod:`nongauss.study`) returns one map of a registered component with the study's
settings, as the workflow's simulation jobs do.
"""

from __future__ import annotations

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
    "ClusterModel",
    "compute_cmb_spectrum",
    "expected_pixel_variance",
    "gaussian_twin",
    "mix",
    "string_map_index",
    "string_normalisation",
    "string_tension",
    "synthesise_cmb",
    "synthesise_ksz",
    "synthesise_strings",
]
