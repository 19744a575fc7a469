"""Interrupted runs, reruns exactly as needed, corrupted intermediate files (issue 8)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from smk_helpers import copy_workflow, run_snakemake, scheduled_jobs

pytestmark = pytest.mark.slow

TABLES = (Path("results/tiny/tables/kurtosis.h5"), Path("results/tiny/tables/products.h5"))


def test_killed_run_resumes_to_the_same_bytes(repo, tiny_run, tmp_path):
    folder = copy_workflow(repo, tmp_path / "killed")
    # the tables only (what the test compares): the figures read them, drawing nothing
    tables = [str(table) for table in TABLES]
    run = ["--cores", "2", "--configfile", "config/tiny.yaml"]
    process = subprocess.Popen(
        [sys.executable, "-m", "snakemake", *run, "--", *tables],
        cwd=folder,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    stats = folder / "results" / "tiny" / "stats"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and len(list(stats.rglob("*.h5"))) < 4:
        time.sleep(0.2)
    os.killpg(process.pid, signal.SIGKILL)  # the whole process tree, mid-run
    process.wait()
    assert not (folder / TABLES[0]).exists(), "the run finished before it was killed"
    # No file that looks complete is half-written: every stats file present reads.
    from nongauss.io import read_stats

    for path in stats.rglob("*.h5"):
        read_stats(path)
    # A killed Snakemake leaves its lock: release it, then resume (README, "Interrupted runs").
    run_snakemake(folder, "--configfile", "config/tiny.yaml", "--unlock")
    run_snakemake(folder, *run, "--rerun-incomplete", "--", *tables)
    for table in TABLES:
        assert (folder / table).read_bytes() == (tiny_run / table).read_bytes()


def _edit(folder: Path, name: str, text: str) -> str:
    (folder / "config" / name).write_text(text)
    return f"config/{name}"


def test_editing_a_ridgelet_setting_reruns_only_analyses_and_tables(tiny_run):
    edit = _edit(tiny_run, "ridgelet.yaml", "transforms:\n  ridgelet:\n    overlap: false\n")
    jobs = scheduled_jobs(tiny_run, "config/tiny.yaml", edit)
    # sky and strings jobs analyse the maps they simulate: their maps come out the same
    # bytes, and what reads maps only (the string normalisation, Figs. 1 and 2, ~7 s
    # together) is redone too; never CAMB or the cluster model.
    analyses = {"sky_last": 1, "strings_last": 1, "analyse_d1_last": 1}
    analyses["analyse_mixtures_last"] = 2
    analyses |= dict.fromkeys(["string_normalisation", "fig1_maps", "fig2_spectra"], 1)
    tables = dict.fromkeys(
        ["kurtosis_table", "paper_tables", "summary", "band_figures", "detection", "all"], 1
    )
    assert jobs == analyses | tables


def test_an_instrument_reruns_only_the_jobs_that_make_mixtures(tiny_run):
    edit = _edit(
        tiny_run, "beam.yaml", "instrument:\n  beam_fwhm_arcmin: 5\n  noise_uk_arcmin: 45\n"
    )
    jobs = scheduled_jobs(tiny_run, "config/tiny.yaml", edit)
    tables = dict.fromkeys(
        ["kurtosis_table", "paper_tables", "summary", "band_figures", "detection", "all"], 1
    )
    # The mixture jobs only (D1, D2 and D3 of the batch), no simulation, no map.
    assert jobs == {"analyse_d1_last": 1, "analyse_mixtures_last": 2} | tables


def test_editing_a_disabled_mask_reruns_nothing(tiny_run):
    # issue 29: mask.holes edited while mask.enabled is false reran every analysis
    edit = _edit(tiny_run, "holes.yaml", "mask:\n  enabled: false\n  holes: 7\n  fill: mean\n")
    assert scheduled_jobs(tiny_run, "config/tiny.yaml", edit) == {}


def test_editing_the_root_seed_reruns_every_random_thing(tiny_run):
    edit = _edit(tiny_run, "seed.yaml", "root_seed: 7\n")
    jobs = scheduled_jobs(tiny_run, "config/tiny.yaml", edit)
    assert jobs["sky_last"] == 1 and jobs["strings_last"] == 1
    assert jobs["analyse_d1_last"] == 1 and jobs["analyse_mixtures_last"] == 2
    assert jobs["string_normalisation"] == 1
    assert {"fig1_maps", "fig2_spectra", "kurtosis_table", "summary"} <= set(jobs)
    # CAMB and the cluster model draw nothing: they stay.
    assert "cmb_spectrum" not in jobs and "cluster_model" not in jobs


def _truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[:500])


def _change_a_value(path: Path) -> None:
    import h5py

    with h5py.File(path, "r+") as handle:  # a value changed, its checksum left as it was
        handle["kurtosis"][0] += 1.0


@pytest.mark.parametrize("damage", [_truncate, _change_a_value], ids=["truncated", "changed"])
def test_a_corrupt_intermediate_names_itself_and_its_remedy(repo, tiny_run, tmp_path, damage):
    folder = copy_workflow(repo, tmp_path / "corrupt")
    for name in ("results", ".snakemake"):
        subprocess.run(["cp", "-a", str(tiny_run / name), str(folder / name)], check=True)
    victim = folder / "results" / "tiny" / "stats" / "cmb" / "0001.h5"
    damage(victim)
    result = run_snakemake(
        folder,
        "--cores",
        "2",
        "--configfile",
        "config/tiny.yaml",
        "--forcerun",
        "kurtosis_table",
        check=False,
    )
    assert result.returncode != 0
    log = (folder / "results" / "tiny" / "logs" / "kurtosis_table" / "job.log").read_text()
    assert "results/tiny/stats/cmb/0001.h5" in log
    command = "snakemake --cores 2 --configfile config/tiny.yaml"
    assert f"regenerate it with: {command} --force results/tiny/stats/cmb/0001.h5" in log
    assert "Traceback" not in log  # the message, not a traceback from inside h5py


def test_a_corrupt_table_names_the_runs_own_command_as_its_remedy(repo, tiny_run, tmp_path):
    """Issue 29: a corrupt kurtosis.h5 gave "snakemake --cores 2", without the run's
    --configfile (which would regenerate the default study's tables, not this one's)."""
    folder = copy_workflow(repo, tmp_path / "corrupt_table")
    for name in ("results", ".snakemake"):
        subprocess.run(["cp", "-a", str(tiny_run / name), str(folder / name)], check=True)
    _truncate(folder / "results" / "tiny" / "tables" / "kurtosis.h5")
    # only paper_tables runs (its siblings that read kurtosis.h5 would race it to fail)
    args = ["--cores", "2", "--configfile", "config/tiny.yaml", "--forcerun", "paper_tables"]
    result = run_snakemake(folder, *args, "--until", "paper_tables", check=False)
    assert result.returncode != 0
    log = next((folder / "results" / "tiny" / "logs" / "paper_tables").rglob("*.log")).read_text()
    command = "snakemake --cores 2 --configfile config/tiny.yaml --forcerun kurtosis_table"
    assert "results/tiny/tables/kurtosis.h5" in log and f"regenerate it with: {command}" in log
    assert "Traceback" not in log
    run_snakemake(folder, *command.split()[1:])  # the remedy, as said, repairs the run
    for table in TABLES:
        assert (folder / table).read_bytes() == (tiny_run / table).read_bytes(), table


@pytest.mark.parametrize(
    ("source", "victim", "rule", "held"),
    [
        ("maps/cmb/0000.h5", "maps/cmb/0001.h5", "analyse_d1", "realisation = 0"),
        ("maps/cmb/0001.h5", "maps/ksz/0001.h5", "analyse_d1", "component = 'cmb'"),
        ("stats/d1/0000.h5", "stats/d1/0001.h5", "kurtosis_table", "realisation = [0]"),
    ],
    ids=["cmb-over-cmb", "cmb-over-ksz", "stats-over-stats"],
)
def test_a_file_copied_over_another_is_refused_not_analysed(
    repo, tiny_run, tmp_path, source, victim, rule, held
):
    """Issue 29: a copied map has a valid checksum; its identity is what gives it away."""
    folder = copy_workflow(repo, tmp_path / "copied")
    for name in ("results", ".snakemake"):
        subprocess.run(["cp", "-a", str(tiny_run / name), str(folder / name)], check=True)
    results = folder / "results" / "tiny"
    subprocess.run(["cp", str(results / source), str(results / victim)], check=True)
    result = run_snakemake(folder, "--cores", "2", "--configfile", "config/tiny.yaml", check=False)
    assert result.returncode != 0
    log = next((results / "logs" / rule).rglob("*.log")).read_text()
    assert f"results/tiny/{victim}' holds {held}" in log
    assert f"--force results/tiny/{victim}" in log and "Traceback" not in log
    for table in TABLES:  # nothing was rebuilt from the wrong file (a failed job's is removed)
        stays = not (folder / table).exists()
        assert stays or (folder / table).read_bytes() == (tiny_run / table).read_bytes()


def test_a_study_whose_ksz_maps_are_all_empty_runs_to_the_end(repo, tmp_path):
    # Clusters above 3e15 Msun/h: rarer than one a map, every KSZ map is empty. A valid
    # config: its KSZ bands have no moments (NaN, left blank), the rest of the study stands.
    folder = copy_workflow(repo, tmp_path / "empty")
    (folder / "config" / "empty_ksz.yaml").write_text(
        "realisations: 3\nksz:\n  mass_min: 3.0e+15\n"
    )
    run_snakemake(
        folder, "--cores", "2", "--configfile", "config/tiny.yaml", "config/empty_ksz.yaml"
    )
    from nongauss.io import read_kurtosis_table, read_stats

    stats = read_stats(folder / "results" / "tiny" / "stats" / "ksz" / "0001.h5")
    assert stats["kurtosis"].isna().all()
    summary = read_kurtosis_table(folder / "results" / "tiny" / "tables" / "kurtosis.h5")
    ksz = summary[summary["group"] == "ksz"]
    assert len(ksz) == 44 and ksz["kurtosis_mean"].isna().all()
    assert (ksz["n_realisations"] == 0).all()
    d1 = summary[summary["group"] == "d1"]
    assert np.isfinite(d1["normalised_kurtosis"]).all()
    assert "| Curvelets |  |  |  |" in (folder / "results/tiny/tables/table2_ksz.md").read_text()
    assert "every ksz map is empty" in (folder / "results" / "tiny" / "summary.md").read_text()
    assert "KSZ map without any cluster" in (folder / "results/tiny/logs/sky/000.log").read_text()


@pytest.mark.parametrize("alphas", ["[5.0e-05, 0.82]", "[1.0e-06]", "[0.333333]"])
def test_every_alpha_the_schema_accepts_plans_its_jobs(repo, tmp_path, alphas):
    # alphas: [5.0e-05] is valid, but its label "5e-05" failed the wildcard's [0-9.]+.
    folder = copy_workflow(repo, tmp_path / "alphas")
    (folder / "config" / "alphas.yaml").write_text(f"alphas: {alphas}\n")
    jobs = scheduled_jobs(folder, "config/tiny.yaml", "config/alphas.yaml")
    assert jobs["analyse_mixtures_last"] == 2 * len(alphas.split(","))


def test_an_alpha_given_on_the_command_line_plans_its_jobs(repo, tmp_path):
    folder = copy_workflow(repo, tmp_path / "command_line")
    jobs = scheduled_jobs(folder, "config/tiny.yaml", "--config", "alphas=[0.9]")
    assert jobs["analyse_mixtures_last"] == 2
