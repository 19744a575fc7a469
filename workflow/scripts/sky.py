"""Rules sky, strings: simulate the component maps of one realisation and analyse each.

The sky job also makes D1 = CMB + KSZ of its realisation (and its twin) from the maps
it holds, as stored (float32), and analyses it.
"""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import numpy as np

from nongauss.analysis import band_statistics, mixture_statistics, statistics_with_twin
from nongauss.datasets import TWIN_OF
from nongauss.io import (
    concat_columns,
    read_cluster_model,
    read_spectrum,
    stats_rows,
    write_map,
    write_stats,
)
from nongauss.seeds import STREAM_CODES, generator, spawn_key
from nongauss.settings import settings_from_config
from nongauss.sims import simulate

realisation = int(snakemake.wildcards.realisation)
params = snakemake.params
present = set(snakemake.input.keys())  # a Namedlist: `in` alone would test its values
spectrum = cluster_model = None
if "spectrum" in present:
    spectrum = read_spectrum(snakemake.input.spectrum, remedy="snakemake --forcerun cmb_spectrum")
if "cluster_model" in present:
    cluster_model = read_cluster_model(
        snakemake.input.cluster_model, remedy="snakemake --forcerun cluster_model"
    )
analysis = settings_from_config(params.analysis, validate=False)
maps = {}
for component in params.components:
    sky = settings_from_config(params.sky[component], check_map_size=False, validate=False)
    image = simulate(component, realisation, sky, spectrum=spectrum, cluster_model=cluster_model)
    # Analyse the map as stored (float32), as the mixtures read it.
    maps[component] = image = image.astype(np.float32).astype(np.float64)
    write_map(
        getattr(snakemake.output, f"{component}_map"),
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
    if params.component_twins:
        rng = generator(analysis.root_seed, "twin", STREAM_CODES[component], realisation)
        statistics = statistics_with_twin(image, rng, analysis)
        datasets = (component, TWIN_OF[component])
    else:
        statistics, datasets = (band_statistics(image, analysis),), (component,)
    rows = [
        stats_rows(dataset, None, realisation, columns)
        for dataset, columns in zip(datasets, statistics, strict=True)
    ]
    write_stats(
        getattr(snakemake.output, f"{component}_stats"),
        concat_columns(*rows),
        {"config_digest": params.digest},
    )
for mixture in params.mixtures:  # D1 of this realisation (none in the strings rule)
    settings = settings_from_config(params.mixture_analysis, validate=False)
    columns = mixture_statistics(mixture, maps, None, realisation, settings)
    write_stats(
        getattr(snakemake.output, mixture), columns, {"config_digest": params.mixture_digest}
    )
