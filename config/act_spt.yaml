# An ACT/SPT-like instrument on top of the study (beyond the paper), results side by side:
#     snakemake --cores 2 --configfile config/act_spt.yaml
instrument:
  beam_fwhm_arcmin: 1.4
  noise_uk_arcmin: 15.0
results_dir: results/act_spt
