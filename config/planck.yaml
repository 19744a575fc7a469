# A Planck-like instrument on top of the study (beyond the paper), results side by side:
#     snakemake --cores 2 --configfile config/planck.yaml
instrument:
  beam_fwhm_arcmin: 5.0
  noise_uk_arcmin: 45.0
results_dir: results/planck
