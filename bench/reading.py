"""How often nongauss.reading calls a Gaussian map non-Gaussian: its false-alarm rate.

    python bench/reading.py [--maps 40] [--size 256] [--twins 20] [--jobs 2]

Gaussian CMB maps (the study's spectrum, seeds 0…maps−1) each analysed against its own
twins, as `nongauss analyse` does; prints one line a map (the largest |𝒦|, the verdict)
and, last, the fraction read non-Gaussian with its binomial error, against the 5 % the
reading's threshold is built for (docs/reading.md).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from nongauss import analyse_against_twins, reading, simulate
from nongauss.seeds import generator
from nongauss.settings import settings_from_config
from nongauss.sims.spectrum import compute_cmb_spectrum
from nongauss.verdict import FALSE_ALARM


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--maps", type=int, default=40, help="Gaussian maps (default 40)")
    parser.add_argument("--size", type=int, default=256, help="map side (default 256)")
    parser.add_argument("--twins", type=int, default=20, help="twins a map (default 20)")
    parser.add_argument("--jobs", type=int, default=2, help="processes (default 2)")
    args = parser.parse_args()
    settings = settings_from_config({"map": {"n_pixels": args.size}}, check_map_size=False)
    spectrum = compute_cmb_spectrum(settings.cosmology)
    alarms, started = 0, time.perf_counter()
    for seed in range(args.maps):
        image = simulate("cmb", seed, settings, spectrum=spectrum)
        bands, _ = analyse_against_twins(
            image, args.twins, generator(seed, "twin", 0, 0), settings, jobs=args.jobs
        )
        verdict = reading(bands)
        alarms += not verdict.gaussian
        largest = np.nanmax(np.abs(bands["normalised_kurtosis"]))
        print(f"map {seed}: max |K| {largest:.2f} -> {verdict.kind}", flush=True)
    rate = alarms / args.maps
    error = math.sqrt(max(rate * (1 - rate), 1.0 / args.maps) / args.maps)
    print(
        f"{alarms} of {args.maps} Gaussian maps read non-Gaussian: {rate:.1%} ± {error:.1%} "
        f"(built for {FALSE_ALARM:.0%}; {args.size}² maps, {args.twins} twins, "
        f"{time.perf_counter() - started:.0f} s)"
    )


if __name__ == "__main__":
    main()
