"""Rule compare_studies: detection limits of several studies (e.g. instruments) side by side."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import CorruptFileError, read_frames, write_frames
from nongauss.plots import plot_study_comparison
from nongauss.report import render_study_comparison
from nongauss.stats.detection import compare_limits

try:
    studies = {
        label: read_frames(path)
        for label, path in zip(snakemake.params.labels, snakemake.input, strict=True)
    }
except CorruptFileError as error:
    sys.exit(f"compare_studies: {error}")  # the message, without a traceback
limits = compare_limits(studies)
write_frames(snakemake.output.table, {"limits": limits}, {"studies": list(studies)})
with open(snakemake.output.markdown, "w") as handle:
    handle.write(render_study_comparison(limits, dict(snakemake.params.folders)))
plot_study_comparison(studies, snakemake.output.figure)
