"""The command line: ``nongauss analyse`` for any map, ``nongauss simulate`` for one sky.

    nongauss analyse MAP [--twins N] [--transforms owt atrous ...] [--out FILE]
    nongauss simulate COMPONENT --seed S --out FILE

Bad input stops before any work with a one-line message naming the problem
(exit status 2); nothing is written unless the whole run succeeds.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

__all__ = ["main"]

#: HEALPix's placeholder of unobserved pixels.
HEALPIX_UNSEEN = -1.6375e30
#: No temperature map holds values this large (μK, or K, or anything physical).
ABSURD_MAGNITUDE = 1e10
MAP_SUFFIXES = {
    ".npy": "npy",
    ".fits": "fits",
    ".fit": "fits",
    ".fits.gz": "fits",
    ".h5": "hdf5",
    ".hdf5": "hdf5",
}
OUTPUT_SUFFIXES = {".csv", ".h5", ".hdf5"}

T = TypeVar("T")


class InputError(ValueError):
    """A user input that cannot be used; the message says which and why."""


def _suffix(path: Path) -> str:
    name = path.name.lower()
    return ".fits.gz" if name.endswith(".fits.gz") else path.suffix.lower()


def read_user_map(path: str | Path, dataset: str | None = None) -> np.ndarray:
    """Read a 2-D map from ``.npy``, FITS (first image HDU) or HDF5, as float64.

    Refuses a missing or unreadable file, a non-2-D array, NaN or infinite pixels,
    HEALPix UNSEEN placeholders and absurd magnitudes, with a message naming them.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"map file {str(path)!r} does not exist")
    kind = MAP_SUFFIXES.get(_suffix(path))
    if kind is None:
        raise InputError(
            f"map file {str(path)!r}: unknown format {_suffix(path)!r}; expected one of "
            f"{', '.join(sorted(MAP_SUFFIXES))}"
        )
    try:
        if kind == "npy":
            data = np.load(path, allow_pickle=False)
        elif kind == "fits":
            data = _read_fits(path)
        else:
            data = _read_hdf5(path, dataset)
    except InputError:
        raise
    except Exception as error:  # any reader's failure is the file's, say so plainly
        raise InputError(f"cannot read map file {str(path)!r}: {error}") from None
    return check_user_map(data, str(path))


def _read_fits(path: Path) -> np.ndarray:
    from astropy.io import fits

    with fits.open(path, memmap=False) as hdus:
        for hdu in hdus:
            if hdu.data is not None and getattr(hdu.data, "ndim", 0) >= 1:
                return np.asarray(hdu.data)
    raise InputError(f"FITS file {str(path)!r} holds no image")


def _read_hdf5(path: Path, dataset: str | None) -> np.ndarray:
    import h5py

    with h5py.File(path, "r") as handle:
        if dataset is not None:
            if dataset not in handle:
                raise InputError(f"HDF5 file {str(path)!r} has no dataset {dataset!r}")
            return handle[dataset][...]
        if "map" in handle:
            return handle["map"][...]
        found = []
        handle.visititems(
            lambda name, node: found.append(name) if getattr(node, "ndim", 0) == 2 else None
        )
        if len(found) != 1:
            raise InputError(
                f"HDF5 file {str(path)!r}: give the dataset with --dataset "
                f"(2-D datasets found: {found or 'none'})"
            )
        return handle[found[0]][...]


def check_user_map(data: Any, name: str = "map") -> np.ndarray:
    """Validate a user's map (see :func:`read_user_map`) and return it as float64."""
    array = np.asarray(data)
    if array.ndim != 2:
        raise InputError(f"{name} must be a 2-D image, got an array of shape {array.shape}")
    if not np.issubdtype(array.dtype, np.number) or np.iscomplexobj(array):
        raise InputError(f"{name} must hold real numbers, got dtype {array.dtype}")
    array = array.astype(np.float64)
    bad = ~np.isfinite(array)
    if bad.any():
        raise InputError(f"{name} has {int(bad.sum())} NaN or infinite pixels; fill or cut them")
    unseen = np.isclose(array, HEALPIX_UNSEEN, rtol=1e-6)
    if unseen.any():
        raise InputError(
            f"{name} has {int(unseen.sum())} HEALPix UNSEEN pixels (-1.6375e30); "
            "fill or cut the unobserved region first"
        )
    peak = float(np.abs(array).max()) if array.size else 0.0
    if peak > ABSURD_MAGNITUDE:
        raise InputError(
            f"{name} has pixel values up to {peak:.3g}, beyond any temperature map "
            f"(limit {ABSURD_MAGNITUDE:g}); is it a mask or a placeholder?"
        )
    return array


def progress(items: Iterable[T], total: int, label: str, stream=sys.stderr) -> Iterator[T]:
    """Yield ``items`` drawing a one-line progress bar on ``stream`` (only on a terminal)."""
    start = time.perf_counter()
    show = hasattr(stream, "isatty") and stream.isatty()
    for done, item in enumerate(items, start=1):
        yield item
        if show:
            width = 30
            filled = int(width * done / total)
            elapsed = time.perf_counter() - start
            stream.write(
                f"\r{label} [{'#' * filled}{'.' * (width - filled)}] {done}/{total} {elapsed:.0f} s"
            )
            stream.flush()
    if show:
        stream.write("\n")


def _settings(config_path: str | None, image_shape: tuple[int, int] | None = None):
    from nongauss.settings import load_config_file, settings_from_config

    config = load_config_file(config_path, check_map_size=False) if config_path else {}
    if image_shape is not None:
        # The user's map decides the geometry; the config keeps the transforms' settings.
        config = {**config, "map": {**config.get("map", {}), "n_pixels": max(64, min(image_shape))}}
        return settings_from_config(config, check_map_size=False)
    return settings_from_config(config)


def check_output_path(out: Path) -> None:
    """Refuse, before any work, an --out whose folder is missing or that is a folder."""
    folder = out.parent  # "." for a bare file name
    if not folder.is_dir():
        raise InputError(f"--out {str(out)!r}: the folder {str(folder)!r} does not exist")
    if out.is_dir():
        raise InputError(f"--out {str(out)!r} is a folder: expected a file name")


def analyse_command(args: argparse.Namespace) -> int:
    from nongauss.analysis import analyse_against_twins
    from nongauss.registry import transform_instances
    from nongauss.seeds import generator

    out = Path(args.out) if args.out else None
    if out is not None and _suffix(out) not in OUTPUT_SUFFIXES:
        raise InputError(f"--out {args.out!r}: expected a .csv, .h5 or .hdf5 file")
    if out is not None:
        check_output_path(out)
    if args.twins < 0:
        raise InputError(f"--twins must be >= 0, got {args.twins}")
    image = read_user_map(args.map, args.dataset)
    settings = _settings(args.config, image.shape)
    known = [instance.table_name for instance in transform_instances(settings.transforms)]
    chosen = args.transforms or known
    unknown = [name for name in chosen if name not in known]
    if unknown:
        raise InputError(f"unknown transforms {unknown}: expected some of {known}")
    rng = generator(args.seed, "twin", 0, 0)
    table, products = analyse_against_twins(
        image,
        args.twins,
        rng,
        settings,
        chosen,
        progress=lambda items, n: progress(items, n, "twins"),
    )
    import pandas as pd

    with pd.option_context("display.max_rows", None, "display.width", 120):
        print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        if not products.empty:
            print()
            print(products.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    if out is not None:
        _write_table(out, table, products)
    return 0


def _write_table(out: Path, table, products) -> None:
    import os

    temporary = out.with_name(f".{out.name}.{os.getpid()}.tmp")
    try:
        if _suffix(out) == ".csv":
            table.to_csv(temporary, index=False)
            if not products.empty:
                products.to_csv(out.with_name(out.stem + "_products.csv"), index=False)
        else:
            from nongauss.io import atomic_h5

            with atomic_h5(temporary) as handle:
                for name, frame in (("bands", table), ("products", products)):
                    group = handle.create_group(name)
                    for column in frame.columns:
                        values = frame[column].to_numpy()
                        if values.dtype == object:
                            values = values.astype("S")
                        group.create_dataset(column, data=values)
        os.replace(temporary, out)
    finally:
        temporary.unlink(missing_ok=True)


def simulate_command(args: argparse.Namespace) -> int:
    from nongauss.registry import COMPONENTS
    from nongauss.sims import simulate

    if args.component not in COMPONENTS:
        raise InputError(
            f"unknown component {args.component!r}: expected one of {list(COMPONENTS)}"
        )
    if args.seed < 0:
        raise InputError(f"--seed must be >= 0, got {args.seed}")
    out = Path(args.out)
    if _suffix(out) not in {".npy", ".h5", ".hdf5", ".fits"}:
        raise InputError(f"--out {args.out!r}: expected a .npy, .h5, .hdf5 or .fits file")
    check_output_path(out)
    from nongauss.settings import load_config_file, settings_from_config

    settings = settings_from_config(
        load_config_file(args.config, check_map_size=False) if args.config else None,
        check_map_size=False,
    )
    started = time.perf_counter()
    image = simulate(args.component, args.seed, settings)
    _write_map(out, image, args.component, args.seed, settings)
    print(
        f"{args.component} map {image.shape[0]}x{image.shape[1]}, rms {image.std():.4g} uK, "
        f"written to {out} in {time.perf_counter() - started:.1f} s"
    )
    return 0


def _write_map(out: Path, image: np.ndarray, component: str, seed: int, settings) -> None:
    import os

    from nongauss.seeds import spawn_key
    from nongauss.settings import config_digest

    attrs = {
        "component": component,
        "realisation": seed,
        "root_seed": str(settings.root_seed),
        "spawn_key": spawn_key(component, seed),
        "config_digest": config_digest(settings.config),
        "pixel_arcmin": settings.map.pixel_arcmin,
    }
    suffix = _suffix(out)
    if suffix in {".h5", ".hdf5"}:
        from nongauss.io import write_map

        write_map(out, image, attrs)
        return
    temporary = out.with_name(f".{out.name}.{os.getpid()}.tmp{suffix}")
    try:
        if suffix == ".npy":
            np.save(temporary, image)
        else:
            from astropy.io import fits

            header = fits.Header()
            header["BUNIT"] = "uK"
            header["COMPNT"] = component
            header["SEED"] = seed
            header["ROOTSEED"] = str(settings.root_seed)
            header["PIXARCM"] = settings.map.pixel_arcmin
            fits.PrimaryHDU(image, header=header).writeto(temporary)
        os.replace(temporary, out)
    finally:
        temporary.unlink(missing_ok=True)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="nongauss",
        description="Detect and tell apart non-Gaussian signatures in CMB maps "
        "(Starck, Aghanim & Forni 2004).",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    analyse = commands.add_parser(
        "analyse",
        help="kurtosis of every band of the five transforms of a map, against Gaussian twins",
        description="Run the multi-scale transforms on MAP and on N Gaussian twins (phase "
        "randomisation: the same 2-D power spectrum), and print per band the kurtosis and "
        "skewness of the map, the twins' mean and scatter, the normalised kurtosis and the "
        "products of the paper.",
    )
    analyse.add_argument("map", help="the map: .npy, .fits (first image HDU) or .h5/.hdf5")
    analyse.add_argument(
        "--dataset", help="HDF5 dataset of the map (default: 'map' or the only 2-D one)"
    )
    analyse.add_argument(
        "--twins",
        type=int,
        default=20,
        help="number of Gaussian twins for the normalised kurtosis (default 20; 0: none)",
    )
    analyse.add_argument(
        "--transforms",
        nargs="+",
        metavar="NAME",
        help="table names of the transforms to run (default: all those of the config: "
        "owt atrous ridgelet16 ridgelet32 curvelet)",
    )
    analyse.add_argument("--config", help="a YAML config whose transforms/boundary sections to use")
    analyse.add_argument(
        "--seed", type=int, default=0, help="seed of the twins' phases (default 0)"
    )
    analyse.add_argument("--out", help="also write the table: .csv (products beside it) or .h5")
    analyse.set_defaults(handler=analyse_command)

    sim = commands.add_parser(
        "simulate",
        help="one map of the CMB, kinetic SZ or cosmic strings with the study's settings",
        description="Simulate one map (uK), realisation SEED, with the study's settings "
        "(or --config).",
    )
    sim.add_argument("component", help="cmb, ksz or cs")
    sim.add_argument("--seed", type=int, required=True, help="realisation number (>= 0)")
    sim.add_argument("--out", required=True, help="output file: .npy, .h5 or .fits")
    sim.add_argument("--config", help="a YAML config overriding the study's settings")
    sim.set_defaults(handler=simulate_command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``nongauss``; returns the exit status."""
    from nongauss.settings import ConfigError

    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except (InputError, ConfigError, ValueError) as error:
        print(f"nongauss {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
