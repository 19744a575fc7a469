# nongauss: the study of Starck, Aghanim & Forni (2004), regenerated.
# Run it with `snakemake --cores 2` (profiles/default is picked up by itself).


import os

from snakemake.utils import min_version, validate

# One BLAS thread per job and a warm glibc heap (nongauss.runtime says why), in the
# environment of every job's interpreter.
from nongauss.runtime import missing_job_environment

os.environ.update(missing_job_environment())

min_version("9.0")


configfile: "config/config.yaml"


# common.smk checks the config first (messages that name the key and its range)
include: "workflow/rules/common.smk"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/sky.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/tables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/contaminants.smk"
include: "workflow/rules/limits.smk"


rule all:
    default_target: True
    input:
        smk_final_targets(),


onstart:
    # Snakemake's job-rate limiter (meant for cluster submission) arms a timer in every
    # scheduling round and each timer starts another round, so rounds multiply with
    # the finished jobs (snakemake PR #3744): 74 s of Snakemake CPU in the default
    # study on 2 cores, 14 s without it. Locally there is nothing to rate-limit.
    # (Snakemake's internals: if they change, this does nothing and the limiter stays.)
    scheduler = getattr(workflow, "scheduler", None)
    if workflow.local_exec and hasattr(scheduler, "job_rate_limiter"):
        scheduler.job_rate_limiter = None
