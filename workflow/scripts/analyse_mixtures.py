"""Rules analyse_d1, analyse_mixtures (and *_last): one mixture of a batch of realisations.

Inputs (cmb, ksz and/or cs) and outputs are lists parallel to ``params.realisations``.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from functools import cache

from nongauss.io import CorruptFileError, read_map, read_scalars, write_stats
from nongauss.registry import COMPONENTS
from nongauss.settings import settings_from_config
from nongauss.sims.mixtures import string_map_index
from nongauss.study import map_identity, mixture_statistics, rerun_command

params, inputs = snakemake.params, snakemake.input
settings = settings_from_config(params.analysis, validate=False)
components = [name for name in COMPONENTS if name in set(inputs.keys())]
command = rerun_command()


@cache  # one string map serves many realisations
def read_component(name: str, path: str, realisation: int):
    """The map at ``path``, refused unless it is ``name``'s map of ``realisation``."""
    identity = map_identity(
        name, realisation, params.maps["root_seed"], params.maps["digests"][name]
    )
    remedy = f"{command} --force {path} && {command}"
    return read_map(path, remedy, identity)[0]


try:
    factor = None
    if "cs" in components:
        remedy = f"{command} --force {inputs.normalisation} && {command}"
        factor = read_scalars(inputs.normalisation, remedy)["factor"]
    for index, label in enumerate(params.realisations):
        maps = {}
        for name in components:
            realisation = int(label)
            if name == "cs":
                realisation = string_map_index(realisation, params.maps["n_string_maps"])
            maps[name] = read_component(name, inputs[name][index], realisation)
        if factor is not None:
            maps["cs"] = maps["cs"] * factor
        columns = mixture_statistics(params.mixture, maps, params.alpha, int(label), settings)
        write_stats(snakemake.output.stats[index], columns, {"config_digest": params.digest})
except CorruptFileError as error:
    sys.exit(f"{snakemake.rule}: {error}")  # the message and its remedy, no traceback
