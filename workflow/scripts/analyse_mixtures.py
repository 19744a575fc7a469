"""Rule analyse_mixtures: D2 and D3 of one (alpha, realisation), each with its twin."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.analysis import mixture_statistics
from nongauss.io import read_map, read_scalars, write_stats
from nongauss.settings import settings_from_config

settings = settings_from_config(snakemake.params.analysis, validate=False)
realisation = int(snakemake.wildcards.realisation)
inputs = snakemake.input
maps = {name: read_map(inputs[name])[0] for name in ("cmb", "ksz", "cs")}
maps["cs"] *= read_scalars(inputs.normalisation)["factor"]
for mixture in snakemake.params.mixtures:
    columns = mixture_statistics(mixture, maps, snakemake.params.alpha, realisation, settings)
    write_stats(
        getattr(snakemake.output, mixture), columns, {"config_digest": snakemake.params.digest}
    )
