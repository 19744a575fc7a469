"""Rule analyse_component: every transform of one component map (and, if asked, its twin)."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.analysis import band_statistics, statistics_with_twin
from nongauss.datasets import TWIN_OF
from nongauss.io import concat_columns, read_map, stats_rows, write_stats
from nongauss.seeds import STREAM_CODES, generator
from nongauss.settings import settings_from_config

settings = settings_from_config(snakemake.params.analysis)
component = snakemake.wildcards.component
realisation = int(snakemake.wildcards.realisation)
image, _ = read_map(snakemake.input.map, remedy=f"snakemake --cores 2 {snakemake.input.map}")
if snakemake.params.component_twins:
    rng = generator(settings.root_seed, "twin", STREAM_CODES[component], realisation)
    statistics = statistics_with_twin(image, rng, settings)
    datasets = (component, TWIN_OF[component])
else:
    statistics, datasets = (band_statistics(image, settings),), (component,)
rows = [stats_rows(d, None, realisation, s) for d, s in zip(datasets, statistics, strict=True)]
write_stats(snakemake.output[0], concat_columns(*rows), {"config_digest": snakemake.params.digest})
