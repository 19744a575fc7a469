"""Write docs/api.md from the docstrings of nongauss's flat public API.

    python docs/make_api.py [--check]

Every name of ``nongauss.__all__``: its signature and its docstring as written (the
examples in them run in tests/test_doctests.py). tests/test_docs.py fails when the
page is not current; ``--check`` exits with status 1, and writes nothing, when it differs.
"""

from __future__ import annotations

import inspect
import sys
from pathlib import Path

import nongauss
from nongauss.markdown import page_command

PAGE = Path(__file__).resolve().parent / "api.md"

HEADER = """# The public API

<!-- Made by docs/make_api.py from the docstrings: edit those. -->

`import nongauss` gives these names (each loads its module on first use); the
subpackages (`nongauss.sims`, `nongauss.sky`, `nongauss.masks`, `nongauss.stats`, …) hold
the rest, in the layers of [layers.md](layers.md).
"""


def _entry(name: str) -> list[str]:
    item = getattr(nongauss, name)
    kind = "class" if inspect.isclass(item) else "function"
    try:
        signature = f"{name}{inspect.signature(item)}"
    except (TypeError, ValueError):
        signature = name
    home = f"{item.__module__}.{item.__qualname__}"
    doc = inspect.cleandoc(item.__doc__ or "(no docstring)")
    return [f"## `{name}`", "", f"{kind} `{home}`", "", "```", signature, "```", "", doc, ""]


def render() -> str:
    lines = [HEADER]
    for name in nongauss.__all__:
        if name != "__version__":
            lines += _entry(name)
    return "\n".join(lines).rstrip() + "\n"


if __name__ == "__main__":
    sys.exit(page_command(PAGE, render, __doc__.splitlines()[0]))
