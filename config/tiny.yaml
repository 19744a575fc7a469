# A tiny study for tests and a first try: 256x256 maps (the smallest that every
# default transform accepts: 5 OWT levels need 224), 3 realisations, under a minute,
# in a results folder of its own (it never touches the study's).
map:
  n_pixels: 256
  pixel_arcmin: 1.5
realisations: 3
root_seed: 20040109
alphas: [0.82]
results_dir: results/tiny
