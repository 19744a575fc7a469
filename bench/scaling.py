"""Time analyse_map and each simulator for growing maps, and the growth per doubling.

    python bench/scaling.py [--sizes 250 500 1000 2000] [--repeats 3] [--min-seconds 2] [--rounds 3]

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
import time
from collections.abc import Callable

import numpy as np
import scipy.fft

import nongauss
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import compute_cmb_spectrum, simulate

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[250, 500, 1000, 2000])
    parser.add_argument("--repeats", type=int, default=3, help="at least this many runs in all")
    parser.add_argument(
        "--min-seconds", type=float, default=2.0, help="and runs enough to fill this time"
    )
    parser.add_argument(
        "--rounds", type=int, default=3, help="sweeps over every size; the fastest counts"
    )
    args = parser.parse_args()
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
