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
from nongauss.transforms.bands import Band, border_frame, centre, check_boundary, kept_band

__all__ = ["atrous", "starlet_planes", "valid_planes"]


def _taps(padded: np.ndarray, step: int, axis: int) -> np.ndarray:
    """h = [1, 4, 6, 4, 1]/16 with taps ``step`` apart along ``axis`` of an array padded
    by 2·step there: symmetric, so the outer and the inner pairs are added first (three
    products, not five, and no zero-filled accumulator)."""
    length = padded.shape[axis] - 4 * step

    def tap(k: int) -> np.ndarray:
        window = [slice(None)] * padded.ndim
        window[axis] = slice(k * step, k * step + length)
        return padded[tuple(window)]

    out = np.add(tap(0), tap(4))
    pair = np.add(tap(1), tap(3))
    pair *= 4.0
    out += pair
    np.multiply(tap(2), 6.0, out=pair)
    out += pair
    out *= 1.0 / 16.0  # exact: a power of two
    return out


def _smooth(plane: np.ndarray, step: int, boundary: str) -> np.ndarray:
    """c_{j+1} from c_j: the separable kernel along axis 1, then axis 0 (step 2^j).

    One pad of both axes: padding commutes with filtering the other axis (each padded
    row is a copy of a row, for every boundary mode), so the rows padded along axis 0
    are smoothed along axis 1 with the others.
    """
    padded = np.pad(plane, 2 * step, mode=check_boundary(boundary))
    return _taps(_taps(padded, step, axis=1), step, axis=0)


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
        coarser = _smooth(smooth, step, boundary)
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

    >>> import numpy as np
    >>> [band.label for band in atrous(np.random.default_rng(1).standard_normal((256, 256)))]
    ['1', '2', '3', '4', '5']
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
        reach = _smooth(reach, step, boundary)
        valid.append(reach <= mask.max_masked_weight)  # exactly 0 where nothing reaches
    return valid
