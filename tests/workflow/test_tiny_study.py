"""The whole workflow end to end on config/tiny.yaml, in a temporary folder."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from smk_helpers import copy_workflow, run_snakemake, scheduled_jobs

pytestmark = pytest.mark.slow


def test_kurtosis_table_structure(tiny_run):
    with open(tiny_run / "config" / "tiny.yaml") as handle:
        n_realisations = yaml.safe_load(handle)["realisations"]
    groups = {
        "cmb": n_realisations,
        "ksz": n_realisations,
        "cs": 3,
        "d1": n_realisations,
        "g1": n_realisations,
        "d2/alpha_0.82": n_realisations,
        "g2/alpha_0.82": n_realisations,
        "d3/alpha_0.82": n_realisations,
        "g3/alpha_0.82": n_realisations,
    }
    with h5py.File(tiny_run / "results" / "tiny" / "tables" / "kurtosis.h5") as table:
        for group, count in groups.items():
            bands = table[f"{group}/atrous"]
            assert list(bands) == ["1", "2", "3", "4", "5"]
            for band in bands.values():
                assert band["kurtosis"].shape == (count,)
                assert np.all(np.isfinite(band["kurtosis"][...]))
                assert np.array_equal(band["realisation"][...], np.arange(count))
                assert band.attrs["n_realisations"] == count
                mean = band["kurtosis"][...].mean()
                assert band.attrs["kurtosis_mean"] == pytest.approx(mean)
                assert np.isfinite(band.attrs["skewness_std"])
        # The clusters are non-Gaussian at the finest scale, their mixture's twin is not.
        assert table["ksz/atrous/1"].attrs["kurtosis_mean"] > 3
        assert abs(table["g1/atrous/1"].attrs["kurtosis_mean"]) < 0.5
        # Every alpha carries the string tension of its normalised strings.
        with h5py.File(
            tiny_run / "results" / "tiny" / "maps" / "cs" / "normalisation.h5"
        ) as scalars:
            factor = float(scalars.attrs["factor"])
        g_mu = table["d2/alpha_0.82/owt/1,3"].attrs["g_mu"]
        assert g_mu == pytest.approx(np.sqrt(1 - 0.82) * factor * 1e-6, rel=1e-12)
        assert "g_mu" not in table["d1/owt/1,3"].attrs
    summary = (tiny_run / "results" / "tiny" / "summary.md").read_text()
    assert f"| 0.82 | 0.18 | {g_mu:.3g} |" in summary


def test_every_job_left_a_log_and_a_benchmark(tiny_run):
    rules = {
        "cmb_spectrum",
        "cluster_model",
        "sky",
        "strings",
        "string_normalisation",
        "analyse_d1",
        "analyse_mixtures",
        "kurtosis_table",
        "paper_tables",
        "summary",
        "fig1_maps",
        "fig2_spectra",
        "band_figures",
        "detection",
    }
    for kind, suffix in (("logs", "*.log"), ("benchmarks", "*.tsv")):
        top = tiny_run / "results" / "tiny" / kind
        assert {p.relative_to(top).parts[0] for p in top.rglob(suffix)} == rules
    # Realisations go ten to a job (the 3 of the tiny study: one sky job for their CMB
    # and KSZ maps, one for D1, one per (mixture, alpha) for D2 and D3), and string maps
    # too (its 3: one job).
    benchmarks = tiny_run / "results" / "tiny" / "benchmarks"
    counts = {"sky": 1, "strings": 1, "analyse_d1": 1, "analyse_mixtures": 2}
    for rule, count in counts.items():
        assert len(list((benchmarks / rule).rglob("*.tsv"))) == count


def test_batches_write_each_realisation_to_its_own_files(tiny_run, tmp_path):
    """11 realisations: a full batch (rules sky, analyse_*) and a last batch of one.

    Every per-map file holds its own realisation, and the first three come out the same
    bytes as in the tiny study's single, shorter batch (rules sky_last, analyse_*_last).
    """
    from nongauss.io import read_map, read_stats

    folder = tmp_path / "eleven"
    shutil.copytree(tiny_run, folder, symlinks=True)
    targets = [
        f"results/tiny/stats/{kind}/{label}.h5"
        for kind in ("cmb", "ksz", "d1", "d2/alpha_0.82", "d3/alpha_0.82")
        for label in ("0000", "0002", "0009", "0010")
    ]
    # the tiny study's three string maps, shared (by default there would be eleven, and
    # the ensemble's normalisation, so D2 and D3, would change)
    (folder / "config" / "eleven.yaml").write_text("realisations: 11\nstrings:\n  n_maps: 3\n")
    eleven = ("config/eleven.yaml", "--", *targets)
    jobs = scheduled_jobs(folder, "config/tiny.yaml", *eleven)
    batch_rules = ("sky", "analyse_d1", "analyse_mixtures")
    per_batch = {"sky": 1, "analyse_d1": 1, "analyse_mixtures": 2}  # D2 and D3
    assert jobs == {
        f"{rule}{last}": per_batch[rule] for rule in batch_rules for last in ("", "_last")
    }
    run_snakemake(folder, "--cores", "2", "--configfile", "config/tiny.yaml", *eleven)
    results, original = folder / "results" / "tiny", tiny_run / "results" / "tiny"
    for target in targets:
        label = Path(target).stem
        assert set(read_stats(folder / target)["realisation"]) == {int(label)}, target
        if label in ("0000", "0002"):
            assert (folder / target).read_bytes() == (tiny_run / target).read_bytes(), target
    for label in ("0000", "0002"):
        for component in ("cmb", "ksz"):
            path = f"maps/{component}/{label}.h5"
            assert (results / path).read_bytes() == (original / path).read_bytes()
    image, attributes = read_map(results / "maps" / "cmb" / "0010.h5")
    assert attributes["realisation"] == 10 and image.shape == (256, 256)


def test_figures_are_pngs(tiny_run):
    names = ["fig1_maps", "fig2_spectra", "detection_vs_string_fraction", "roc_single_map"] + [
        f"{name}_alpha_0.82" for name in ("kurtosis_bands", "normalised_kurtosis", "products")
    ]
    for name in names:
        path = tiny_run / "results" / "tiny" / "figures" / f"{name}.png"
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_tables_products_and_summary(tiny_run):
    from nongauss.datasets import paper_table_names
    from nongauss.io import read_kurtosis_table, read_products_table

    tables = tiny_run / "results" / "tiny" / "tables"
    for name in paper_table_names(["0.82"]):
        assert (tables / f"{name}.csv").stat().st_size > 0
        assert (tables / f"{name}.md").read_text().startswith("### ")
    assert "Table A4" in (tables / "paper_tables.md").read_text()
    summary = read_kurtosis_table(tables / "kurtosis.h5")
    d1 = summary[summary["group"] == "d1"]
    assert np.all(np.isfinite(d1["normalised_kurtosis"]))
    products = read_products_table(tables / "products.h5")
    assert set(products["group"]) == {"d1", "d2/alpha_0.82", "d3/alpha_0.82"}
    assert set(products["product"]) == {
        f"{a}_x_{b}" for a in ("atrous", "owt") for b in ("curvelet", "ridgelet16", "ridgelet32")
    }
    text = (tiny_run / "results" / "tiny" / "summary.md").read_text()
    assert text.count("## (") == 7
    assert "Smallest string power fraction" in text and "Single-map detection rates" in text
    from nongauss.io import read_frames

    detection = read_frames(tables / "detection.h5")
    assert {"curves/d2", "limits/d3", "single_map/d1"} <= set(detection)
    assert text.count("reproduced") >= 7


def test_report_builds(tiny_run):
    run_snakemake(
        tiny_run, "--configfile", "config/tiny.yaml", "--report", "results/tiny/report.html"
    )
    report = (tiny_run / "results" / "tiny" / "report.html").read_text(errors="replace")
    assert "fig1_maps.png" in report


def test_adding_an_alpha_runs_only_its_mixtures(tiny_run):
    (tiny_run / "config" / "two_alphas.yaml").write_text("alphas: [0.82, 0.9]\n")
    jobs = scheduled_jobs(tiny_run, "config/tiny.yaml", "config/two_alphas.yaml")
    # No simulation, no D1 and no analysis of the existing alpha: only the new alpha's
    # mixtures, the tables they feed and the figures of both alphas.
    tables = {"kurtosis_table", "paper_tables", "summary", "detection", "all"}
    assert jobs == {"analyse_mixtures_last": 2, "band_figures": 2} | dict.fromkeys(tables, 1)


def test_second_run_does_nothing(tiny_run):
    result = run_snakemake(tiny_run, "--cores", "2", "--configfile", "config/tiny.yaml")
    assert "Nothing to be done" in result.stdout + result.stderr


def test_one_core_gives_the_same_bytes(repo, tiny_run, tmp_path):
    # the tables only: the figures and the report read them and draw nothing at random
    folder = copy_workflow(repo, tmp_path / "one_core")
    tables = ("results/tiny/tables/kurtosis.h5", "results/tiny/tables/products.h5")
    run_snakemake(folder, "--cores", "1", "--configfile", "config/tiny.yaml", "--", *tables)
    for table in tables:
        assert (folder / table).read_bytes() == (tiny_run / table).read_bytes(), table


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        ({"alphas": [1.2]}, "alphas[0]"),
        ({"map": {"n_pixels": 200, "pixel_arcmin": 1.5}}, "map.n_pixels"),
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


def test_studies_are_compared_side_by_side(repo, tiny_run, tmp_path):
    folder = copy_workflow(repo, tmp_path / "compare")
    for name in ("results", ".snakemake"):
        subprocess.run(["cp", "-a", str(tiny_run / name), str(folder / name)], check=True)
    edit = folder / "config" / "compare.yaml"
    edit.write_text("comparison:\n  this study: results/tiny\n  Planck-like: results/planck\n")
    # A study that was not run stops the workflow, naming the key and the remedy.
    result = run_snakemake(folder, "-n", "--configfile", "config/tiny.yaml", str(edit), check=False)
    assert result.returncode != 0
    message = result.stdout + result.stderr
    assert "config key 'comparison.Planck-like' = 'results/planck'" in message
    assert "expected results/planck/tables/detection.h5 and " in message
    assert "Traceback" not in message
    # Once it exists (here: this study's tables again), only the comparison runs.
    other = folder / "results" / "planck" / "tables"
    other.mkdir(parents=True)
    for table in ("detection.h5", "kurtosis.h5", "products.h5"):
        shutil.copy(folder / "results" / "tiny" / "tables" / table, other / table)
    jobs = scheduled_jobs(folder, "config/tiny.yaml", str(edit))
    assert jobs == {"compare_studies": 1, "all": 1}
    run_snakemake(folder, "--cores", "2", "--configfile", "config/tiny.yaml", str(edit))
    text = (folder / "results" / "tiny" / "tables" / "comparison.md").read_text()
    assert "| this study | Planck-like |" in text and "| curvelet |" in text
    # the findings a-g as each study judges them (the same tables: the same verdicts)
    findings = (folder / "results" / "tiny" / "tables" / "findings_by_study.md").read_text()
    assert "| finding | this study | Planck-like |" in findings
    rows = [line for line in findings.splitlines() if line.startswith("| (")]
    assert len(rows) == 7 and all(row.split("|")[2] == row.split("|")[3] for row in rows)
    figure = folder / "results" / "tiny" / "figures" / "detection_by_study.png"
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
