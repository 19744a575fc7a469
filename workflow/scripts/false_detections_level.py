"""Rule false_detections_level: one string-free sky's kurtosis, its twins' and its null's."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.contaminants import frames_of_level, level_kurtosis
from nongauss.io import write_frames
from nongauss.settings import settings_from_config

params = snakemake.params
settings = settings_from_config(params.sky, validate=False)
values, bands = level_kurtosis(settings, snakemake.wildcards.level, params.maps)
write_frames(
    snakemake.output[0],
    frames_of_level(values, bands),
    {"config_digest": params.digest, "level": snakemake.wildcards.level},
)
