"""Rule summary: the paper's findings a-g judged from this run's tables."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.registry import import_plugins

import_plugins(snakemake.params.plugins)  # the config's transforms, before any table

from pathlib import Path

from nongauss.io import CorruptFileError, read_frames, read_study_tables
from nongauss.report import summary_document
from nongauss.study import regenerate_command

remedy = regenerate_command("kurtosis_table")
try:
    summary, products = read_study_tables(
        snakemake.input.kurtosis, snakemake.input.products, remedy
    )
    detection = read_frames(snakemake.input.detection, regenerate_command("detection"))
except CorruptFileError as error:
    sys.exit(f"summary: {error}")  # the message, without a traceback
text = summary_document(
    summary,
    products,
    detection,
    snakemake.params.alpha,
    snakemake.params.digest,
)
Path(snakemake.output[0]).write_text(text)
