"""Rules analyse_d1, analyse_mixture: build D from its components, analyse D and its twin."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import pandas as pd

from nongauss.analysis import analyse_with_twin
from nongauss.datasets import TWIN_OF
from nongauss.io import read_map, read_scalars, write_stats
from nongauss.seeds import STREAM_CODES, generator
from nongauss.settings import settings_from_config
from nongauss.sims import mix

settings = settings_from_config(snakemake.params.analysis)
mixture = snakemake.params.mixture
alpha = snakemake.params.alpha
realisation = int(snakemake.wildcards.realisation)
inputs = snakemake.input
present = set(inputs.keys())  # a Namedlist: `in` alone would test its values
maps = {name: read_map(inputs[name])[0] for name in ("cmb", "ksz", "cs") if name in present}
if "cs" in maps:
    maps["cs"] *= read_scalars(inputs.normalisation)["factor"]
image = mix(mixture, maps["cmb"], maps.get("ksz"), maps.get("cs"), alpha)
rng = generator(settings.root_seed, "twin", STREAM_CODES[mixture], realisation)
tables = []
for dataset, table in zip(
    (mixture, TWIN_OF[mixture]), analyse_with_twin(image, rng, settings), strict=True
):
    table.insert(0, "dataset", dataset)
    table.insert(1, "alpha", float("nan") if alpha is None else alpha)
    table.insert(2, "realisation", realisation)
    tables.append(table)
write_stats(
    snakemake.output[0],
    pd.concat(tables, ignore_index=True),
    {"config_digest": snakemake.params.digest},
)
