"""Rules sky, sky_last, strings: simulate component maps and analyse each.

A sky job takes a batch of realisations (``params.realisations``, its named outputs
lists parallel to them), a strings job one string map. Each map is analysed as stored
(float32), as the mixture jobs read it.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import numpy as np

from nongauss.io import read_cluster_model, read_spectrum, write_map, write_stats
from nongauss.seeds import spawn_key
from nongauss.settings import settings_from_config
from nongauss.sims import simulate
from nongauss.study import component_statistics

params = snakemake.params
outputs = snakemake.output
present = set(snakemake.input.keys())  # a Namedlist: `in` alone would test its values
spectrum = cluster_model = None
if "spectrum" in present:
    spectrum = read_spectrum(snakemake.input.spectrum, remedy="snakemake --forcerun cmb_spectrum")
if "cluster_model" in present:
    cluster_model = read_cluster_model(
        snakemake.input.cluster_model, remedy="snakemake --forcerun cluster_model"
    )
analysis = settings_from_config(params.analysis, validate=False)
skies = {
    component: settings_from_config(params.sky[component], check_map_size=False, validate=False)
    for component in params.components
}


def output_file(name: str, index: int) -> str:
    """The index-th file of a named output (a list in batch jobs, one file otherwise)."""
    files = getattr(outputs, name)
    return files if isinstance(files, str) else files[index]


# One realisation after the other: a batch job holds one realisation's maps at a time.
for index, label in enumerate(params.realisations):
    realisation = int(label)
    for component, sky in skies.items():
        image = simulate(
            component, realisation, sky, spectrum=spectrum, cluster_model=cluster_model
        )
        # Analyse the map as stored (float32), as the mixtures read it.
        image = image.astype(np.float32).astype(np.float64)
        write_map(
            output_file(f"{component}_map", index),
            image,
            {
                "component": component,
                "realisation": realisation,
                "root_seed": str(sky.root_seed),
                "spawn_key": spawn_key(component, realisation),
                "config_digest": params.sky_digests[component],
                "pixel_arcmin": sky.map.pixel_arcmin,
            },
        )
        columns = component_statistics(
            component, image, realisation, analysis, params.component_twins
        )
        write_stats(
            output_file(f"{component}_stats", index), columns, {"config_digest": params.digest}
        )
