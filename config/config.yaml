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
transforms:            # the keys are the arguments of nongauss.transforms.<name>
  owt:                 # decimated bi-orthogonal 7/9 wavelet
    n_scales: 5
    wavelet: rbio4.4   # the reference 7/9 bank (7-tap analysis low-pass)
  atrous:              # isotropic a trous wavelet (starlet)
    n_scales: 5        # detail bands J; the coarse plane is not analysed
  ridgelet:            # local ridgelets, one transform per block size
    block_sizes: [16, 32]
    overlap: true      # step ceil(B/2)
    normalise: true    # MAD renormalisation per (scale, direction, position)
    exclude_border: true
  curvelet:            # starlet planes through local ridgelets (blocks 17, 33, 33, 65, 65)
    n_scales: 5
    min_block_size: 16
    overlap: true
    normalise: true
    exclude_border: true
ksz:                   # kinetic SZ of galaxy clusters (Press-Schechter, beta model)
  gas_fraction: 0.1
  mass_min: 1.0e+13    # Msun/h
  mass_max: 5.0e+15    # Msun/h
  z_min: 0.01
  z_max: 5.0
  mass_function: press_schechter   # or sheth_tormen
  core_ratio: 10       # p = R_vir / r_c
strings:               # cosmic strings, Kaiser-Stebbins segments
  n_maps: null         # one string map per realisation (the paper shared 3: config/paper.yaml)
  per_hubble_volume: 10
  speed: 0.6           # units of c (gamma v = 0.75)
  g_mu: 1.0e-06
  segment_length: 1.0  # in Hubble lengths: rho t^2/mu = per_hubble_volume x segment_length
  z_start: null        # earliest slice; null: last scattering (the whole history)
  normalisation: cmb_variance      # one factor for the ensemble; or g_mu
statistics:
  n_bootstrap: 1000    # bootstrap resamples of the realisations (errors of K-normalised, products)
  component_twins: false   # twins for CMB, KSZ, CS maps too (one more analysis per map)
instrument:            # beyond the paper: beam and white noise on D1-D3 (0 = off)
  beam_fwhm_arcmin: 0
  noise_uk_arcmin: 0
mask:                  # beyond the paper: a mask on every map and twin (docs/masks.md)
  enabled: false
  holes: 200           # point-source holes, uniform positions
  radius_arcmin: [3.0, 10.0]   # hole radii, uniform between
  edge_arcmin: 30.0    # unobserved strip along the last columns
  fill: diffusion      # masked pixels filled by harmonic inpainting (or: mean)
  max_masked_weight: 0.0       # OWT/a trous: share of a filter's weight allowed on masked pixels
  min_observed_fraction: 1.0   # ridgelet/curvelet: observed share a block needs
ignore_memory_limit: false     # run even above the machine's memory (docs/costs.md)
results_dir: results   # every output goes below this folder
