"""Rule gmu_limits: the limits table (with the literature) and its figure."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

import pandas as pd

from nongauss.atomic import atomic_path
from nongauss.io import CorruptFileError, read_frames
from nongauss.plots import plot_gmu_limits
from nongauss.study import regenerate_command
from nongauss.tension import render_gmu_limits

curves, rows = {}, []
try:
    for path in snakemake.input:
        frames = read_frames(path, regenerate_command("limit_case"))
        row = frames["thresholds"]
        key = (row["instrument"].iloc[0], bool(row["contaminants"].iloc[0]))
        curves[key] = frames["curve"]
        rows.append(row)
except CorruptFileError as error:
    sys.exit(f"gmu_limits: {error}")
thresholds = pd.concat(rows, ignore_index=True)
with atomic_path(snakemake.output.csv) as temporary:
    thresholds.to_csv(temporary, index=False)
with atomic_path(snakemake.output.md) as temporary:
    temporary.write_text(render_gmu_limits(thresholds), encoding="utf-8")
plot_gmu_limits(curves, thresholds, snakemake.output.figure)
