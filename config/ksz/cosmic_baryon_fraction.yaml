# KSZ preset: every cluster holds the cosmic baryon fraction as hot gas,
# f_gas = Omega_b / Omega_m = 0.024 / 0.140 (the largest physical value; power x 2.9).
#     snakemake --cores 2 --configfile config/ksz/cosmic_baryon_fraction.yaml
ksz:
  gas_fraction: 0.1714
results_dir: results/ksz/cosmic_baryon_fraction
