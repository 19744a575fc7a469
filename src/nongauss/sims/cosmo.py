"""Background cosmology and linear structure from colossus, and physical constants.

One home for the colossus set-up (no cache written to the home folder:
``persistence=''``) shared by the cluster and string models.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np

from nongauss.parameters import Cosmology

__all__ = [
    "C_KM_S",
    "G_MPC_KMS2_MSUN",
    "age_gyr",
    "colossus_cosmology",
    "comoving_distance_mpc",
    "expansion_rate",
]

C_KM_S = 299_792.458  # speed of light, km/s
G_MPC_KMS2_MSUN = 4.300917e-9  # Newton's G in Mpc (km/s)^2 / Msun
SIGMA_T_M2 = 6.6524587321e-29  # Thomson cross-section, m^2
PROTON_MASS_KG = 1.67262192369e-27
MSUN_KG = 1.98847e30
MPC_M = 3.0856775814913673e22
MPC_PER_GYR_C = C_KM_S * 3.15576e16 / 3.0856775814913673e19  # c·1 Gyr in Mpc


@cache
def colossus_cosmology(cosmology: Cosmology, interpolation: bool = True):
    """A colossus ``Cosmology`` for our parameters (flat, radiation included).

    ``interpolation=False`` gives exact integrals beyond colossus's z = 500 tables
    (needed at last scattering).
    """
    from colossus.cosmology import cosmology as colossus

    h = cosmology.h
    return colossus.Cosmology(
        name=f"nongauss-{hash(cosmology)}",
        flat=True,
        H0=100 * h,
        Om0=(cosmology.ombh2 + cosmology.omch2) / h**2,
        Ob0=cosmology.ombh2 / h**2,
        sigma8=cosmology.sigma8,
        ns=cosmology.ns,
        Tcmb0=cosmology.t_cmb,
        interpolation=interpolation,
        persistence="",
    )


# The background as colossus has it (flat; photons and three massless neutrinos of
# N_eff = 3.046), integrated here on one fine grid: colossus's exact age and distance
# (an adaptive quadrature per redshift) cost 2 s, and its import 0.8 s, in every job
# that draws strings (tests/sims/test_strings.py holds them equal to 10⁻⁶).
_PHOTON_DENSITY = 4.4814665013636476e-07  # Ω_γ h² / T_CMB⁴ (colossus's constant)
_NEUTRINO_PER_PHOTON = 0.22710731766 * 3.046  # Ω_ν / Ω_γ: 7/8 (4/11)^(4/3) N_eff
_LN_1PZ_MAX = math.log(1e8)  # beyond, radiation alone: the age's tail analytically
_GRID_POINTS = 40_001  # steps of 4.6e-4 in ln(1 + z): the trapezoid's error ~1e-8
_SECONDS_PER_GYR = 3.15576e16
_KM_PER_MPC = 3.0856775814913673e19


def _densities(cosmology: Cosmology) -> tuple[float, float, float]:
    """(Ω_m, Ω_r, Ω_Λ) today, flat."""
    h2 = cosmology.h**2
    matter = (cosmology.ombh2 + cosmology.omch2) / h2
    radiation = _PHOTON_DENSITY * cosmology.t_cmb**4 / h2 * (1 + _NEUTRINO_PER_PHOTON)
    return matter, radiation, 1.0 - matter - radiation


def expansion_rate(cosmology: Cosmology, z) -> np.ndarray:
    """E(z) = H(z)/H₀ (colossus's, docs/simulations.md).

    >>> from nongauss.settings import settings_from_config
    >>> round(float(expansion_rate(settings_from_config().cosmology, 0.0)), 12)
    1.0
    """
    matter, radiation, vacuum = _densities(cosmology)
    zp1 = 1.0 + np.asarray(z, dtype=np.float64)
    return np.sqrt(matter * zp1**3 + radiation * zp1**4 + vacuum)


@cache
def _background(cosmology: Cosmology):
    """ln(1 + z) on a grid, H₀·age and H₀·D/c there (trapezoid rule in ln(1 + z))."""
    x = np.linspace(0.0, _LN_1PZ_MAX, _GRID_POINTS)
    zp1 = np.exp(x)
    inverse = 1.0 / expansion_rate(cosmology, zp1 - 1.0)
    step = x[1] - x[0]
    # age: ∫_x^∞ dx'/E; in radiation domination E = √Ω_r (1 + z)², a tail e^(−2x)/(2√Ω_r)
    tail = math.exp(-2 * _LN_1PZ_MAX) / (2 * math.sqrt(_densities(cosmology)[1]))
    pieces = 0.5 * step * (inverse[1:] + inverse[:-1])
    age = np.append(np.cumsum(pieces[::-1])[::-1], 0.0) + tail
    # distance: ∫_0^x (1 + z) dx'/E
    pieces = 0.5 * step * (zp1[1:] * inverse[1:] + zp1[:-1] * inverse[:-1])
    distance = np.concatenate([[0.0], np.cumsum(pieces)])
    return x, age, distance


def age_gyr(cosmology: Cosmology, z) -> np.ndarray:
    """The age of the universe at redshift ``z``, Gyr (Julian years of 365.25 days)."""
    x, age, _ = _background(cosmology)
    hubble_time = _KM_PER_MPC / (100 * cosmology.h) / _SECONDS_PER_GYR
    # log of the age: near a power of (1 + z), where linear interpolation is exact
    ln_age = np.interp(np.log1p(np.asarray(z, dtype=np.float64)), x, np.log(age))
    return hubble_time * np.exp(ln_age)


def comoving_distance_mpc(cosmology: Cosmology, z) -> np.ndarray:
    """The comoving distance to redshift ``z``, Mpc."""
    x, _, distance = _background(cosmology)
    hubble_distance = C_KM_S / (100 * cosmology.h)
    return hubble_distance * np.interp(np.log1p(np.asarray(z, dtype=np.float64)), x, distance)
