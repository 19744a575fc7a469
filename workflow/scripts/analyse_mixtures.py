"""Rules analyse_d1, analyse_mixtures (and *_last): one mixture of a batch of realisations.

Each map with its twin; the inputs (cmb, and ksz and/or cs) and the output ``stats``
are lists parallel to ``params.realisations``; ``params.alpha`` is None for D1.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import read_map, read_scalars, write_stats
from nongauss.settings import settings_from_config
from nongauss.study import mixture_statistics

params = snakemake.params
settings = settings_from_config(params.analysis, validate=False)
inputs = snakemake.input
present = set(inputs.keys())  # a Namedlist: `in` alone would test its values
components = [name for name in ("cmb", "ksz", "cs") if name in present]
factor = read_scalars(inputs.normalisation)["factor"] if "cs" in components else None
string_maps = {}  # a string map serves every n_maps-th realisation: read once
for index, label in enumerate(params.realisations):
    maps = {}
    for name in components:
        path = inputs[name][index]
        if name != "cs":
            maps[name] = read_map(path)[0]
            continue
        if path not in string_maps:
            string_maps[path] = read_map(path)[0] * factor
        maps[name] = string_maps[path]
    columns = mixture_statistics(params.mixture, maps, params.alpha, int(label), settings)
    write_stats(snakemake.output.stats[index], columns, {"config_digest": params.digest})
