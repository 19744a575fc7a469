"""Rule fig2_spectra: the paper's Fig. 2, measured from the maps, CAMB over-plotted."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import numpy as np

from nongauss.flatsky import binned_power_spectrum
from nongauss.io import read_map, read_scalars, read_spectrum
from nongauss.plots import plot_spectra

pixel_arcmin = snakemake.params.pixel_arcmin
alpha = snakemake.params.alpha
nyquist = np.pi / np.radians(pixel_arcmin / 60)
edges = np.geomspace(60, nyquist, 31)


def mean_band_power(paths):
    spectra = [binned_power_spectrum(read_map(p)[0], pixel_arcmin, edges) for p in paths]
    ell = spectra[0][0]
    cl = np.mean([s[1] for s in spectra], axis=0)
    return ell, ell * (ell + 1) * cl / (2 * np.pi)


spectrum = read_spectrum(snakemake.input.spectrum)
factor = read_scalars(snakemake.input.normalisation)["factor"]
ell_cmb, cmb = mean_band_power(snakemake.input.cmb)
ell_ksz, ksz = mean_band_power(snakemake.input.ksz)
ell_cs, cs = mean_band_power(snakemake.input.cs)
camb_ell = spectrum.ell[int(edges[0]) : int(nyquist)]  # the multipoles the maps hold
camb = camb_ell * (camb_ell + 1) * spectrum.at(camb_ell) / (2 * np.pi)
plot_spectra(
    [
        ("CAMB input (primary CMB)", camb_ell, camb, {"color": "k", "lw": 1}),
        (
            f"CMB maps (mean of {len(snakemake.input.cmb)})",
            ell_cmb,
            cmb,
            {"ls": "-", "marker": "o", "ms": 3},
        ),
        (f"KSZ maps (mean of {len(snakemake.input.ksz)})", ell_ksz, ksz, {"ls": "--"}),
        (
            f"(1−α)·CS, α = {alpha:g} ({len(snakemake.input.cs)} maps)",
            ell_cs,
            (1 - alpha) * factor**2 * cs,
            {"ls": ":"},
        ),
    ],
    snakemake.output[0],
    title="Power spectra of the simulated components",
)
