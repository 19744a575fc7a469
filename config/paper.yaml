# The block layout of the paper's published tables: side-by-side ridgelet and curvelet
# blocks (no overlap), on top of the study, in a results folder of its own:
#     snakemake --cores 2 --configfile config/paper.yaml
#
# The paper's text describes overlapping blocks (section 2.3: "The image is decomposed
# into smoothly overlapping blocks of side-length B pixels [...] we use an overlap to
# avoid blocking artifacts"), so the study keeps overlap: true. But its Gaussian-CMB
# numbers reveal side-by-side blocks: the MAD renormalisation over n blocks gives a
# Gaussian field an excess kurtosis of about 16.2/n, and the paper's CMB ridgelet
# B = 32 band 1 (0.061) and curvelet j = 4, 5 bands (0.26-0.29) are what n side-by-side
# blocks give, not overlapping ones (0.024, 0.07-0.09). docs/layouts.md compares both.
# And the paper's three string maps, shared by the 100 realisations (map i mod 3).
strings:
  n_maps: 3
transforms:
  ridgelet:
    overlap: false
  curvelet:
    overlap: false
results_dir: results/paper
