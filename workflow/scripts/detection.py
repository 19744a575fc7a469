"""Rule detection: string-fraction limits, single-map detection rates and ROC curves."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.datasets import TITLES, twin_group
from nongauss.io import (
    read_kurtosis_table,
    read_per_map_kurtosis,
    read_products_table,
    read_scalars,
    write_frames,
)
from nongauss.plots import plot_detection, plot_roc, plot_single_map_rates
from nongauss.stats.detection import (
    detection_curves,
    detection_limits,
    single_map_by_fraction,
    single_map_table,
)
from nongauss.stats.reduce import add_string_tension

summary = read_kurtosis_table(snakemake.input.kurtosis)
products = read_products_table(snakemake.input.products)
alphas = snakemake.params.alphas
factor = read_scalars(snakemake.input.normalisation)["factor"]
frames, curves, rocs, rates = {}, {}, {}, {}
for mixture in ("d2", "d3"):
    curves[TITLES[mixture]] = add_string_tension(
        detection_curves(summary, products, mixture), factor, snakemake.params.g_mu
    )
    frames[f"curves/{mixture}"] = curves[TITLES[mixture]]
    frames[f"limits/{mixture}"] = detection_limits(curves[TITLES[mixture]])
groups = {"d1": "d1"} | {f"{m}/alpha_{a}": f"{m}/alpha_{a}" for m in ("d2", "d3") for a in alphas}
per_map = read_per_map_kurtosis(
    snakemake.input.kurtosis, [*groups.values(), *map(twin_group, groups.values())]
)
tables = {}
for group in groups:
    tables[group], roc = single_map_table(per_map, summary, group, twin_group(group))
    frames[f"single_map/{group}"] = tables[group]
    mixture = group.split("/")[0]
    if group in {"d1", f"d2/alpha_{alphas[0]}", f"d3/alpha_{alphas[0]}"}:
        rocs[TITLES[mixture] if mixture == "d1" else f"{TITLES[mixture]}, α = {alphas[0]}"] = roc
for mixture in ("d2", "d3"):
    rates[TITLES[mixture]] = frames[f"single_map_by_fraction/{mixture}"] = single_map_by_fraction(
        tables, mixture
    )
write_frames(snakemake.output.table, frames, {"alphas": list(alphas), "detection_sigma": 3.0})
plot_detection(curves, snakemake.output.curves)
plot_roc(rocs, snakemake.output.roc)
plot_single_map_rates(rates, snakemake.output.rates)
