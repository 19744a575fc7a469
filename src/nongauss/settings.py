"""The study's settings: one typed object, frozen from a checked config.

:func:`settings_from_config` completes and checks a config dict
(:mod:`nongauss.config`) and freezes it into small dataclasses, one per section.
"""

from __future__ import annotations

import copy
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
from nongauss.parameters import (
    MASS_FUNCTIONS,
    STRING_NORMALISATIONS,
    Cosmology,
    KSZParameters,
    MaskSettings,
    Settings,
    SourceParameters,
    StringParameters,
)

__all__ = [
    "MASS_FUNCTIONS",  # the dataclasses live in nongauss.parameters, re-exported here
    "STRING_NORMALISATIONS",
    "Cosmology",
    "KSZParameters",
    "StringParameters",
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


def settings_from_config(
    config: dict[str, Any] | None = None, check_map_size: bool = True, validate: bool = True
) -> Settings:
    """Validate ``config`` (defaults filled from the schema) into :class:`Settings`.

    ``check_map_size=False`` skips the check that the map fits every transform;
    ``validate=False`` trusts an already validated config (workflow jobs).

    >>> settings = settings_from_config({"map": {"n_pixels": 256}})
    >>> settings.map, settings.boundary
    (MapGeometry(n_pixels=256, pixel_arcmin=1.5), 'mirror')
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
        cmb_lensed=full["cmb"]["lensed"],
        sources=SourceParameters(**full["sources"]),
        tsz_residual=full["tsz"]["residual"],
    )
