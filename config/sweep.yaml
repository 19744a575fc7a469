# Beyond the paper: the mixtures for a sweep of string power fractions 1 - alpha
# (alpha = 1 is the null, no strings). Use on top of the study:
#     snakemake --cores 2 --configfile config/sweep.yaml
# results/tables/detection.h5, results/figures/detection_vs_string_fraction.png and
# the "detection power" section of results/summary.md come out of it.
alphas: [0.82, 0.9, 0.95, 0.98, 1.0]
