# A tiny study for tests and a first try: 128x128 maps, 3 realisations (< 1 minute).
map:
  n_pixels: 128
  pixel_arcmin: 1.5
realisations: 3
root_seed: 20040109
alphas: [0.82]
