# The default study seen through a mask, in a results folder of its own: 200 point-source
# holes of 3'-10' radius and a 30' survey edge (about 9 % of the pixels), drawn once from
# the root seed and applied to every map and twin. docs/masks.md sets its tables beside
# the unmasked study's:
#   snakemake --cores 2 --configfile config/masked.yaml
mask:
  enabled: true
  holes: 200
  radius_arcmin: [3.0, 10.0]
  edge_arcmin: 30.0
results_dir: results/masked
