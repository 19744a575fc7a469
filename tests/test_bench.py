"""The benchmark scripts refuse bad arguments with a message, before any work."""

import subprocess
import sys

import pytest


@pytest.mark.parametrize(
    ("script", "arguments", "message"),
    [
        ("study.py", ["--config", "no-such-config.yaml"], "--config no-such-config.yaml: no such"),
        ("study.py", ["--cores", "0"], "--cores must be >= 1"),
        ("scaling.py", ["--sizes", "100"], "--sizes 100: config key 'map.n_pixels' = 100"),
        ("transforms.py", ["--size", "50"], "--size 50: config key 'map.n_pixels' = 50"),
        ("transforms.py", ["--repeats", "2"], "--repeats must be >= 3"),
        ("strings.py", ["--repeat", "0"], "--repeat must be >= 1"),
        ("strings.py", ["--size", "4"], "--size 4: config key 'map.n_pixels' = 4"),
    ],
)
def test_bad_arguments_name_themselves(repo, script, arguments, message):
    result = subprocess.run(
        [sys.executable, str(repo / "bench" / script), *arguments],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.slow
def test_the_realisations_sweep_plans_the_study_and_prints_its_growth(repo):
    import json

    result = subprocess.run(
        [sys.executable, str(repo / "bench" / "scaling.py"), "--realisations", "3", "30"],
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    figures = json.loads(result.stdout.strip().splitlines()[-1])["realisations"]
    # 3 realisations: one short batch; 30: three full ones, each sky and mixture rule x3
    assert figures["30"]["jobs"] > figures["3"]["jobs"] > 10
    assert "growth of the seconds per step of [10.0] realisations" in result.stdout


@pytest.mark.slow
def test_the_study_benchmark_reads_the_benchmarks_of_the_configs_results_dir(repo):
    """config/tiny.yaml writes to results/tiny: the benchmark found no jobs there and
    crashed on max() of nothing."""
    import json

    result = subprocess.run(
        [sys.executable, str(repo / "bench" / "study.py"), "--config", "config/tiny.yaml"],
        capture_output=True,
        text=True,
        timeout=900,
        cwd=repo,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    figures = json.loads(result.stdout.strip().splitlines()[-1])
    assert figures["n_jobs"] > 10 and figures["wall_s"] > 0


def test_the_transforms_benchmark_takes_a_config(repo, tmp_path):
    config = tmp_path / "blocks.yaml"
    config.write_text("transforms:\n  ridgelet:\n    block_sizes: [8]\n  owt:\n    n_scales: 3\n")
    result = subprocess.run(
        [sys.executable, str(repo / "bench" / "transforms.py"), "--config", str(config)]
        + ["--size", "128", "--repeats", "3"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert '"size": 128' in result.stdout


@pytest.mark.slow
def test_the_sky_null_benchmark_analyses_a_gaussian_cap_and_prints_its_largest_k(repo):
    # nside 256 (13.7′ pixels, patches of 87): the full-resolution run's path in 20 s
    run = subprocess.run(
        [sys.executable, str(repo / "bench" / "sky_null.py"), "--nside", "256", "--cap", "25"]
        + ["--twins", "4"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr
    last = run.stdout.strip().splitlines()[-1]
    largest = float(last.split(": ")[1].split()[0])
    assert last.startswith("largest |combined 𝒦| over ") and 0 < largest < 6, run.stdout
