"""Rules sky, sky_last, strings: simulate component maps, store and analyse each.

A sky job takes a batch of realisations (its outputs are lists parallel to them).
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import read_cluster_model, read_spectrum, write_map, write_stats
from nongauss.settings import settings_from_config
from nongauss.study import component_statistics, stored_component

params, inputs, outputs = snakemake.params, snakemake.input, snakemake.output
present = set(inputs.keys())  # a Namedlist: `in` alone would test its values
remedy = "snakemake --forcerun {}".format
spectrum = model = None
if "spectrum" in present:
    spectrum = read_spectrum(inputs.spectrum, remedy=remedy("cmb_spectrum"))
if "cluster_model" in present:
    model = read_cluster_model(inputs.cluster_model, remedy=remedy("cluster_model"))
analysis = settings_from_config(params.analysis, validate=False)
for component in params.components:
    sky = settings_from_config(params.sky[component], check_map_size=False, validate=False)
    for index, label in enumerate(params.realisations):  # one map in memory at a time
        files = [getattr(outputs, f"{component}_{kind}") for kind in ("map", "stats")]
        files = [f if isinstance(f, str) else f[index] for f in files]
        digest = params.sky_digests[component]
        image, attributes = stored_component(component, int(label), sky, digest, spectrum, model)
        write_map(files[0], image, attributes)
        columns = component_statistics(
            component, image, int(label), analysis, params.component_twins
        )
        write_stats(files[1], columns, {"config_digest": params.digest})
