"""Rule kurtosis_table: reduce the per-map statistics into kurtosis.h5 and products.h5."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import pandas as pd

from nongauss.io import (
    CorruptFileError,
    read_scalars,
    read_stats,
    write_kurtosis_table,
    write_products_table,
)
from nongauss.stats.reduce import add_group_column, add_string_tension, study_tables

try:
    tables = [
        read_stats(path, remedy=f"snakemake --cores 2 --force {path} && snakemake --cores 2")
        for path in snakemake.input.stats
    ]
except CorruptFileError as error:
    sys.exit(f"kurtosis_table: {error}")  # the message, without a traceback
per_map = add_group_column(pd.concat(tables, ignore_index=True))
summary, products = study_tables(per_map, snakemake.params.root_seed, snakemake.params.n_bootstrap)
factor = read_scalars(snakemake.input.normalisation)["factor"]
summary = add_string_tension(summary, factor, snakemake.params.g_mu)
attrs = {"config_digest": snakemake.params.digest, "n_bootstrap": snakemake.params.n_bootstrap}
write_kurtosis_table(snakemake.output.kurtosis, summary, per_map, attrs)
write_products_table(snakemake.output.products, products, attrs)
