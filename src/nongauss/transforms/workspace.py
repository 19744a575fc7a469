"""Work arrays kept between calls, one set per thread (docs/costs.md).

A fresh array of a few MB is mapped and faulted in by the kernel page by page each
time it is made, in a process with glibc's default settings (a library user's): the
ridgelet pipeline's blocks, half-spectrum and samples cost a tenth of an analysis
that way. The transforms take them from :func:`thread_workspace` instead; an array
from it lives until the same thread asks for the same name again, so only a
computation that is done with it before returning may use one, and no function
returns one. A workspace keeps at most :data:`KEPT_BYTES` (an analysis of a 500² map
needs ~140 MB of them); beyond, its arrays are fresh each time, so that a process that
once analysed a huge map does not hold its gigabytes for good.
"""

from __future__ import annotations

import math
import threading

import numpy as np

__all__ = ["KEPT_BYTES", "Workspace", "thread_workspace", "work_array"]

#: Most bytes a workspace keeps between calls.
KEPT_BYTES = 256 * 2**20


class Workspace:
    """Named work buffers, each grown to the largest size asked for and then kept, while
    they total at most ``kept_bytes``."""

    def __init__(self, kept_bytes: int = KEPT_BYTES) -> None:
        self._buffers: dict[tuple[str, np.dtype], np.ndarray] = {}
        self._kept_bytes = kept_bytes

    def array(self, name: str, shape: tuple[int, ...], dtype: type) -> np.ndarray:
        """An uninitialised array of ``shape``: a view of the buffer ``name``, or a fresh
        array when keeping it would exceed the workspace's bytes."""
        key = (name, np.dtype(dtype))
        size = math.prod(shape)
        buffer = self._buffers.get(key)
        if buffer is None or buffer.size < size:
            kept = sum(b.nbytes for k, b in self._buffers.items() if k != key)
            if kept + size * key[1].itemsize > self._kept_bytes:
                return np.empty(shape, key[1])
            buffer = self._buffers[key] = np.empty(size, key[1])
        return buffer[:size].reshape(shape)


_LOCAL = threading.local()  # one workspace per thread: threads never share a buffer


def thread_workspace() -> Workspace:
    """This thread's workspace (made on first use)."""
    workspace = getattr(_LOCAL, "workspace", None)
    if workspace is None:
        workspace = _LOCAL.workspace = Workspace()
    return workspace


def work_array(
    workspace: Workspace | None, name: str, shape: tuple[int, ...], dtype: type
) -> np.ndarray:
    """``workspace.array(name, shape, dtype)``, or a fresh array without a workspace."""
    if workspace is None:
        return np.empty(shape, dtype)
    return workspace.array(name, shape, dtype)
