# The study of Starck, Aghanim & Forni (2004): every key, with the paper's values.
# Types, ranges and meanings: workflow/schemas/config.schema.yaml (and the README).
map:
  n_pixels: 500        # map side, pixels (the paper: 500)
  pixel_arcmin: 1.5    # pixel side, arcmin (12.5 degrees on a side)
realisations: 100      # CMB and KSZ realisations, hence of each mixture
root_seed: 20040109    # root of every SeedSequence
alphas: [0.82]         # mixing ratios of D2, D3 (power fraction of the inflationary CMB)
boundary: mirror       # mirror | edge | periodic, for every transform
cosmology:             # WMAP first year, power-law LCDM (Spergel et al. 2003)
  h: 0.72
  ombh2: 0.024
  omch2: 0.116
  tau: 0.166
  ns: 0.99
  sigma8: 0.9          # A_s is tuned to give it
  t_cmb: 2.725         # K
  lmax: 8000
  lensed: false        # unlensed scalar C_l as in the paper
transforms:
  atrous:
    n_scales: 5        # detail bands J; the coarse plane is not analysed
