"""First-generation curvelet transform (paper §2.4, docs/transforms.md).

The starlet splits the image into J detail planes (the coarse plane is not
processed); plane j goes through the local ridgelet transform with blocks of
B_min·2^floor(j/2) pixels, made odd as in the reference code (17, 33, 33, 65, 65
for B_min = 16), with its own MAD renormalisation. Band "j,r" holds ridgelet
scale r (1 finest, the ridgelet coarse scale included) of plane j.

Gaussian fields: the curvelet bands of a Gaussian random field carry a positive
kurtosis offset of the algorithm's own at the coarse planes (the paper's CMB-only
Table A1 has K ≈ 0.26 at j = 4, 5); ``tests/transforms/test_curvelet.py`` pins
the measured value. It is why the study normalises by Gaussian twins.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from nongauss.blas import one_blas_thread
from nongauss.flatsky import check_map
from nongauss.geometry import curvelet_block_sizes
from nongauss.masks import MaskRule
from nongauss.transforms.atrous import starlet_planes, valid_planes
from nongauss.transforms.bands import Band, centre, working_copy
from nongauss.transforms.ridgelet import (
    WORKING_DTYPE,
    block_grid,
    interior_band,
    local_ridgelet_scales,
    observed_blocks,
)
from nongauss.transforms.workspace import Workspace

__all__ = ["curvelet", "curvelet_block_sizes"]


@one_blas_thread()
def curvelet(
    image: np.ndarray,
    n_scales: int = 5,
    min_block_size: int = 16,
    overlap: bool = True,
    boundary: str = "mirror",
    normalise: bool = True,
    exclude_border: bool = True,
    planes: list[np.ndarray] | None = None,
    mask: MaskRule | None = None,
    workspace: Workspace | None = None,
) -> list[Band]:
    """Curvelet bands "j,r" in the paper's order (3, 4, 4, 4, 4 of them for J = 5).

    Parameters are those of :func:`nongauss.transforms.ridgelet`, with ``n_scales``
    starlet detail planes and ``min_block_size`` B_min; ``planes`` is
    ``starlet_planes(image, n_scales, boundary)`` if already at hand; ``mask`` as for
    ridgelets, block by block at each scale's block size, a pixel of plane j counting as
    observed when the masked pixels cannot reach it
    (:func:`~nongauss.transforms.atrous.valid_planes`); ``workspace`` as for ridgelets
    (the bands are views of its arrays, valid until its next use).

    >>> import numpy as np
    >>> bands = curvelet(np.random.default_rng(1).standard_normal((256, 256)))
    >>> len(bands), bands[0].label
    (19, '1,1')
    """
    image = centre(check_map(image))
    sizes = curvelet_block_sizes(n_scales, min_block_size)
    for size in sizes:  # refuse a too-small map before any work
        block_grid(image.shape, size, overlap)
    if planes is None:
        planes = starlet_planes(image, n_scales, boundary)
    valid = None if mask is None else valid_planes(mask, n_scales, boundary)
    bands = []
    for j, (plane, size) in enumerate(zip(planes[:-1], sizes, strict=True), start=1):
        keep = None
        if mask is not None:  # a block counts when no pixel of its plane sees the mask
            seen = replace(mask, observed=valid[j - 1])
            keep = observed_blocks(seen, image.shape, size, overlap, boundary)
        working, unit = working_copy(plane, WORKING_DTYPE)
        scales, _ = local_ridgelet_scales(
            working,
            size,
            overlap,
            boundary,
            normalise,
            dtype=working.dtype.type,  # the working copy's precision, decided once
            keep=keep,
            workspace=workspace,
            name=f"curvelet plane {j} coefficients",
        )
        unit = 1.0 if normalise else unit  # MAD-normalised coefficients have no unit
        bands += [
            interior_band(f"{j},{r}", scale, exclude_border, unit, keep)
            for r, scale in enumerate(scales, start=1)
        ]
    return bands
