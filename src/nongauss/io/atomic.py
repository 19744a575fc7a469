"""Files that appear only once complete, and the error of a file that cannot be read.

Every output of the study and of the command line is written to a temporary file
beside its target and renamed into place: a killed job or a full disk never leaves a
file that looks complete.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

__all__ = ["CorruptFileError", "atomic_h5", "atomic_path"]


class CorruptFileError(OSError):
    """An input file cannot be read; the message names it and the remedy."""


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str = "") -> Iterator[Path]:
    """A temporary path to write; renamed to ``path`` when the block ends without error.

    ``suffix`` ends the temporary name (writers that choose the format by the name,
    numpy's ``.npy``, need it). The folder is made if missing.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp{suffix}")
    try:
        yield temporary
        os.replace(temporary, target)
    finally:
        temporary.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_h5(path: str | os.PathLike[str]) -> Iterator[Any]:
    """Open an HDF5 file for writing that appears at ``path`` only once complete."""
    import h5py

    with atomic_path(path) as temporary, h5py.File(temporary, "w", track_order=True) as handle:
        yield handle
