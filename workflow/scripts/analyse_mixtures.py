"""Rules analyse_d1, analyse_mixtures (and *_last): one mixture of a batch of realisations.

Inputs (cmb, ksz and/or cs) and outputs are lists parallel to ``params.realisations``.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from functools import cache

from nongauss.io import read_map, read_scalars, write_stats
from nongauss.registry import COMPONENTS
from nongauss.settings import settings_from_config
from nongauss.study import mixture_statistics

params, inputs = snakemake.params, snakemake.input
settings = settings_from_config(params.analysis, validate=False)
components = [name for name in COMPONENTS if name in set(inputs.keys())]
factor = read_scalars(inputs.normalisation)["factor"] if "cs" in components else None
read_strings = cache(lambda path: read_map(path)[0] * factor)  # one map serves many

stored = {name: read_strings if name == "cs" else (lambda p: read_map(p)[0]) for name in components}

for index, label in enumerate(params.realisations):
    maps = {name: stored[name](inputs[name][index]) for name in components}
    columns = mixture_statistics(params.mixture, maps, params.alpha, int(label), settings)
    write_stats(snakemake.output.stats[index], columns, {"config_digest": params.digest})
