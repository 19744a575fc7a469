# What fools the Gaussian twins (beyond the paper): string-free skies - the lensed CMB,
# + KSZ, + point sources below the flux cut, + a tSZ residual, + the Simons Observatory
# LAT's beam and noise - against twins and against a realistic null, into
# results/contaminants/tables/false_detections.{csv,md}; and the paper's D1-D3 with these
# skies (lensed CMB, sources, tSZ residual, SO noise) beside the paper's unlensed ones:
#     snakemake --cores 2 --configfile config/contaminants.yaml
cmb:
  lensed: true            # lensing's non-Gaussianity, not only its spectrum
sources:
  enabled: true           # radio + dusty galaxies; those above the flux cut are masked
  flux_cut_mjy: null      # the instrument preset's: 4.7 mJy for the SO LAT
tsz:
  residual: 0.1           # a tenth of the clusters' tSZ left by component separation
instrument:
  preset: so_lat          # beam 1.4', 10 uK arcmin, l_knee 1000 (Ade et al. 2019)
false_detections:
  enabled: true
  maps: 50
results_dir: results/contaminants
