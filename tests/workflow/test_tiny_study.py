"""The whole workflow end to end on config/tiny.yaml, in a temporary folder."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

pytestmark = pytest.mark.slow

WORKFLOW_FILES = ("Snakefile", "config", "workflow", "profiles")


def copy_workflow(repo: Path, target: Path) -> Path:
    target.mkdir(parents=True, exist_ok=True)
    for name in WORKFLOW_FILES:
        source = repo / name
        if source.is_dir():
            shutil.copytree(source, target / name)
        else:
            shutil.copy(source, target / name)
    return target


def run_snakemake(folder: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "snakemake", *args]
    result = subprocess.run(command, cwd=folder, capture_output=True, text=True, timeout=600)
    if check and result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed:\n{result.stdout}\n{result.stderr}")
    return result


@pytest.fixture(scope="module")
def tiny_run(repo, tmp_path_factory):
    folder = copy_workflow(repo, tmp_path_factory.mktemp("tiny"))
    run_snakemake(folder, "--cores", "2", "--configfile", "config/tiny.yaml")
    return folder


def test_kurtosis_table_structure(tiny_run):
    with open(tiny_run / "config" / "tiny.yaml") as handle:
        n_realisations = yaml.safe_load(handle)["realisations"]
    with h5py.File(tiny_run / "results" / "tables" / "kurtosis.h5") as table:
        assert "cmb" in table
        bands = table["cmb/atrous"]
        assert list(bands) == ["1", "2", "3", "4", "5"]
        for band in bands.values():
            assert band["kurtosis"].shape == (n_realisations,)
            assert np.all(np.isfinite(band["kurtosis"][...]))
            assert np.array_equal(band["realisation"][...], np.arange(n_realisations))
            assert band.attrs["n_realisations"] == n_realisations
            mean = band["kurtosis"][...].mean()
            assert band.attrs["kurtosis_mean"] == pytest.approx(mean)
            assert np.isfinite(band.attrs["skewness_std"])


def test_every_job_left_a_log_and_a_benchmark(tiny_run):
    logs = {p.parent.name for p in (tiny_run / "results" / "logs").rglob("*.log")}
    benchmarks = {
        p.relative_to(tiny_run / "results" / "benchmarks").parts[0]
        for p in (tiny_run / "results" / "benchmarks").rglob("*.tsv")
    }
    rules = {"cmb_spectrum", "simulate_cmb", "analyse_component", "kurtosis_table"}
    assert rules <= benchmarks
    assert {"cmb_spectrum", "simulate_cmb", "kurtosis_table"} <= logs


def test_second_run_does_nothing(tiny_run):
    result = run_snakemake(tiny_run, "--cores", "2", "--configfile", "config/tiny.yaml")
    assert "Nothing to be done" in result.stdout + result.stderr


def test_one_core_gives_the_same_bytes(repo, tiny_run, tmp_path):
    folder = copy_workflow(repo, tmp_path / "one_core")
    run_snakemake(folder, "--cores", "1", "--configfile", "config/tiny.yaml")
    table = Path("results/tables/kurtosis.h5")
    assert (folder / table).read_bytes() == (tiny_run / table).read_bytes()


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        ({"alphas": [1.2]}, "alphas[0]"),
        ({"map": {"n_pixels": 64, "pixel_arcmin": 1.5}}, "map.n_pixels"),
        ({"realisations": -1}, "realisations"),
    ],
)
def test_bad_config_stops_before_any_job(repo, tmp_path, edit, key):
    folder = copy_workflow(repo, tmp_path / "bad")
    with open(folder / "config" / "tiny.yaml") as handle:
        config = yaml.safe_load(handle)
    config.update(edit)
    with open(folder / "config" / "bad.yaml", "w") as handle:
        yaml.safe_dump(config, handle)
    result = run_snakemake(folder, "--cores", "2", "--configfile", "config/bad.yaml", check=False)
    assert result.returncode != 0
    assert key in result.stdout + result.stderr
    assert not (folder / "results").exists()
