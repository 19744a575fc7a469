"""One BLAS thread for the numbers of an analysis, whatever the process was started with.

OpenBLAS splits a matrix product over its threads in blocks whose size depends on the
number of threads (and on the kernel it picked for the CPU, ``OPENBLAS_CORETYPE``), so
the ridgelets' products differ in their last bits between a process with 2 BLAS
threads and one with 1 (measured: 𝒦 of two curvelet bands moved by ~10⁻⁹ relative).
The study's parallelism is across maps, not inside a product, so every entry point that
computes a number (the transforms, the moments, the reductions, the simulations) runs
under :func:`one_blas_thread`: the same bits with 1, 2 or 4 BLAS threads in the
caller, in a worker or in a Snakemake job, and no environment variable needed before
the interpreter starts. Bits are the same on one machine kind (one BLAS kernel); across
kinds (e.g. Haswell against SkylakeX kernels) the ridgelets' float32 products round
differently: a band's kurtosis agrees to ~2·10⁻⁶ relative and a normalised kurtosis to
~10⁻⁴ absolute (docs/costs.md, "Reproducibility").

The limit is process-wide (``openblas_set_num_threads``) and it stays: the first entry
sets one thread and no exit restores the caller's count. Restoring it on the way out
was measured to be unsafe: with analyses running in several Python threads at once,
OpenBLAS (0.3.31) then ran some of them with two threads, whose products differ in
their last bits, and it ignores a count set from another thread once the main thread
has set one. So a caller who raises its BLAS threads (``threadpoolctl``) for its own
linear algebra should do so on the main thread and then analyse on the main thread or
in processes; the next analysis there sets one thread again.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from contextlib import ContextDecorator
from typing import Any, TypeVar

__all__ = ["blas_threads", "one_blas_thread"]

_lock = threading.Lock()
_controllers: list[Any] | None = None

F = TypeVar("F", bound=Callable[..., Any])


def _blas_controllers() -> list[Any]:
    """The BLAS libraries loaded in this process (numpy's first), found once."""
    global _controllers
    if _controllers is None:
        import numpy  # noqa: F401  (its BLAS must be loaded to be found)
        from threadpoolctl import ThreadpoolController

        _controllers = list(ThreadpoolController().select(user_api="blas").lib_controllers)
    return _controllers


def blas_threads() -> int:
    """The number of threads numpy's BLAS uses now (1 inside :func:`one_blas_thread`)."""
    controllers = _blas_controllers()
    return max((c.get_num_threads() or 1 for c in controllers), default=1)


class _OneBlasThread(ContextDecorator):
    def __enter__(self) -> _OneBlasThread:
        with _lock:
            for controller in _blas_controllers():
                if controller.get_num_threads() != 1:
                    controller.set_num_threads(1)
        return self

    def __exit__(self, *exc: object) -> None:
        return None


def one_blas_thread() -> _OneBlasThread:
    """A context (and decorator) under which numpy's BLAS runs one thread (and stays at one).

    >>> from nongauss.blas import blas_threads, one_blas_thread
    >>> with one_blas_thread():
    ...     blas_threads()
    1
    """
    return _OneBlasThread()
