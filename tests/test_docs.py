"""The documentation pages made from the code stay current."""

import importlib.util
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parent.parent / "docs"


def _module(name):
    spec = importlib.util.spec_from_file_location(name, DOCS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_configuration_page_is_made_from_the_current_schema():
    page = (DOCS / "configuration.md").read_text()
    assert page == _module("make_configuration").render(), (
        "docs/configuration.md is stale: run python docs/make_configuration.py"
    )


def test_the_configuration_page_lists_every_key_of_the_default_config():
    from nongauss.settings import default_config

    page = (DOCS / "configuration.md").read_text()

    def keys(node, prefix=""):
        for key, value in node.items():
            if isinstance(value, dict) and value:
                yield from keys(value, f"{prefix}{key}.")
            else:
                yield f"{prefix}{key}"

    missing = [key for key in keys(default_config()) if f"`{key}`" not in page]
    assert not missing


#: The developers' folder of specs, which a user's clone does not have (spelt in two
#: pieces so that this file does not cite it either).
DEVELOPERS_FOLDER = "shared" + "/"


@pytest.mark.parametrize("page", sorted(p.name for p in DOCS.glob("*.md")))
def test_no_page_cites_the_developers_specs(page):
    assert DEVELOPERS_FOLDER not in (DOCS / page).read_text()


def test_the_api_page_is_made_from_the_current_docstrings():
    page = (DOCS / "api.md").read_text()
    assert page == _module("make_api").render(), "docs/api.md is stale: run python docs/make_api.py"


def test_every_public_name_has_a_docstring_with_an_example():
    import nongauss

    missing = [
        name
        for name in nongauss.__all__
        if name != "__version__" and ">>>" not in (getattr(nongauss, name).__doc__ or "")
    ]
    assert missing == []
