# KSZ preset: cores half as large (p = R_vir / r_c = 20): more concentrated gas, more
# power at the first scales.
#     snakemake --cores 2 --configfile config/ksz/small_cores.yaml
ksz:
  core_ratio: 20
results_dir: results/ksz/small_cores
