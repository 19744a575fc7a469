"""What a telescope does to a sky: a Gaussian beam and white noise (beyond the paper).

Applied to a mixture D before its Gaussian twin is made, so that the twin carries
the same beam and noise spectrum (the twin keeps D's whole 2-D periodogram).
"""

from __future__ import annotations

import math

import numpy as np

from nongauss.flatsky import ell_modulus

__all__ = ["observe"]


def observe(
    image: np.ndarray,
    pixel_arcmin: float,
    beam_fwhm_arcmin: float,
    noise_uk_arcmin: float,
    rng: np.random.Generator | None = None,
) -> np.ndarray:
    """``image`` (μK) smoothed by a Gaussian beam of FWHM ``beam_fwhm_arcmin`` and with
    white noise of ``noise_uk_arcmin`` μK·arcmin added (σ per pixel = noise / pixel side).

    Zero beam and zero noise return the image unchanged. The beam is the flat-sky
    transfer function exp(−ℓ²σ_b²/2), σ_b = FWHM/sqrt(8 ln 2), on the periodic torus.
    """
    if beam_fwhm_arcmin < 0 or noise_uk_arcmin < 0:
        raise ValueError(
            f"beam FWHM and noise level must be >= 0, got {beam_fwhm_arcmin} and {noise_uk_arcmin}"
        )
    image = np.asarray(image, dtype=np.float64)
    observed = image
    if beam_fwhm_arcmin > 0:
        sigma = math.radians(beam_fwhm_arcmin / 60) / math.sqrt(8 * math.log(2))
        ell = ell_modulus(image.shape, pixel_arcmin)
        transfer = np.exp(-0.5 * (ell * sigma) ** 2)
        observed = np.fft.irfft2(np.fft.rfft2(image) * transfer, s=image.shape)
    if noise_uk_arcmin > 0:
        if rng is None:
            raise ValueError("noise needs a random generator (rng)")
        observed = observed + rng.standard_normal(image.shape) * (noise_uk_arcmin / pixel_arcmin)
    return observed
