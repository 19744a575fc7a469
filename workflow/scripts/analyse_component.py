"""Rule analyse_component: every transform of one component map, per-band statistics."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.analysis import analyse_map
from nongauss.io import read_map, write_stats
from nongauss.settings import settings_from_config

settings = settings_from_config(snakemake.params.analysis)
image, _ = read_map(snakemake.input.map, remedy=f"snakemake --cores 2 {snakemake.input.map}")
table = analyse_map(image, settings)
table.insert(0, "dataset", snakemake.wildcards.component)
table.insert(1, "alpha", float("nan"))
table.insert(2, "realisation", int(snakemake.wildcards.realisation))
write_stats(snakemake.output[0], table, {"config_digest": snakemake.params.digest})
