"""The lensed primary CMB on the periodic flat-sky torus (docs/simulations.md, "Lensed CMB").

Beyond the paper, whose CMB is Gaussian and unlensed. The unlensed temperature T and
the lensing potential φ are drawn together from CAMB's C_ℓ^TT, C_ℓ^φφ and C_ℓ^Tφ; the
lensed sky is the remap T̃(x) = T(x + ∇φ(x)) (Lewis & Challinor 2006, eq. 4.1), and
the map is its pixel average, as for every other component.

How, and why exactly: the fields are drawn on a grid ``upsample`` = 2 times finer
than the map's, whose Nyquist multipole (14,400 for 1.5′ pixels) lies above the
spectra's lmax, so T is band-limited on that grid and its value at any point is the
finite Fourier sum of its modes. That sum is evaluated at the displaced points by a
type-2 non-uniform FFT (``finufft``, to ``NUFFT_TOLERANCE``): no interpolation error
beyond the tolerance. The lensed samples are then averaged over the map's pixels in
Fourier space (each fine mode times the pixel's window, folded onto the map's grid).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from nongauss.flatsky import pixel_radians, pixel_window
from nongauss.parameters import Cosmology
from nongauss.sims.spectrum import (
    UNREADABLE_CACHE,
    _camb_params,
    cache_folder,
    compute_cmb_spectrum,
    compute_in_fresh_process,
    read_cache_file,
    writable_folder,
)

__all__ = [
    "NUFFT_TOLERANCE",
    "LensingSpectra",
    "cached_lensing_spectra",
    "compute_lensing_spectra",
    "lens_band_limited",
    "rms_deflection_arcmin",
    "pixel_average_fine",
    "synthesise_lensed_cmb",
]

#: Relative tolerance of the type-2 NUFFT that evaluates T at the displaced points.
NUFFT_TOLERANCE = 1e-7
#: Fine grid points per map pixel side: Nyquist 2× the map's, above lmax = 8000.
UPSAMPLE = 2


@dataclass(frozen=True)
class LensingSpectra:
    """CAMB's spectra for the lensed sky, ℓ = 0..lmax: unlensed and lensed C_ℓ^TT (μK²),
    the lensing potential's C_ℓ^φφ (dimensionless, raw) and C_ℓ^Tφ (μK)."""

    ell: np.ndarray
    cl_tt_unlensed: np.ndarray
    cl_tt_lensed: np.ndarray
    cl_pp: np.ndarray
    cl_tp: np.ndarray

    def at(self, name: str, ell: np.ndarray) -> np.ndarray:
        """Spectrum ``name`` (a field of this class) at multipoles ``ell``, linearly
        interpolated; zero for ℓ < 2 and above lmax."""
        values = np.interp(ell, self.ell, getattr(self, name), left=0.0, right=0.0)
        return np.where(ell < 2, 0.0, values)


@cache
def compute_lensing_spectra(cosmology: Cosmology) -> LensingSpectra:
    """Run CAMB for ``cosmology`` (A_s tuned to its σ8, as for the unlensed CMB) with
    the lensing potential; the arrays are read-only, being shared."""
    import camb

    amplitude = compute_cmb_spectrum(dataclasses.replace(cosmology, lensed=False)).scalar_amplitude
    params = _camb_params(dataclasses.replace(cosmology, lensed=True), amplitude)
    params.set_for_lmax(cosmology.lmax, lens_potential_accuracy=2)
    results = camb.get_results(params)
    lmax = cosmology.lmax
    unlensed = results.get_unlensed_scalar_cls(CMB_unit="muK", raw_cl=True, lmax=lmax)[:, 0]
    lensed = results.get_lensed_scalar_cls(CMB_unit="muK", raw_cl=True, lmax=lmax)[:, 0]
    potential = results.get_lens_potential_cls(lmax=lmax, CMB_unit="muK", raw_cl=True)
    arrays = {
        "ell": np.arange(lmax + 1, dtype=np.float64),
        "cl_tt_unlensed": np.array(unlensed, dtype=np.float64),
        "cl_tt_lensed": np.array(lensed, dtype=np.float64),
        "cl_pp": np.array(potential[:, 0], dtype=np.float64),
        "cl_tp": np.array(potential[:, 1], dtype=np.float64),
    }
    for array in arrays.values():
        array.flags.writeable = False
    return LensingSpectra(**arrays)


def _cache_path(cosmology: Cosmology, folder: Path) -> Path:
    import camb

    key = json.dumps(
        # lensing 3: written by a fresh process (compute_in_fresh_process)
        {"cosmology": dataclasses.asdict(cosmology), "camb": camb.__version__, "lensing": 3},
        sort_keys=True,
    )
    return folder / f"lensing-spectra-{hashlib.sha256(key.encode()).hexdigest()[:16]}.npz"


def cached_lensing_spectra(cosmology: Cosmology, folder: Path | None = None) -> LensingSpectra:
    """:func:`compute_lensing_spectra`, read from (or written to, atomically) the cache
    folder of the CAMB spectra (:func:`nongauss.sims.spectrum.cache_folder`): CAMB with
    the lensing potential takes ~10 s, once per cosmology and CAMB version."""
    folder = cache_folder() if folder is None else Path(folder)
    path = _cache_path(cosmology, folder)
    fields = ("ell", "cl_tt_unlensed", "cl_tt_lensed", "cl_pp", "cl_tp")
    try:
        return LensingSpectra(**read_cache_file(path, fields))
    except UNREADABLE_CACHE:
        pass
    # in a fresh process: the same bits whatever CAMB ran here before
    target = f"{__name__}:compute_lensing_spectra"
    if writable_folder(folder) and compute_in_fresh_process(target, cosmology, path, fields):
        return LensingSpectra(**read_cache_file(path, fields))
    return compute_lensing_spectra(cosmology)  # a read-only cache folder: no file


def _fine_multipoles(n_fine: int, fine_dx: float) -> tuple[np.ndarray, np.ndarray]:
    ell_0 = 2 * np.pi * np.fft.fftfreq(n_fine, fine_dx)
    ell_1 = 2 * np.pi * np.fft.rfftfreq(n_fine, fine_dx)
    return ell_0, ell_1


def lens_band_limited(
    modes: np.ndarray,
    deflection_0: np.ndarray,
    deflection_1: np.ndarray,
    fine_dx: float,
    band_limit: int | None = None,
) -> np.ndarray:
    """T(x + d(x)) at every point x of the grid, T given by its ``rfft2`` ``modes``.

    ``modes`` are those of a band-limited field on the square grid of spacing
    ``fine_dx`` radians, zero beyond the mode index ``band_limit`` along either axis
    (default: the grid's Nyquist index less one); ``deflection_0/1`` the displacement
    (radians) along axes 0 and 1 at every grid point. The Fourier sum over the
    (2·band_limit + 1)² modes is evaluated at the displaced points by a type-2 NUFFT,
    exact to :data:`NUFFT_TOLERANCE`; one thread (the study's workers each have one).
    """
    import finufft

    n_fine = deflection_0.shape[0]
    limit = n_fine // 2 - 1 if band_limit is None else int(band_limit)
    if not 0 <= limit < n_fine // 2:
        raise ValueError(f"band_limit must lie in [0, {n_fine // 2 - 1}], got {band_limit!r}")
    rows = np.arange(-limit, limit + 1) % n_fine
    positive = modes[rows, : limit + 1]
    # the negative axis-1 frequencies of a real field: F(k0, −k1) = conj F(−k0, k1)
    negative = np.conj(modes[(-rows) % n_fine, 1 : limit + 1][:, ::-1])
    centred = np.concatenate([negative, positive], axis=1) / n_fine**2
    scale = 2 * np.pi / n_fine
    grid = np.arange(n_fine) * scale
    points_0 = np.mod(grid[:, None] + deflection_0 * (scale / fine_dx) + np.pi, 2 * np.pi)
    points_1 = np.mod(grid[None, :] + deflection_1 * (scale / fine_dx) + np.pi, 2 * np.pi)
    values = finufft.nufft2d2(
        (points_0 - np.pi).ravel(),
        (points_1 - np.pi).ravel(),
        np.ascontiguousarray(centred),
        eps=NUFFT_TOLERANCE,
        isign=1,
        nthreads=1,
    )
    return values.real.reshape(n_fine, n_fine)


def pixel_average_fine(fine: np.ndarray, upsample: int, pixel_dx: float) -> np.ndarray:
    """The map of averages over pixels of side ``pixel_dx`` of the band-limited field
    sampled on ``fine``, a grid ``upsample`` times finer (pixel centres on fine points).

    Every fine mode is multiplied by the pixel's window and folded onto the coarse
    grid's modes (the aliases a coarse sampling makes); exact for a field without
    power above the fine grid's Nyquist multipole.
    """
    n_fine = fine.shape[0]
    n_map = n_fine // upsample
    fine_dx = pixel_dx / upsample
    ell = 2 * np.pi * np.fft.fftfreq(n_fine, fine_dx)
    modes = np.fft.fft2(fine) * pixel_window(ell[:, None], ell[None, :], pixel_dx)
    folded = modes.reshape(upsample, n_map, upsample, n_map).sum(axis=(0, 2))
    return np.fft.ifft2(folded).real / upsample**2


def synthesise_lensed_cmb(
    spectra: LensingSpectra,
    n_pixels: int,
    pixel_arcmin: float,
    rng: np.random.Generator,
    lensed: bool = True,
) -> np.ndarray:
    """One lensed CMB map of pixel averages in μK (float64, ``n_pixels`` square, periodic).

    T and φ are Gaussian with C_ℓ^TT (unlensed), C_ℓ^φφ and their correlation C_ℓ^Tφ:
    φ = (C^Tφ/C^TT)·T + an independent part of power C^φφ − (C^Tφ)²/C^TT. The map is
    the pixel average of T(x + ∇φ(x)) (module docstring). ``lensed=False`` keeps φ = 0:
    the same draws unlensed, the map's pixel-averaged T (to :data:`NUFFT_TOLERANCE`).
    """
    dx = pixel_radians(pixel_arcmin)
    n_fine = UPSAMPLE * n_pixels
    fine_dx = dx / UPSAMPLE
    ell_0, ell_1 = _fine_multipoles(n_fine, fine_dx)
    ell = np.hypot(ell_0[:, None], ell_1[None, :])
    # the band limit: no mode at or beyond the fine grid's Nyquist multipole
    inside = (np.abs(ell_0) < np.pi / fine_dx)[:, None] & (ell_1 < np.pi / fine_dx)[None, :]
    cl_tt = spectra.at("cl_tt_unlensed", ell) * inside
    white_t = np.fft.rfft2(rng.standard_normal((n_fine, n_fine)))
    white_p = np.fft.rfft2(rng.standard_normal((n_fine, n_fine)))
    temperature = white_t * (np.sqrt(cl_tt) / fine_dx)
    if not lensed:
        fine = np.fft.irfft2(temperature, s=(n_fine, n_fine))
        return pixel_average_fine(fine, UPSAMPLE, dx)
    cl_pp = spectra.at("cl_pp", ell) * inside
    cl_tp = spectra.at("cl_tp", ell) * inside
    with np.errstate(divide="ignore", invalid="ignore"):
        correlated = np.where(cl_tt > 0, cl_tp / np.sqrt(cl_tt), 0.0)
        independent = np.sqrt(np.clip(cl_pp - correlated**2, 0.0, None))
    potential = (white_t * correlated + white_p * independent) / fine_dx
    shape = (n_fine, n_fine)
    deflection_0 = np.fft.irfft2(1j * ell_0[:, None] * potential, s=shape)
    deflection_1 = np.fft.irfft2(1j * ell_1[None, :] * potential, s=shape)
    # every mode of T lies within lmax: the NUFFT needs no mode beyond it
    band_limit = min(int(spectra.ell[-1] * fine_dx * n_fine / (2 * np.pi)) + 1, n_fine // 2 - 1)
    fine = lens_band_limited(temperature, deflection_0, deflection_1, fine_dx, band_limit)
    return pixel_average_fine(fine, UPSAMPLE, dx)


def rms_deflection_arcmin(spectra: LensingSpectra) -> float:
    """sqrt(Σ (2ℓ+1)/4π ℓ(ℓ+1) C_ℓ^φφ) in arcmin: the sky's rms lensing deflection
    (≈ 2.5′ in ΛCDM), for the docs and as a check of the potential's units."""
    ell = spectra.ell
    variance = np.sum((2 * ell + 1) / (4 * math.pi) * ell * (ell + 1) * spectra.cl_pp)
    return math.degrees(math.sqrt(variance)) * 60
