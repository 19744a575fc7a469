"""Write docs/configuration.md from the config schema: every key, its type, range and default.

    python docs/make_configuration.py [--check]

The schema (src/nongauss/config.schema.yaml) is the one source of every key; this
page is made from it, and tests/test_docs.py fails when the page is not current.
``--check`` exits with status 1, and writes nothing, when the page differs.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import yaml

from nongauss.markdown import markdown_table, page_command

DOCS = Path(__file__).resolve().parent
SCHEMA = DOCS.parent / "src" / "nongauss" / "config.schema.yaml"
PAGE = DOCS / "configuration.md"

HEADER = """# Configuration

<!-- Made by docs/make_configuration.py from src/nongauss/config.schema.yaml: edit those. -->

`config/config.yaml` is the paper's study; every key below has its default there and
in the schema (`workflow/schemas/config.schema.yaml`), which is checked before any job
runs. Unknown keys are errors. A bad value stops the run with a message that names it:

    invalid configuration: config key 'alphas[0]' = 1.2 is invalid: expected a value >= 0 and <= 1

Write numbers with an exponent as `1.0e+13`: YAML (and so Snakemake) reads `1e13` as
text, and the message then says how to write it. Presets that sit on top of the
study, each in its own results folder: `config/tiny.yaml` (a first try, a minute),
`config/sweep.yaml` (the α sweep), `config/planck.yaml`, `config/act_spt.yaml`,
`config/instruments.yaml` (instruments), `config/ksz/*.yaml` (KSZ models,
[ksz_models.md](ksz_models.md)).

"""
COLUMNS = ["key", "type", "default", "allowed", "meaning"]


def _type(node: dict[str, Any]) -> str:
    kind = node.get("type", "")
    if kind == "array":
        return f"list of {node.get('items', {}).get('type', 'values')}"
    if "enum" in node:
        return "one of " + ", ".join(f"`{v}`" for v in node["enum"])
    return kind if isinstance(kind, str) else " or ".join(kind)


def _allowed(node: dict[str, Any]) -> str:
    parts = []
    items = node.get("items", {}) if node.get("type") == "array" else {}
    for source in (node, items):
        for key, text in (
            ("minimum", "≥ {}"),
            ("exclusiveMinimum", "> {}"),
            ("maximum", "≤ {}"),
            ("exclusiveMaximum", "< {}"),
            ("minItems", "at least {} items"),
        ):
            if key in source:
                parts.append(text.format(source[key]))
        if "enum" in source and source is items:
            parts.append("each one of " + ", ".join(f"`{v}`" for v in source["enum"]))
    return ", ".join(parts)


def _default(node: dict[str, Any]) -> str:
    if "default" not in node or isinstance(node["default"], dict) and not node["default"]:
        return "" if node.get("type") == "object" else "(none)"
    return f"`{yaml.safe_dump(node['default'], default_flow_style=True).strip()}`".replace(
        "\n...", ""
    )


def _rows(node: dict[str, Any], prefix: str = "") -> list[list[str]]:
    rows = []
    for key, child in node.get("properties", {}).items():
        name = f"{prefix}{key}"
        description = " ".join(str(child.get("description", "")).split())
        if child.get("type") == "object" and "properties" in child:
            rows.append([f"**`{name}`**", "section", "", "", description])
            rows += _rows(child, f"{name}.")
            continue
        rows.append([f"`{name}`", _type(child), _default(child), _allowed(child), description])
    return rows


def render() -> str:
    """The page's text from the schema."""

    schema = yaml.safe_load(SCHEMA.read_text())
    return HEADER + "\n".join(markdown_table(COLUMNS, _rows(schema))) + "\n"


if __name__ == "__main__":
    sys.exit(page_command(PAGE, render, __doc__.splitlines()[0]))
