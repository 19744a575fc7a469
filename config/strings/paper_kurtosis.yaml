# Calibration, not physics: strings only from z = 9 on (a network of limited dynamic
# range, 11 of its 16 time slices left out), which gives the paper's kurtosis of the
# strings alone at the OWT's diagonal band (its Table 3: K = 51.4; these maps: 49 with
# a scatter of 14 a map). A Nambu-Goto network strings all the way from last scattering
# (config.yaml): K = 1.5 there, the central-limit law of many segments a line of sight.
# See docs/simulations.md ("The paper's regime").
#     snakemake --cores 2 --configfile config/strings/paper_kurtosis.yaml
strings:
  z_start: 9
results_dir: results/strings/paper_kurtosis
