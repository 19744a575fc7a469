"""The registry is an object: built fresh by ``default_registry()``, added to only by
what a config or an installed package's entry points name (docs/extending.md)."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from nongauss.registry import (
    REGISTRY,
    Registry,
    Transform,
    default_registry,
    entry_point_plugins,
)


def _toy(name: str, role: str | None = None) -> Transform:
    return Transform(
        name=name,
        function=lambda image, **options: [],
        band_labels=lambda options: ["1"],
        min_pixels=lambda options: (8, f"transforms.{name}"),
        title=lambda table: name,
        short=lambda table: name.upper(),
        product_role=role,
    )


def test_a_default_registry_holds_the_built_in_entries_and_nothing_else():
    registry = default_registry()
    assert list(registry.transforms) == ["owt", "atrous", "ridgelet", "curvelet"]
    assert list(registry.components) == ["cmb", "ksz", "cs", "ps", "tsz"]
    # the paper's three are stored maps; the contaminants are drawn in the mixtures
    contaminants = [name for name, c in registry.components.items() if c.contaminant]
    assert contaminants == ["ps", "tsz"]
    assert registry.plugins == []
    # A fresh object each time: adding to one leaves the others, and the process's, alone.
    registry.register_transform(_toy("toy"))
    assert "toy" not in default_registry().transforms
    assert "toy" not in REGISTRY.transforms


def test_a_registry_answers_from_its_own_entries_only():
    registry = default_registry()
    names = ["atrous", "owt", "ridgelet16", "curvelet", "wave"]
    assert ("atrous", "wave") not in registry.product_pairs(names)
    registry.register_transform(_toy("wave", role="directional"))
    pairs = registry.product_pairs(names)
    assert ("atrous", "wave") in pairs and ("owt", "wave") in pairs
    assert registry.transform_of("wave").name == "wave"
    with pytest.raises(ValueError, match="no registered transform makes the table 'wave'"):
        default_registry().transform_of("wave")
    # Unmeasured: planned as the costliest measured entry (the curvelet's figures).
    assert registry.transform_cost(registry.transforms["wave"]) == registry.transform_cost(
        registry.transforms["curvelet"]
    )


def test_registering_a_name_twice_or_a_bad_role_is_refused():
    registry = Registry()
    registry.register_transform(_toy("toy"))
    with pytest.raises(ValueError, match="already registered"):
        registry.register_transform(_toy("toy"))
    registry.register_transform(_toy("toy", role="wavelet"), replace=True)
    assert registry.transforms["toy"].product_role == "wavelet"
    with pytest.raises(ValueError, match="product_role must be"):
        registry.register_transform(_toy("odd", role="scalar"))


def test_an_installed_packages_entry_point_registers_its_transform_when_a_config_loads(
    tmp_path,
):
    # An installed package, as pip leaves it: a module and a dist-info naming it.
    (tmp_path / "toy_ep_plugin.py").write_text(
        textwrap.dedent(
            """
            from nongauss.registry import Transform, register_transform
            register_transform(Transform(
                name="toyep", function=lambda image, **o: [], band_labels=lambda o: ["1"],
                min_pixels=lambda o: (8, "transforms.toyep"), title=lambda t: "toy",
                short=lambda t: "TOY"))
            """
        )
    )
    info = tmp_path / "toy_ep_plugin-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: toy-ep-plugin\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[nongauss.plugins]\ntoy = toy_ep_plugin\n")
    script = textwrap.dedent(
        f"""
        import sys
        sys.path.insert(0, {str(tmp_path)!r})
        from nongauss.registry import REGISTRY, entry_point_plugins
        assert "toyep" not in REGISTRY.transforms, "imported before any config"
        assert entry_point_plugins() == ["toy_ep_plugin"]
        from nongauss.config import default_config
        default_config()
        assert "toyep" in REGISTRY.transforms
        assert REGISTRY.plugins == ["toy_ep_plugin"], REGISTRY.plugins
        """
    )
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


def test_this_environment_declares_no_entry_point_plugin():
    # The suite's own tables assume the built-ins only.
    assert entry_point_plugins() == []
