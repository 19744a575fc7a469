# Gμ limits a real search would quote (beyond the paper): strings injected at a Gμ grid
# (1e-8 ... 1e-6, six points a decade) into simulated skies of every instrument preset,
# each with contaminants (lensed CMB, KSZ, sources below its flux cut) and without (the
# Gaussian unlensed CMB and its noise), into results/limits/tables/gmu_limits.{csv,md}
# and figures/gmu_limits.png (docs/limits.md). Not the paper's study, which it skips:
#     snakemake --cores 2 --configfile config/limits.yaml
paper_study: false
limits:
  enabled: true
  instruments: [none, planck_143, act_dr6, spt3g, so_lat, cmb_s4]
  contaminants: [true, false]
  sims: 40                # per case: 20 train the combined statistic, 20 calibrate it
  g_mu_min: 1.0e-8
  g_mu_max: 1.0e-6
  points: 13              # every other one: the coarse grid, kept beside
results_dir: results/limits
