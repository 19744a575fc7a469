# KSZ preset calibrated to the paper: the KSZ's share of the variance of D1's first
# a trous scale is 9.5 % in the paper (its Tables 2 and 4: K(D1) = K(KSZ) * share^2,
# 0.731 = 80.4 * 0.095^2) against 1.7 % in the one-halo model at f_gas = 0.1. Power
# scales as f_gas^2: f_gas = 0.24 gives the paper's share. Not physical (above the
# cosmic baryon fraction 0.171): a stand-in for whatever made the paper's KSZ maps
# stronger on small scales (see docs/ksz_models.md).
#     snakemake --cores 2 --configfile config/ksz/paper_share.yaml
ksz:
  gas_fraction: 0.24
results_dir: results/ksz/paper_share
