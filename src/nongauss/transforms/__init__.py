"""Multi-scale transforms of the study (paper section 2; docs/transforms.md).

Each returns a list of :class:`Band` in the paper's order, each with its
``label`` and exactly the ``coefficients`` that enter the statistics (after the
border rule and, for ridgelets and curvelets, the MAD renormalisation).
:func:`run_transforms` runs the registered ones (:mod:`nongauss.registry`) on a map.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from nongauss.blas import one_blas_thread
from nongauss.transforms.atrous import atrous, starlet_planes
from nongauss.transforms.bands import BOUNDARY_MODES, Band, centre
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
    "run_transforms",
    "starlet_planes",
]


@one_blas_thread()
def run_transforms(
    image: np.ndarray,
    sections: Mapping[str, Mapping[str, Any]],
    boundary: str = "mirror",
    names: Sequence[str] | None = None,
    mask: Any = None,
    workspace: Any = None,
) -> dict[str, list[Band]]:
    """Every registered transform of ``image``: {table name: its bands}, tables' order.

    ``sections`` is the config's ``transforms`` mapping (each transform's keyword
    arguments); ``names`` picks some table names (default: all). The à trous planes
    are made once and shared by the transforms that start from them (à trous and
    curvelets), when their numbers of scales agree. ``mask``, a
    :class:`~nongauss.masks.MaskRule`, goes to every transform (the map already filled).
    ``workspace`` (:mod:`nongauss.transforms.workspace`) goes to the transforms that take
    one: their bands are then views of its arrays, valid until its next use.
    """
    from nongauss.flatsky import check_map
    from nongauss.geometry import min_pixels_atrous
    from nongauss.registry import transform_instances

    instances = transform_instances(sections, names)
    sharing = [i for i in instances if i.transform.shares_planes]
    n_planes = {i.options.get("n_scales") for i in sharing}
    planes = None
    if len(sharing) > 1 and len(n_planes) == 1:
        (count,) = n_planes
        image = centre(check_map(image, min_shape=min_pixels_atrous(count)))
        planes = starlet_planes(image, count, boundary)
    bands = {}
    for instance in instances:
        extra = {"planes": planes} if instance.transform.shares_planes else {}
        if mask is not None:
            extra["mask"] = mask
        if workspace is not None and instance.transform.takes_workspace:
            extra["workspace"] = workspace
        bands[instance.table_name] = instance.transform.function(
            image, boundary=boundary, **instance.options, **extra
        )
    return bands
