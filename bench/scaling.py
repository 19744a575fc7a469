"""Time analyse_map and each simulator for growing maps, and the growth per doubling;
or plan the workflow for growing numbers of realisations, and the growth per ×10.

    python bench/scaling.py [--sizes 250 500 1000 2000] [--repeats 3] [--min-seconds 2] [--rounds 3]
    python bench/scaling.py --realisations 100 1000 10000 [--profile profiles/slurm]

With ``--realisations`` each count is a dry run (``snakemake -n``) of the study in a
temporary copy of the workflow: its wall time, its peak memory, and the jobs it plans
(with ``--profile``, through that profile: its executor, its groups), then the growth
of each per ×10 realisations (10 for a DAG linear in them).

For an N² log N algorithm a doubling of N costs about 4.2-4.5 times more. Each time
is the fastest of at least 3 runs that fill at least 2 s (single-core, job environment),
spread over 3 rounds that sweep every size in turn.

Two library primitives are timed beside them as the machine's own reference: one
``scipy.fft.rfft2`` of an N² map, and a scatter-add (``np.bincount``) of N² random
values into an N² map, what painting clusters and strings does. Once the arrays leave
the caches (N = 2000: 32 MB a map), these grow faster than N² log N themselves.
"""

from __future__ import annotations

from nongauss.runtime import reexec_with_job_environment

# One core and the allocator settings of a workflow job (set before numpy loads).
reexec_with_job_environment()

import argparse  # noqa: E402
import json
import re
import resource
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import scipy.fft

import nongauss
from nongauss import simulate
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import compute_cmb_spectrum

#: What is timed: the code, and the library primitives it is measured against.
CODE = ("analyse_map", "cmb", "ksz", "cs")
REFERENCE = ("rfft2", "scatter")


def best_seconds(function, repeats: int, min_total: float) -> float:
    """Fastest of at least ``repeats`` runs, and of enough runs to fill ``min_total`` s.

    The code is deterministic, so the spread between runs is the machine's (other
    processes, the VM's neighbours): the fastest run is the cost of the code itself
    (as timeit advises), and fast cases (a few ms at N = 250) are run more often.
    """
    times: list[float] = []
    while len(times) < repeats or sum(times) < min_total:
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def growth_factors(seconds: list[float]) -> list[float]:
    """Ratio of each time to the one before (per doubling of N)."""
    return [round(b / a, 2) for a, b in zip(seconds, seconds[1:], strict=False)]


def size_cases(size: int, spectrum) -> dict[str, Callable[[], object]]:
    """What is timed at map side ``size``: the code, then the two reference primitives."""
    settings = settings_from_config({"map": {"n_pixels": size}})
    image = simulate("cmb", 0, settings, spectrum=spectrum)
    simulate("ksz", 0, settings)  # build the cluster model once per size
    simulate("cs", 0, settings)
    random = np.random.default_rng(size)
    pixels = random.integers(0, size * size, size=size * size)
    values = random.random(size * size)
    return {
        "analyse_map": lambda: nongauss.analyse_map(image, settings),
        "cmb": lambda: simulate("cmb", 1, settings, spectrum=spectrum),
        "ksz": lambda: simulate("ksz", 1, settings),
        "cs": lambda: simulate("cs", 1, settings),
        "rfft2": lambda: scipy.fft.rfft2(image),
        "scatter": lambda: np.bincount(pixels, weights=values, minlength=size * size),
    }


REPO = Path(__file__).resolve().parents[1]


def dry_run(folder: Path, realisations: int, profile: str | None) -> dict[str, float]:
    """Wall seconds, peak MB and planned jobs of ``snakemake -n`` for ``realisations``."""
    command = ["snakemake", "-n", "--config", f"realisations={realisations}"]
    if profile:
        command += ["--profile", str(REPO / profile)]
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    start = time.perf_counter()
    run = subprocess.run(command, cwd=folder, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if run.returncode:
        raise SystemExit(f"snakemake -n of {realisations} realisations failed:\n{run.stderr}")
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss  # KB, the largest child
    totals = re.findall(r"^total\s+(\d+)", run.stdout + run.stderr, flags=re.MULTILINE)
    return {
        "seconds": round(seconds, 2),
        "peak_mb": round(max(peak, before) / 1024, 1),
        "jobs": int(totals[-1]) if totals else 0,
    }


def realisation_sweep(counts: list[int], profile: str | None) -> None:
    """Dry runs of the study for each number of realisations, and the growth per ×10."""
    with tempfile.TemporaryDirectory() as temporary:
        folder = Path(temporary)
        for name in ("Snakefile", "config", "workflow", "profiles"):
            source = REPO / name
            copy = shutil.copytree if source.is_dir() else shutil.copy  # symlinks followed
            copy(source, folder / name)
        runs = {n: dry_run(folder, n, profile) for n in counts}
    for n, run in runs.items():
        print(
            f"{n:6d} realisations: {run['seconds']:7.2f} s, {run['peak_mb']:7.1f} MB, "
            f"{run['jobs']} jobs" + (f" ({profile})" if profile else "")
        )
    for key in ("seconds", "jobs"):
        values = [runs[n][key] for n in counts]
        steps = [round(b / a, 2) for a, b in zip(values, values[1:], strict=False)]
        ratios = [round(b / a, 1) for a, b in zip(counts, counts[1:], strict=False)]
        print(f"growth of the {key} per step of {ratios} realisations: {steps}")
    print(json.dumps({"realisations": runs, "profile": profile}))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--realisations",
        type=int,
        nargs="+",
        help="plan the study for these numbers of realisations (dry runs) instead",
    )
    parser.add_argument("--profile", help="with --realisations: plan through this profile")
    parser.add_argument("--sizes", type=int, nargs="+", default=[250, 500, 1000, 2000])
    parser.add_argument("--repeats", type=int, default=3, help="at least this many runs in all")
    parser.add_argument(
        "--min-seconds", type=float, default=2.0, help="and runs enough to fill this time"
    )
    parser.add_argument(
        "--rounds", type=int, default=3, help="sweeps over every size; the fastest counts"
    )
    args = parser.parse_args()
    if args.realisations:
        if min(args.realisations) < 3:
            parser.error(f"--realisations must be >= 3, got {min(args.realisations)}")
        return realisation_sweep(args.realisations, args.profile)
    if min(args.repeats, args.rounds) < 1:
        parser.error("--repeats and --rounds must be >= 1")
    for size in args.sizes:
        try:
            settings_from_config({"map": {"n_pixels": size}})
        except ConfigError as error:
            parser.error(f"--sizes {size}: {error}")
    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    cases = {size: size_cases(size, spectrum) for size in args.sizes}
    # The sizes are swept again in each round (a slow spell of the machine then hits
    # one round of every size, not every run of one size) and each time is the
    # fastest of its rounds.
    best: dict[str, dict[int, float]] = {}
    runs_per_round = -(-args.repeats // args.rounds)  # ceil: at least --repeats in all
    for round_number in range(args.rounds):
        for size, functions in cases.items():
            for name, function in functions.items():
                seconds = best_seconds(function, runs_per_round, args.min_seconds / args.rounds)
                by_size = best.setdefault(name, {})
                by_size[size] = min(seconds, by_size.get(size, seconds))
        print(f"round {round_number + 1} of {args.rounds} done", flush=True)
    seconds_of = {name: [by_size[size] for size in args.sizes] for name, by_size in best.items()}
    timings = {name: seconds_of[name] for name in CODE}
    reference = {name: seconds_of[name] for name in REFERENCE}
    for index, size in enumerate(args.sizes):
        print(
            f"N = {size:5d}: "
            + ", ".join(f"{k} {v[index]:.3f} s" for k, v in timings.items())
            + " | reference: "
            + ", ".join(f"{k} {1e3 * v[index]:.2f} ms" for k, v in reference.items())
        )
    growth = {name: growth_factors(values) for name, values in timings.items()}
    reference_growth = {name: growth_factors(values) for name, values in reference.items()}
    for name, factors in growth.items():
        print(f"growth per doubling, {name}: {factors}")
    for name, factors in reference_growth.items():
        print(f"growth per doubling, reference {name}: {factors}")
    print(
        json.dumps(
            {
                "sizes": args.sizes,
                "seconds": timings,
                "growth": growth,
                "reference_seconds": reference,
                "reference_growth": reference_growth,
            }
        )
    )


if __name__ == "__main__":
    main()
