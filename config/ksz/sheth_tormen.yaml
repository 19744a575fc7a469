# KSZ preset: the Sheth-Tormen mass function (more massive clusters than Press-Schechter).
#     snakemake --cores 2 --configfile config/ksz/sheth_tormen.yaml
ksz:
  mass_function: sheth_tormen
results_dir: results/ksz/sheth_tormen
