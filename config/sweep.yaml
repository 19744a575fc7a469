# Beyond the paper: the mixtures for a sweep of string power fractions 1 - alpha
# (alpha = 1 is the null, no strings), in a results folder of its own:
#     snakemake --cores 2 --configfile config/sweep.yaml
# results/sweep/tables/detection.h5, results/sweep/figures/detection_vs_string_fraction.png
# and the "detection power" section of results/sweep/summary.md come out of it.
alphas: [0.82, 0.9, 0.95, 0.98, 1.0]
# Twenty string maps instead of the paper's three: the strings' own scatter is part of
# every error (the bootstrap resamples string maps as clusters), and with three maps it
# dominates. Cost: 17 more string maps (~3 s each to simulate and analyse), and their
# normalisation, Figs. 1-2 and every mixture job rerun, as the mixtures use other maps.
strings:
  n_maps: 20
results_dir: results/sweep
