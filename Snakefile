# nongauss: the study of Starck, Aghanim & Forni (2004), regenerated.
# Run it with `snakemake --cores 2` (profiles/default is picked up by itself).


import os

from snakemake.utils import min_version, validate

# One BLAS thread per job: the jobs already fill the cores, and threaded BLAS
# would oversubscribe them (measured: 1.6 s against 1.0 s per analysis).
for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(variable, "1")
# glibc hands every large temporary array back to the kernel and faults it in again
# on the next one; keeping freed memory in the process cut a job's system time from
# ~1 s to ~0.2 s (bench/study.py). Read by each job's interpreter at start-up.
os.environ.setdefault("MALLOC_MMAP_THRESHOLD_", str(32 * 2**20))
os.environ.setdefault("MALLOC_TRIM_THRESHOLD_", str(2**30))

min_version("9.0")


configfile: "config/config.yaml"


# common.smk checks the config first (messages that name the key and its range)
include: "workflow/rules/common.smk"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/sky.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"


rule all:
    default_target: True
    input:
        smk_final_targets(),
