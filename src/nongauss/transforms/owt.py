"""Decimated bi-orthogonal 7/9 wavelet transform (OWT), docs/transforms.md.

Default wavelet ``rbio4.4`` (analysis low-pass of 7 taps, the reference "7/9"
bank). Each level filters along axis 1 then axis 0 and recurses on the low-low
band; the bands are cropped to the reference sizes (low-pass ceil(n/2), high-pass
floor(n/2) samples), so that the next level extends the cropped band as the
reference code does. Bands "j,d": d = 1 high-pass along axis 1 (horizontal),
d = 2 high-pass along axis 0 (vertical), d = 3 diagonal. Border rule: drop the
coefficients closer than 3 to any edge of the band.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np

from nongauss.flatsky import check_map
from nongauss.geometry import OWT_BORDER, min_pixels_owt
from nongauss.masks import MaskRule
from nongauss.transforms.bands import Band, border_frame, centre, check_boundary, kept_band

__all__ = ["check_wavelet", "owt", "owt_bands", "owt_reach"]

_PYWT_MODES = {"mirror": "reflect", "edge": "constant", "periodic": "periodization"}


@cache
def _leading_extra(name: str) -> int:
    """How many extra leading coefficients pywt's non-periodic modes keep for ``name``.

    Measured once against 'periodization' on a random signal (2 for rbio4.4): the
    reference's first coefficient is pywt's coefficient of that index.
    """
    import pywt

    signal = np.random.default_rng(0).standard_normal(64)
    reference = pywt.dwt(signal, name, mode="periodization")[0]
    extended = pywt.dwt(signal, name, mode="reflect")[0]
    interior = np.arange(12, 20)
    for shift in range(extended.size - reference.size + 1):
        if np.allclose(extended[shift + interior], reference[interior]):
            return shift
    raise ValueError(
        f"wavelet {name!r}: its coefficients cannot be aligned with the reference's "
        "positions (pywt downsamples it at another phase in its non-periodic modes than "
        "in 'periodization'): expected a wavelet such as rbio4.4, bior4.4, haar or db3"
    )


def check_wavelet(name: str):
    """The pywt wavelet ``name``, or a ValueError saying why it cannot serve the OWT."""
    import pywt

    try:
        basis = pywt.Wavelet(name)
    except ValueError:
        raise ValueError(f"unknown wavelet {name!r}: see pywt.wavelist(kind='discrete')") from None
    _leading_extra(basis.name)
    return basis


def _dwt_axis(
    data: np.ndarray, wavelet, mode: str, axis: int, name: str | None = None
) -> tuple[np.ndarray, np.ndarray]:
    import pywt

    n = data.shape[axis]
    low, high = pywt.dwt(data, wavelet, mode=mode, axis=axis)
    start = 0 if mode == "periodization" else _leading_extra(name or wavelet.name)
    low = np.take(low, np.arange(start, start + math.ceil(n / 2)), axis=axis)
    high = np.take(high, np.arange(start, start + n // 2), axis=axis)
    return low, high


def owt_bands(
    image: np.ndarray, n_scales: int = 5, wavelet: str = "rbio4.4", boundary: str = "mirror"
) -> list[dict[int, np.ndarray]]:
    """Per level j = 1..J the detail planes {1: d1, 2: d2, 3: d3}, before the border rule."""

    image = check_map(image)
    check_boundary(boundary)
    return _cascade(image, check_wavelet(wavelet), _PYWT_MODES[boundary], n_scales, None)


def _cascade(image, basis, mode: str, n_scales: int, name: str | None):
    levels = []
    approximation = image
    for _ in range(n_scales):  # one iteration per level
        low_1, high_1 = _dwt_axis(approximation, basis, mode, axis=1, name=name)
        low_low, low_high = _dwt_axis(low_1, basis, mode, axis=0, name=name)
        high_low, high_high = _dwt_axis(high_1, basis, mode, axis=0, name=name)
        levels.append({1: high_low, 2: low_high, 3: high_high})
        approximation = low_low
    return levels


def owt_reach(
    masked: np.ndarray, n_scales: int = 5, wavelet: str = "rbio4.4", boundary: str = "mirror"
) -> list[dict[int, np.ndarray]]:
    """Per level and direction, the share of each coefficient's filter weight that falls
    on masked pixels (``masked``: 1 masked, 0 observed): the same cascade with each
    filter's absolute values, normalised to unit sum."""
    import pywt

    basis = check_wavelet(wavelet)
    bank = [np.abs(np.asarray(f, dtype=np.float64)) for f in basis.filter_bank]
    bank = [f / f.sum() for f in bank]
    weights = pywt.Wavelet(f"{basis.name}-weights", filter_bank=bank)
    return _cascade(masked, weights, _PYWT_MODES[boundary], n_scales, basis.name)


def owt(
    image: np.ndarray,
    n_scales: int = 5,
    wavelet: str = "rbio4.4",
    boundary: str = "mirror",
    mask: MaskRule | None = None,
) -> list[Band]:
    """OWT bands "1,1" … "J,3" without the 3 coefficients nearest each band edge.

    Parameters
    ----------
    image : 2-D array, any shape with at least 7 coefficients per axis at level J
    n_scales : number of levels J (paper: 5)
    wavelet : a PyWavelets discrete wavelet (default ``rbio4.4``, the reference 7/9)
    boundary : "mirror" (pywt 'reflect', default), "edge" ('constant') or "periodic"
    mask : a :class:`~nongauss.masks.MaskRule` (the map already filled): each band keeps
        the coefficients with at most ``max_masked_weight`` of their filters' weight on
        masked pixels (:func:`owt_reach`)

    >>> import numpy as np
    >>> bands = owt(np.random.default_rng(1).standard_normal((256, 256)))
    >>> len(bands), [band.label for band in bands[:4]]
    (15, ['1,1', '1,2', '1,3', '2,1'])
    """
    image = centre(check_map(image))
    if n_scales < 1:
        raise ValueError(f"n_scales must be >= 1, got {n_scales}")
    if min(image.shape) < min_pixels_owt(n_scales):
        raise ValueError(
            f"image of shape {image.shape} is too small for {n_scales} OWT levels: "
            f"expected at least {min_pixels_owt(n_scales)} pixels along each axis"
        )
    levels = owt_bands(image, n_scales, wavelet, boundary)
    if mask is None:
        return [
            Band(label=f"{j},{d}", coefficients=border_frame(plane, OWT_BORDER))
            for j, level in enumerate(levels, start=1)
            for d, plane in level.items()
        ]
    reach = owt_reach(mask.masked, n_scales, wavelet, boundary)
    return [
        kept_band(
            f"{j},{d}",
            border_frame(plane, OWT_BORDER),
            border_frame(reach[j - 1][d], OWT_BORDER) <= mask.max_masked_weight,
        )
        for j, level in enumerate(levels, start=1)
        for d, plane in level.items()
    ]
