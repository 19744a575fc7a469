# Beyond the paper: the detection limits of the alpha sweep with no instrument, a
# Planck-like and an ACT/SPT-like one, side by side (results/tables/comparison.md and
# results/figures/detection_by_study.png). Run the two instrument sweeps first:
#     snakemake --cores 2 --configfile config/sweep.yaml config/planck.yaml
#     snakemake --cores 2 --configfile config/sweep.yaml config/act_spt.yaml
#     snakemake --cores 2 --configfile config/sweep.yaml config/instruments.yaml
comparison:
  no instrument: results/sweep
  Planck-like: results/planck
  ACT/SPT-like: results/act_spt
