"""Twins over worker processes: the same numbers as in one process, and honest failures."""

import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from nongauss.analysis import analyse_against_twins
from nongauss.cli import main
from nongauss.workers import WorkerError, WorkerPool

SHAPE = (256, 256)
TRANSFORMS = ["owt", "atrous", "ridgelet16"]


def _map() -> np.ndarray:
    return np.random.default_rng(3).standard_normal(SHAPE) ** 3  # non-Gaussian


def test_twins_over_processes_equal_the_serial_twins_bit_for_bit():
    tables = [
        analyse_against_twins(_map(), 5, np.random.default_rng(11), transforms=TRANSFORMS, jobs=j)
        for j in (1, 2, 3)
    ]
    for table, products in tables[1:]:
        pd.testing.assert_frame_equal(table, tables[0][0], check_exact=True)
        pd.testing.assert_frame_equal(products, tables[0][1], check_exact=True)
    # each twin its own generator: not five copies of one twin
    assert (tables[0][0]["twin_kurtosis_std"] > 0).all()


def test_the_command_line_gives_the_same_table_with_any_number_of_jobs(tmp_path):
    np.save(tmp_path / "map.npy", _map())
    tables = []
    for jobs in ("1", "2"):
        out = tmp_path / f"jobs{jobs}.csv"
        argv = ["analyse", str(tmp_path / "map.npy"), "--twins", "4", "--jobs", jobs]
        assert main([*argv, "--transforms", "atrous", "--out", str(out)]) == 0
        tables.append(pd.read_csv(out))
    pd.testing.assert_frame_equal(tables[0], tables[1], check_exact=True)


def _fails(item, shared):
    if item == 2:
        raise ValueError(f"item {item} refused by {shared}")
    return item * 10


def test_a_workers_exception_comes_back_naming_itself():
    with WorkerPool(2) as pool:
        assert list(pool.map("tests.test_workers:_fails", [0, 1], "me")) == [0, 10]
    refused = "ValueError: item 2 refused by me"
    with WorkerPool(2) as pool, pytest.raises(WorkerError, match=refused):
        list(pool.map("tests.test_workers:_fails", [0, 1, 2, 3], "me"))


def _dies(item, shared):
    import os

    os._exit(item)


def test_a_worker_that_dies_is_reported_not_waited_for():
    with WorkerPool(2) as pool, pytest.raises(WorkerError, match="exit status 3"):
        list(pool.map("tests.test_workers:_dies", [3, 3], None))


def test_bad_numbers_of_jobs_are_refused():
    for jobs in (0, -1, 1.5):
        with pytest.raises(ValueError, match="jobs must be a whole number >= 1"):
            WorkerPool(jobs)
    with pytest.raises(ValueError, match="jobs must be a whole number >= 1, got 0"):
        analyse_against_twins(_map(), 2, np.random.default_rng(0), transforms=["owt"], jobs=0)


def test_a_script_without_a_main_guard_can_use_workers(tmp_path):
    # multiprocessing's "spawn" would import this script again in each worker (and hang)
    script = tmp_path / "unguarded.py"
    script.write_text(
        "import numpy as np\n"
        "from nongauss.analysis import analyse_against_twins\n"
        "image = np.random.default_rng(3).standard_normal((256, 256)) ** 3\n"
        "for jobs in (1, 2):\n"
        "    table, _ = analyse_against_twins(image, 2, np.random.default_rng(1),\n"
        "                                     transforms=['owt'], jobs=jobs)\n"
        "    print(table['normalised_kurtosis'].round(12).tolist())\n"
    )
    run = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=120, check=True
    )
    serial, parallel = run.stdout.strip().splitlines()
    assert serial == parallel


def test_masked_twins_with_ridgelets_and_curvelets_equal_over_processes():
    """The red team's case: a mask, the transforms whose products go through BLAS."""
    observed = np.ones(SHAPE)
    observed[100:140, 30:90] = 0
    tables = [
        analyse_against_twins(
            _map(),
            3,
            np.random.default_rng(2),
            transforms=["ridgelet32", "curvelet"],
            mask=observed,
            jobs=j,
        )[0]
        for j in (1, 2)
    ]
    pd.testing.assert_frame_equal(tables[1], tables[0], check_exact=True)


def test_a_config_plugin_transform_runs_in_the_workers(tmp_path):
    """Issue 29: with --jobs 2 the workers never imported the config's plugins
    (``WorkerError: ValueError: unknown transforms ['laplacian']``). The plugin is found
    on the caller's sys.path only (no PYTHONPATH), as from a script's own folder."""
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    plugin = Path(__file__).parent / "workflow" / "plugins" / "toy_laplacian.py"
    shutil.copy(plugin, tmp_path / plugin.name)
    np.save(tmp_path / "map.npy", np.random.default_rng(2).standard_normal((128, 128)) ** 3)
    (tmp_path / "toy.yaml").write_text(
        "plugins: [toy_laplacian]\ntransforms:\n  laplacian:\n    step: 2\n"
    )
    script = (
        "import sys; sys.path.insert(0, sys.argv[1]); from nongauss.cli import main; "
        "sys.exit(main(sys.argv[2:]))"
    )
    tables = []
    for jobs in ("1", "2"):
        out = tmp_path / f"jobs{jobs}.csv"
        argv = ["analyse", "map.npy", "--config", "toy.yaml", "--twins", "4", "--jobs", jobs]
        argv += ["--transforms", "laplacian", "atrous", "--out", str(out)]
        environment = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        done = subprocess.run(
            [sys.executable, "-c", script, str(tmp_path), *argv],
            cwd=tmp_path,
            env=environment,
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stderr
        tables.append(out.read_bytes())
    assert tables[0] == tables[1] and b"laplacian" in tables[0]
