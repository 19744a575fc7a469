"""A transform registered from outside the package runs through the whole tiny study."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from smk_helpers import copy_workflow, run_snakemake

pytestmark = pytest.mark.slow

PLUGIN = Path(__file__).parent / "plugins" / "toy_laplacian.py"


def test_a_plugin_transform_runs_in_every_job_and_lands_in_the_tables(repo, tmp_path):
    folder = copy_workflow(repo, tmp_path / "study")
    plugins = tmp_path / "plugins"
    plugins.mkdir()
    shutil.copy(PLUGIN, plugins / PLUGIN.name)
    config = yaml.safe_load((folder / "config" / "tiny.yaml").read_text())
    config |= {
        "realisations": 3,
        "plugins": ["toy_laplacian"],
        "transforms": {"laplacian": {"step": 2}},
        "results_dir": "results/toy",
    }
    (folder / "config" / "toy.yaml").write_text(yaml.safe_dump(config))
    environment = os.environ | {
        "PYTHONPATH": os.pathsep.join(filter(None, [str(plugins), os.environ.get("PYTHONPATH")]))
    }
    run_snakemake(folder, "--cores", "2", "--configfile", "config/toy.yaml", env=environment)
    with h5py.File(folder / "results" / "toy" / "tables" / "kurtosis.h5") as table:
        for group in ("cmb", "ksz", "d1", "g1", "d2/alpha_0.82", "g3/alpha_0.82"):
            band = table[f"{group}/laplacian/1"]
            assert band["kurtosis"].shape == (3,)
            assert np.all(np.isfinite(band["kurtosis"][...]))
        # The clusters are sharp: their Laplacian is very non-Gaussian, the twin's is not.
        assert table["ksz/laplacian/1"].attrs["kurtosis_mean"] > 3
        assert abs(table["g1/laplacian/1"].attrs["kurtosis_mean"]) < 1
        assert "owt" in table["d1"]  # the paper's transforms are still there
    tables = folder / "results" / "toy" / "tables"
    assert "Laplacian (toy)" in (tables / "table4_d1.md").read_text()
    assert (folder / "results" / "toy" / "summary.md").exists()


def test_an_unregistered_transform_section_is_refused_before_any_job(repo, tmp_path):
    folder = copy_workflow(repo, tmp_path / "study")
    result = run_snakemake(
        folder, "-n", "--config", "transforms={'laplacian': {'step': 2}}", check=False
    )
    assert result.returncode != 0
    assert "transforms.laplacian" in result.stderr + result.stdout
    assert "no transform of that name is registered" in result.stderr + result.stdout
