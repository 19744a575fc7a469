# Calibration, not physics: no cluster below 6e13 Msun/h, which gives the paper's
# kurtosis of the KSZ alone at the first a trous scale (its Table 2: 80.4; these maps:
# 85 with a scatter of 7 a map; the lightest clusters set it, not the profiles), and a
# gas fraction of 0.44 (above the cosmic baryon fraction 0.171) that keeps the paper's
# 9.5 % share of D1's first-scale variance. See docs/ksz_models.md.
#     snakemake --cores 2 --configfile config/ksz/paper_kurtosis.yaml
ksz:
  mass_min: 6.0e+13
  gas_fraction: 0.44
results_dir: results/ksz/paper_kurtosis
