"""The study's settings as small frozen dataclasses, one per config section.

Plain data, below everything that reads them (the simulators, the masks, the
analysis); :func:`nongauss.settings.settings_from_config` builds them from a checked
config.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from nongauss.geometry import MapGeometry

__all__ = [
    "MASS_FUNCTIONS",
    "STRING_NORMALISATIONS",
    "Cosmology",
    "KSZParameters",
    "MaskSettings",
    "Settings",
    "SourceParameters",
    "StringParameters",
]

MASS_FUNCTIONS: tuple[str, ...] = ("press_schechter", "sheth_tormen")
STRING_NORMALISATIONS: tuple[str, ...] = ("cmb_variance", "g_mu")


@dataclass(frozen=True)
class Cosmology:
    """Flat ΛCDM parameters (docs/simulations.md)."""

    h: float
    ombh2: float
    omch2: float
    tau: float
    ns: float
    sigma8: float
    t_cmb: float
    lmax: int
    lensed: bool


@dataclass(frozen=True)
class KSZParameters:
    """Cluster-population settings (config section ``ksz``, docs/simulations.md)."""

    gas_fraction: float
    mass_min: float  # M⊙/h
    mass_max: float
    z_min: float
    z_max: float
    mass_function: str
    core_ratio: float  # p = R_vir / r_c
    #: Resolution of the (z, ln M) grid of expected counts (numerical, not physics).
    n_z: int = 120
    n_mass: int = 60

    def __post_init__(self) -> None:
        if not self.gas_fraction > 0:
            raise ValueError(f"ksz.gas_fraction must be > 0, got {self.gas_fraction}")
        if not 0 < self.mass_min < self.mass_max:
            raise ValueError(
                f"ksz.mass_min ({self.mass_min:g}) must be > 0 and below ksz.mass_max "
                f"({self.mass_max:g})"
            )
        if not 0 < self.z_min < self.z_max:
            raise ValueError(
                f"ksz.z_min ({self.z_min}) must be > 0 and below ksz.z_max ({self.z_max})"
            )
        if self.mass_function not in MASS_FUNCTIONS:
            raise ValueError(
                f"ksz.mass_function must be one of {list(MASS_FUNCTIONS)}, "
                f"got {self.mass_function!r}"
            )


@dataclass(frozen=True)
class StringParameters:
    """String-network settings (config section ``strings``, docs/simulations.md)."""

    per_hubble_volume: float
    speed: float  # units of c
    g_mu: float
    #: A segment's length in Hubble lengths ℓ_H (its imprint's width stays ℓ_H).
    segment_length: float = 1.0
    #: The earliest slice starts here (the network's dynamic range); default: last
    #: scattering, the whole history.
    z_start: float | None = None
    z_last_scattering: float = 1089.0

    def __post_init__(self) -> None:
        if not self.per_hubble_volume > 0:
            raise ValueError(f"strings.per_hubble_volume must be > 0, got {self.per_hubble_volume}")
        if not 0 < self.speed < 1:
            raise ValueError(f"strings.speed must lie in (0, 1) (units of c), got {self.speed}")
        if not self.g_mu > 0:
            raise ValueError(f"strings.g_mu must be > 0, got {self.g_mu}")
        if not self.segment_length > 0:
            raise ValueError(f"strings.segment_length must be > 0, got {self.segment_length}")
        if self.z_start is not None and not 0 < self.z_start <= self.z_last_scattering:
            raise ValueError(
                f"strings.z_start must lie in (0, {self.z_last_scattering:g}] (last "
                f"scattering), got {self.z_start}"
            )

    @property
    def gamma_v(self) -> float:
        return self.speed / math.sqrt(1 - self.speed**2)

    @property
    def density_parameter(self) -> float:
        """ρt²/μ of the network: N_H segments of ``segment_length`` ℓ_H per Hubble
        volume ℓ_H³, with ℓ_H = c·t (the string length per volume times t², over μ)."""
        return self.per_hubble_volume * self.segment_length

    @property
    def first_redshift(self) -> float:
        """The redshift where the earliest slice starts."""
        return self.z_last_scattering if self.z_start is None else self.z_start


@dataclass(frozen=True)
class SourceParameters:
    """Extragalactic point sources (config section ``sources``, docs/simulations.md)."""

    enabled: bool = False
    #: Sources at or above it (mJy) are masked; None: the instrument preset's, or none.
    flux_cut_mjy: float | None = None
    flux_min_mjy: float = 0.1
    radio_scale: float = 1.0
    dusty_scale: float = 1.0
    hole_radius_beams: float = 2.0

    def __post_init__(self) -> None:
        if not self.flux_min_mjy > 0:
            raise ValueError(f"sources.flux_min_mjy must be > 0, got {self.flux_min_mjy}")
        if self.flux_cut_mjy is not None and not self.flux_cut_mjy > self.flux_min_mjy:
            raise ValueError(
                f"sources.flux_cut_mjy ({self.flux_cut_mjy:g}) must be above "
                f"sources.flux_min_mjy ({self.flux_min_mjy:g}), the faintest source drawn"
            )


@dataclass(frozen=True)
class MaskSettings:
    """The ``mask`` section: the study's simulated mask and the rules of masked analysis
    (:mod:`nongauss.masks`, docs/masks.md)."""

    enabled: bool = False
    holes: int = 200
    radius_arcmin: tuple[float, float] = (3.0, 10.0)
    edge_arcmin: float = 30.0
    fill: str = "diffusion"
    max_masked_weight: float = 0.0
    min_observed_fraction: float = 1.0


@dataclass(frozen=True)
class Settings:
    """The whole study's settings, validated.

    Build it with :func:`settings_from_config`; ``config`` keeps the completed
    dict so that sections can be digested or passed on unchanged.

    >>> from nongauss.settings import settings_from_config
    >>> settings_from_config({"alphas": [0.9]}).alphas
    (0.9,)
    """

    map: MapGeometry
    realisations: int
    root_seed: int
    alphas: tuple[float, ...]
    boundary: str
    cosmology: Cosmology
    ksz: KSZParameters
    strings: StringParameters
    n_string_maps: int
    string_normalisation: str
    #: Per transform, the keyword arguments of its function in nongauss.transforms.
    transforms: dict[str, dict[str, Any]]
    config: dict[str, Any]
    mask: MaskSettings = MaskSettings()
    #: The CMB remapped by a lensing potential (``cmb.lensed``).
    cmb_lensed: bool = False
    sources: SourceParameters = SourceParameters()
    #: Share of the clusters' thermal SZ left in the mixtures (``tsz.residual``).
    tsz_residual: float = 0.0
