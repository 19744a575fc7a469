"""Process settings for the heavy numpy work of a job (read when a process starts).

BLAS and glibc read these variables when the interpreter starts, so they must be in
the environment of the process before it runs: the Snakefile sets them for every job,
``bench/scaling.py`` restarts itself with them.
"""

from __future__ import annotations

import os
import sys

__all__ = [
    "JOB_ENVIRONMENT",
    "missing_job_environment",
    "reexec_with_job_environment",
]

#: - One BLAS/OpenMP thread per process: the jobs already fill the cores, and threaded
#:   BLAS oversubscribed them (measured: 1.6 s against 1.0 s per analysis).
#: - glibc serves arrays above its mmap threshold with fresh pages from the kernel and
#:   returns them on free, so every large temporary is faulted in again: at N = 1000 a
#:   third of analyse_map's CPU went to the kernel. Never mmap, never trim: the heap
#:   keeps its pages for the next array (system time 1-2 s -> ~0 per analysis; peak
#:   memory unchanged, 1.07 GB at N = 1000).
JOB_ENVIRONMENT: dict[str, str] = {
    "OPENBLAS_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "MALLOC_MMAP_MAX_": "0",
    "MALLOC_TRIM_THRESHOLD_": str(2**40),
}


def missing_job_environment(environ: dict[str, str] | None = None) -> dict[str, str]:
    """The variables of :data:`JOB_ENVIRONMENT` that ``environ`` (os.environ) lacks."""
    environ = os.environ if environ is None else environ
    return {key: value for key, value in JOB_ENVIRONMENT.items() if key not in environ}


def reexec_with_job_environment() -> None:
    """Restart this Python program with :data:`JOB_ENVIRONMENT` (no-op if already set)."""
    missing = missing_job_environment()
    if missing:
        os.execve(sys.executable, [sys.executable, *sys.argv], {**os.environ, **missing})
