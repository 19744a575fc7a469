"""Median time of each transform, of the statistics and of analyse_map on one map.

    taskset -c 0 python bench/transforms.py [--size 500] [--repeats 7] [--job-environment]
                                            [--profile]

A plain Python process, as a library user runs it: no environment variables (give
``--job-environment`` to restart with those of a workflow job, nongauss.runtime).
Pin it to one core with ``taskset -c 0``: OpenBLAS then starts one thread, as it does
in a job. Prints one line per case, then the split of analyse_map (the five
transforms, the moments of their bands, the rest), every figure also as a multiple of
a numpy ``rfft2`` of the same map (to compare machines), and, last, the same figures
as one JSON object. With ``--profile``, first where analyse_map's time goes function by
function (cProfile's own time of each, per analysis: numpy's operators and matrix
products count in the function that calls them).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

# Parsed before numpy loads: --job-environment restarts the process with the variables.
_ARGUMENTS = argparse.ArgumentParser(description=__doc__.splitlines()[0])
_ARGUMENTS.add_argument("--size", type=int, default=500, help="map side (default 500)")
_ARGUMENTS.add_argument(
    "--config", help="a config file whose transforms settings are timed (default: the study's)"
)
_ARGUMENTS.add_argument("--repeats", type=int, default=7, help="timed runs (default 7)")
_ARGUMENTS.add_argument(
    "--job-environment",
    action="store_true",
    help="run with the environment of a workflow job (one BLAS thread, allocator settings)",
)
_ARGUMENTS.add_argument(
    "--profile", action="store_true", help="print analyse_map's time function by function first"
)
ARGS = _ARGUMENTS.parse_args()
if ARGS.job_environment:
    from nongauss.runtime import reexec_with_job_environment

    reexec_with_job_environment()

import numpy as np  # noqa: E402

import nongauss  # noqa: E402
from nongauss.analysis import run_transforms  # noqa: E402
from nongauss.config import load_config_file  # noqa: E402
from nongauss.settings import ConfigError, settings_from_config  # noqa: E402
from nongauss.stats.moments import band_moments  # noqa: E402


def median_ms(function, repeats: int) -> float:
    function()  # warm the caches (tables, matrices)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return 1000 * statistics.median(times)


def print_profile(function, repeats: int) -> None:
    """cProfile's own time of each function over ``repeats`` calls, per call, largest first."""
    import cProfile
    import pstats

    function()  # warm the caches and the work arrays
    profiler = cProfile.Profile()
    profiler.enable()
    for _ in range(repeats):
        function()
    profiler.disable()
    rows = pstats.Stats(profiler).stats.items()  # (file, line, name): (cc, nc, tt, ct, callers)
    own = sorted(((tt, key) for key, (_, _, tt, _, _) in rows), reverse=True)
    total = sum(tt for tt, _ in own)
    print(f"analyse_map under cProfile: {1000 * total / repeats:.1f} ms a call; own time of")
    for tt, (path, line, name) in own[:16]:
        where = f"{os.path.basename(path)}:{line}" if line else "numpy/builtin"
        print(f"  {1000 * tt / repeats:7.1f} ms  {name} ({where})")


def main() -> None:
    if ARGS.repeats < 3:
        _ARGUMENTS.error(f"--repeats must be >= 3 (a median of at least three), got {ARGS.repeats}")
    try:
        config = load_config_file(ARGS.config, check_map_size=False) if ARGS.config else {}
    except ConfigError as error:
        _ARGUMENTS.error(f"--config {ARGS.config}: {error}")
    try:
        config["map"] = {**config.get("map", {}), "n_pixels": ARGS.size}
        settings = settings_from_config(config)
    except ConfigError as error:
        _ARGUMENTS.error(f"--size {ARGS.size}: {error}")
    image = np.random.default_rng(0).standard_normal((ARGS.size, ARGS.size))
    bands = run_transforms(image, settings.transforms, settings.boundary)
    if ARGS.profile:
        print_profile(lambda: nongauss.analyse_map(image, settings), ARGS.repeats)
    cases = {
        "rfft2": lambda: np.fft.rfft2(image),
        # each transform of the settings (the config's block sizes, scales) on its own
        **{
            name: lambda name=name: run_transforms(
                image, settings.transforms, settings.boundary, [name]
            )
            for name in bands
        },
        "all_transforms": lambda: run_transforms(image, settings.transforms, settings.boundary),
        "moments": lambda: band_moments(bands),
        "analyse_map": lambda: nongauss.analyse_map(image, settings),
    }
    results = {name: round(median_ms(case, ARGS.repeats), 2) for name, case in cases.items()}
    reference = results["rfft2"]
    environment = "job environment" if ARGS.job_environment else "plain process"
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(f"{ARGS.size}² map, {environment}, {cores} core(s) allowed, median of {ARGS.repeats}")
    for name, value in results.items():
        print(f"{name:15s} {value:9.2f} ms  {value / reference:8.1f} × rfft2")
    rest = results["analyse_map"] - results["all_transforms"] - results["moments"]
    print(
        f"analyse_map = transforms {results['all_transforms']:.1f} + moments "
        f"{results['moments']:.1f} + the rest (checks, masks, table) {rest:.1f} ms"
    )
    n_coefficients = sum(b.coefficients.size for table in bands.values() for b in table)
    print(f"coefficients: {n_coefficients:,} in {sum(map(len, bands.values()))} bands")
    print(
        json.dumps(
            {
                "size": ARGS.size,
                "environment": environment,
                "cores": cores,
                "median_ms": results,
                "rfft2_multiples": {k: round(v / reference, 1) for k, v in results.items()},
                "n_coefficients": n_coefficients,
            }
        )
    )


if __name__ == "__main__":
    main()
