"""The same numbers whatever the BLAS thread count, the split of the work or the CPU kernel.

The machines CI runs on set ``OPENBLAS_CORETYPE=Haswell OPENBLAS_L2_SIZE=512``; there,
before :mod:`nongauss.blas`, a parent with two BLAS threads and its one-thread workers
gave curvelet/ridgelet 𝒦 that differed by ~10⁻⁹. Each case runs in a fresh interpreter
with the variables this test sets, so it holds with and without them in the caller.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from nongauss.blas import blas_threads, one_blas_thread

#: The analysis every subprocess runs: a non-Gaussian map against its twins, with the
#: transforms whose matrix products go through BLAS (ridgelets, curvelets).
_SCRIPT = """
import json, sys
import numpy as np
from nongauss.analysis import analyse_against_twins
from nongauss.blas import blas_threads
threads_before = blas_threads()
jobs = int(sys.argv[1])
image = np.random.default_rng(3).standard_normal((128, 128)) ** 3
table, products = analyse_against_twins(
    image, 3, np.random.default_rng(11), transforms=["atrous", "ridgelet16", "curvelet"], jobs=jobs
)
print(json.dumps({
    "threads": [threads_before, blas_threads()],
    "kurtosis": table["kurtosis"].tolist(),
    "twins": table["twin_kurtosis_mean"].tolist(),
    "normalised": table["normalised_kurtosis"].tolist(),
    "products": products["value"].tolist(),
}))
"""

_KINDS = {
    "Haswell kernel, 512 kB L2": {"OPENBLAS_CORETYPE": "Haswell", "OPENBLAS_L2_SIZE": "512"},
    "the CPU's own kernel": {},
}


def _run(kind: dict[str, str], threads: int, jobs: int) -> dict:
    environment = {
        key: value
        for key, value in os.environ.items()
        if not key.startswith(("OPENBLAS_", "OMP_", "MKL_", "MALLOC_"))
    }
    environment.update(kind, OPENBLAS_NUM_THREADS=str(threads))
    done = subprocess.run(
        [sys.executable, "-c", _SCRIPT, str(jobs)],
        env=environment,
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    before, after = result.pop("threads")
    assert before == min(threads, os.cpu_count()) and after == 1  # one from then on
    return result


@pytest.mark.slow
@pytest.mark.parametrize("kind", list(_KINDS))
def test_tables_are_the_same_bits_with_1_2_4_blas_threads_and_1_2_3_jobs(kind):
    cases = [(1, 1), (2, 1), (4, 1), (2, 2), (4, 3), (1, 3)]
    first, *others = [_run(_KINDS[kind], threads, jobs) for threads, jobs in cases]
    for (threads, jobs), other in zip(cases[1:], others, strict=True):
        assert other == first, f"{threads} BLAS threads, {jobs} jobs"


@pytest.mark.slow
def test_tables_agree_across_blas_kernels_to_the_stated_tolerance():
    """docs/costs.md: across kernels the bits differ. The ridgelets and curvelets work
    in float32 (rounding ~6e-8 a product, measured 5e-6 relative in a band's kurtosis
    between the Haswell and SkylakeX kernels): kurtosis to 2e-5 relative, 𝒦 (its
    difference from the twins' mean over their scatter, measured 8e-5) to 1e-3, 3,000
    times finer than the 3σ a detection is called at."""
    haswell, native = (_run(kind, 2, 1) for kind in _KINDS.values())
    assert len(haswell["products"]) > 0
    for column in ("kurtosis", "twins"):
        np.testing.assert_allclose(haswell[column], native[column], rtol=2e-5, atol=1e-7)
    for column in ("normalised", "products"):
        np.testing.assert_allclose(haswell[column], native[column], rtol=1e-4, atol=1e-3)


def test_one_blas_thread_holds_inside_nested_contexts_and_after_them():
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=2, user_api="blas"):
        with one_blas_thread():
            assert blas_threads() == 1
            with one_blas_thread():
                assert blas_threads() == 1
            assert blas_threads() == 1  # still inside the outer one
        # stays at one: restoring on exit raced with analyses in other threads
        assert blas_threads() == 1


_THREADS_FIRST = """
from concurrent.futures import ThreadPoolExecutor
import numpy as np
from nongauss.transforms import ridgelet
images = [np.random.default_rng(seed).standard_normal((200, 200)) ** 3 for seed in range(4)]
with ThreadPoolExecutor(4) as pool:  # the process's first analyses, in threads at once
    together = list(pool.map(lambda x: ridgelet(x, 16)[0].coefficients.copy(), images * 3))
serial = [ridgelet(image, 16)[0].coefficients for image in images]
print(all(np.array_equal(c, serial[i % 4]) for i, c in enumerate(together)))
"""


@pytest.mark.parametrize("kind", list(_KINDS))
def test_first_analyses_in_threads_equal_the_serial_ones_under_two_blas_threads(kind):
    """Restoring the caller's two threads on each exit let OpenBLAS run some analyses of
    concurrent Python threads with two threads (ridgelet coefficients off in the last
    bits, Haswell kernel): the one thread is set once and stays."""
    environment = {k: v for k, v in os.environ.items() if not k.startswith("OPENBLAS_")}
    environment.update(_KINDS[kind], OPENBLAS_NUM_THREADS="2")
    done = subprocess.run(
        [sys.executable, "-c", _THREADS_FIRST], env=environment, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "True"


def test_an_analysis_under_two_blas_threads_equals_one_under_one(monkeypatch):
    """In one process: the caller's thread count changes no bit of a ridgelet table."""
    from threadpoolctl import threadpool_limits

    import nongauss

    image = np.random.default_rng(5).standard_normal((128, 128)) ** 3
    tables = []
    for threads in (1, 2, 4):
        with threadpool_limits(limits=threads, user_api="blas"):
            tables.append(nongauss.analyse_map(image, transforms=["ridgelet16", "curvelet"]))
    for table in tables[1:]:
        assert table.equals(tables[0])
