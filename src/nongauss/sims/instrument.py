"""What a telescope does to a sky: a Gaussian beam and its noise (beyond the paper), and
the study's contaminants at the telescope's frequency (point sources, thermal SZ).

Applied to a mixture D before its Gaussian twin is made, so that the twin carries
the same beam and noise spectrum (the twin keeps D's whole 2-D periodogram).
"""

from __future__ import annotations

import math

import numpy as np

from nongauss.flatsky import ell_modulus
from nongauss.parameters import Settings
from nongauss.sims.ksz import ClusterModel, synthesise_tsz
from nongauss.sims.noise import Instrument, hits_of, instrument_of, synthesise_noise
from nongauss.sims.sources import synthesise_source_sky

__all__ = [
    "observe",
    "observe_study",
    "source_flux_cut_mjy",
    "study_instrument",
    "synthesise_study_sources",
    "synthesise_study_tsz",
]


def observe(
    image: np.ndarray,
    pixel_arcmin: float,
    beam_fwhm_arcmin: float,
    noise_uk_arcmin: float,
    rng: np.random.Generator | None = None,
    knee_ell: float = 0.0,
    knee_index: float = 0.0,
    hits: np.ndarray | None = None,
) -> np.ndarray:
    """``image`` (μK) smoothed by a Gaussian beam of FWHM ``beam_fwhm_arcmin`` and with
    noise of ``noise_uk_arcmin`` μK·arcmin added (σ per pixel = noise / pixel side):
    white, or with the atmosphere's 1/f (``knee_ell``, ``knee_index``) and a depth map
    ``hits`` (:func:`nongauss.sims.noise.synthesise_noise`).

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
        if image.shape[0] != image.shape[1]:
            raise ValueError(f"noise needs a square map, got {image.shape}")
        observed = observed + synthesise_noise(
            image.shape[0], pixel_arcmin, noise_uk_arcmin, rng, knee_ell, knee_index, hits
        )
    return observed


def study_instrument(settings: Settings) -> Instrument:
    """The study's instrument: its ``instrument`` section's preset or keys."""
    return instrument_of(settings.config.get("instrument", {}))


def source_flux_cut_mjy(settings: Settings) -> float | None:
    """The study's source flux cut (mJy): ``sources.flux_cut_mjy``, else the
    instrument preset's, else None (no source is masked)."""
    if settings.sources.flux_cut_mjy is not None:
        return settings.sources.flux_cut_mjy
    return study_instrument(settings).flux_cut_mjy


def synthesise_study_sources(
    settings: Settings, rng: np.random.Generator, below_cut_only: bool = False
) -> tuple[np.ndarray, np.ndarray | None]:
    """The study's point-source map (μK) and the pixels its bright-source holes leave
    observed (None: no cut), at the instrument's frequency; holes of
    ``sources.hole_radius_beams`` beam FWHMs (:func:`synthesise_source_sky`)."""
    instrument = study_instrument(settings)
    return synthesise_source_sky(
        settings.sources,
        instrument.frequency_ghz,
        source_flux_cut_mjy(settings),
        settings.sources.hole_radius_beams * instrument.beam_fwhm_arcmin,
        settings.map.n_pixels,
        settings.map.pixel_arcmin,
        settings.cosmology.t_cmb,
        rng,
        below_cut_only,
    )


def synthesise_study_tsz(
    settings: Settings, ksz_rng: np.random.Generator, model: ClusterModel | None = None
) -> np.ndarray:
    """The study's thermal SZ residual (μK, ``tsz.residual`` of it) of the clusters
    that ``ksz_rng`` (a KSZ map's generator) draws, at the instrument's frequency."""
    return synthesise_tsz(
        settings.cosmology,
        settings.ksz,
        settings.map.n_pixels,
        settings.map.pixel_arcmin,
        ksz_rng,
        settings.tsz_residual,
        study_instrument(settings).frequency_ghz,
        model,
    )


def observe_study(
    image: np.ndarray, settings: Settings, rng: np.random.Generator | None
) -> np.ndarray:
    """``image`` seen by the study's instrument: its beam, then its noise (white, 1/f,
    depth map) drawn from ``rng``."""
    section = settings.config.get("instrument", {})
    instrument = study_instrument(settings)
    return observe(
        image,
        settings.map.pixel_arcmin,
        instrument.beam_fwhm_arcmin,
        instrument.noise_uk_arcmin,
        rng,
        instrument.knee_ell,
        instrument.knee_index,
        hits_of(section, settings.map.n_pixels),
    )
