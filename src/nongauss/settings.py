"""The study's settings: one typed object, frozen from a checked config.

:func:`settings_from_config` completes and checks a config dict
(:mod:`nongauss.config`) and freezes it into small dataclasses, one per section.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any

from nongauss.config import (
    ConfigError,
    complete_config,
    config_digest,
    default_config,
    load_config_file,
    load_schema,
)
from nongauss.geometry import MapGeometry

MASS_FUNCTIONS: tuple[str, ...] = ("press_schechter", "sheth_tormen")
STRING_NORMALISATIONS: tuple[str, ...] = ("cmb_variance", "g_mu")

__all__ = [
    "ConfigError",  # re-exported from nongauss.config, where they live
    "MaskSettings",
    "Settings",
    "complete_config",
    "config_digest",
    "default_config",
    "load_config_file",
    "load_schema",
    "settings_from_config",
]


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
    #: Full width of the linear ramp across the step, pixels. 0.5 reproduces the
    #: spec's slope ℓ^-0.86 of ℓ(ℓ+1)C_ℓ (2000 < ℓ < 6000); a 1-pixel ramp gives ℓ^-1.2.
    ramp_pixels: float
    z_last_scattering: float = 1089.0

    def __post_init__(self) -> None:
        if not self.per_hubble_volume > 0:
            raise ValueError(f"strings.per_hubble_volume must be > 0, got {self.per_hubble_volume}")
        if not 0 < self.speed < 1:
            raise ValueError(f"strings.speed must lie in (0, 1) (units of c), got {self.speed}")
        if not self.ramp_pixels > 0:
            raise ValueError(f"strings.ramp_pixels must be > 0, got {self.ramp_pixels}")
        if not self.g_mu > 0:
            raise ValueError(f"strings.g_mu must be > 0, got {self.g_mu}")

    @property
    def gamma_v(self) -> float:
        return self.speed / math.sqrt(1 - self.speed**2)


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


def settings_from_config(
    config: dict[str, Any] | None = None, check_map_size: bool = True, validate: bool = True
) -> Settings:
    """Validate ``config`` (defaults filled from the schema) into :class:`Settings`.

    ``check_map_size=False`` skips the check that the map fits every transform;
    ``validate=False`` trusts an already validated config (workflow jobs).
    """
    full = complete_config(config, check_map_size, validate)
    strings = {k: v for k, v in full["strings"].items() if k not in {"n_maps", "normalisation"}}
    return Settings(
        map=MapGeometry(**full["map"]),
        realisations=full["realisations"],
        root_seed=full["root_seed"],
        alphas=tuple(full["alphas"]),
        boundary=full["boundary"],
        cosmology=Cosmology(**full["cosmology"]),
        ksz=KSZParameters(**full["ksz"]),
        strings=StringParameters(**strings),
        n_string_maps=full["strings"]["n_maps"],
        string_normalisation=full["strings"]["normalisation"],
        transforms=copy.deepcopy(full["transforms"]),
        config=full,
        mask=MaskSettings(
            **{**full["mask"], "radius_arcmin": tuple(full["mask"]["radius_arcmin"])}
        ),
    )
