"""Background cosmology and linear structure from colossus, and physical constants.

One home for the colossus set-up (no cache written to the home folder:
``persistence=''``) shared by the cluster and string models.
"""

from __future__ import annotations

from functools import cache

from nongauss.parameters import Cosmology

__all__ = ["C_KM_S", "G_MPC_KMS2_MSUN", "colossus_cosmology"]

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
