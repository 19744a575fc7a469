"""Extragalactic point sources: radio galaxies and dusty star-forming galaxies
(docs/simulations.md, "Point sources").

Beyond the paper (Aghanim et al. 2003 show that point sources drive the excess
kurtosis of the finest bands). Sources are Poisson-placed (no clustering) with the
differential counts dN/dS of two published models, kept as package data at 143 GHz:

- radio: de Zotti et al. (2005, A&A 431, 893), total of flat- and steep-spectrum;
- dusty: Béthermin et al. (2011, A&A 529, A4), the median model.

Their fluxes are carried to the map's frequency ν by a power law S ∝ ν^index
(:data:`SPECTRAL_INDEX`: −0.5 for radio, 3.5 for dusty galaxies, the mean indices
SPT measured between 95, 150 and 220 GHz), which is only meant for 90–230 GHz.
A source's flux S becomes ΔT = S / (dB/dT · Ω_pixel) in the pixel that holds it:
the exact pixel average of a point. The beam is the instrument's, applied to the
whole sky afterwards (:func:`nongauss.sims.instrument.observe`).

Sources fainter than ``flux_min`` are too many to draw one by one (10⁶ per 156 deg²
above 0.1 mJy); their Poisson power ∫₀^{S_min} S² dN/dS is added as Gaussian white
noise of exactly that power, so the map's Poisson power is the whole integral below
the cut. Sources above ``flux_cut`` are painted too, and cut out by the mask of
:func:`source_holes` (as a survey masks what it detects).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

from nongauss.flatsky import pixel_radians
from nongauss.masks import disc_holes
from nongauss.parameters import SourceParameters

__all__ = [
    "POPULATIONS",
    "SPECTRAL_INDEX",
    "TABLE_FREQUENCY_GHZ",
    "SourceCatalogue",
    "SourceCounts",
    "draw_sources",
    "flux_moment",
    "jansky_per_kelvin",
    "paint_sources",
    "poisson_power",
    "source_counts",
    "source_holes",
    "study_counts",
    "synthesise_source_sky",
    "synthesise_sources",
]

POPULATIONS: tuple[str, ...] = ("radio", "dusty")
#: S ∝ ν^index from the tables' 143 GHz to the map's frequency.
SPECTRAL_INDEX: dict[str, float] = {"radio": -0.5, "dusty": 3.5}
TABLE_FREQUENCY_GHZ = 143.0
#: The brightest source drawn (Jy): a 156 deg² map holds one above it once in ~10⁴.
FLUX_MAX_JY = 10.0
#: The frequencies where the power-law scaling from 143 GHz is meant to hold.
FREQUENCY_RANGE_GHZ = (90.0, 230.0)

_PLANCK = 6.62607015e-34  # J s
_BOLTZMANN = 1.380649e-23  # J/K
_LIGHT = 299_792_458.0  # m/s


def jansky_per_kelvin(frequency_ghz: float, t_cmb: float) -> float:
    """dB_ν/dT at the CMB temperature, in Jy sr⁻¹ K⁻¹ (3.98·10⁸ at 150 GHz)."""
    nu = frequency_ghz * 1e9
    x = _PLANCK * nu / (_BOLTZMANN * t_cmb)
    derivative = 2 * _BOLTZMANN * (nu / _LIGHT) ** 2 * x * x * math.exp(x) / math.expm1(x) ** 2
    return derivative * 1e26


@dataclass(frozen=True)
class SourceCounts:
    """dN/dS (per Jy per sr) of one population at ``frequency_ghz``, tabulated at
    ``flux_jy``; log-log linear between the points."""

    population: str
    frequency_ghz: float
    flux_jy: np.ndarray
    dn_ds: np.ndarray

    def at(self, flux_jy: np.ndarray) -> np.ndarray:
        """dN/dS at ``flux_jy`` (log-log interpolation; zero outside the table)."""
        log_s = np.log(np.asarray(flux_jy, dtype=np.float64))
        values = np.interp(
            log_s, np.log(self.flux_jy), np.log(self.dn_ds), left=-np.inf, right=-np.inf
        )
        return np.exp(values)


@cache
def _table(population: str) -> tuple[np.ndarray, np.ndarray]:
    text = resources.files("nongauss").joinpath(f"data/counts_{population}_143ghz.csv").read_text()
    rows = [line for line in text.splitlines() if line and not line.startswith("#")]
    values = np.array([[float(v) for v in row.split(",")] for row in rows[1:]])
    return values[:, 0], values[:, 1]


def source_counts(
    population: str, frequency_ghz: float = 150.0, scale: float = 1.0
) -> SourceCounts:
    """The counts of ``population`` ("radio" or "dusty") at ``frequency_ghz``, times
    ``scale`` (a free amplitude: 1 is the published model)."""
    if population not in POPULATIONS:
        raise ValueError(f"source population {population!r}: expected one of {list(POPULATIONS)}")
    low, high = FREQUENCY_RANGE_GHZ
    if not low <= frequency_ghz <= high:
        raise ValueError(
            f"frequency_ghz = {frequency_ghz!r}: the source counts are scaled from 143 GHz "
            f"and meant for {low:g}-{high:g} GHz"
        )
    if not scale > 0:
        raise ValueError(f"the counts' scale must be > 0, got {scale!r}")
    flux, dn_ds = _table(population)
    ratio = (frequency_ghz / TABLE_FREQUENCY_GHZ) ** SPECTRAL_INDEX[population]
    # S' = ratio·S: the same sources, dN/dS' = dN/dS / ratio
    return SourceCounts(population, float(frequency_ghz), flux * ratio, dn_ds / ratio * scale)


def _segments(counts: SourceCounts, flux_min: float, flux_max: float):
    """Log-log linear segments of ``counts`` over [flux_min, flux_max]: (lower flux,
    ratio upper/lower, dN/dS at the lower flux, slope γ with dN/dS ∝ S^−γ)."""
    inner = counts.flux_jy[(counts.flux_jy > flux_min) & (counts.flux_jy < flux_max)]
    edges = np.concatenate([[flux_min], inner, [flux_max]])
    edges = edges[(edges >= counts.flux_jy[0]) & (edges <= counts.flux_jy[-1])]
    lower, upper = edges[:-1], edges[1:]
    n_lower, n_upper = counts.at(lower), counts.at(upper)
    ratio = upper / lower
    slope = -np.log(n_upper / n_lower) / np.log(ratio)
    return lower, ratio, n_lower, slope


def _power_integral(exponent: np.ndarray, ratio: np.ndarray) -> np.ndarray:
    """∫₁^ratio t^(exponent − 1) dt, exact also where the exponent is 0."""
    small = np.abs(exponent) < 1e-9
    safe = np.where(small, 1.0, exponent)
    return np.where(small, np.log(ratio), (ratio**safe - 1) / safe)


def flux_moment(counts: SourceCounts, moment: int, flux_min: float, flux_max: float) -> float:
    """∫ S^moment dN/dS dS over [flux_min, flux_max] (per sr; Jy^moment), exact for the
    log-log linear table. moment 0: the number of sources; 2: the Poisson power."""
    lower, ratio, n_lower, slope = _segments(counts, flux_min, flux_max)
    exponent = moment + 1 - slope
    return float(np.sum(n_lower * lower ** (moment + 1) * _power_integral(exponent, ratio)))


def poisson_power(
    counts: list[SourceCounts], flux_cut_jy: float, frequency_ghz: float, t_cmb: float
) -> float:
    """C_ℓ (μK², flat in ℓ) of Poisson sources below ``flux_cut_jy``: Σ ∫ S² dN/dS dS
    over the populations, converted by dB/dT."""
    total = sum(flux_moment(c, 2, 0.0, flux_cut_jy) for c in counts)
    return total * (1e6 / jansky_per_kelvin(frequency_ghz, t_cmb)) ** 2


@dataclass(frozen=True)
class SourceCatalogue:
    """The sources of one map: flux (Jy), position in pixels along axes 0 and 1 (in
    [0, N), pixel i spanning [i, i + 1)), and population index into POPULATIONS."""

    flux_jy: np.ndarray
    x: np.ndarray
    y: np.ndarray
    population: np.ndarray


def draw_sources(
    counts: list[SourceCounts],
    flux_min_jy: float,
    flux_max_jy: float,
    solid_angle: float,
    n_pixels: int,
    rng: np.random.Generator,
) -> SourceCatalogue:
    """Poisson-drawn sources with fluxes in [flux_min_jy, flux_max_jy) on a map of
    ``solid_angle`` sr: a Poisson number per table segment, fluxes by the exact inverse
    of the segment's power law, uniform positions. No loop over sources."""
    fluxes, populations = [], []
    for counts_ in counts:
        lower, ratio, n_lower, slope = _segments(counts_, flux_min_jy, flux_max_jy)
        expected = n_lower * lower * _power_integral(1 - slope, ratio) * solid_angle
        number = rng.poisson(expected)
        segment = np.repeat(np.arange(number.size), number)
        u = rng.random(segment.size)
        exponent = (1 - slope)[segment]
        small = np.abs(exponent) < 1e-9
        safe = np.where(small, 1.0, exponent)
        # inverse CDF of p(t) ∝ t^(exponent − 1) on [1, ratio]
        t = np.where(
            small,
            ratio[segment] ** u,
            (1 + u * (ratio[segment] ** safe - 1)) ** (1 / safe),
        )
        fluxes.append(lower[segment] * t)
        populations.append(np.full(segment.size, POPULATIONS.index(counts_.population)))
    flux = np.concatenate(fluxes) if fluxes else np.zeros(0)  # no population: no source
    population = np.concatenate(populations) if populations else np.zeros(0)
    x = rng.random(flux.size) * n_pixels
    y = rng.random(flux.size) * n_pixels
    return SourceCatalogue(flux, x, y, population.astype(np.int8))


def paint_sources(
    catalogue: SourceCatalogue,
    n_pixels: int,
    pixel_arcmin: float,
    frequency_ghz: float,
    t_cmb: float,
) -> np.ndarray:
    """ΔT (μK) of the sources, each in the pixel that holds it: S/(dB/dT·Ω_pixel)."""
    omega = pixel_radians(pixel_arcmin) ** 2
    to_uk = 1e6 / (jansky_per_kelvin(frequency_ghz, t_cmb) * omega)
    index = np.floor(catalogue.x).astype(np.int64) * n_pixels + np.floor(catalogue.y).astype(
        np.int64
    )
    weights = catalogue.flux_jy * to_uk
    flat = np.bincount(index, weights=weights, minlength=n_pixels * n_pixels).astype(np.float64)
    return flat.reshape(n_pixels, n_pixels)


def source_holes(
    catalogue: SourceCatalogue,
    flux_cut_jy: float,
    radius_arcmin: float,
    n_pixels: int,
    pixel_arcmin: float,
) -> np.ndarray:
    """The observed pixels (True) once every source at or above ``flux_cut_jy`` is cut
    out by a disc of ``radius_arcmin`` (at least one pixel)."""
    bright = catalogue.flux_jy >= flux_cut_jy
    radius = max(radius_arcmin / pixel_arcmin, 1.0)
    centres = np.stack([catalogue.x[bright], catalogue.y[bright]], axis=1)
    return ~disc_holes((n_pixels, n_pixels), centres, radius)


def synthesise_sources(
    counts: list[SourceCounts],
    n_pixels: int,
    pixel_arcmin: float,
    t_cmb: float,
    rng: np.random.Generator,
    flux_min_jy: float = 1e-4,
    flux_max_jy: float = 10.0,
) -> tuple[np.ndarray, SourceCatalogue]:
    """One map (μK) of the sources of ``counts`` with fluxes below ``flux_max_jy``, and
    the catalogue of those drawn one by one (fluxes ≥ ``flux_min_jy``).

    Below ``flux_min_jy`` the sources' power is Gaussian white noise of the same C_ℓ
    (module docstring). The frequency is that of the counts.
    """
    if not 0 < flux_min_jy < flux_max_jy:
        raise ValueError(
            "flux_min_jy and flux_max_jy must satisfy 0 < min < max, got "
            f"{flux_min_jy!r} and {flux_max_jy!r}"
        )
    frequencies = {c.frequency_ghz for c in counts}
    if len(frequencies) != 1:
        raise ValueError(
            f"the populations' counts are at different frequencies: {sorted(frequencies)}"
        )
    (frequency,) = frequencies
    dx = pixel_radians(pixel_arcmin)
    catalogue = draw_sources(counts, flux_min_jy, flux_max_jy, (n_pixels * dx) ** 2, n_pixels, rng)
    image = paint_sources(catalogue, n_pixels, pixel_arcmin, frequency, t_cmb)
    faint_power = poisson_power(counts, flux_min_jy, frequency, t_cmb)
    # white noise of flat C_ℓ: σ² per pixel = C / Ω_pixel
    image += rng.standard_normal((n_pixels, n_pixels)) * math.sqrt(faint_power) / dx
    return image, catalogue


def study_counts(parameters: SourceParameters, frequency_ghz: float) -> list[SourceCounts]:
    """Both populations' counts at ``frequency_ghz`` with the ``sources`` section's scales."""
    scales = {"radio": parameters.radio_scale, "dusty": parameters.dusty_scale}
    return [source_counts(name, frequency_ghz, scales[name]) for name in POPULATIONS]


def synthesise_source_sky(
    parameters: SourceParameters,
    frequency_ghz: float,
    flux_cut_mjy: float | None,
    hole_radius_arcmin: float,
    n_pixels: int,
    pixel_arcmin: float,
    t_cmb: float,
    rng: np.random.Generator,
    below_cut_only: bool = False,
) -> tuple[np.ndarray, np.ndarray | None]:
    """(the sources' map in μK, the observed pixels or None): every source up to
    :data:`FLUX_MAX_JY`, those at or above ``flux_cut_mjy`` cut out by discs of
    ``hole_radius_arcmin``; ``below_cut_only``: only the sources below the cut and no
    holes (the null of a map whose own mask already cuts its bright sources)."""
    counts = study_counts(parameters, frequency_ghz)
    cut = None if flux_cut_mjy is None else flux_cut_mjy * 1e-3
    top = cut if (below_cut_only and cut is not None) else FLUX_MAX_JY
    image, catalogue = synthesise_sources(
        counts, n_pixels, pixel_arcmin, t_cmb, rng, parameters.flux_min_mjy * 1e-3, top
    )
    if cut is None or below_cut_only:
        return image, None
    return image, source_holes(catalogue, cut, hole_radius_arcmin, n_pixels, pixel_arcmin)
