"""Rules sky, sky_last, strings: simulate component maps, store and analyse each.

A sky job takes a batch of realisations (its outputs are lists parallel to them).
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import write_map, write_stats
from nongauss.settings import settings_from_config
from nongauss.study import component_statistics, read_sky_context, stored_component

params, outputs = snakemake.params, snakemake.output
context = read_sky_context(dict(snakemake.input.items()))  # a Namedlist: its named files
analysis = settings_from_config(params.analysis, validate=False)
for component in params.components:
    sky = settings_from_config(params.sky[component], check_map_size=False, validate=False)
    digest, twin = params.sky_digests[component], params.component_twins
    maps, stats = getattr(outputs, f"{component}_map"), getattr(outputs, f"{component}_stats")
    maps, stats = ([f] if isinstance(f, str) else f for f in (maps, stats))
    for index, label in enumerate(params.realisations):  # one map in memory at a time
        image, attributes = stored_component(component, int(label), sky, digest, **context)
        write_map(maps[index], image, attributes)
        columns = component_statistics(component, image, int(label), analysis, twin)
        write_stats(stats[index], columns, {"config_digest": params.digest})
