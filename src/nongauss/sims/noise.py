"""A telescope's noise: white noise of a depth map and atmospheric 1/f, and the
instrument presets (docs/simulations.md, "Noise" and "Instruments").

Beyond the paper. The noise's power spectrum at the mean depth is
N_ℓ = N_white·(1 + (ℓ_knee/ℓ)^α_knee), N_white = (noise level in μK·rad)²; a map is
unit white noise coloured by sqrt(N_ℓ/N_white) in Fourier space and scaled by the
pixel's σ = noise/pixel side. A depth (hit-count) map h modulates it pixel by pixel:
noise × sqrt(h̄/h), so the local variance goes as 1/h and the level given is that at
the mean depth h̄. The presets (package data ``data/instruments.yaml``) cite their
sources.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cache
from importlib import resources

import numpy as np

from nongauss.flatsky import ell_modulus
from nongauss.sims.sources import jansky_per_kelvin, poisson_power

__all__ = [
    "HIT_PATTERNS",
    "Instrument",
    "hits_of",
    "instrument_of",
    "instrument_names",
    "instrument_preset",
    "noise_power",
    "detection_flux_cut_mjy",
    "point_source_threshold_mjy",
    "smooth_hits",
    "synthesise_noise",
]

#: The depth maps made without a file.
HIT_PATTERNS: tuple[str, ...] = ("uniform", "smooth")


@dataclass(frozen=True)
class Instrument:
    """A telescope at one frequency (the keys of ``data/instruments.yaml``)."""

    name: str
    title: str
    reference: str
    beam_fwhm_arcmin: float
    noise_uk_arcmin: float
    knee_ell: float
    knee_index: float
    #: The survey's area and flux cut: None for an instrument given by its keys alone.
    area_deg2: float | None
    flux_cut_mjy: float | None
    frequency_ghz: float

    @property
    def is_noiseless(self) -> bool:
        return self.beam_fwhm_arcmin == 0 and self.noise_uk_arcmin == 0

    def __post_init__(self) -> None:
        for key in ("beam_fwhm_arcmin", "noise_uk_arcmin", "knee_ell", "knee_index"):
            if not getattr(self, key) >= 0:
                raise ValueError(f"instrument {self.name!r}: {key} must be >= 0")
        for key in ("area_deg2", "flux_cut_mjy"):
            value = getattr(self, key)
            if value is not None and not value > 0:
                raise ValueError(f"instrument {self.name!r}: {key} must be > 0 or None")


@cache
def _presets() -> dict[str, Instrument]:
    import yaml

    text = resources.files("nongauss").joinpath("data/instruments.yaml").read_text()
    names = {f.name for f in fields(Instrument)}
    presets = {}
    for name, entry in yaml.safe_load(text).items():
        presets[name] = Instrument(name=name, **{k: v for k, v in entry.items() if k in names})
    return presets


def instrument_names() -> list[str]:
    """The names of the instrument presets."""
    return list(_presets())


def instrument_preset(name: str) -> Instrument:
    """The preset ``name``; an unknown name is refused with the list of known ones."""
    presets = _presets()
    if name not in presets:
        raise ValueError(f"unknown instrument {name!r}: expected one of {list(presets)}")
    return presets[name]


def instrument_of(section: dict) -> Instrument:
    """The instrument of a config's ``instrument`` section: its preset, or the keys
    (beam, noise, knee, frequency) as an instrument named "custom", without area or
    flux cut."""
    if section.get("preset"):
        return instrument_preset(section["preset"])
    return Instrument(
        name="custom",
        title="the config's beam and noise",
        reference="",
        beam_fwhm_arcmin=float(section.get("beam_fwhm_arcmin", 0.0)),
        noise_uk_arcmin=float(section.get("noise_uk_arcmin", 0.0)),
        knee_ell=float(section.get("knee_ell", 0.0)),
        knee_index=float(section.get("knee_index", 0.0)),
        area_deg2=None,
        flux_cut_mjy=None,
        frequency_ghz=float(section.get("frequency_ghz", 150.0)),
    )


def hits_of(section: dict, n_pixels: int) -> np.ndarray | None:
    """The depth map of an ``instrument`` section: None (uniform), the smooth pattern,
    or the .npy file it names, checked (:func:`check_hits`)."""
    hits = section.get("hits", "uniform")
    if hits == "uniform":
        return None
    if hits == "smooth":
        return smooth_hits(n_pixels)
    return check_hits(np.load(hits, allow_pickle=False), (n_pixels, n_pixels), hits)


def noise_power(
    ell: np.ndarray, noise_uk_arcmin: float, knee_ell: float = 0.0, knee_index: float = 0.0
) -> np.ndarray:
    """N_ℓ (μK²) = N_white·(1 + (ℓ_knee/ℓ)^α), N_white = (noise·arcmin in radians)²; at
    ℓ = 0 the white level alone."""
    ell = np.asarray(ell, dtype=np.float64)
    white = (noise_uk_arcmin * math.radians(1 / 60)) ** 2
    if knee_ell <= 0 or knee_index <= 0:
        return np.full(ell.shape, white)
    with np.errstate(divide="ignore"):
        atmosphere = np.where(ell > 0, (knee_ell / np.where(ell > 0, ell, 1.0)) ** knee_index, 0.0)
    return white * (1 + atmosphere)


def smooth_hits(n_pixels: int) -> np.ndarray:
    """A smooth depth map: deepest at the centre, a tenth of it in the corners
    ((1 + cos πu)(1 + cos πv)/4 · 0.9 + 0.1, u and v from −1 to 1 across the map)."""
    u = np.linspace(-1, 1, n_pixels)
    profile = (1 + np.cos(np.pi * u)) / 2
    return 0.9 * profile[:, None] * profile[None, :] + 0.1


def check_hits(hits: np.ndarray, shape: tuple[int, int], name: str = "hits") -> np.ndarray:
    """``hits`` as float64 of ``shape``, finite and > 0 everywhere, else a ValueError
    naming what is wrong."""
    array = np.asarray(hits, dtype=np.float64)
    if array.shape != tuple(shape):
        raise ValueError(f"{name}: a depth map of shape {tuple(shape)} expected, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: the depth map has NaN or infinite pixels")
    if not np.all(array > 0):
        raise ValueError(
            f"{name}: the depth map has {int(np.sum(array <= 0))} pixels <= 0 (no hits): "
            "mask them instead"
        )
    return array


def synthesise_noise(
    n_pixels: int,
    pixel_arcmin: float,
    noise_uk_arcmin: float,
    rng: np.random.Generator,
    knee_ell: float = 0.0,
    knee_index: float = 0.0,
    hits: np.ndarray | None = None,
) -> np.ndarray:
    """One noise map (μK): N_ℓ of :func:`noise_power` at the mean depth, modulated by
    the depth map ``hits`` (variance ∝ 1/hits; None: uniform)."""
    sigma = noise_uk_arcmin / pixel_arcmin
    white = rng.standard_normal((n_pixels, n_pixels)) * sigma
    if knee_ell > 0 and knee_index > 0:
        ell = ell_modulus(white.shape, pixel_arcmin)
        colour = np.sqrt(noise_power(ell, 1.0, knee_ell, knee_index) / noise_power(ell, 1.0)[0, 0])
        white = np.fft.irfft2(np.fft.rfft2(white) * colour, s=white.shape)
    if hits is not None:
        depth = check_hits(hits, white.shape)
        white = white * np.sqrt(depth.mean() / depth)
    return white


def point_source_threshold_mjy(
    instrument: Instrument,
    cmb_power,
    t_cmb: float = 2.7255,
    significance: float = 5.0,
    lmax: int = 20_000,
    confusion_power: float = 0.0,
) -> float:
    """``significance`` × the flux noise (mJy) of the matched filter for a point source
    seen by ``instrument`` on a sky of spectrum ``cmb_power`` (a function of ℓ, μK²)
    plus the flat ``confusion_power`` (μK²) of the fainter sources:
    σ_S = dB/dT·[∫ ℓ dℓ/2π · B_ℓ²/((C_ℓ + C_conf) B_ℓ² + N_ℓ)]^(−1/2)."""
    ell = np.arange(2, lmax + 1, dtype=np.float64)
    sigma_beam = math.radians(instrument.beam_fwhm_arcmin / 60) / math.sqrt(8 * math.log(2))
    beam = np.exp(-0.5 * (ell * sigma_beam) ** 2)
    noise = noise_power(ell, instrument.noise_uk_arcmin, instrument.knee_ell, instrument.knee_index)
    information = np.sum(
        ell / (2 * np.pi) * beam**2 / ((cmb_power(ell) + confusion_power) * beam**2 + noise)
    )
    sigma_kelvin_sr = 1e-6 / math.sqrt(information)
    return significance * sigma_kelvin_sr * jansky_per_kelvin(instrument.frequency_ghz, t_cmb) * 1e3


def detection_flux_cut_mjy(
    instrument: Instrument, cmb_power, counts, t_cmb: float = 2.7255, significance: float = 5.0
) -> float:
    """The self-consistent ``significance``-σ detection threshold (mJy): the matched
    filter's (:func:`point_source_threshold_mjy`) with the confusion power of the sources
    of ``counts`` (a list of :class:`~nongauss.sims.sources.SourceCounts`) below the
    threshold itself, found by fixed-point iteration (it converges in a few steps)."""
    cut = point_source_threshold_mjy(instrument, cmb_power, t_cmb, significance)
    for _ in range(50):
        confusion = poisson_power(counts, cut * 1e-3, instrument.frequency_ghz, t_cmb)
        new = point_source_threshold_mjy(
            instrument, cmb_power, t_cmb, significance, confusion_power=confusion
        )
        if abs(new - cut) < 1e-4 * cut:
            return new
        cut = new
    return cut
