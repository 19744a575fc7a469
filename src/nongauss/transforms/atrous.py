"""Isotropic undecimated "à trous" wavelet (starlet), docs/transforms.md.

Kernel h = [1, 4, 6, 4, 1]/16, separable (axis 1 then axis 0), with holes:
at step j the taps sit at offsets 0, ±2^j, ±2·2^j. c_0 = image,
c_{j+1} = h_j * c_j, w_{j+1} = c_j − c_{j+1}; Σ_j w_j + c_J = image exactly.
Border rule: at scale j a frame of 2^j pixels is left out of the statistics.
"""

from __future__ import annotations

import numpy as np

from nongauss.flatsky import check_map
from nongauss.geometry import min_pixels_atrous
from nongauss.masks import MaskRule
from nongauss.transforms.bands import Band, border_frame, centre, check_boundary, kept_band, pad

__all__ = ["atrous", "starlet_planes", "valid_planes"]

_KERNEL = np.array([1.0, 4.0, 6.0, 4.0, 1.0]) / 16.0


def _smooth_axis(plane: np.ndarray, step: int, boundary: str, axis: int) -> np.ndarray:
    padded = pad(plane, 2 * step, boundary, axis)
    length = plane.shape[axis]
    out = np.zeros_like(plane)
    for tap, weight in enumerate(_KERNEL):  # five taps, each a whole-array shift
        start = tap * step
        window = [slice(None)] * plane.ndim
        window[axis] = slice(start, start + length)
        out += weight * padded[tuple(window)]
    return out


def starlet_planes(
    image: np.ndarray, n_scales: int = 5, boundary: str = "mirror"
) -> list[np.ndarray]:
    """The ``n_scales`` detail planes w_1..w_J followed by the coarse plane c_J.

    Every plane has the image's shape; they sum to the image.
    """
    image = check_map(image)
    check_boundary(boundary)
    if n_scales < 1:
        raise ValueError(f"n_scales must be >= 1, got {n_scales}")
    planes = []
    smooth = image
    for j in range(n_scales):
        step = 2**j
        coarser = _smooth_axis(_smooth_axis(smooth, step, boundary, axis=1), step, boundary, axis=0)
        planes.append(smooth - coarser)
        smooth = coarser
    planes.append(smooth)
    return planes


def atrous(
    image: np.ndarray,
    n_scales: int = 5,
    boundary: str = "mirror",
    planes: list[np.ndarray] | None = None,
    mask: MaskRule | None = None,
) -> list[Band]:
    """À trous wavelet bands "1".."J", each without its border frame of 2^j pixels.

    Parameters
    ----------
    image : 2-D array (any shape large enough for the frames)
    n_scales : number of detail bands J (paper: 5); the coarse plane is not returned
    boundary : "mirror" (default), "edge" or "periodic"
    planes : ``starlet_planes(image, n_scales, boundary)`` if already at hand (the
        curvelet transform starts from the same planes)
    mask : a :class:`~nongauss.masks.MaskRule` (the map already filled): scale j keeps
        the coefficients whose smoothing kernel c_j puts at most ``max_masked_weight``
        of its weight on masked pixels (w_j's support is c_j's)
    """
    image = centre(check_map(image, min_shape=min_pixels_atrous(n_scales)))
    if planes is None:
        planes = starlet_planes(image, n_scales, boundary)
    if mask is None:
        return [
            Band(label=str(j), coefficients=border_frame(plane, 2**j))
            for j, plane in enumerate(planes[:-1], start=1)
        ]
    valid = valid_planes(mask, n_scales, boundary)
    return [
        kept_band(str(j), border_frame(plane, 2**j), border_frame(valid[j - 1], 2**j) > 0.5)
        for j, plane in enumerate(planes[:-1], start=1)
    ]


def valid_planes(mask: MaskRule, n_scales: int, boundary: str = "mirror") -> list[np.ndarray]:
    """Per starlet scale j, the pixels whose w_j the masked pixels cannot reach: the share
    of c_j's smoothing kernel (w_j's support is c_j's) on masked pixels is at most
    ``mask.max_masked_weight``; booleans of the map's shape."""
    valid, reach = [], mask.masked
    for j in range(n_scales):
        step = 2**j
        reach = _smooth_axis(_smooth_axis(reach, step, boundary, axis=1), step, boundary, axis=0)
        valid.append(reach <= mask.max_masked_weight)  # exactly 0 where nothing reaches
    return valid
