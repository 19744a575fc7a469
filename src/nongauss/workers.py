"""Worker processes for independent pieces of one analysis (``analyse_against_twins(jobs=N)``).

Each worker is a fresh ``python -m nongauss.workers`` started with the job environment
(:mod:`nongauss.runtime`: one BLAS thread, an allocator that keeps its pages), so N of
them fill N cores without oversubscribing them. Unlike :mod:`multiprocessing`'s "spawn",
a worker never imports the caller's script again: a script without an
``if __name__ == "__main__":`` guard, a notebook or an interactive session work alike.

Protocol: the parent writes one pickle (the plugin modules it imported, the function's
"module:name", the shared argument, and the items with their positions); the worker
writes one pickle per item as it finishes it: ``(position, result)``, or
``(position, None, message)`` when the function raised. Results come back in the
items' order, whatever the number of workers.
"""

from __future__ import annotations

import importlib
import os
import pickle
import queue
import subprocess
import sys
import threading
from collections.abc import Iterator, Sequence
from typing import Any

from nongauss.registry import IMPORTED_PLUGINS, import_plugins
from nongauss.runtime import JOB_ENVIRONMENT

__all__ = ["WorkerError", "WorkerPool", "resolve_function"]


class WorkerError(RuntimeError):
    """A worker process failed: its function raised, or the process died."""


def resolve_function(name: str):
    """The function named "module:function" (importing the module)."""
    module, _, attribute = name.partition(":")
    return getattr(importlib.import_module(module), attribute)


class WorkerPool:
    """``jobs`` worker processes, started when entered and stopped when left."""

    def __init__(self, jobs: int) -> None:
        if int(jobs) != jobs or jobs < 1:
            raise ValueError(f"jobs must be a whole number >= 1, got {jobs!r}")
        self.jobs = int(jobs)

    def __enter__(self) -> WorkerPool:

        environment = {**os.environ, **JOB_ENVIRONMENT}
        if IMPORTED_PLUGINS:  # a config's plugins (sent with the job): the workers find
            # them where this process found them (its script's folder, a notebook's cwd)
            path = [entry or os.getcwd() for entry in sys.path]
            environment["PYTHONPATH"] = os.pathsep.join(path)
        self._processes = [
            subprocess.Popen(
                [sys.executable, "-m", "nongauss.workers"],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,  # its messages go to this process's stderr
                env=environment,
            )
            for _ in range(self.jobs)
        ]
        return self

    def __exit__(self, *exc: object) -> None:
        for process in self._processes:
            if process.poll() is None:
                process.kill()
            process.wait()
            for stream in (process.stdin, process.stdout):
                stream.close()

    def map(self, function: str, items: Sequence[Any], shared: Any) -> Iterator[Any]:
        """``function(item, shared)`` of every item ("module:name"), yielded in order."""
        items = list(items)
        results: queue.Queue = queue.Queue()
        shares = [list(range(w, len(items), self.jobs)) for w in range(self.jobs)]
        for process, share in zip(self._processes, shares, strict=True):
            job = (list(IMPORTED_PLUGINS), function, shared, [(i, items[i]) for i in share])
            threading.Thread(target=_feed, args=(process, job, len(share), results)).start()
        done: dict[int, Any] = {}
        following = 0
        while following < len(items):
            message = results.get()
            if len(message) == 3:
                raise WorkerError(message[2])
            position, value = message
            done[position] = value
            while following in done:
                yield done.pop(following)
                following += 1


def _feed(process: subprocess.Popen, job: tuple, count: int, results: queue.Queue) -> None:
    """Send a worker its job, then pass on each of its ``count`` answers (a thread)."""
    try:
        pickle.dump(job, process.stdin, protocol=pickle.HIGHEST_PROTOCOL)
        process.stdin.close()
        for _ in range(count):
            results.put(pickle.load(process.stdout))
    except Exception:  # a pipe closed under the thread (EOF, OSError, a released buffer)
        status = process.wait()
        results.put((-1, None, f"a worker process stopped (exit status {status}): see above"))


def _serve(source: Any, sink: Any) -> None:
    plugins, function, shared, items = pickle.load(source)
    import_plugins(plugins)  # they register their transforms, as in the parent
    function = resolve_function(function)
    for position, item in items:
        try:
            answer: tuple = (position, function(item, shared))
        except Exception as error:  # the parent raises it, naming it
            answer = (position, None, f"{type(error).__name__}: {error}")
        pickle.dump(answer, sink, protocol=pickle.HIGHEST_PROTOCOL)
        sink.flush()


if __name__ == "__main__":
    # The answers get the real stdout; whatever the work prints goes to stderr.
    answers = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    _serve(sys.stdin.buffer, answers)
