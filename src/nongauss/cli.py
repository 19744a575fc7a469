"""The command line: ``nongauss analyse`` for any map, ``nongauss simulate`` for one sky.

    nongauss analyse MAP [--twins N] [--transforms owt atrous ...] [--out FILE]
    nongauss simulate COMPONENT --seed S --out FILE

Bad input stops before any work with a one-line message naming the problem
(exit status 2); nothing is written unless the whole run succeeds.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import TypeVar

import numpy as np

from nongauss import sky
from nongauss.analysis import (
    analyse_against_null,
    analyse_against_twins,
    check_cost,
    estimate_cost,
)
from nongauss.flatsky import HEALPIX_UNSEEN
from nongauss.io.user_maps import (
    OUTPUT_SUFFIXES,
    InputError,
    check_user_map,
    file_suffix,
    output_files,
    read_user_array,
    read_user_map,
    write_user_map,
    write_user_table,
)
from nongauss.limits import MemoryLimitError
from nongauss.masks import observed_pixels
from nongauss.registry import COMPONENTS, transform_instances
from nongauss.seeds import generator, spawn_key
from nongauss.settings import ConfigError, config_digest, load_config_file, settings_from_config
from nongauss.sims.noise import instrument_names
from nongauss.sims.spectrum import CACHE_VARIABLE, cache_folder, cached_cmb_spectrum
from nongauss.skies import MIN_NULL_SIMULATIONS, NullSimulations, null_sky
from nongauss.sky import analyse_patches
from nongauss.study import simulate
from nongauss.tension import limit_gmu
from nongauss.verdict import null_reading, reading
from nongauss.workers import WorkerError

__all__ = ["main"]

T = TypeVar("T")


def progress(items: Iterable[T], total: int, label: str, stream=None) -> Iterator[T]:
    """Yield ``items``, telling ``stream`` (default: the standard error of the moment)
    how far along: a redrawn bar on a terminal, and elsewhere (a log file, a pipe) one
    line at every 10 %."""
    stream = sys.stderr if stream is None else stream
    start = time.perf_counter()
    show = hasattr(stream, "isatty") and stream.isatty()
    step = max(1, total // 10)
    for done, item in enumerate(items, start=1):
        yield item
        if not show and (done % step == 0 or done == total):
            elapsed = time.perf_counter() - start
            stream.write(f"{label}: {done}/{total} ({100 * done // total} %) {elapsed:.0f} s\n")
            stream.flush()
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

    config = load_config_file(config_path, check_map_size=False) if config_path else {}
    if image_shape is not None:
        # The user's map decides the geometry (its shape, not the config's map.n_pixels,
        # which only the simulators read); the config keeps the transforms' settings.
        settings = settings_from_config(config, check_map_size=False)
        if settings.mask.enabled:
            print(
                f"nongauss analyse: note: mask.enabled in {config_path!r} draws the study's "
                "simulated mask, not used on a map of yours: give its mask with --mask "
                "(the mask section's rules, fill and validity, apply to it)",
                file=sys.stderr,
            )
        return settings
    return settings_from_config(config)


#: Twins below which the scatter σ_K,G (±1/√(2(N−1))) is too rough for a 3σ reading.
RECOMMENDED_TWINS = 20

#: Largest seed a map's provenance can record (an HDF5 int64 spawn key).
MAX_SEED = 2**63 - 1


def check_output_path(
    out: Path,
    inputs: Sequence[str | None] = (),
    size: int = 0,
    companions: Sequence[str] | None = None,
) -> None:
    """Refuse, before any work, an --out that cannot or must not be written.

    Its folder must exist and be writable with ``size`` bytes free. None of the files it
    writes (``out`` and, with ``companions``, its CSV companions: :func:`output_files`)
    may be a folder, have a name longer than the file system takes, or be any of
    ``inputs`` (the same file, or a link to it): the table would replace the map, the
    mask or the config it was made from.
    """
    import os
    import shutil

    folder = out.parent  # "." for a bare file name
    if not folder.is_dir():
        raise InputError(f"--out {str(out)!r}: the folder {str(folder)!r} does not exist")
    written = output_files(out, companions) if companions is not None else [out]
    try:
        longest = os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        longest = 255
    for path in written:
        role = "" if path == out else f" writes {str(path)!r}, which"
        if len(os.fsencode(path.name)) > longest:
            raise InputError(
                f"--out {str(out)!r}{role} has a name of {len(os.fsencode(path.name))} bytes: "
                f"this file system takes at most {longest}"
            )
        if path.is_dir():
            raise InputError(f"--out {str(out)!r}{role} is a folder: expected a file name")
        for given in filter(None, inputs):
            source = Path(given)
            same = source.exists() and (
                path.resolve() == source.resolve()
                or (path.exists() and os.path.samefile(path, source))
            )
            if same:
                raise InputError(
                    f"--out {str(out)!r}{role} is the input {str(given)!r}: choose another file"
                )
    if not os.access(folder, os.W_OK):
        raise InputError(f"--out {str(out)!r}: the folder {str(folder)!r} is not writable")
    free = shutil.disk_usage(folder).free
    if free < size:
        raise InputError(
            f"--out {str(out)!r}: {free / 1e6:.1f} MB free in {str(folder)!r}, "
            f"the output needs about {size / 1e6:.1f} MB"
        )


#: An analysis estimated to take longer (one core) or more memory is announced first.
ANNOUNCE_SECONDS, ANNOUNCE_BYTES = 10.0, 1e9


def check_analysis_cost(
    shape,
    settings,
    chosen,
    n_twins: int,
    ignore_limit: bool,
    jobs: int = 1,
    what: str = "twins",
    command: str = "analyse",
) -> None:
    """Say what a large analysis will cost before it starts; refuse it above the
    machine's available memory unless --ignore-memory-limit."""

    if not ignore_limit:
        remedy = "pass --ignore-memory-limit to go on anyway"
        check_cost(shape, settings, chosen, remedy, n_jobs=max(1, min(jobs, n_twins)))
    cost = estimate_cost(shape, settings, chosen, n_maps=1 + n_twins)
    if cost.seconds > ANNOUNCE_SECONDS or cost.bytes > ANNOUNCE_BYTES:
        print(
            f"nongauss {command}: a {shape[0]}×{shape[1]} map and {n_twins} {what}: "
            f"{cost.describe()} (one core, estimated)",
            file=sys.stderr,
        )


def _map_and_mask(args: argparse.Namespace):
    """The map (float64, its masked pixels 0) and its observed pixels (None: no mask)."""

    if args.mask is None:
        return read_user_map(args.map, args.dataset, args.hdu), None
    raw = read_user_array(args.map, args.dataset, args.hdu)
    mask = args.mask
    if mask != "unseen":
        if Path(mask).resolve() == Path(args.map).resolve():
            raise InputError(f"--mask {mask!r} is the map itself: give the mask's own file")
        mask = read_user_array(mask, hdu=args.mask_hdu, what="mask", any_image=True)
    try:
        image, observed = observed_pixels(raw, mask)
    except ValueError as error:
        raise InputError(f"--mask {args.mask!r}: {error}") from None
    print(
        f"nongauss analyse: {int(observed.sum())} of {observed.size} pixels observed "
        f"({100 * observed.mean():.1f} %)",
        file=sys.stderr,
    )
    return check_user_map(image, args.map), observed


def _binary_sky_mask(values: np.ndarray, name: str) -> np.ndarray:
    """A sky mask of 0 and 1 (NaN/UNSEEN: 0), or a one-line refusal naming it."""

    values = np.where(np.isfinite(values) & (values != HEALPIX_UNSEEN), values, 0.0)
    strange = ~np.isin(values, (0.0, 1.0))
    if strange.any():
        raise InputError(
            f"--mask {name!r}: {int(strange.sum())} pixels are neither 0 nor 1 (e.g. "
            f"{values[strange][0]:g}): expected a mask of 0 (unobserved) and 1 (observed); "
            "threshold an apodised mask yourself"
        )
    return values


def _fits_hdu(hdus, given: str | None, name: str):
    """The HDU --hdu names (a number or an EXTNAME), or the first with data."""
    if given is None:
        found = next((h for h in hdus if h.data is not None), None)
        if found is None:
            raise InputError(f"{name!r} has no HDU with data")
        return found
    try:
        return hdus[int(given)] if given.lstrip("-").isdigit() else hdus[given]
    except (IndexError, KeyError):
        names = [f"{i} ({h.name})" for i, h in enumerate(hdus)]
        raise InputError(
            f"--hdu {given!r}: {name!r} has no such HDU; it has {', '.join(names)}"
        ) from None


def _car_image(hdu, name: str):
    """The 2-D intensity of a CAR HDU and its celestial WCS (a STOKES or frequency cube:
    its first plane, I), or a one-line refusal."""
    from astropy.wcs import WCS

    if hdu.data is None:
        raise InputError(f"{name!r}: the HDU {hdu.name!r} holds no image")
    wcs = WCS(hdu.header)
    if not wcs.has_celestial:
        raise InputError(
            f"{name!r}: the HDU {hdu.name!r} has no celestial WCS (CTYPE1/2 such as "
            "RA---CAR, DEC--CAR): --car needs the map's sky coordinates"
        )
    data = np.asarray(hdu.data, dtype=np.float64)
    if data.ndim > 2:  # numpy's axes are the WCS's reversed: the celestial ones last
        print(
            f"nongauss analyse: {name!r} is a {data.ndim}-D cube {data.shape}: "
            "analysing its first plane (Stokes I)",
            file=sys.stderr,
        )
        data = data.reshape(-1, *data.shape[-2:])[0]
    if data.ndim != 2:
        raise InputError(f"{name!r}: expected a 2-D image, got shape {data.shape}")
    return data, wcs.celestial


def _sky_patches(args: argparse.Namespace, settings_for) -> list:
    """The flat patches of a HEALPix (--healpix) or CAR/WCS (--car) sky map."""

    if args.centre and not -90 <= args.centre[1] <= 90:
        raise InputError(
            f"--centre {args.centre[0]:g} {args.centre[1]:g}: latitude not in [-90, 90]"
        )
    if args.pixel_arcmin is not None and not 0 < args.pixel_arcmin <= 60:
        raise InputError(f"--pixel-arcmin {args.pixel_arcmin}: expected (0, 60]′")
    centres = [tuple(args.centre)] if args.centre else None
    try:
        if args.healpix:
            import healpy

            values = healpy.read_map(args.map, field=0, dtype=np.float64)
            map_pixel = healpy.nside2resol(healpy.npix2nside(values.size), arcmin=True)
        else:
            from astropy.io import fits

            with fits.open(args.map) as hdus:
                image, wcs = _car_image(_fits_hdu(hdus, args.hdu, args.map), args.map)
            map_pixel = 60 * float(np.abs(wcs.pixel_scale_matrix).diagonal().min())
    except ImportError as error:
        raise InputError(str(error)) from None
    except (OSError, ValueError, TypeError) as error:
        hint = " (a HEALPix map? pass --healpix)" if args.car else ""
        raise InputError(f"cannot read sky map {args.map!r}: {error}{hint}") from None
    pixel = args.pixel_arcmin or sky.default_pixel_arcmin(map_pixel)
    n = args.patch_pixels or sky.default_patch_pixels(pixel)
    try:
        sky.check_patch_geometry(n, pixel)
    except ValueError as error:
        raise InputError(f"--patch-pixels / --pixel-arcmin: {error}") from None
    settings_for(n)  # the memory and time of the patches' analyses, before cutting them
    mask = None
    if args.mask not in (None, "unseen"):
        try:
            if args.healpix:
                mask = healpy.read_map(args.mask, field=0, dtype=np.float64)
            else:
                mask = read_user_array(args.mask, hdu=args.mask_hdu, what="mask", any_image=True)
        except (OSError, ValueError, TypeError) as error:
            raise InputError(f"cannot read --mask {args.mask!r}: {error}") from None
        mask = _binary_sky_mask(mask, args.mask)
        size = values.size if args.healpix else image.shape
        if mask.size != values.size if args.healpix else mask.shape != image.shape:
            raise InputError(f"--mask {args.mask!r} has {mask.shape}, the map {size}")
    if args.healpix:
        patches = list(sky.patches_of_healpix(values, n, pixel, mask, args.min_observed, centres))
    else:
        tiled = centres is None
        if tiled:
            centres = sky.patch_centres(n, pixel)
        patches = []
        for lon, lat in centres:
            patch = sky.car_patch(image, wcs, lon, lat, n, pixel, mask)
            if tiled and patch.observed.any():
                patch = patch.owning(sky.owned_pixels(lon, lat, n, pixel, centres))
            if patch.observed_fraction >= args.min_observed:
                patches.append(patch)
    said = f"{len(patches)} patches of {n}×{n} pixels of {pixel:.3g}′ ({n * pixel / 60:.1f}°)"
    print(f"nongauss analyse: {said}", file=sys.stderr)
    if not patches:
        raise InputError(
            f"no patch of {args.map!r} has {args.min_observed:.0%} of its pixels observed"
        )
    return patches


def sky_command(args: argparse.Namespace, out: Path | None) -> int:
    """``nongauss analyse SKY --healpix|--car``: every patch, and the patches combined."""

    chosen: dict = {}

    def settings_for(n_pixels: int) -> None:

        settings = _settings(args.config, (n_pixels, n_pixels))
        instances = transform_instances(settings.transforms)
        known = [i.table_name for i in instances]
        unknown = [name for name in args.transforms or () if name not in known]
        if unknown:
            raise InputError(f"unknown transforms {unknown}: expected some of {known}")
        fit = [i.table_name for i in instances if i.min_pixels <= n_pixels]
        wanted = args.transforms or known
        too_big = [name for name in wanted if name not in fit]
        if too_big and args.transforms:
            raise InputError(
                f"patches of {n_pixels} pixels are too small for {too_big}: "
                f"run those that fit with --transforms {' '.join(fit)}"
                if fit
                else f"patches of {n_pixels} pixels are too small for every transform"
            )
        if too_big:
            if not fit:
                raise InputError(f"patches of {n_pixels} pixels are too small for every transform")
            print(
                f"nongauss analyse: patches of {n_pixels} pixels: {', '.join(too_big)} left "
                "out (too few pixels a side; a finer map, or --pixel-arcmin smaller)",
                file=sys.stderr,
            )
        transforms = [name for name in wanted if name in fit]
        chosen.update(transforms=transforms)
        check_analysis_cost(
            (n_pixels, n_pixels), settings, transforms, args.twins, args.ignore_memory_limit
        )
        chosen.update(settings=settings)

    patches = _sky_patches(args, settings_for)
    settings = chosen["settings"]
    per_patch, combined = analyse_patches(
        patches,
        args.twins,
        generator(args.seed, "twin", 0, 0),
        settings,
        chosen["transforms"],
        progress=lambda items, n: progress(items, n, "patches"),
        jobs=args.jobs,
    )
    import pandas as pd

    with pd.option_context("display.max_rows", None, "display.width", 120):
        print(combined.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    if out is not None:
        write_user_table(out, per_patch, per_patch.iloc[0:0], {"combined": combined})
    return 0


def analyse_command(args: argparse.Namespace) -> int:

    out = Path(args.out) if args.out else None
    if out is not None and file_suffix(out) not in OUTPUT_SUFFIXES:
        raise InputError(f"--out {args.out!r}: expected a .csv, .h5 or .hdf5 file")
    if out is not None:
        companions = ("products", "combined") if args.healpix or args.car else ("products",)
        inputs = (args.map, args.config, None if args.mask == "unseen" else args.mask)
        check_output_path(out, inputs, size=1_000_000, companions=companions)
    if args.twins < 0:
        raise InputError(f"--twins must be >= 0, got {args.twins}")
    if args.twins == 1:
        raise InputError(
            "--twins 1: the normalised kurtosis divides by the twins' scatter, which one "
            "twin does not have; give 0 (no normalisation) or 2 or more (20 recommended)"
        )
    if 1 < args.twins < RECOMMENDED_TWINS:
        spread = 100 / np.sqrt(2 * (args.twins - 1))
        print(
            f"nongauss analyse: warning: with {args.twins} twins their scatter is known to "
            f"±{spread:.0f} %, so a normalised kurtosis of 3 is not 3σ; "
            f"use --twins {RECOMMENDED_TWINS} or more",
            file=sys.stderr,
        )
    if args.jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {args.jobs}")
    _check_null_options(args)
    if args.healpix and args.car:
        raise InputError("--healpix and --car: give one (the sky map's pixelisation)")
    if args.healpix or args.car:
        if args.null != "twins":
            raise InputError("--null sims: for a flat map; HEALPix and CAR skies use twins")
        return sky_command(args, out)
    image, observed = _map_and_mask(args)
    settings = _settings(args.config, image.shape)
    instances = transform_instances(settings.transforms)
    known = [instance.table_name for instance in instances]
    chosen = args.transforms or known
    unknown = [name for name in chosen if name not in known]
    if unknown:
        raise InputError(f"unknown transforms {unknown}: expected some of {known}")
    side = min(image.shape)
    too_big = [i for i in instances if i.table_name in chosen and i.min_pixels > side]
    if too_big:
        fit = [i.table_name for i in instances if i.min_pixels <= side]
        needs = ", ".join(f"{i.table_name} needs {i.min_pixels}" for i in too_big)
        hint = f"run those that fit with --transforms {' '.join(fit)}" if fit else "none fits"
        raise InputError(f"map of shape {image.shape} is too small ({needs} pixels a side): {hint}")
    if image.shape[0] != image.shape[1] and args.null != "twins":
        raise InputError(f"--null sims: the null skies are square, the map is {image.shape}")
    twins = args.twins if args.null != "sims" else 0
    null = None
    if args.null != "twins":
        sky_ = null_sky(settings, args.instrument, n_pixels=image.shape[0])
        null = NullSimulations(sky_, args.sims)
    check_analysis_cost(
        image.shape,
        settings,
        chosen,
        twins + args.sims * (null is not None),
        args.ignore_memory_limit,
        args.jobs,
    )
    rng = generator(args.seed, "twin", 0, 0)
    table, products = analyse_against_twins(
        image,
        twins,
        rng,
        settings,
        chosen,
        progress=lambda items, n: progress(items, n, "twins"),
        ignore_memory_limit=True,  # checked above, with the command line's remedy
        mask=observed,
        jobs=args.jobs,
    )
    if args.null != "twins":
        if args.null == "sims":
            table = table.drop(
                columns=["twin_kurtosis_mean", "twin_kurtosis_std", "normalised_kurtosis"]
            )
        table, products = _against_simulated_null(
            null, args, image, observed, settings, chosen, table, products
        )
    import pandas as pd

    with pd.option_context("display.max_rows", None, "display.width", 120):
        print(table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        if not products.empty:
            print()
            print(products.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    if out is not None:
        write_user_table(out, table, products)
    if twins >= 2:
        print()
        print("\n".join(reading(table).lines()))
    if args.null != "twins":
        print()
        print("\n".join(null_reading(table).lines()))
    return 0


def _check_null_options(args: argparse.Namespace) -> None:
    """--null, --instrument and --sims make sense together, before any work."""
    if args.instrument is not None and args.instrument not in instrument_names():
        raise InputError(f"--instrument {args.instrument!r}: expected one of {instrument_names()}")
    if args.null == "twins":
        if args.instrument is not None:
            raise InputError("--instrument sets the simulated null's telescope: add --null sims")
        return
    if args.sims < MIN_NULL_SIMULATIONS:
        raise InputError(
            f"--sims {args.sims}: a null of fewer than {MIN_NULL_SIMULATIONS} simulations "
            f"knows its scatter to worse than ±16 %; give --sims {MIN_NULL_SIMULATIONS} or "
            "more (100 recommended)"
        )


def _against_simulated_null(null, args, image, observed, settings, chosen, table, products):
    """The twins' table (or the bare bands) with the simulated null's columns beside."""
    null_table, null_products = analyse_against_null(
        image,
        null,
        settings,
        chosen,
        mask=observed,
        jobs=args.jobs,
        progress=lambda items, n: progress(items, n, "null maps"),
        ignore_memory_limit=True,
    )
    added = [column for column in null_table.columns if column not in table.columns]
    merged = table.join(null_table[added])
    merged.attrs = {**table.attrs, **null_table.attrs}
    null_products = null_products.rename(columns={"value": "null_value"})
    if products.empty:
        return merged, null_products
    return merged, products.join(null_products[["null_value"]])


def limit_command(args: argparse.Namespace) -> int:
    """nongauss limit: the strings' significance in a map and a 95 % limit on Gμ."""
    out = Path(args.out)
    if file_suffix(out) not in OUTPUT_SUFFIXES:
        raise InputError(f"--out {args.out!r}: expected a .csv, .h5 or .hdf5 file")
    inputs = (args.map, args.config, None if args.mask == "unseen" else args.mask)
    check_output_path(out, inputs, size=100_000, companions=())
    if args.instrument is not None and args.instrument not in instrument_names():
        raise InputError(f"--instrument {args.instrument!r}: expected one of {instrument_names()}")
    if args.sims < MIN_NULL_SIMULATIONS:
        raise InputError(
            f"--sims {args.sims}: fewer than {MIN_NULL_SIMULATIONS} simulations leave the "
            "limit's belt unknown; give 20 or more (100 recommended)"
        )
    if args.jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {args.jobs}")
    low, high, points = args.grid
    if not 0 < low < high or int(points) != points or points < 2:
        raise InputError(
            f"--grid {low:g} {high:g} {points:g}: expected 0 < low < high and 2 or more points"
        )
    image, observed = _map_and_mask(args)
    if image.shape[0] != image.shape[1]:
        raise InputError(f"a limit needs a square map (the null skies are), got {image.shape}")
    settings = _settings(args.config, image.shape)
    grid = np.geomspace(low, high, int(points))
    analyses = args.sims * (len(grid) + 1)
    what = "analyses (simulations × Gμ)"
    check_analysis_cost(image.shape, settings, None, analyses, False, args.jobs, what, "limit")
    result = limit_gmu(
        image,
        settings,
        args.instrument,
        observed,
        args.sims,
        grid,
        jobs=args.jobs,
        progress=lambda items, n: progress(items, n, "simulations"),
        contaminants=not args.no_contaminants,
    )
    import pandas as pd

    with pd.option_context("display.max_rows", None, "display.width", 120):
        print(result.table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    table = result.table.copy()
    table.attrs = {"null": result.null, "statement": result.statement()}
    write_user_table(out, table, pd.DataFrame())
    print(f"null: {result.null}, {result.n_sims} simulations")
    if math.isfinite(result.expected_limit):
        print(
            f"expected limit of a string-free sky like this one: Gμ < {result.expected_limit:.2g}"
        )
    print(result.statement())
    return 0


def simulate_command(args: argparse.Namespace) -> int:

    if args.component not in COMPONENTS:
        raise InputError(
            f"unknown component {args.component!r}: expected one of {list(COMPONENTS)}"
        )
    if not 0 <= args.seed <= MAX_SEED:
        raise InputError(f"--seed must be >= 0 and < 2**63, got {args.seed}")
    out = Path(args.out)
    if file_suffix(out) not in {".npy", ".h5", ".hdf5", ".fits"}:
        raise InputError(f"--out {args.out!r}: expected a .npy, .h5, .hdf5 or .fits file")

    settings = settings_from_config(
        load_config_file(args.config, check_map_size=False) if args.config else None,
        check_map_size=False,
    )
    check_output_path(out, (args.config,), size=8 * settings.map.n_pixels**2)
    if args.component == "tsz" and settings.tsz_residual == 0:
        raise InputError(
            "tsz: tsz.residual is 0 (the default), an empty map; give a --config with "
            "tsz: {residual: 0.1}, say"
        )
    started = time.perf_counter()
    spectrum = None
    if args.component == "cmb":  # CAMB's C_ℓ: computed once per cosmology, then from disk
        spectrum, cache, hit = cached_cmb_spectrum(settings.cosmology)
        if cache is None:
            said = (
                f"computed by CAMB and not cached: {str(cache_folder())!r} is not a "
                f"writable folder (set {CACHE_VARIABLE} to one)"
            )
        else:
            said = f"read from {cache}" if hit else f"computed by CAMB and cached in {cache}"
        print(f"nongauss simulate: the CMB spectrum was {said}", file=sys.stderr)
    image = simulate(args.component, args.seed, settings, spectrum=spectrum)
    write_user_map(out, image, _map_attributes(args.component, args.seed, settings))
    print(
        f"{args.component} map {image.shape[0]}x{image.shape[1]}, rms {image.std():.4g} uK, "
        f"written to {out} in {time.perf_counter() - started:.1f} s"
    )
    return 0


def _map_attributes(component: str, seed: int, settings) -> dict:

    return {
        "component": component,
        "realisation": seed,
        "root_seed": str(settings.root_seed),
        "spawn_key": spawn_key(component, seed),
        "config_digest": config_digest(settings.config),
        "pixel_arcmin": settings.map.pixel_arcmin,
    }


class _Parser(argparse.ArgumentParser):
    """argparse's parser, its usage errors one line (exit status 2) as all the others."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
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
    analyse.add_argument("map", help="the map: .npy, .fits (see --hdu) or .h5/.hdf5")
    analyse.add_argument(
        "--dataset", help="HDF5 dataset of the map (default: 'map' or the only 2-D one)"
    )
    analyse.add_argument(
        "--hdu",
        help="FITS HDU of the map, a number or a name (default: the first 2-D floating-point "
        "image; an integer image, such as a mask, needs --hdu)",
    )
    analyse.add_argument(
        "--twins",
        type=int,
        default=20,
        help="number of Gaussian twins for the normalised kurtosis (default 20; 0: none)",
    )
    analyse.add_argument(
        "--jobs",
        type=int,
        default=1,
        help="processes that analyse the twins at once (default 1; the same numbers "
        "whatever N, on one machine kind: docs/costs.md); as many as the machine's cores "
        "is fastest",
    )
    analyse.add_argument(
        "--transforms",
        nargs="+",
        metavar="NAME",
        help="table names of the transforms to run (default: all those of the config: "
        "owt atrous ridgelet16 ridgelet32 curvelet)",
    )
    analyse.add_argument(
        "--mask",
        help="the map's mask, 1 observed and 0 not (a .npy, FITS or HDF5 file of the map's "
        "shape), or 'unseen': the map's own NaN and HEALPix UNSEEN pixels. Masked pixels are "
        "filled and every band keeps the coefficients they cannot reach (docs/masks.md)",
    )
    analyse.add_argument("--mask-hdu", help="FITS HDU of the mask (default: the first 2-D image)")
    sky = analyse.add_argument_group(
        "sky maps", "cut a curved sky into gnomonic patches, each analysed with its mask"
    )
    sky.add_argument("--healpix", action="store_true", help="MAP is a HEALPix map (FITS)")
    sky.add_argument("--car", action="store_true", help="MAP is a FITS image with a WCS (CAR)")
    sky.add_argument(
        "--centre",
        nargs=2,
        type=float,
        metavar=("LON", "LAT"),
        help="one patch at this centre, degrees (default: tile the sky with disjoint patches)",
    )
    sky.add_argument(
        "--patch-pixels",
        type=int,
        help="patch side in pixels (default 500, or as many as 20° holds)",
    )
    sky.add_argument(
        "--pixel-arcmin",
        type=float,
        help="patch pixel, arcmin (default: the sky map's own pixel, resampled harmonically "
        "for HEALPix and by a cubic spline for CAR; docs/masks.md)",
    )
    sky.add_argument(
        "--min-observed",
        type=float,
        default=0.5,
        help="smallest observed fraction of a patch to analyse it (default 0.5)",
    )
    analyse.add_argument(
        "--config",
        help="a YAML config whose transforms/boundary/mask sections to use (boundary: "
        "periodic only for a map that wraps, as simulations do: on a real map it makes "
        "the wrap edge a line that the ridgelets and curvelets detect)",
    )
    analyse.add_argument(
        "--seed", type=int, default=0, help="seed of the twins' phases (default 0)"
    )
    null = analyse.add_argument_group(
        "a realistic null",
        "normalise against simulated string-free skies (lensed CMB, KSZ, sources below the "
        "instrument's flux cut, its beam and noise) through the same mask, instead of or "
        "beside the Gaussian twins (docs/reading.md)",
    )
    null.add_argument(
        "--null",
        choices=("twins", "sims", "both"),
        default="twins",
        help="twins: Gaussian twins of the map (default); sims: simulated skies; both",
    )
    null.add_argument(
        "--instrument",
        help=f"the null's telescope, one of {', '.join(instrument_names())} (default: none, "
        "a noiseless map at the map's own pixel size, map.pixel_arcmin of --config)",
    )
    null.add_argument(
        "--sims",
        type=int,
        default=100,
        help=f"simulations of the null (default 100; at least {MIN_NULL_SIMULATIONS})",
    )
    analyse.add_argument(
        "--out",
        help="also write the table: .csv (its products in <out>_products.csv beside it, "
        "replaced if there) or .h5",
    )
    analyse.add_argument(
        "--ignore-memory-limit",
        action="store_true",
        help="go on when the estimated peak memory exceeds the machine's available memory",
    )
    analyse.set_defaults(handler=analyse_command)

    limit = commands.add_parser(
        "limit",
        help="the significance of cosmic strings in a map and a 95 % upper limit on Gμ",
        description="Inject strings at a Gμ grid into N simulated string-free skies of the "
        "map's geometry (lensed CMB, KSZ, sources below the instrument's cut, its beam and "
        "noise), train a combined statistic over every band on half of them, and give the "
        "map's significance and the Neyman 95 % upper limit from the other half "
        "(docs/limits.md).",
    )
    limit.add_argument("map", help="the map: .npy, .fits (see --hdu) or .h5/.hdf5, μK")
    limit.add_argument("--dataset", help="HDF5 dataset of the map")
    limit.add_argument("--hdu", help="FITS HDU of the map")
    limit.add_argument(
        "--instrument",
        help=f"the map's telescope, one of {', '.join(instrument_names())} (default: none, "
        "a noiseless map at its own pixel size, map.pixel_arcmin of --config)",
    )
    limit.add_argument("--mask", help="the map's mask, 1 observed and 0 not, or 'unseen'")
    limit.add_argument("--mask-hdu", help="FITS HDU of the mask")
    limit.add_argument(
        "--sims", type=int, default=100, help="null simulations (default 100; at least 20)"
    )
    limit.add_argument(
        "--grid",
        nargs=3,
        type=float,
        default=(1e-8, 1e-6, 9),
        metavar=("LOW", "HIGH", "POINTS"),
        help="the Gμ grid, log-spaced (default 1e-8 1e-6 9)",
    )
    limit.add_argument(
        "--no-contaminants",
        action="store_true",
        help="a null of the Gaussian unlensed CMB and noise alone (no lensing, KSZ, sources)",
    )
    limit.add_argument("--jobs", type=int, default=1, help="processes (default 1)")
    limit.add_argument("--config", help="a YAML config (transforms, boundary, map.pixel_arcmin)")
    limit.add_argument("--out", required=True, help="the table per Gμ: .csv or .h5")
    limit.set_defaults(handler=limit_command, healpix=False, car=False)

    sim = commands.add_parser(
        "simulate",
        help="one map of a sky component (CMB, KSZ, strings, sources, tSZ residual)",
        description="Simulate one map (uK), realisation SEED, with the study's settings "
        "(or --config).",
    )
    sim.add_argument("component", help="cmb, ksz, cs, ps (point sources) or tsz (the tSZ residual)")
    sim.add_argument("--seed", type=int, required=True, help="realisation number (>= 0)")
    sim.add_argument("--out", required=True, help="output file: .npy, .h5 or .fits")
    sim.add_argument("--config", help="a YAML config overriding the study's settings")
    sim.set_defaults(handler=simulate_command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``nongauss``; returns the exit status."""

    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except (InputError, ConfigError, ValueError, MemoryLimitError) as error:
        print(f"nongauss {args.command}: error: {error}", file=sys.stderr)
        return 2
    except WorkerError as error:
        print(
            f"nongauss {args.command}: error: {error} (rerun; --jobs 1 works in-process)",
            file=sys.stderr,
        )
        return 1
    except OSError as error:  # a write that failed after the checks (disk full, removed folder)
        print(f"nongauss {args.command}: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"nongauss {args.command}: interrupted; nothing was written", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
