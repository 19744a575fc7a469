# Paths, targets and config access: every path pattern of the workflow lives here.


import os

from snakemake.exceptions import WorkflowError

from nongauss.settings import ConfigError, complete_config, config_digest

try:
    STUDY = complete_config(config)
except ConfigError as error:
    raise WorkflowError(f"invalid configuration: {error}") from None
config.update(STUDY)

N_REALISATIONS = STUDY["realisations"]
REALISATIONS = [f"{i:04d}" for i in range(N_REALISATIONS)]

RESULTS = "results"
SPECTRUM = f"{RESULTS}/spectrum/cmb_cl.h5"
COMPONENT_MAP = f"{RESULTS}/maps/{{component}}/{{realisation}}.h5"
COMPONENT_STATS = f"{RESULTS}/stats/{{component}}/{{realisation}}.h5"
KURTOSIS_TABLE = f"{RESULTS}/tables/kurtosis.h5"


def smk_job_file(kind, suffix, rule_name, wildcards):
    """results/<kind>/<rule>/<wildcard values>.<suffix>, or .../job.<suffix>."""
    parts = [f"{{{name}}}" for name in wildcards] or ["job"]
    return os.path.join(RESULTS, kind, rule_name, *parts) + suffix


def smk_log(rule_name, *wildcards):
    """Log file of a job of rule_name."""
    return smk_job_file("logs", ".log", rule_name, wildcards)


def smk_benchmark(rule_name, *wildcards):
    """Benchmark file of a job of rule_name (seconds, memory)."""
    return smk_job_file("benchmarks", ".tsv", rule_name, wildcards)


# Config sections each kind of job depends on, passed as params so that editing
# a section reruns exactly the jobs that use it.
SKY_CONFIG = {key: STUDY[key] for key in ("map", "root_seed", "cosmology")}
ANALYSIS_CONFIG = {key: STUDY[key] for key in ("map", "boundary", "transforms")}
SKY_DIGEST = config_digest(SKY_CONFIG)
ANALYSIS_DIGEST = config_digest(ANALYSIS_CONFIG)

ANALYSED_COMPONENTS = ["cmb"]
ENV = "../envs/nongauss.yaml"


wildcard_constraints:
    component="cmb|ksz|cs",
    realisation=r"\d{4}",


def smk_component_stats():
    return expand(
        COMPONENT_STATS, component=ANALYSED_COMPONENTS, realisation=REALISATIONS
    )


def smk_final_targets():
    return [KURTOSIS_TABLE]
