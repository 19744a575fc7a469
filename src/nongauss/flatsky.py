"""Flat-sky geometry on the periodic torus: multipole grids and power spectra.

Conventions (docs/simulations.md): a map of N_0 × N_1 pixels of side
dx radians has the multipole grid ℓ = 2π·fftfreq(N, dx) along each axis; for a
map whose spectrum is C_ℓ, ⟨|FFT(T)_k|²⟩ = N_0·N_1·C(|ℓ_k|)/dx².
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import numpy as np

__all__ = [
    "band_average",
    "binned_power_spectrum",
    "check_map",
    "ell_modulus",
    "mean_band_power",
    "pixel_averaged_power",
    "pixel_radians",
    "pixel_window",
]


def pixel_radians(pixel_arcmin: float) -> float:
    """Pixel side in radians."""
    if not pixel_arcmin > 0:
        raise ValueError(f"pixel_arcmin must be > 0, got {pixel_arcmin!r}")
    return math.radians(pixel_arcmin / 60.0)


#: HEALPix's placeholder of unobserved pixels (healpy.UNSEEN).
HEALPIX_UNSEEN = -1.6375e30
#: The largest value that np.isclose(value, HEALPIX_UNSEEN, rtol=1e-6) can accept.
_UNSEEN_HIGHEST = HEALPIX_UNSEEN + 1e-8 + 1e-6 * abs(HEALPIX_UNSEEN)
#: The largest |pixel| analysed: the transforms' weighted sums (taps up to 6, FFTs) of
#: a pixel near float64's 1.8e308 overflow to inf and NaN bands; moments do not depend
#: on the unit, and maps scaled up to 1e305 were measured exact.
MAX_ABS_PIXEL = 1e300


def check_map(image: object, name: str = "image", min_shape: int = 1) -> np.ndarray:
    """Return ``image`` as a float64 2-D array, or raise a ValueError naming the problem.

    The one check of a map for the library and the command line: refuses masked arrays
    (their masked pixels would be analysed as if observed; :func:`nongauss.analyse_map`
    takes them apart first, :mod:`nongauss.masks`), arrays
    that are not 2-D, NaN or infinite pixels, pixels beyond ±``MAX_ABS_PIXEL``, HEALPix
    UNSEEN placeholders, and maps
    smaller than ``min_shape`` pixels along either axis.
    """
    if isinstance(image, np.ma.MaskedArray):
        masked = int(np.ma.count_masked(image))
        raise ValueError(
            f"{name} is a masked array ({masked} masked pixels): a transform needs every "
            "pixel; nongauss.analyse_map uses the mask (fills the masked pixels and keeps "
            "the coefficients they cannot reach), or give a transform mask=MaskRule(...)"
        )
    array = np.asarray(image)
    if array.ndim != 2:
        raise ValueError(f"{name} must be a 2-D array, got shape {array.shape}")
    if not np.issubdtype(array.dtype, np.number) or np.iscomplexobj(array):
        raise ValueError(f"{name} must hold real numbers, got dtype {array.dtype}")
    array = array.astype(np.float64, copy=False)
    # Two reductions, no temporaries, decide both checks for nearly every map (a NaN or
    # an infinity makes an extreme non-finite; UNSEEN pixels make the minimum ~-1.6e30):
    # the per-pixel tests run only when one of them may fail (an analysis checks its map
    # several times).
    lowest, highest = (float(array.min()), float(array.max())) if array.size else (0.0, 0.0)
    if not (np.isfinite(lowest) and np.isfinite(highest)):
        bad = int(np.count_nonzero(~np.isfinite(array)))
        raise ValueError(f"{name} has {bad} NaN or infinite pixels; fill or cut them")
    if max(-lowest, highest) > MAX_ABS_PIXEL:
        raise ValueError(
            f"{name} has pixels up to {max(-lowest, highest):.3g} in absolute value: "
            f"expected at most {MAX_ABS_PIXEL:.0e} (the transforms' sums would overflow); "
            "rescale the map, its kurtosis does not depend on the unit"
        )
    if lowest <= _UNSEEN_HIGHEST:
        unseen = np.isclose(array, HEALPIX_UNSEEN, rtol=1e-6)
        if unseen.any():
            raise ValueError(
                f"{name} has {int(unseen.sum())} HEALPix UNSEEN pixels (-1.6375e30); "
                "fill or cut the unobserved region first"
            )
    if min(array.shape) < min_shape:
        raise ValueError(
            f"{name} of shape {array.shape} is too small: expected at least "
            f"{min_shape} pixels along each axis"
        )
    return array


def ell_modulus(shape: tuple[int, int], pixel_arcmin: float, real: bool = True) -> np.ndarray:
    """|ℓ| on the FFT grid of a map of ``shape`` (``rfft2`` layout when ``real``)."""
    dx = pixel_radians(pixel_arcmin)
    ell_0 = 2 * np.pi * np.fft.fftfreq(shape[0], dx)
    ell_1 = 2 * np.pi * (np.fft.rfftfreq(shape[1], dx) if real else np.fft.fftfreq(shape[1], dx))
    return np.hypot(ell_0[:, None], ell_1[None, :])


def pixel_window(ell_0: np.ndarray, ell_1: np.ndarray, dx: float) -> np.ndarray:
    """Transfer function of averaging over a square pixel of side ``dx`` radians.

    sinc(ℓ_0·dx/2)·sinc(ℓ_1·dx/2), the Fourier transform of the pixel's box: every
    simulated component is a map of pixel averages (the paper's maps are pixel images,
    section 3), so every one carries this window.
    """
    return np.sinc(ell_0 * dx / (2 * np.pi)) * np.sinc(ell_1 * dx / (2 * np.pi))


def pixel_averaged_power(
    sky_power: Callable[[np.ndarray], np.ndarray],
    shape: tuple[int, int],
    pixel_arcmin: float,
    n_alias: int = 1,
    real: bool = True,
) -> np.ndarray:
    """Expected C on the FFT grid of a map of pixel averages of a sky of ``sky_power``.

    Sampling the pixel-averaged sky folds every multipole ℓ + 2π·n/dx onto ℓ (n an
    integer pair): the map's power is Σ_n C(|ℓ_n|)·W²(ℓ_n), W the :func:`pixel_window`,
    summed over |n_i| ≤ ``n_alias``. Exact for a Gaussian field and for Poisson-placed
    sources (independent modes add their power); ``⟨|FFT(T)_k|²⟩ = N_0 N_1 C_k / dx²``.
    """
    dx = pixel_radians(pixel_arcmin)
    ell_0 = 2 * np.pi * np.fft.fftfreq(shape[0], dx)
    ell_1 = 2 * np.pi * (np.fft.rfftfreq(shape[1], dx) if real else np.fft.fftfreq(shape[1], dx))
    period = 2 * np.pi / dx
    total = np.zeros((ell_0.size, ell_1.size))
    for shift_0 in range(-n_alias, n_alias + 1):  # a few alias images, not pixels
        aliased_0 = ell_0 + shift_0 * period
        for shift_1 in range(-n_alias, n_alias + 1):
            aliased_1 = ell_1 + shift_1 * period
            window = pixel_window(aliased_0[:, None], aliased_1[None, :], dx)
            total += sky_power(np.hypot(aliased_0[:, None], aliased_1[None, :])) * window**2
    return total


def band_average(
    power: np.ndarray, pixel_arcmin: float, bin_edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(ell_mean, mean power, n_modes)`` per bin of a full-plane (``fft2``) power array."""
    ell = ell_modulus(power.shape, pixel_arcmin, real=False)
    index = np.digitize(ell.ravel(), bin_edges) - 1
    valid = (index >= 0) & (index < len(bin_edges) - 1)
    n_bins = len(bin_edges) - 1
    counts = np.bincount(index[valid], minlength=n_bins).astype(float)
    sums = np.bincount(index[valid], weights=power.ravel()[valid], minlength=n_bins)
    ell_sums = np.bincount(index[valid], weights=ell.ravel()[valid], minlength=n_bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        return ell_sums / counts, sums / counts, counts


def binned_power_spectrum(
    image: np.ndarray, pixel_arcmin: float, bin_edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Band-averaged C_ℓ of a periodic map (μK² if the map is in μK).

    Returns ``(ell_mean, cl, n_modes)`` per bin ``[edge_i, edge_{i+1})``, where
    ``cl = ⟨|FFT(T)|²⟩·dx²/(N_0 N_1)`` over the full-plane modes in the bin and
    ``n_modes`` counts them (cosmic variance of a bin: C_ℓ·sqrt(2/n_modes),
    halved in n because T is real).
    """
    image = check_map(image)
    dx = pixel_radians(pixel_arcmin)
    power = np.abs(np.fft.fft2(image)) ** 2 * dx**2 / image.size
    return band_average(power, pixel_arcmin, bin_edges)


def mean_band_power(
    images: Iterable[np.ndarray], pixel_arcmin: float, bin_edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray, int]:
    """``(ell_mean, D_ℓ = ℓ(ℓ+1)C_ℓ/2π, n_maps)``: the band power of maps, averaged.

    One map at a time (a hundred 500² maps never sit in memory together).
    """
    total, ell, count = None, None, 0
    for image in images:
        ell, cl, _ = binned_power_spectrum(image, pixel_arcmin, bin_edges)
        total = cl if total is None else total + cl
        count += 1
    if count == 0:
        raise ValueError("mean_band_power needs at least one map")
    return ell, ell * (ell + 1) * total / count / (2 * np.pi), count
