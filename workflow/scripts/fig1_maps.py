"""Rule fig1_maps: the paper's Fig. 1 from the first realisation."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import math

from nongauss.io import read_map, read_scalars
from nongauss.plots import plot_maps
from nongauss.sims import mix

alpha = snakemake.params.alpha
cmb, ksz, cs = (read_map(snakemake.input[name])[0] for name in ("cmb", "ksz", "cs"))
cs *= read_scalars(snakemake.input.normalisation)["factor"]
plot_maps(
    {
        "Primary CMB": cmb,
        "Kinetic SZ": ksz,
        f"Cosmic strings, √(1−α)·CS, α = {alpha:g}": math.sqrt(1 - alpha) * cs,
        "D3 = √α CMB + √(1−α) CS + KSZ": mix("d3", cmb, ksz, cs, alpha),
    },
    snakemake.params.pixel_arcmin,
    snakemake.output[0],
)
