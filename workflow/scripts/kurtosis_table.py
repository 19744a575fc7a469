"""Rule kurtosis_table: reduce the per-map statistics into kurtosis.h5 and products.h5."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.registry import import_plugins

import_plugins(snakemake.params.plugins)  # the config's transforms, before any table

from nongauss.io import (
    CorruptFileError,
    read_all_stats,
    read_scalars,
    write_kurtosis_table,
    write_products_table,
)
from nongauss.stats.reduce import add_group_column, study_tables
from nongauss.study import rerun_command

params = snakemake.params
command = rerun_command()
remedy = f"{command} --force {{path}} && {command}"
try:
    per_map = add_group_column(read_all_stats(snakemake.input.stats, remedy, params.identities))
except CorruptFileError as error:
    sys.exit(f"kurtosis_table: {error}")  # the message, without a traceback
tension = (read_scalars(snakemake.input.normalisation)["factor"], params.g_mu)
summary, products = study_tables(
    per_map, params.root_seed, params.n_bootstrap, tension, params.n_string_maps
)
attrs = {"config_digest": params.digest, "n_bootstrap": params.n_bootstrap}
write_kurtosis_table(snakemake.output.kurtosis, summary, per_map, attrs)
write_products_table(snakemake.output.products, products, attrs)
