"""The study's configuration: the schema, its defaults, validation and the checks.

The single home of every default and every allowed range is the JSON schema
``nongauss/config.schema.yaml`` (the workflow validates against the same file
through ``workflow/schemas/config.schema.yaml``). This module fills the schema's
defaults, imports the config's plugins, validates, words the errors so that they name
the key, its value and what is allowed (:class:`ConfigError`), adds the checks that
involve several keys, and digests sections. :mod:`nongauss.settings` freezes a
checked config into typed settings.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Mapping
from functools import cache
from importlib import resources
from typing import Any

import numpy as np

from nongauss.datasets import alpha_label
from nongauss.parameters import KSZParameters, SourceParameters
from nongauss.registry import TRANSFORMS, import_plugins
from nongauss.sims.noise import HIT_PATTERNS, check_hits, instrument_names, instrument_preset

__all__ = [
    "ConfigError",
    "complete_config",
    "config_digest",
    "default_config",
    "load_config_file",
    "load_schema",
    "min_map_pixels",
    "numbers_from_command_line",
    "sections_used",
]


class ConfigError(ValueError):
    """A configuration value is missing, of the wrong type or out of range."""


@cache
def _schema_text() -> str:
    return resources.files("nongauss").joinpath("config.schema.yaml").read_text()


@cache
def _parsed_schema() -> dict[str, Any]:
    import yaml

    # libyaml's loader where present: 10x faster than the pure-Python one.
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(_schema_text(), Loader=loader)  # noqa: S506 - a safe loader


def load_schema() -> dict[str, Any]:
    """The config schema as a dict (a fresh copy each call)."""
    return copy.deepcopy(_parsed_schema())


def _fill_defaults(instance: dict[str, Any], schema: dict[str, Any]) -> None:
    """Fill missing keys of ``instance`` (in place) from the schema's defaults."""
    for key, sub in schema.get("properties", {}).items():
        if key not in instance and "default" in sub:
            instance[key] = copy.deepcopy(sub["default"])
        if isinstance(instance.get(key), dict) and sub.get("type") == "object":
            _fill_defaults(instance[key], sub)


def _integral_floats_as_int(value: Any, schema: dict[str, Any]) -> Any:
    """``value`` with every integer-typed number as an int (validated: 10.0 is an integer
    to JSON Schema, but range(10.0) or np.zeros((256.0, 256.0)) fail deep in a job)."""
    kind = schema.get("type")
    if kind == "integer" and isinstance(value, float) and value.is_integer():
        return int(value)
    if kind == "object" and isinstance(value, dict):
        properties = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        for key, item in value.items():
            sub = properties.get(key, extra if isinstance(extra, dict) else {})
            value[key] = _integral_floats_as_int(item, sub)
    if kind == "array" and isinstance(value, list) and isinstance(schema.get("items"), dict):
        return [_integral_floats_as_int(item, schema["items"]) for item in value]
    return value


def _key_path(path: Any) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text or "<top level>"


def _reads_as_number(value: Any) -> bool:
    """A text that Python reads as a finite number ("1e13", "5e-3")."""
    if not isinstance(value, str):
        return False
    try:
        return math.isfinite(float(value))
    except ValueError:
        return False


def _yaml_number(text: str) -> str:
    """``text`` as YAML 1.1 reads a float: "1e13" → "1.0e+13", "5.5e-3" stays."""
    mantissa, _, exponent = text.strip().lower().partition("e")
    if "." not in mantissa:
        mantissa += ".0"
    if exponent and exponent[0] not in "+-":
        exponent = "+" + exponent
    return f"{mantissa}e{exponent}" if exponent else mantissa


def _path_pattern() -> str:
    """The schema's pattern for folder names (results_dir, comparison)."""
    return _parsed_schema()["properties"]["results_dir"]["pattern"]


def _describe(error: Any) -> str:
    """One sentence naming the key, the value and what the schema allows."""
    key = _key_path(error.absolute_path)
    sub = error.schema if isinstance(error.schema, dict) else {}
    value = error.instance
    if error.validator == "additionalProperties":
        allowed = ", ".join(sorted(sub.get("properties", {})))
        return f"config key {key!r}: {error.message}; allowed keys are: {allowed}"
    bounds = []
    if "minimum" in sub:
        bounds.append(f">= {sub['minimum']}")
    if "exclusiveMinimum" in sub:
        bounds.append(f"> {sub['exclusiveMinimum']}")
    if "maximum" in sub:
        bounds.append(f"<= {sub['maximum']}")
    if "exclusiveMaximum" in sub:
        bounds.append(f"< {sub['exclusiveMaximum']}")
    if error.validator in {
        "minimum",
        "maximum",
        "exclusiveMinimum",
        "exclusiveMaximum",
    }:
        expected = "a value " + " and ".join(bounds)
    elif error.validator == "enum":
        expected = "one of " + ", ".join(map(repr, sub["enum"]))
    elif error.validator == "type":
        expected = f"of type {sub['type']}" + (f" ({' and '.join(bounds)})" if bounds else "")
        if sub.get("type") == "array" and not isinstance(value, (list, dict)):
            expected += f"; write a list, [{value}]"
        if sub.get("type") in {"number", "integer"} and _reads_as_number(value):
            if sub["type"] == "integer" and float(value).is_integer():
                expected += f"; {value!r} is text: write it as an integer, {int(float(value))}"
            elif "e" in value.lower():
                # PyYAML (YAML 1.1) takes 1e13 or 5e-3 for text: only 1.0e+13 is a number.
                expected += (
                    f"; YAML reads {value} as text: write it with a dot and a signed "
                    f"exponent, {_yaml_number(value)}"
                )
            else:
                expected += f"; {value!r} is text: write it without quotes"
    elif error.validator == "pattern" and sub.get("pattern") == _path_pattern():
        # Paths go into Snakemake rules and shell commands: no spaces, no quotes.
        expected = "a path of letters, digits and _ . / - only (no spaces)"
    else:
        expected = error.message
    return f"config key {key!r} = {value!r} is invalid: expected {expected}"


def _check_finite(node: Any, path: tuple = ()) -> None:
    """Refuse NaN and infinities, which JSON-schema ranges let through (NaN < 0 is False)."""
    if isinstance(node, dict):
        for key, value in node.items():
            _check_finite(value, (*path, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            _check_finite(value, (*path, index))
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(
            f"config key {_key_path(path)!r} = {node!r} is invalid: expected a finite number"
        )


def complete_config(
    config: dict[str, Any] | None = None, check_map_size: bool = True, validate: bool = True
) -> dict[str, Any]:
    """Return a copy of ``config`` with the schema's defaults filled in, validated.

    With ``check_map_size`` the map must also fit every configured transform (the
    workflow's start-up check); simulations alone can do without it. Raises
    :class:`ConfigError` naming the first offending key. ``validate=False`` only
    fills the defaults: for workflow jobs, whose config the Snakefile validated
    before any job started (saves ~0.1 s of jsonschema per job).
    """
    filled = copy.deepcopy(config) if config else {}
    if not isinstance(filled, dict):
        raise ConfigError(f"the config must be a mapping of keys, got {type(config)}")
    schema = load_schema()
    _load_plugins(filled)
    _apply_instrument_preset(filled, validate)
    _fill_defaults(filled, schema)
    _fill_plugin_defaults(filled)
    _fill_string_maps(filled)
    if not validate:
        return filled
    import jsonschema

    _check_finite(filled)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(filled), key=lambda e: list(e.absolute_path))
    if errors:
        raise ConfigError(_describe(errors[0]))
    filled = _integral_floats_as_int(filled, schema)
    _check_consistency(filled, check_map_size)
    return filled


#: Keys of the ``instrument`` section added after the paper's study, and their defaults.
_LATER_INSTRUMENT_DEFAULTS = {
    "preset": None,
    "frequency_ghz": 150,
    "knee_ell": 0,
    "knee_index": 0,
    "hits": "uniform",
}
#: The keys of the ``instrument`` section that a preset sets.
PRESET_KEYS = ("beam_fwhm_arcmin", "noise_uk_arcmin", "knee_ell", "knee_index", "frequency_ghz")


def _apply_instrument_preset(config: dict[str, Any], validate: bool) -> None:
    """An ``instrument.preset`` sets its keys to its values (before the schema's
    defaults), so that a completed config says what the preset is; a key given with
    another value than the preset's or the default is refused (one of the two would be
    ignored), as is an unknown preset."""
    section = config.get("instrument")
    if not isinstance(section, dict) or section.get("preset") is None:
        return
    name = section["preset"]
    if name not in instrument_names():
        raise ConfigError(
            f"config key 'instrument.preset' = {name!r}: expected one of {instrument_names()}"
        )
    preset = instrument_preset(name)
    defaults = _parsed_schema()["properties"]["instrument"]["properties"]
    for key in PRESET_KEYS:
        value = getattr(preset, key)
        # a key at the schema's default (as config/config.yaml spells them) yields
        given = section.get(key, value)
        if validate and given != value and given != defaults[key]["default"]:
            raise ConfigError(
                f"config key 'instrument.{key}' = {given!r} is set by "
                f"instrument.preset = {name!r} to {value!r}: give the preset or the keys, "
                "not both"
            )
        section[key] = value


def _fill_string_maps(config: dict[str, Any]) -> None:
    """``strings.n_maps: null`` (the default): one string map per realisation, each
    mixture's strings its own (the paper's three shared maps: config/paper.yaml)."""
    strings = config.get("strings")
    if isinstance(strings, dict) and strings.get("n_maps") is None:
        strings["n_maps"] = config.get("realisations")


def _load_plugins(config: dict[str, Any]) -> None:
    """Import the config's ``plugins`` (each registers transforms or components)."""

    modules = config.get("plugins", [])
    if not isinstance(modules, list) or not all(isinstance(m, str) for m in modules):
        raise ConfigError(f"config key 'plugins' = {modules!r}: expected a list of module names")
    try:
        import_plugins(modules)
    except ValueError as error:
        raise ConfigError(f"config key 'plugins': {error}") from None


def _fill_plugin_defaults(config: dict[str, Any]) -> None:

    sections = config.get("transforms", {})
    for name, section in sections.items():
        schema = TRANSFORMS[name].schema if name in TRANSFORMS else None
        if schema is not None and isinstance(section, dict):
            _fill_defaults(section, schema)


def _check_transform_sections(config: dict[str, Any]) -> None:
    """Every ``transforms`` section names a registered transform and fits its schema."""
    import jsonschema

    for name, section in config["transforms"].items():
        if name not in TRANSFORMS:
            raise ConfigError(
                f"config key 'transforms.{name}': no transform of that name is registered; "
                f"expected one of {list(TRANSFORMS)} (a module under 'plugins' can add one)"
            )
        schema = TRANSFORMS[name].schema
        if schema is None:
            continue
        errors = list(jsonschema.Draft202012Validator(schema).iter_errors(section))
        if errors:
            where = "".join(f".{part}" for part in errors[0].absolute_path)
            raise ConfigError(f"config key 'transforms.{name}{where}': {errors[0].message}")


def numbers_from_command_line(
    config: dict[str, Any], command_line: Mapping[str, Any]
) -> dict[str, Any]:
    """``config`` with the command line's numbers as numbers (and true/false as booleans).

    ``snakemake --config 'alphas=[0.9]'`` hands the workflow the text "0.9": text that a
    number-typed key receives from the command line (``command_line``, the ``--config``
    values) and that reads as a number is that number. A config file keeps its own rules
    (text there is refused, with the spelling to use).
    """
    schema = load_schema()
    out = copy.deepcopy(config)

    def convert(value: Any, node: dict[str, Any]) -> Any:
        if isinstance(value, list):
            items = node.get("items", {})
            return [convert(v, items) for v in value]
        if isinstance(value, str) and node.get("type") in {"number", "integer"}:
            try:
                number = float(value)
            except ValueError:
                return value
            if node.get("type") == "integer" and number.is_integer():
                return int(number)
            return number
        if isinstance(value, str) and node.get("type") == "boolean":
            return {"true": True, "false": False}.get(value.lower(), value)
        return value

    def walk(target: dict[str, Any], given: Mapping[str, Any], node: dict[str, Any]) -> None:
        for key, value in given.items():
            child = node.get("properties", {}).get(key, {})
            if isinstance(value, Mapping) and isinstance(target.get(key), dict):
                walk(target[key], value, child)
            elif key in target:
                target[key] = convert(target[key], child)

    walk(out, command_line, schema)
    return out


def default_config() -> dict[str, Any]:
    """The study's config with every default of the schema (the paper's study)."""
    return complete_config({})


def load_config_file(path: str, check_map_size: bool = True) -> dict[str, Any]:
    """Read a YAML config file and complete it (see :func:`complete_config`)."""
    import yaml

    try:
        with open(path) as handle:
            raw = yaml.safe_load(handle) or {}
    except OSError as error:
        raise ConfigError(f"cannot read config file {path!r}: {error}") from None
    except yaml.YAMLError as error:  # the line and column, in one line, no traceback
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(error, "problem", None) or str(error).splitlines()[0]
        raise ConfigError(f"config file {path!r} is not valid YAML{where}: {problem}") from None
    if not isinstance(raw, dict):
        raise ConfigError(
            f"config file {path!r} must hold a mapping of keys, got {type(raw).__name__}"
        )
    return complete_config(raw, check_map_size)


def min_map_pixels(config: dict[str, Any]) -> tuple[int, str]:
    """Smallest map side every configured transform accepts, and the setting that sets it.

    Each transform's own size rule (:mod:`nongauss.registry`).
    """

    sections = config["transforms"]
    return max(
        transform.min_pixels(sections[name])
        for name, transform in TRANSFORMS.items()
        if name in sections
    )


def _check_consistency(config: dict[str, Any], check_map_size: bool) -> None:

    _check_transform_sections(config)
    check_results_dir(config["results_dir"])
    for label, folder in config.get("comparison", {}).items():
        try:
            check_results_dir(folder)
        except ConfigError as error:
            raise ConfigError(
                str(error).replace("'results_dir'", f"'comparison.{label}'")
            ) from None
    for index, alpha in enumerate(config["alphas"]):
        # Paths, groups and the jobs' α all come from the label: it must be α itself
        # (0.8200001 would run as 0.82, beside a 0.82 of the same name).
        if float(alpha_label(alpha)) != alpha:
            raise ConfigError(
                f"config key 'alphas[{index}]' = {alpha!r} has more digits than the 6 "
                f"significant ones its file names keep: expected {alpha_label(alpha)}"
            )

    try:
        KSZParameters(**config["ksz"])
        SourceParameters(**config["sources"])
    except ValueError as error:
        raise ConfigError(f"config key {error}") from None
    if config["cmb"]["lensed"] and config["cosmology"]["lensed"]:
        raise ConfigError(
            "config key 'cmb.lensed' = true remaps the unlensed CMB by a lensing potential; "
            "with cosmology.lensed = true it would be lensed twice: expected "
            "cosmology.lensed: false"
        )
    hits = config["instrument"]["hits"]
    if hits not in HIT_PATTERNS:
        side = config["map"]["n_pixels"]
        name = f"'instrument.hits' = {hits!r}"
        try:
            depth = np.load(hits, allow_pickle=False)
        except (OSError, ValueError) as error:
            raise ConfigError(
                f"config key {name}: expected uniform, smooth or a readable .npy file ({error})"
            ) from None
        try:
            check_hits(depth, (side, side), name)
        except ValueError as error:
            raise ConfigError(f"config key {error}") from None
    n_pixels = config["map"]["n_pixels"]
    needed, setting = min_map_pixels(config)
    if check_map_size and n_pixels < needed:
        raise ConfigError(
            f"config key 'map.n_pixels' = {n_pixels} is too small for the largest "
            f"transform scale (set by {setting}): expected >= {needed}"
        )

    for name, transform in TRANSFORMS.items():
        if transform.check_options is not None and name in config["transforms"]:
            try:
                transform.check_options(config["transforms"][name])
            except ValueError as error:  # "<key>: <what is wrong>"
                key, _, reason = str(error).partition(": ")
                raise ConfigError(f"config key 'transforms.{name}.{key}': {reason}") from None
    nyquist = math.pi / math.radians(config["map"]["pixel_arcmin"] / 60.0)
    lmax = config["cosmology"]["lmax"]
    largest = _parsed_schema()["properties"]["cosmology"]["properties"]["lmax"]["maximum"]
    if nyquist > largest:
        # No lmax would do: the pixels are finer than the CAMB spectrum can reach.
        finest = 60.0 * math.degrees(math.pi / largest)
        raise ConfigError(
            f"config key 'map.pixel_arcmin' = {config['map']['pixel_arcmin']} asks for the "
            f"CMB spectrum up to multipole {nyquist:.0f}, beyond cosmology.lmax's largest "
            f"value {largest}: expected pixels of at least {finest:.3g} arcmin"
        )
    if lmax < nyquist:
        raise ConfigError(
            f"config key 'cosmology.lmax' = {lmax} is below the map's Nyquist "
            f"multipole {nyquist:.0f} (map.pixel_arcmin = "
            f"{config['map']['pixel_arcmin']}): expected >= {math.ceil(nyquist)}"
        )


#: Folders a study must never write into (nor below): the system's own.
SYSTEM_FOLDERS = (
    "/bin",
    "/boot",
    "/dev",
    "/etc",
    "/lib",
    "/lib64",
    "/proc",
    "/sbin",
    "/sys",
    "/usr",
    "/var",
)


def check_results_dir(value: str, project: str | None = None) -> None:
    """``results_dir`` is inside the project, or an absolute folder that is not the system's.

    Refused: a relative path that climbs out of the project (``..``), the root or a
    top-level folder (``/``, ``/home``), anything in a system folder (``/usr/...``), and
    the project folder (``project``, by default the working folder the workflow runs
    in) or a folder holding it, however written.
    """
    import os
    import posixpath

    project_folder = os.path.realpath(project if project is not None else os.getcwd())
    if posixpath.isabs(value):
        resolved = os.path.realpath(value)
        if resolved == project_folder or project_folder.startswith(resolved.rstrip("/") + "/"):
            raise ConfigError(
                f"config key 'results_dir' = {value!r} is the project folder or holds it: "
                "expected a folder inside it (results) or an absolute path elsewhere"
            )

    normal = posixpath.normpath(value)
    if not posixpath.isabs(normal):
        if normal == ".." or normal.startswith("../"):
            raise ConfigError(
                f"config key 'results_dir' = {value!r} leaves the project folder: expected a "
                "folder inside it (results, results/planck) or an absolute path"
            )
        if normal == ".":
            raise ConfigError(
                f"config key 'results_dir' = {value!r} is the project folder itself: expected "
                "a folder inside it (results)"
            )
        return
    parts = [part for part in normal.split("/") if part]
    if len(parts) < 2 or any(
        normal == folder or normal.startswith(folder + "/") for folder in SYSTEM_FOLDERS
    ):
        raise ConfigError(
            f"config key 'results_dir' = {value!r} is a system or top-level folder: expected "
            "a folder inside the project, or an absolute path below a folder of yours "
            "(/scratch/me/results)"
        )


def config_digest(section: Any) -> str:
    """SHA-256 (hex, 16 characters) of a config section in canonical JSON."""
    text = json.dumps(section, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def sections_used(config: dict[str, Any], *keys: str) -> dict[str, Any]:
    """The ``keys`` sections of a complete ``config`` as a job uses them: a disabled
    mask is ``{"enabled": False}`` alone, so that editing its other keys (holes, fill)
    reruns nothing and changes no digest (docs/outputs.md, what reruns); the config's
    ``plugins``, when it has any, go with every job's sections."""
    used = {key: config[key] for key in keys}
    if "mask" in used and not used["mask"]["enabled"]:
        used["mask"] = {"enabled": False}
    # Keys beyond the paper, left out at their defaults: the paper's study keeps the
    # digests (and files) it had before they existed.
    if "instrument" in used:
        instrument = used["instrument"]
        used["instrument"] = {
            key: value
            for key, value in instrument.items()
            if key not in _LATER_INSTRUMENT_DEFAULTS or value != _LATER_INSTRUMENT_DEFAULTS[key]
        }
    if "cmb" in used and not used["cmb"]["lensed"]:
        del used["cmb"]
    if config.get("plugins"):  # a job's settings import them, as the Snakefile did
        used["plugins"] = config["plugins"]
    return used
