"""Rule detection: string-fraction limits, single-map detection rates and ROC curves."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import (
    read_kurtosis_table,
    read_per_map_kurtosis,
    read_products_table,
    read_scalars,
    write_frames,
)
from nongauss.plots import plot_detection, plot_roc, plot_single_map_rates
from nongauss.stats.detection import detection_groups, detection_study

inputs, params, alphas = snakemake.input, snakemake.params, snakemake.params.alphas
factor = read_scalars(inputs.normalisation)["factor"]
study = detection_study(
    read_kurtosis_table(inputs.kurtosis),
    read_products_table(inputs.products),
    read_per_map_kurtosis(inputs.kurtosis, detection_groups(alphas)),
    alphas,
    factor,
    *(params.g_mu, params.root_seed, params.n_bootstrap, params.n_string_maps),
)
write_frames(snakemake.output.table, study.frames, {"alphas": list(alphas), "detection_sigma": 3.0})
plot_detection(study.curves, snakemake.output.curves)
plot_roc(study.rocs, snakemake.output.roc)
plot_single_map_rates(study.rates, snakemake.output.rates)
