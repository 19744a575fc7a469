"""The null a real map obeys: simulated string-free skies as a survey sees them
(docs/simulations.md, "A null without strings").

Beyond the paper, whose Gaussian twins keep a map's power spectrum but none of the
non-Gaussianity that lensing, point sources and the SZ effects bring (Aghanim et al.
2003; MacCrann et al. 2024). A :class:`NullSky` is a recipe: the lensed CMB, the KSZ,
the point sources below the survey's flux cut (those above are in the map's own mask),
optionally a thermal SZ residual, then the instrument's beam and noise. Null map i of
a recipe is drawn from the "null" stream, keyed on (component, i): the same for every
number of processes, and never one of the study's own realisations.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

import numpy as np

from nongauss.config import config_digest, sections_used
from nongauss.registry import COMPONENTS
from nongauss.seeds import STREAM_CODES, generator, stream_codes
from nongauss.settings import Settings, settings_from_config
from nongauss.sims.instrument import (
    observe_study,
    source_flux_cut_mjy,
    study_instrument,
    synthesise_study_sources,
    synthesise_study_tsz,
)
from nongauss.sims.ksz import cluster_model, map_solid_angle
from nongauss.sims.lensing import cached_lensing_spectra
from nongauss.sims.noise import instrument_preset

__all__ = [
    "MIN_NULL_SIMULATIONS",
    "NullSimulations",
    "NullSky",
    "null_noise_generator",
    "null_sky",
    "null_sky_map",
    "simulate_null_map",
]

#: Fewer simulations leave a band's null scatter known to worse than ±16 %.
MIN_NULL_SIMULATIONS = 20


@dataclass(frozen=True)
class NullSky:
    """What each null simulation holds, with the settings that draw it (``settings``:
    the map's geometry, the transforms and these components' sections)."""

    settings: Settings
    lensed: bool = True
    ksz: bool = True
    sources: bool = True
    tsz_residual: float = 0.0

    def describe(self) -> str:
        """The recipe in words, e.g. "lensed CMB + KSZ + sources below 4.7 mJy + SO LAT
        noise and beam"."""
        parts = ["lensed CMB" if self.lensed else "unlensed CMB"]
        if self.ksz:
            parts.append("KSZ")
        if self.sources:
            cut = source_flux_cut_mjy(self.settings)
            parts.append("all sources" if cut is None else f"sources below {cut:g} mJy")
        if self.tsz_residual > 0:
            parts.append(f"{self.tsz_residual:g} of the tSZ")
        instrument = study_instrument(self.settings)
        if instrument.is_noiseless:
            parts.append("no beam nor noise")
        else:
            knee = f", ℓ_knee {instrument.knee_ell:g}" if instrument.knee_ell > 0 else ""
            parts.append(
                f"{instrument.title} (beam {instrument.beam_fwhm_arcmin:g}′, "
                f"{instrument.noise_uk_arcmin:g} μK·arcmin{knee})"
            )
        return " + ".join(parts)


@dataclass(frozen=True)
class NullSimulations:
    """``count`` null maps of ``sky`` (:func:`simulate_null_map` of 0 … count − 1), for
    :func:`nongauss.analysis.analyse_against_null`.

    >>> from nongauss.settings import settings_from_config
    >>> sky = null_sky(settings_from_config({"map": {"n_pixels": 64}}, check_map_size=False))
    >>> NullSimulations(sky, 20).count
    20
    """

    sky: NullSky
    count: int

    def __post_init__(self) -> None:
        if int(self.count) != self.count or self.count < 3:
            raise ValueError(f"a null ensemble needs at least 3 maps, got {self.count!r}")


def null_sky(
    settings: Settings,
    instrument: str | None = None,
    sources: bool | None = None,
    tsz_residual: float = 0.0,
    n_pixels: int | None = None,
    contaminants: bool = True,
) -> NullSky:
    """The realistic null for maps of ``settings``' geometry (``n_pixels`` a side if
    given: the map's): lensed CMB + KSZ, with an instrument preset (``instrument``: its
    beam, noise and the sources below its flux cut) or none (a noiseless map at its own
    pixel size; sources only if ``sources``). ``contaminants=False``: the Gaussian
    unlensed CMB and the instrument's noise alone (no KSZ, no sources).

    ``settings.config`` keeps its transforms, boundary and mask rules; its sky sections
    become the null's: ``cmb.lensed`` on, ``cosmology.lensed`` off.

    >>> from nongauss.settings import settings_from_config
    >>> settings = settings_from_config({"map": {"n_pixels": 64}}, check_map_size=False)
    >>> null_sky(settings, "so_lat").describe()[:46]
    'lensed CMB + KSZ + sources below 4.7 mJy + Sim'
    """
    if instrument is not None:
        instrument_preset(instrument)  # an unknown name stops here, in one line
    config = copy.deepcopy(settings.config)
    if n_pixels is not None:
        config["map"]["n_pixels"] = int(n_pixels)
    config["cmb"] = {"lensed": contaminants}
    config["cosmology"]["lensed"] = False
    with_sources = instrument is not None if sources is None else sources
    with_sources &= contaminants
    config["sources"] = {**config["sources"], "enabled": with_sources}
    config["tsz"] = {"residual": tsz_residual}
    section = {key: config["instrument"][key] for key in ("hits",)}
    if instrument is not None:
        section["preset"] = instrument
    config["instrument"] = section
    null_settings = settings_from_config(config, check_map_size=False)
    return NullSky(null_settings, contaminants, contaminants, with_sources, tsz_residual)


def _null_generator(null: NullSky, stream: str, index: int) -> np.random.Generator:
    codes = stream_codes()
    return generator(null.settings.root_seed, "null", codes[stream], index)


def _cached_context(null: NullSky) -> dict[str, Any]:
    # the cluster model and CAMB's spectra, once per sky and process
    key = config_digest(sections_used(null.settings.config, "map", "cosmology", "ksz"))
    if _CONTEXTS.get("key") != key:
        settings = null.settings
        _CONTEXTS.clear()
        _CONTEXTS["key"] = key
        _CONTEXTS["lensing"] = cached_lensing_spectra(settings.cosmology)
        solid_angle = map_solid_angle(settings.map.n_pixels, settings.map.pixel_arcmin)
        _CONTEXTS["cluster_model"] = cluster_model(settings.cosmology, settings.ksz, solid_angle)
    return _CONTEXTS


_CONTEXTS: dict[str, Any] = {}


def null_sky_map(null: NullSky, index: int) -> np.ndarray:
    """The sky of null map ``index`` before the instrument (μK): its components summed.
    Each component's draws are keyed on (its stream, ``index``) within the "null"
    stream, the tSZ on the KSZ's (the same clusters)."""
    if int(index) != index or index < 0:
        raise ValueError(f"a null map's index must be a whole number >= 0, got {index!r}")
    settings = null.settings
    context = _cached_context(null)
    image = COMPONENTS["cmb"].simulate(settings, _null_generator(null, "cmb", index), context)
    if null.ksz:
        rng = _null_generator(null, "ksz", index)
        image = image + COMPONENTS["ksz"].simulate(settings, rng, context)
    if null.sources:
        rng = _null_generator(null, "ps", index)
        image = image + synthesise_study_sources(settings, rng, below_cut_only=True)[0]
    if null.tsz_residual > 0:
        rng = _null_generator(null, "ksz", index)
        image = image + synthesise_study_tsz(settings, rng, context["cluster_model"])
    return image


def null_noise_generator(null: NullSky, index: int) -> np.random.Generator:
    """The generator of null map ``index``'s instrument noise (a fresh one each call:
    the same noise for every sky put through it)."""
    return generator(null.settings.root_seed, "null", STREAM_CODES["noise"], index)


def simulate_null_map(null: NullSky, index: int) -> np.ndarray:
    """Null map ``index`` (μK, float64) of ``null``: :func:`null_sky_map` seen by its
    instrument (beam, then noise)."""
    image = null_sky_map(null, index)
    return observe_study(image, null.settings, null_noise_generator(null, index))
