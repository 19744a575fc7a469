"""Rule fig2_spectra: the paper's Fig. 2, measured from the maps, the models over-plotted."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import read_cluster_model, read_map, read_scalars, read_spectrum
from nongauss.plots import component_spectra_figure
from nongauss.settings import settings_from_config

inputs = snakemake.input
component_spectra_figure(
    (read_map(path)[0] for path in inputs.cmb),
    (read_map(path)[0] for path in inputs.ksz),
    (read_map(path)[0] for path in inputs.cs),
    read_spectrum(inputs.spectrum),
    read_cluster_model(inputs.cluster_model),
    settings_from_config(snakemake.params.sky, check_map_size=False, validate=False),
    read_scalars(inputs.normalisation)["factor"],
    snakemake.params.alpha,
    snakemake.output[0],
)
