"""Rule summary: the paper's findings a-g judged from this run's tables."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from pathlib import Path

from nongauss.io import read_frames, read_kurtosis_table, read_products_table
from nongauss.stats.findings import summary_document

summary = read_kurtosis_table(snakemake.input.kurtosis)
text = summary_document(
    summary,
    read_products_table(snakemake.input.products),
    read_frames(snakemake.input.detection),
    snakemake.params.alpha,
    snakemake.params.digest,
)
Path(snakemake.output[0]).write_text(text)
