"""Multi-scale transforms of the study (paper section 2; docs/transforms.md).

Each returns a list of :class:`Band` in the paper's order, each with its
``label`` and exactly the ``coefficients`` that enter the statistics (after the
border rule and, for ridgelets and curvelets, the MAD renormalisation).
:func:`nongauss.analysis.run_transforms` runs the registered ones
(:mod:`nongauss.registry`) on a map.
"""

from __future__ import annotations

from nongauss.transforms.atrous import atrous, starlet_planes
from nongauss.transforms.bands import BOUNDARY_MODES, Band
from nongauss.transforms.curvelet import curvelet
from nongauss.transforms.owt import owt
from nongauss.transforms.ridgelet import ridgelet

__all__ = [
    "BOUNDARY_MODES",
    "Band",
    "atrous",
    "curvelet",
    "owt",
    "ridgelet",
    "starlet_planes",
]
