"""Gaussian primary CMB on the periodic flat-sky torus (simulations.md §1)."""

from __future__ import annotations

import numpy as np

from nongauss.flatsky import ell_modulus, pixel_radians
from nongauss.sims.spectrum import CMBSpectrum

__all__ = ["expected_pixel_variance", "synthesise_cmb"]


def synthesise_cmb(
    spectrum: CMBSpectrum, n_pixels: int, pixel_arcmin: float, rng: np.random.Generator
) -> np.ndarray:
    """One Gaussian CMB map in μK (float64, ``n_pixels`` square, periodic).

    Unit white noise w is coloured in Fourier space: rfft2(w)·sqrt(C(|ℓ|))/dx,
    with the ℓ = 0 mode set to zero, so ⟨|FFT(T)_k|²⟩ = N²·C(ℓ_k)/dx².
    """
    dx = pixel_radians(pixel_arcmin)
    white = rng.standard_normal((n_pixels, n_pixels))
    amplitude = np.sqrt(spectrum.at(ell_modulus(white.shape, pixel_arcmin))) / dx
    amplitude[0, 0] = 0.0
    return np.fft.irfft2(np.fft.rfft2(white) * amplitude, s=white.shape)


def expected_pixel_variance(spectrum: CMBSpectrum, n_pixels: int, pixel_arcmin: float) -> float:
    """Σ_k C(ℓ_k)/(N·dx)²: the ensemble-mean pixel variance of :func:`synthesise_cmb`."""
    dx = pixel_radians(pixel_arcmin)
    cl = spectrum.at(ell_modulus((n_pixels, n_pixels), pixel_arcmin, real=False))
    cl[0, 0] = 0.0
    return float(cl.sum() / (n_pixels * dx) ** 2)
