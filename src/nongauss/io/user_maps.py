"""Maps that users bring and tables they take away: readers, checks, atomic writers.

``read_user_map`` reads ``.npy``, FITS (the first image HDU) and HDF5 maps and refuses,
with a message naming the problem, what no analysis should see (NaN, HEALPix UNSEEN
placeholders, absurd magnitudes). The writers put a table or a map in place only once
it is complete (:func:`nongauss.atomic.atomic_path`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from nongauss.atomic import atomic_h5, atomic_path
from nongauss.flatsky import check_map
from nongauss.io.study_files import write_map

__all__ = [
    "MAP_SUFFIXES",
    "OUTPUT_SUFFIXES",
    "InputError",
    "check_user_map",
    "file_suffix",
    "output_files",
    "read_user_array",
    "read_user_map",
    "write_user_map",
    "write_user_table",
]

MAP_SUFFIXES = {
    ".npy": "npy",
    ".fits": "fits",
    ".fit": "fits",
    ".fits.gz": "fits",
    ".h5": "hdf5",
    ".hdf5": "hdf5",
}
OUTPUT_SUFFIXES = {".csv", ".h5", ".hdf5"}


class InputError(ValueError):
    """A user input that cannot be used; the message says which and why."""


def file_suffix(path: Path) -> str:
    """The format suffix of a file name, lower case (``.fits.gz`` counts as one)."""
    name = path.name.lower()
    return ".fits.gz" if name.endswith(".fits.gz") else path.suffix.lower()


def read_user_map(
    path: str | Path, dataset: str | None = None, hdu: str | None = None
) -> np.ndarray:
    """Read a 2-D map from ``.npy``, FITS (first floating-point image HDU) or HDF5, as
    float64.

    Refuses a missing or unreadable file, a non-2-D array, NaN or infinite pixels,
    HEALPix UNSEEN placeholders, and an ``hdu`` or ``dataset`` given for a format that
    has none, with a message naming them.
    """
    return check_user_map(read_user_array(path, dataset, hdu), str(path))


def read_user_array(
    path: str | Path,
    dataset: str | None = None,
    hdu: str | None = None,
    what: str = "map",
    any_image: bool = False,
) -> np.ndarray:
    """The 2-D array of a ``.npy``, FITS or HDF5 file as stored, unchecked (a map with
    masked pixels, or a mask: ``any_image`` takes a FITS file's first 2-D image whatever
    its type, where a map's is the first floating-point one)."""
    path = Path(path)
    if not path.is_file():
        if path.exists():  # a folder, a FIFO, a device: there, but no file to read
            raise InputError(f"{what} file {str(path)!r} is not a regular file")
        raise InputError(f"{what} file {str(path)!r} does not exist")
    kind = MAP_SUFFIXES.get(file_suffix(path))
    if kind is None:
        raise InputError(
            f"{what} file {str(path)!r}: unknown format {file_suffix(path)!r}; expected one of "
            f"{', '.join(sorted(MAP_SUFFIXES))}"
        )
    for option, value, applies in (("--hdu", hdu, "fits"), ("--dataset", dataset, "hdf5")):
        if value is not None and kind != applies:
            raise InputError(
                f"{option} {value!r} applies to {applies.upper()} maps; {str(path)!r} is not one"
            )
    try:
        if kind == "npy":
            return np.load(path, allow_pickle=False)
        if kind == "fits":
            return _read_fits(path, hdu, any_image)
        return _read_hdf5(path, dataset)
    except InputError:
        raise
    except Exception as error:  # any reader's failure is the file's, say so plainly
        raise InputError(f"cannot read {what} file {str(path)!r}: {error}") from None


def _read_fits(path: Path, hdu: str | None = None, any_image: bool = False) -> np.ndarray:
    """The map of a FITS file: HDU ``hdu`` (a number or a name), or by default the first
    2-D floating-point image. An integer or boolean image (a mask, counts) is never taken
    by default: it needs ``hdu``."""
    from astropy.io import fits

    with fits.open(path, memmap=False) as hdus:
        if hdu is not None:
            key: int | str = int(hdu) if str(hdu).isdigit() else hdu
            try:
                chosen = hdus[key]
            except (KeyError, IndexError):
                names = [f"{i} {h.name}" for i, h in enumerate(hdus)]
                raise InputError(
                    f"FITS file {str(path)!r} has no HDU {hdu!r}: it has {', '.join(names)}"
                ) from None
            if chosen.data is None or getattr(chosen.data, "ndim", 0) != 2:
                raise InputError(f"FITS file {str(path)!r}: HDU {hdu!r} holds no 2-D image")
            return np.asarray(chosen.data)
        images = [
            (i, h)
            for i, h in enumerate(hdus)
            if h.data is not None
            and getattr(h.data, "ndim", 0) == 2
            and getattr(h.data, "dtype", None) is not None
            and h.data.dtype.kind in "iufb"
        ]
        for _, image in images:
            if image.data.dtype.kind == "f" or any_image:
                return np.asarray(image.data)
        if images:
            listed = ", ".join(f"{i} ({h.name}, {h.data.dtype})" for i, h in images)
            raise InputError(
                f"FITS file {str(path)!r} holds no floating-point image, only {listed}: "
                "give the map's HDU with --hdu"
            )
        if any(h.header.get("PIXTYPE") == "HEALPIX" or "NSIDE" in h.header for h in hdus):
            raise InputError(
                f"FITS file {str(path)!r} holds a HEALPix map, not a 2-D image: add --healpix "
                "to cut it into flat patches"
            )
    raise InputError(f"FITS file {str(path)!r} holds no 2-D image")


def _read_hdf5(path: Path, dataset: str | None) -> np.ndarray:
    import h5py

    with h5py.File(path, "r") as handle:
        found: list[str] = []
        handle.visititems(
            lambda name, node: found.append(name) if getattr(node, "ndim", 0) == 2 else None
        )
        if dataset is not None:
            if dataset not in handle:
                raise InputError(f"HDF5 file {str(path)!r} has no dataset {dataset!r}")
            if not isinstance(handle[dataset], h5py.Dataset):
                raise InputError(
                    f"HDF5 file {str(path)!r}: {dataset!r} is a group, not a dataset "
                    f"(2-D datasets found: {found or 'none'})"
                )
            return handle[dataset][...]
        if isinstance(handle.get("map"), h5py.Dataset):
            return handle["map"][...]
        if len(found) != 1:
            raise InputError(
                f"HDF5 file {str(path)!r}: give the dataset with --dataset "
                f"(2-D datasets found: {found or 'none'})"
            )
        return handle[found[0]][...]


def check_user_map(data: Any, name: str = "map") -> np.ndarray:
    """Validate a user's map and return it as float64: :func:`nongauss.flatsky.check_map`,
    the library's own check, its ValueError an :class:`InputError`. Any finite values are
    analysed, in any units and with any offset (docs/transforms.md, "Numerics")."""

    try:
        return check_map(data, name)
    except ValueError as error:
        raise InputError(str(error)) from None


def output_files(out: Path, companions: Sequence[str] = ("products",)) -> list[Path]:
    """Every file :func:`write_user_table` writes for ``out``: the table, and for CSV each
    companion ``<out>_<name>.csv`` beside it (HDF5 holds them as groups of one file)."""
    if file_suffix(out) != ".csv":
        return [out]
    return [out, *(out.with_name(f"{out.stem}_{name}.csv") for name in companions)]


def write_user_table(
    out: Path, table: Any, products: Any, others: dict[str, Any] | None = None
) -> None:
    """The CLI's table (and products, and ``others`` by name): CSV (each companion beside
    it, ``<out>_<name>.csv``, :func:`output_files`) or HDF5 (a group each), atomically."""
    companions = {"products": products, **(others or {})}
    if file_suffix(out) == ".csv":
        with atomic_path(out) as temporary:
            table.to_csv(temporary, index=False)
        for name, frame in companions.items():
            companion = out.with_name(f"{out.stem}_{name}.csv")
            if frame.empty:  # a companion left by an earlier run would belong to another table
                companion.unlink(missing_ok=True)
            else:
                with atomic_path(companion) as temporary:
                    frame.to_csv(temporary, index=False)
        return
    with atomic_h5(out) as handle:
        for name, frame in (("bands", table), *companions.items()):
            group = handle.create_group(name)
            for column in frame.columns:
                values = frame[column].to_numpy()
                if values.dtype == object:
                    values = values.astype("S")
                group.create_dataset(column, data=values)


def write_user_map(out: Path, image: np.ndarray, attrs: dict[str, Any]) -> None:
    """A simulated map as ``.npy``, FITS (header from ``attrs``) or the study's HDF5."""
    suffix = file_suffix(out)
    if suffix in {".h5", ".hdf5"}:
        write_map(out, image, attrs)
        return
    with atomic_path(out, suffix) as temporary:
        if suffix == ".npy":
            np.save(temporary, image)
            return
        from astropy.io import fits

        header = fits.Header()
        header["BUNIT"] = "uK"
        header["COMPNT"] = attrs["component"]
        header["SEED"] = attrs["realisation"]
        header["ROOTSEED"] = attrs["root_seed"]
        header["PIXARCM"] = attrs["pixel_arcmin"]
        fits.PrimaryHDU(image, header=header).writeto(temporary)
