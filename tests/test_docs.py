"""The documentation pages made from the code stay current."""

import importlib.util
import re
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


def _headline_row(title: str, first_cell: str) -> list[float]:
    """The numbers of the row of docs/headline.md's table ``title`` that starts so."""
    text = (DOCS / "headline.md").read_text()
    table = text[text.index(title) :]
    line = next(row for row in table.splitlines() if row.startswith(f"| {first_cell} |"))
    cells = [cell.strip() for cell in line.strip("|").split("|")]
    return [float(c) for c in cells if c.replace(".", "", 1).replace("-", "", 1).isdigit()]


def test_the_readmes_headline_numbers_are_those_of_the_generated_page():
    # issue 30: every number the README quotes comes from a generated page
    readme = (DOCS.parent / "README.md").read_text()
    product = _headline_row("Table 7:", "𝒦_AT × 𝒦_CUR")
    shown = " | ".join(
        f"{value:,.0f} ± {error:,.0f}".replace(",", " ") if value > 1 else f"{value} ± {error}"
        for value, error in zip(product[0:6:2], product[1:6:2], strict=True)
    )
    assert f"| this study | {shown} |" in readme
    curvelet, owt = (
        _headline_row("Table 5:", "Curvelets"),
        _headline_row("Table 5:", "Bi-orthogonal Wavelet"),
    )
    assert (
        f"𝒦 = {curvelet[-1 - 1]:.0f} ± {curvelet[-1]:.0f} against {owt[-2]:.0f} ± {owt[-1]:.0f}"
        in (readme)
    )


@pytest.mark.parametrize("script", sorted(p.name for p in DOCS.glob("*.py")))
def test_every_docs_script_imports(script, monkeypatch):
    # The pages' generators run seldom (minutes each): a moved name must fail here, not
    # on the next regeneration (docs/ksz_models.py imported `simulate` from its old home).
    import importlib.util

    monkeypatch.syspath_prepend(str(DOCS))  # they import each other (make_headline)
    spec = importlib.util.spec_from_file_location(script.removesuffix(".py"), DOCS / script)
    spec.loader.exec_module(importlib.util.module_from_spec(spec))


def test_the_readmes_g_mu_and_ksz_share_are_those_of_the_generated_pages():
    # issue 30: the README said 1.8 % where docs/ksz_models.md said 0.017
    readme = (DOCS.parent / "README.md").read_text()
    headline = (DOCS / "headline.md").read_text()
    g_mu = re.search(r"are those of Gμ = (\d\.\d+)e-0(\d)\.", headline)
    mantissa, exponent = float(g_mu.group(1)), int(g_mu.group(2))
    assert f"Gμ = {mantissa:.1f}·10⁻{'⁰¹²³⁴⁵⁶⁷⁸⁹'[exponent]}" in readme
    models = (DOCS / "ksz_models.md").read_text()
    row = re.search(r"\| study default \| the study's \| [^|]+ \| ([0-9.]+) \|", models)
    share = float(row.group(1))
    for page in (readme, (DOCS / "science.md").read_text()):
        assert f"{100 * share:.1f} % of the variance of D1's first à trous" in page
