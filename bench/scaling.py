"""Time analyse_map and each simulator for growing maps, and the growth per doubling.

    python bench/scaling.py [--sizes 250 500 1000 2000] [--repeats 3] [--min-seconds 2]

For an N² log N algorithm a doubling of N costs about 4.2-4.5 times more. Each time
is the fastest of at least 3 runs that fill at least 2 s (single-core, job environment).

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

import numpy as np
import scipy.fft

import nongauss
from nongauss.settings import settings_from_config
from nongauss.sims import compute_cmb_spectrum, simulate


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[250, 500, 1000, 2000])
    parser.add_argument("--repeats", type=int, default=3, help="at least this many runs")
    parser.add_argument(
        "--min-seconds", type=float, default=2.0, help="and runs enough to fill this time"
    )
    args = parser.parse_args()
    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    timings: dict[str, list[float]] = {"analyse_map": [], "cmb": [], "ksz": [], "cs": []}
    reference: dict[str, list[float]] = {"rfft2": [], "scatter": []}
    for size in args.sizes:
        settings = settings_from_config({"map": {"n_pixels": size}})
        image = simulate("cmb", 0, settings, spectrum=spectrum)
        simulate("ksz", 0, settings)  # build the cluster model once per size
        simulate("cs", 0, settings)
        cases = {
            "analyse_map": lambda m=image, s=settings: nongauss.analyse_map(m, s),
            "cmb": lambda s=settings: simulate("cmb", 1, s, spectrum=spectrum),
            "ksz": lambda s=settings: simulate("ksz", 1, s),
            "cs": lambda s=settings: simulate("cs", 1, s),
        }
        for name, function in cases.items():
            timings[name].append(best_seconds(function, args.repeats, args.min_seconds))
        random = np.random.default_rng(size)
        pixels = random.integers(0, size * size, size=size * size)
        values = random.random(size * size)
        primitives = {
            "rfft2": lambda m=image: scipy.fft.rfft2(m),
            "scatter": lambda p=pixels, v=values, n=size * size: np.bincount(
                p, weights=v, minlength=n
            ),
        }
        for name, function in primitives.items():
            reference[name].append(best_seconds(function, args.repeats, args.min_seconds))
        print(
            f"N = {size:5d}: "
            + ", ".join(f"{k} {v[-1]:.3f} s" for k, v in timings.items())
            + " | reference: "
            + ", ".join(f"{k} {1e3 * v[-1]:.2f} ms" for k, v in reference.items())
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
