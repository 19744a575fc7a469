"""Rule summary: the paper's findings a-g judged from this run's tables."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from pathlib import Path

import h5py

from nongauss.io import read_frames, read_kurtosis_table, read_products_table
from nongauss.stats.findings import judge_findings, render_detection, render_summary

summary = read_kurtosis_table(snakemake.input.kurtosis)
products = read_products_table(snakemake.input.products)
with h5py.File(snakemake.input.kurtosis) as handle:
    n_realisations = int(handle["d1/atrous/1"].attrs["n_realisations"])
provenance = f"{n_realisations} realisations; config digest {snakemake.params.digest}."
findings = judge_findings(summary, products, snakemake.params.alpha)
text = render_summary(findings, snakemake.params.alpha, provenance)
text += "\n" + render_detection(read_frames(snakemake.input.detection), snakemake.params.alpha)
Path(snakemake.output[0]).write_text(text)
