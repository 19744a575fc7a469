"""Time the realistic skies' components and one analysis against a simulated null.

    python bench/skies.py [--size 500] [--repeat 5] [--sims 100] [--jobs 2] [--no-null]

Prints the median time of one map of each component (lensed CMB, point sources, tSZ
residual, SO-like noise, a whole null map) at SIZE², then the wall time of
`nongauss analyse MAP --null sims --instrument so_lat --sims N --jobs J` on a SIZE²
map (docs/costs.md). One BLAS thread, as the study's jobs.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from nongauss.settings import settings_from_config
from nongauss.sims.instrument import observe_study, synthesise_study_sources, synthesise_study_tsz
from nongauss.sims.ksz import cluster_model, map_solid_angle
from nongauss.sims.lensing import cached_lensing_spectra, synthesise_lensed_cmb
from nongauss.skies import null_sky, simulate_null_map


def median_time(function, repeat: int) -> float:
    function()  # warm: caches, FFT plans
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=500)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--sims", type=int, default=100)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--no-null", action="store_true", help="skip the CLI's null run")
    args = parser.parse_args()
    config = {
        "map": {"n_pixels": args.size},
        "instrument": {"preset": "so_lat"},
        "sources": {"enabled": True},
        "tsz": {"residual": 0.1},
    }
    settings = settings_from_config(config, check_map_size=False)
    spectra = cached_lensing_spectra(settings.cosmology)
    model = cluster_model(
        settings.cosmology, settings.ksz, map_solid_angle(args.size, settings.map.pixel_arcmin)
    )
    rng = np.random.default_rng(0)
    pixel = settings.map.pixel_arcmin
    timings = {
        "lensed CMB": lambda: synthesise_lensed_cmb(spectra, args.size, pixel, rng),
        "point sources": lambda: synthesise_study_sources(settings, rng),
        "tSZ residual": lambda: synthesise_study_tsz(settings, rng, model),
        "SO LAT beam and noise": lambda: observe_study(np.zeros((args.size,) * 2), settings, rng),
    }
    null = null_sky(settings, "so_lat")
    counter = iter(range(10**6))
    timings["null map (all of it)"] = lambda: simulate_null_map(null, next(counter))
    for name, function in timings.items():
        print(f"{name:24s} {median_time(function, args.repeat):7.3f} s per {args.size}² map")
    if args.no_null:
        return
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "map.npy"
        np.save(path, simulate_null_map(null, 999_999))
        command = [
            sys.executable,
            "-m",
            "nongauss.cli",
            "analyse",
            str(path),
            "--null",
            "sims",
            "--instrument",
            "so_lat",
            "--sims",
            str(args.sims),
            "--jobs",
            str(args.jobs),
            "--config",
            str(Path(folder) / "config.yaml"),
        ]
        (Path(folder) / "config.yaml").write_text(f"map:\n  n_pixels: {args.size}\n")
        started = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall = time.perf_counter() - started
    print(
        f"nongauss analyse --null sims --sims {args.sims} --jobs {args.jobs}: {wall:.1f} s "
        f"wall ({args.size}² map)"
    )


if __name__ == "__main__":
    main()
