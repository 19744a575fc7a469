# Calibration, not physics: the paper's regime, both skies of the paper_kurtosis presets
# at once (config/strings/paper_kurtosis.yaml, config/ksz/paper_kurtosis.yaml): strings
# from z = 9 on, clusters above 6e13 Msun/h with f_gas = 0.44. Its findings beside the
# physical skies' answer "do the paper's conclusions follow from its method or from its
# skies?" (docs/science.md).
#     snakemake --cores 2 --configfile config/paper_regime.yaml
strings:
  z_start: 9
ksz:
  mass_min: 6.0e+13
  gas_fraction: 0.44
results_dir: results/paper_regime
