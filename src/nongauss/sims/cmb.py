"""Gaussian primary CMB on the periodic flat-sky torus (docs/simulations.md).

Every component of the study is a map of pixel averages (the KSZ and the strings are
integrated over each pixel), so the CMB is too: its Fourier amplitudes carry the
pixel window and the power folded in from beyond the Nyquist multipole
(:func:`nongauss.flatsky.pixel_averaged_power`). Sampled at pixel centres instead,
it was ~29 % too strong against the KSZ in the OWT's diagonal band.
"""

from __future__ import annotations

import numpy as np

from nongauss.flatsky import pixel_averaged_power, pixel_radians
from nongauss.sims.spectrum import CMBSpectrum

__all__ = ["expected_pixel_variance", "pixel_averaged_cmb_power", "synthesise_cmb"]


def pixel_averaged_cmb_power(
    spectrum: CMBSpectrum, shape: tuple[int, int], pixel_arcmin: float, real: bool = True
) -> np.ndarray:
    """Expected C (μK²) of each FFT mode of a pixel-averaged CMB map; 0 at ℓ = 0.

    C(ℓ) is zero above the spectrum's lmax, so one alias image per axis suffices
    while lmax < 3·(Nyquist multipole).
    """
    power = pixel_averaged_power(spectrum.at, shape, pixel_arcmin, n_alias=1, real=real)
    power[0, 0] = 0.0
    return power


def synthesise_cmb(
    spectrum: CMBSpectrum, n_pixels: int, pixel_arcmin: float, rng: np.random.Generator
) -> np.ndarray:
    """One Gaussian CMB map of pixel averages in μK (float64, ``n_pixels`` square, periodic).

    Unit white noise w is coloured in Fourier space: rfft2(w)·sqrt(C_k)/dx with C_k
    from :func:`pixel_averaged_cmb_power` (zero at ℓ = 0), so ⟨|FFT(T)_k|²⟩ = N²·C_k/dx².
    """
    dx = pixel_radians(pixel_arcmin)
    white = rng.standard_normal((n_pixels, n_pixels))
    amplitude = np.sqrt(pixel_averaged_cmb_power(spectrum, white.shape, pixel_arcmin)) / dx
    return np.fft.irfft2(np.fft.rfft2(white) * amplitude, s=white.shape)


def expected_pixel_variance(spectrum: CMBSpectrum, n_pixels: int, pixel_arcmin: float) -> float:
    """Σ_k C_k/(N·dx)²: the ensemble-mean pixel variance of :func:`synthesise_cmb`."""
    dx = pixel_radians(pixel_arcmin)
    power = pixel_averaged_cmb_power(spectrum, (n_pixels, n_pixels), pixel_arcmin, real=False)
    return float(power.sum() / (n_pixels * dx) ** 2)
