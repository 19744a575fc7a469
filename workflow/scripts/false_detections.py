"""Rule false_detections: the table of string-free skies against twins and a null."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.atomic import atomic_path
from nongauss.contaminants import (
    false_detection_table,
    level_of_frames,
    level_sky,
    render_false_detections,
)
from nongauss.io import CorruptFileError, read_frames
from nongauss.settings import settings_from_config
from nongauss.study import regenerate_command

params = snakemake.params
settings = settings_from_config(params.sky, validate=False)
values, bands = {}, None
try:
    for level, path in zip(params.levels, snakemake.input, strict=True):
        frames = read_frames(path, regenerate_command("false_detections_level"))
        values[level], bands = level_of_frames(frames)
except CorruptFileError as error:
    sys.exit(f"false_detections: {error}")
table = false_detection_table(values, bands)
description = "Skies: " + level_sky(settings, params.levels[-1]).describe()
with atomic_path(snakemake.output.csv) as temporary:
    table.to_csv(temporary, index=False)
with atomic_path(snakemake.output.md) as temporary:
    temporary.write_text(render_false_detections(table, description), encoding="utf-8")
