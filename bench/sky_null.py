"""A Gaussian HEALPix sky seen in a polar cap, through `nongauss analyse --healpix`:
the largest |combined 𝒦| over the bands (a Gaussian sky should stay below 4).

    python bench/sky_null.py [--nside 2048] [--cap 15] [--twins 10] [--jobs 2]

The suite tests nside 512 (a 30° cap) and a galactic cut at nside 1024; this runs the
same known answer at full resolution, where the harmonic resampling (map2alm at
ℓ ≤ 3·nside − 1) costs minutes: 2048 with a 15° cap and 10 twins took 866 s on 2 cores
beside other work (docs/costs.md). Prints the sky, the patches, the seconds, each valid
band's combined 𝒦 and, last, the largest |combined 𝒦|.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import healpy
import numpy as np
import pandas as pd

from nongauss.cli import main as nongauss_main
from nongauss.settings import settings_from_config
from nongauss.sims.spectrum import compute_cmb_spectrum


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nside", type=int, default=2048, help="HEALPix nside (default 2048)")
    parser.add_argument("--cap", type=float, default=15.0, help="cap radius, ° (default 15)")
    parser.add_argument("--twins", type=int, default=10, help="twins a patch (default 10)")
    parser.add_argument("--jobs", type=int, default=2, help="processes (default 2)")
    args = parser.parse_args()
    spectrum = compute_cmb_spectrum(settings_from_config().cosmology)
    np.random.seed(args.nside)  # noqa: NPY002 - healpy's synfast draws from numpy's global generator
    lmax = 3 * args.nside - 1
    values = healpy.synfast(spectrum.cl_tt[: lmax + 1], args.nside, lmax=lmax)
    theta, _ = healpy.pix2ang(args.nside, np.arange(values.size))
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        healpy.write_map(folder / "sky.fits", values, dtype=np.float64)
        cap = (theta < np.radians(args.cap)) * 1.0
        healpy.write_map(folder / "cap.fits", cap, dtype=np.float64)
        argv = [
            "analyse",
            str(folder / "sky.fits"),
            "--healpix",
            "--mask",
            str(folder / "cap.fits"),
        ]
        argv += ["--twins", str(args.twins), "--jobs", str(args.jobs)]
        started = time.perf_counter()
        if nongauss_main([*argv, "--out", str(folder / "sky.csv")]) != 0:
            raise SystemExit("nongauss analyse failed")
        seconds = time.perf_counter() - started
        patches = pd.read_csv(folder / "sky.csv")["patch"].nunique()
        combined = pd.read_csv(folder / "sky_combined.csv")
    valid = combined.dropna(subset="combined_normalised_kurtosis")
    print(f"nside {args.nside}, a {args.cap:g}° cap: {patches} patches, {args.twins} twins each")
    print(f"analysed in {seconds:.0f} s with {args.jobs} jobs")
    for row in valid.itertuples():
        print(f"  {row.transform:>10} {row.band:>5}  {row.combined_normalised_kurtosis:+.2f}")
    largest = float(np.abs(valid["combined_normalised_kurtosis"]).max())
    print(f"largest |combined 𝒦| over {len(valid)} bands: {largest:.2f} (Gaussian: below 4)")


if __name__ == "__main__":
    main()
