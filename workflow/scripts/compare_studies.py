"""Rule compare_studies: several studies side by side (e.g. instruments, or the physical
skies and the paper's regime): their detection limits and their findings a-g."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.io import CorruptFileError, read_frames, read_study_tables, write_frames
from nongauss.plots import plot_study_comparison
from nongauss.report import render_findings_side_by_side, render_study_comparison
from nongauss.stats.detection import compare_limits
from nongauss.stats.findings import judge_findings

params, inputs = snakemake.params, snakemake.input
try:
    studies = {
        label: read_frames(path)
        for label, path in zip(params.labels, inputs.detection, strict=True)
    }
    tables = {
        label: read_study_tables(kurtosis, products)
        for label, kurtosis, products in zip(
            params.labels, inputs.kurtosis, inputs.products, strict=True
        )
    }
    findings = {
        label: judge_findings(summary, products, params.alpha)
        for label, (summary, products) in tables.items()
    }
except (CorruptFileError, ValueError) as error:
    sys.exit(f"compare_studies: {error}")  # the message, without a traceback
limits = compare_limits(studies)
write_frames(snakemake.output.table, {"limits": limits}, {"studies": list(studies)})
with open(snakemake.output.markdown, "w") as handle:
    handle.write(render_study_comparison(limits, dict(snakemake.params.folders)))
plot_study_comparison(studies, snakemake.output.figure)
with open(snakemake.output.findings, "w") as handle:
    handle.write(render_findings_side_by_side(findings, dict(params.folders)))
