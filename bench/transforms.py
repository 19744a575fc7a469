"""Median time of each transform and of analyse_map on one map (default 500 x 500).

    python bench/transforms.py [--size 500] [--repeats 7]

Prints one line per transform and, last, the same figures as one JSON object.
One core and the allocator settings of a workflow job (nongauss.runtime), as a job runs.
"""

from __future__ import annotations

from nongauss.runtime import reexec_with_job_environment

# Set before numpy loads its BLAS and the allocator starts handing out memory.
reexec_with_job_environment()

import argparse  # noqa: E402
import json
import statistics
import time

import numpy as np

import nongauss
from nongauss.settings import ConfigError, settings_from_config
from nongauss.transforms import atrous, curvelet, owt, ridgelet

BUDGET_MS = {
    "owt": 20,
    "atrous": 40,
    "ridgelet16": 200,
    "ridgelet32": 200,
    "curvelet": 600,
    "analyse_map": 1000,
}


def median_ms(function, repeats: int) -> float:
    function()  # warm the caches (tables, matrices)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return 1000 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error(f"--repeats must be >= 1, got {args.repeats}")
    try:
        settings = settings_from_config({"map": {"n_pixels": args.size}})
    except ConfigError as error:
        parser.error(f"--size {args.size}: {error}")
    image = np.random.default_rng(0).standard_normal((args.size, args.size))
    cases = {
        "owt": lambda: owt(image),
        "atrous": lambda: atrous(image),
        "ridgelet16": lambda: ridgelet(image, 16),
        "ridgelet32": lambda: ridgelet(image, 32),
        "curvelet": lambda: curvelet(image),
        "analyse_map": lambda: nongauss.analyse_map(image, settings),
    }
    results = {}
    for name, function in cases.items():
        results[name] = round(median_ms(function, args.repeats), 1)
        print(f"{name:12s} {results[name]:8.1f} ms   (budget {BUDGET_MS[name]} ms)")
    print(json.dumps({"size": args.size, "median_ms": results}))


if __name__ == "__main__":
    main()
