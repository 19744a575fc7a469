"""Limits said before the work: memory and time estimates, refusals with the numbers."""

from __future__ import annotations

import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import nongauss
from nongauss import cli
from nongauss.analysis import estimate_cost
from nongauss.limits import MEMORY_VARIABLE, MemoryLimitError, available_memory

REPO = Path(__file__).resolve().parent.parent


def _map(side: int = 256) -> np.ndarray:
    return np.random.default_rng(0).standard_normal((side, side))


def test_the_memory_estimate_bounds_the_measured_peak_closely():
    image = _map(512)
    nongauss.analyse_map(image[:256, :256])  # imports and caches out of the measurement
    tracemalloc.start()
    nongauss.analyse_map(image)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    estimate = estimate_cost(image.shape).bytes
    assert peak <= estimate <= 1.4 * peak, (peak, estimate)


def test_the_estimate_grows_with_the_pixels_and_the_maps():
    small, large = estimate_cost((500, 500)), estimate_cost((1000, 1000), n_maps=3)
    assert large.bytes == pytest.approx(4 * small.bytes)
    assert large.seconds == pytest.approx(12 * small.seconds)
    only_owt = estimate_cost((1000, 1000), transforms=["owt"])
    assert only_owt.bytes < large.bytes / 10


def test_the_limit_variable_caps_the_available_memory(monkeypatch):
    monkeypatch.setenv(MEMORY_VARIABLE, "1e6")
    assert available_memory() == 1e6
    monkeypatch.setenv(MEMORY_VARIABLE, "lots")
    with pytest.raises(ValueError, match="NONGAUSS_MEMORY_LIMIT='lots'"):
        available_memory()


@pytest.mark.parametrize("value", ["nan", "-5", "0", "inf"])
def test_a_limit_variable_that_is_no_positive_size_is_refused(monkeypatch, value):
    # issue 29: nan disabled the limit, -5 read as "-5e-09 GB available"
    monkeypatch.setenv(MEMORY_VARIABLE, value)
    with pytest.raises(ValueError, match=f"NONGAUSS_MEMORY_LIMIT='{value}': expected a positive"):
        available_memory()


def test_analyse_map_refuses_a_map_above_the_memory_before_any_work(monkeypatch):
    monkeypatch.setenv(MEMORY_VARIABLE, "1e7")
    with pytest.raises(MemoryLimitError, match=r"256×256 map needs about 0\.\d+ GB .* 0\.01 GB"):
        nongauss.analyse_map(_map())
    table = nongauss.analyse_map(_map(), transforms=["atrous"], ignore_memory_limit=True)
    assert len(table) == 5


def test_the_cli_refuses_with_the_numbers_and_goes_on_with_the_flag(monkeypatch, tmp_path, capsys):
    path = tmp_path / "map.npy"
    np.save(path, _map())
    monkeypatch.setenv(MEMORY_VARIABLE, "1e7")
    assert cli.main(["analyse", str(path), "--twins", "0"]) == 2
    error = capsys.readouterr().err
    assert "GB" in error and "--ignore-memory-limit" in error and "Traceback" not in error
    args = ["analyse", str(path), "--twins", "2", "--transforms", "owt", "--ignore-memory-limit"]
    assert cli.main(args) == 0


def test_the_cli_announces_a_long_analysis(tmp_path, capsys, monkeypatch):
    path = tmp_path / "map.npy"
    np.save(path, _map())
    argv = ["analyse", str(path), "--twins", "2", "--transforms", "owt"]
    assert cli.main(argv) == 0
    assert "estimated" not in capsys.readouterr().err  # 3 maps of OWT: well under 10 s
    # 201 maps of the five transforms are estimated above the announcing threshold
    assert estimate_cost((256, 256), n_maps=201).seconds > cli.ANNOUNCE_SECONDS
    monkeypatch.setattr(cli, "ANNOUNCE_SECONDS", 0.0)  # announce even this small one
    assert cli.main(argv) == 0
    assert "256×256 map and 2 twins: about" in capsys.readouterr().err


@pytest.mark.slow
def test_a_study_above_the_memory_is_refused_before_any_job(tmp_path):
    command = [sys.executable, "-m", "snakemake", "-n", "--cores", "2"]
    environment = {**__import__("os").environ, MEMORY_VARIABLE: "1e9"}
    result = subprocess.run(
        command, cwd=REPO, env=environment, capture_output=True, text=True, check=False
    )
    assert result.returncode != 0
    assert "each job of the study on 500×500 maps needs about" in result.stdout + result.stderr
    assert "ignore_memory_limit=true" in result.stdout + result.stderr
    result = subprocess.run(
        [*command, "--config", "ignore_memory_limit=true"],
        cwd=REPO,
        env=environment,
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr[-2000:]


def test_a_map_wider_than_the_simulators_limit_meets_only_the_memory_check(
    monkeypatch, tmp_path, capsys
):
    # issue 29: an 8,200² map was refused through "config key 'map.n_pixels'", which the
    # user never set, and --ignore-memory-limit could not lift it
    path = tmp_path / "wide.npy"
    np.lib.format.open_memmap(path, mode="w+", dtype=np.float32, shape=(8200, 8200)).flush()
    monkeypatch.setenv(MEMORY_VARIABLE, "1e9")
    assert cli.main(["analyse", str(path), "--twins", "0", "--transforms", "atrous"]) == 2
    error = capsys.readouterr().err
    assert "8200×8200 map needs about" in error and "--ignore-memory-limit" in error, error
    assert "map.n_pixels" not in error
