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

__all__ = [
    "CHECKSUM_ATTRIBUTE",
    "CorruptFileError",
    "atomic_h5",
    "atomic_path",
    "content_checksum",
    "verify_checksum",
]

#: Root attribute of every HDF5 file the study writes: the SHA-256 of its content.
CHECKSUM_ATTRIBUTE = "content_sha256"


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


def _attribute_bytes(value: Any) -> bytes:
    import numpy as np

    array = np.asarray(value)
    if array.dtype.kind in "OUS":  # text: its characters, whatever h5py's string type
        return "\x1f".join(str(v) for v in array.ravel().tolist()).encode()
    return array.dtype.str.encode() + array.tobytes()


def content_checksum(handle: Any, datasets: dict[str, Any] | None = None) -> str:
    """SHA-256 of an HDF5 file's content: every dataset's dtype, shape and bytes and
    every attribute (but the checksum itself), object by object in name order.

    HDF5 attributes carry no checksum of their own, and the study keeps its summaries in
    attributes: a digest of the whole content guards both. Each dataset read for it is
    put in ``datasets`` (by name) if given: a reader then need not read it again.
    """
    import hashlib

    import h5py

    digest = hashlib.sha256()

    def add(name: str, node: Any) -> None:
        digest.update(name.encode() + b"\x00")
        if isinstance(node, h5py.Dataset):
            data = node[()]
            if datasets is not None:
                datasets[name] = data
            digest.update(str(node.dtype).encode() + str(node.shape).encode())
            digest.update(_attribute_bytes(data))
        for key in sorted(node.attrs):
            if key != CHECKSUM_ATTRIBUTE:
                digest.update(key.encode() + b"=" + _attribute_bytes(node.attrs[key]) + b";")

    add("/", handle)
    names: list[str] = []
    handle.visit(names.append)
    for name in sorted(names):
        add(name, handle[name])
    return digest.hexdigest()


def verify_checksum(
    handle: Any, path: str | os.PathLike[str], what: str, remedy: str | None
) -> dict[str, Any]:
    """Refuse a file whose content does not match the checksum it was written with; else
    its datasets' values (by name), as read for the checksum."""
    stored = handle.attrs.get(CHECKSUM_ATTRIBUTE)
    hint = f"; regenerate it with: {remedy}" if remedy else ""
    if stored is None:
        raise CorruptFileError(f"{what} {os.fspath(path)!r} has no content checksum{hint}")
    datasets: dict[str, Any] = {}
    try:
        actual = content_checksum(handle, datasets)
    except (OSError, ValueError, KeyError) as error:  # a chunk that no longer decodes
        raise CorruptFileError(f"cannot read {what} {os.fspath(path)!r} ({error}){hint}") from None
    if actual != str(stored):
        raise CorruptFileError(
            f"{what} {os.fspath(path)!r} is corrupt: its content does not match its checksum{hint}"
        )
    return datasets


@contextlib.contextmanager
def atomic_h5(path: str | os.PathLike[str]) -> Iterator[Any]:
    """Open an HDF5 file for writing that appears at ``path`` only once complete, with
    the checksum of its content (:func:`content_checksum`) as a root attribute."""
    import h5py

    with atomic_path(path) as temporary, h5py.File(temporary, "w", track_order=True) as handle:
        yield handle
        handle.flush()
        handle.attrs[CHECKSUM_ATTRIBUTE] = content_checksum(handle)
