"""Rule detection: string-fraction limits, single-map detection rates and ROC curves."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.datasets import TITLES, twin_group
from nongauss.io import (
    read_kurtosis_table,
    read_per_map_kurtosis,
    read_products_table,
    write_frames,
)
from nongauss.plots import plot_detection, plot_roc
from nongauss.stats.detection import detection_curves, detection_limits, single_map_table

summary = read_kurtosis_table(snakemake.input.kurtosis)
products = read_products_table(snakemake.input.products)
alpha = snakemake.params.alpha
frames, curves, rocs = {}, {}, {}
for mixture in ("d2", "d3"):
    curves[TITLES[mixture]] = detection_curves(summary, products, mixture)
    frames[f"curves/{mixture}"] = curves[TITLES[mixture]]
    frames[f"limits/{mixture}"] = detection_limits(curves[TITLES[mixture]])
groups = {"d1": "d1", "d2": f"d2/alpha_{alpha}", "d3": f"d3/alpha_{alpha}"}
per_map = read_per_map_kurtosis(
    snakemake.input.kurtosis, [*groups.values(), *map(twin_group, groups.values())]
)
for name, group in groups.items():
    table, roc = single_map_table(per_map, summary, group, twin_group(group))
    frames[f"single_map/{name}"] = table
    rocs[f"{TITLES[name]}, α = {alpha}" if name != "d1" else TITLES[name]] = roc
write_frames(snakemake.output.table, frames, {"alpha": alpha, "detection_sigma": 3.0})
plot_detection(curves, snakemake.output.curves)
plot_roc(rocs, snakemake.output.roc)
