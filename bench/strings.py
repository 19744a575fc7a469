"""Time the painting of one string map, by its lines and window by window.

    python bench/strings.py [--size 500] [--repeat 7] [--seed 0] [--windows]

Draws the segments of the default config's string map ``seed`` at SIZE² and prints
the minimum and median time of `paint_segments` (the painter by lines for segments at
least two pixels wide, docs/simulations.md), the segments and the lattice points the
lines take, the time as a multiple of one rfft2 of the map (to compare machines), and
with ``--windows`` the window-by-window painter on the same segments and their largest
difference; the last line is the same figures as one JSON object (docs/costs.md).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import math
import statistics
import time

import numpy as np

from nongauss.seeds import generator
from nongauss.settings import ConfigError, settings_from_config
from nongauss.sims import string_painting, strings


def timed(function, repeat: int) -> list[float]:
    function()  # warm: caches, the Laplacian's eigenvalues
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        function()
        times.append(time.perf_counter() - started)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=500)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--windows", action="store_true")
    args = parser.parse_args()
    if args.repeat < 1:
        parser.error(f"--repeat must be >= 1, got {args.repeat}")
    try:
        settings = settings_from_config({"map": {"n_pixels": args.size}}, check_map_size=False)
    except ConfigError as error:
        parser.error(f"--size {args.size}: {error}")
    dx = math.radians(settings.map.pixel_arcmin / 60)
    slices = strings.string_slices(settings.cosmology, settings.strings, (args.size * dx) ** 2)
    segments = strings._draw_segments(
        slices,
        settings.strings,
        args.size,
        dx,
        settings.cosmology.t_cmb * 1e6,
        generator(settings.root_seed, "cs", args.seed),
    )
    painted = timed(lambda: string_painting.paint_segments(segments, args.size), args.repeat)
    image = np.random.default_rng(0).standard_normal((args.size, args.size))
    rfft2 = min(timed(lambda: np.fft.rfft2(image), 20))
    figures = {
        "size": args.size,
        "segments": int(segments.slice_of.size),
        "clipped": int((~segments.wraps).sum()),
        "paint_min_s": round(min(painted), 4),
        "paint_median_s": round(statistics.median(painted), 4),
        "rfft2_multiples": round(min(painted) / rfft2, 1),
    }
    print(f"{figures['segments']:,} segments ({figures['clipped']} clipped) on {args.size}²")
    print(
        f"paint_segments: {figures['paint_min_s']:.3f} s (median {figures['paint_median_s']:.3f}"
        f" s of {args.repeat}), {figures['rfft2_multiples']:.0f} × rfft2 ({rfft2 * 1e3:.2f} ms)"
    )
    if args.windows:
        by_lines = string_painting.paint_segments(segments, args.size)
        windows = timed(lambda: string_painting._paint_windows(segments, args.size), 1)
        difference = float(
            np.abs(string_painting._paint_windows(segments, args.size) - by_lines).max()
        )
        figures |= {"windows_s": round(min(windows), 3), "largest_difference_uk": difference}
        print(
            f"window by window: {figures['windows_s']:.2f} s; largest difference "
            f"{difference:.2g} μK (largest value {np.abs(by_lines).max():.0f} μK)"
        )
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
