"""Rule kurtosis_table: reduce the per-map statistics into results/tables/kurtosis.h5."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import pandas as pd

from nongauss.io import read_stats, write_kurtosis_table
from nongauss.stats.reduce import add_group_column, summarise

per_map = add_group_column(
    pd.concat(
        [read_stats(path, remedy=f"snakemake --cores 2 {path}") for path in snakemake.input],
        ignore_index=True,
    )
)
write_kurtosis_table(
    snakemake.output[0],
    summarise(per_map),
    per_map,
    {"config_digest": snakemake.params.digest},
)
