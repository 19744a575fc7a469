"""Rule detection: string-fraction limits, single-map detection rates and ROC curves."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.registry import import_plugins

import_plugins(snakemake.params.plugins)  # the config's transforms, before any table

from nongauss.io import (
    CorruptFileError,
    read_kurtosis_table,
    read_per_map_kurtosis,
    read_products_table,
    read_scalars,
    write_frames,
)
from nongauss.plots import plot_detection, plot_roc, plot_single_map_rates
from nongauss.stats.detection import detection_groups, detection_study
from nongauss.study import regenerate_command

inputs, params, alphas = snakemake.input, snakemake.params, snakemake.params.alphas
remedy = regenerate_command("kurtosis_table")
try:
    scalars = read_scalars(inputs.normalisation, regenerate_command("string_normalisation"))
    tables = (
        read_kurtosis_table(inputs.kurtosis, remedy),
        read_products_table(inputs.products, remedy),
        read_per_map_kurtosis(inputs.kurtosis, detection_groups(alphas), remedy),
    )
except CorruptFileError as error:
    sys.exit(f"detection: {error}")  # the message, without a traceback
study = detection_study(
    *tables,
    alphas,
    scalars["factor"],
    *(params.g_mu, params.root_seed, params.n_bootstrap, params.n_string_maps),
)
write_frames(snakemake.output.table, study.frames, {"alphas": list(alphas), "detection_sigma": 3.0})
plot_detection(study.curves, snakemake.output.curves)
plot_roc(study.rocs, snakemake.output.roc)
plot_single_map_rates(study.rates, snakemake.output.rates)
