"""Rule band_figures: K per band, normalised K and the products for one alpha."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.registry import import_plugins

import_plugins(snakemake.params.plugins)  # the config's transforms, before any table

from nongauss.datasets import TITLES
from nongauss.plots import plot_band_kurtosis, plot_normalised_kurtosis, plot_products
from nongauss.study import read_study_tables_or_exit
from nongauss.tables import products_table

alpha = snakemake.wildcards.alpha
summary, products = read_study_tables_or_exit(
    "band_figures", snakemake.input.kurtosis, snakemake.input.products
)
mixtures = {"d1": "d1", "d2": f"d2/alpha_{alpha}", "d3": f"d3/alpha_{alpha}"}
components = {TITLES[c]: c for c in ("cmb", "ksz", "cs")}
mixture_titles = {TITLES[d]: g for d, g in mixtures.items()}
twins = [g.replace("d", "g", 1) for g in mixtures.values()]
plot_band_kurtosis(summary, components, mixture_titles, twins, snakemake.output.kurtosis_bands)
plot_normalised_kurtosis(summary, mixture_titles, snakemake.output.normalised)
columns = {"CMB+SZ": "d1", "CMB+CS": mixtures["d2"], "CMB+SZ+CS": mixtures["d3"]}
table = products_table(products[products["product"].str.startswith("atrous_")], columns)
plot_products(table, list(columns), snakemake.output.products)
