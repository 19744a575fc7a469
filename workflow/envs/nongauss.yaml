# The software of every rule: this repository's package and its dependencies
# (pyproject.toml). Used with `snakemake --sdm conda`; by default the rules run
# in the current environment, where `pip install -e .` put the same package.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
