"""Rules analyse_mixtures(_last): D2 and D3 at one alpha of a batch of realisations.

Each with its twin; the inputs (cmb, ksz, cs) and outputs (d2, d3) are lists parallel
to ``params.realisations``.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.analysis import mixture_statistics
from nongauss.io import read_map, read_scalars, write_stats
from nongauss.settings import settings_from_config

settings = settings_from_config(snakemake.params.analysis, validate=False)
inputs, outputs = snakemake.input, snakemake.output
factor = read_scalars(inputs.normalisation)["factor"]
string_maps = {}  # a string map serves every n_maps-th realisation: read once
for index, label in enumerate(snakemake.params.realisations):
    maps = {name: read_map(inputs[name][index])[0] for name in ("cmb", "ksz")}
    string_file = inputs.cs[index]
    if string_file not in string_maps:
        string_maps[string_file] = read_map(string_file)[0] * factor
    maps["cs"] = string_maps[string_file]
    for mixture in snakemake.params.mixtures:
        columns = mixture_statistics(mixture, maps, snakemake.params.alpha, int(label), settings)
        write_stats(outputs[mixture][index], columns, {"config_digest": snakemake.params.digest})
