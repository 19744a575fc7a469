"""Multi-scale transforms of the study (shared/specs/transforms.md).

Each returns a list of :class:`Band` in the paper's order, with exactly the
coefficients that enter the statistics.
"""

from nongauss.transforms.atrous import atrous, starlet_planes
from nongauss.transforms.bands import BOUNDARY_MODES, Band

__all__ = ["BOUNDARY_MODES", "Band", "atrous", "starlet_planes"]
