"""Rules analyse_d1, analyse_mixtures: build each D from its components, analyse it and its twin."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.analysis import statistics_with_twin
from nongauss.datasets import TWIN_OF
from nongauss.io import concat_columns, read_map, read_scalars, stats_rows, write_stats
from nongauss.seeds import STREAM_CODES, generator
from nongauss.settings import settings_from_config
from nongauss.sims import mix
from nongauss.sims.instrument import observe

settings = settings_from_config(snakemake.params.analysis, validate=False)
instrument = settings.config["instrument"]
alpha = snakemake.params.alpha
realisation = int(snakemake.wildcards.realisation)
inputs = snakemake.input
present = set(inputs.keys())  # a Namedlist: `in` alone would test its values
maps = {name: read_map(inputs[name])[0] for name in ("cmb", "ksz", "cs") if name in present}
if "cs" in maps:
    maps["cs"] *= read_scalars(inputs.normalisation)["factor"]
for mixture in snakemake.params.mixtures:
    image = mix(mixture, maps["cmb"], maps.get("ksz"), maps.get("cs"), alpha)
    image = observe(
        image,
        settings.map.pixel_arcmin,
        instrument["beam_fwhm_arcmin"],
        instrument["noise_uk_arcmin"],
        generator(settings.root_seed, "noise", STREAM_CODES[mixture], realisation),
    )
    rng = generator(settings.root_seed, "twin", STREAM_CODES[mixture], realisation)
    statistics = statistics_with_twin(image, rng, settings)
    rows = [
        stats_rows(dataset, alpha, realisation, columns)
        for dataset, columns in zip((mixture, TWIN_OF[mixture]), statistics, strict=True)
    ]
    write_stats(
        getattr(snakemake.output, mixture),
        concat_columns(*rows),
        {"config_digest": snakemake.params.digest},
    )
