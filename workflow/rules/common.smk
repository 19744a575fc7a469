# Paths, targets and config access: every path pattern of the workflow lives here.


import os
import re
import sys

from snakemake.exceptions import WorkflowError

from nongauss.datasets import alpha_label, paper_table_names
from nongauss.contaminants import LEVELS as CONTAMINANT_LEVEL_NAMES
from nongauss.config import (
    ConfigError,
    complete_config,
    config_digest,
    numbers_from_command_line,
    sections_used,
)
from nongauss.limits import MemoryLimitError, check_memory, study_estimate
from nongauss.paper import PAPER_ALPHA
from nongauss.registry import COMPONENTS, transform_cost, transform_instances
from nongauss.settings import settings_from_config
from nongauss.study import RERUN_VARIABLE, batch_digits, stats_identity
from nongauss.sims.mixtures import string_map_index

try:
    # `--config 'alphas=[0.9]'` arrives as text: the command line's numbers are numbers.
    config.update(numbers_from_command_line(config, workflow.config_settings.config))
    STUDY = complete_config(config)
except ConfigError as error:
    raise WorkflowError(f"invalid configuration: {error}") from None
config.update(STUDY)
STUDY_SETTINGS = settings_from_config(STUDY, validate=False)

ENV = "../envs/nongauss.yaml"


def smk_relative(path):
    """A path inside the working folder as a relative one (as the user typed it)."""
    relative = os.path.relpath(path)
    return path if relative.startswith("..") else relative


# The command that reruns this study, its config files included: the remedy that a
# message about a corrupt intermediate prints.
SNAKEMAKE_COMMAND = " ".join(
    [
        "snakemake --cores 2",
        *(f"--configfile {smk_relative(f)}" for f in workflow.overwrite_configfiles),
    ]
)
os.environ[RERUN_VARIABLE] = SNAKEMAKE_COMMAND  # read by the jobs
RESULTS = STUDY["results_dir"]


def smk_realisations(count):
    """Realisation numbers as they appear in paths: 0000, 0001, ..."""
    return [f"{i:04d}" for i in range(count)]


REALISATIONS = smk_realisations(STUDY["realisations"])

# Sky and mixture jobs take their realisations ten (or, above 1,000 realisations, a
# hundred) at a time, by the labels' last digits (nongauss.study.batch_digits): batch
# "000" is 0000-0009, so a job's outputs are {batch}0 ... {batch}9, a pattern Snakemake
# can match. Ten maps a job make the interpreter's start-up (~0.5 s) and the benchmark's
# last, unsampled half second small beside the job's work; a hundred keep a 10^4 study
# at ~400 jobs (docs/outputs.md). A last, shorter batch has rules of its own (sky_last,
# analyse_d1_last, analyse_mixtures_last).
BATCH_DIGITS = batch_digits(STUDY["realisations"])
BATCH_SIZE = 10**BATCH_DIGITS


def smk_batches(labels):
    """{batch: its realisation labels}, the batch being a label without its last digits."""
    batches = {}
    for label in labels:
        batches.setdefault(label[:-BATCH_DIGITS], []).append(label)
    return batches


BATCHES = smk_batches(REALISATIONS)
FULL_BATCHES = [batch for batch, labels in BATCHES.items() if len(labels) == BATCH_SIZE]
LAST_BATCH = next(
    (batch for batch, labels in BATCHES.items() if len(labels) < BATCH_SIZE), None
)


def smk_batch_constraint(batches):
    """A wildcard constraint matching exactly these batches (none: matches nothing)."""
    return "|".join(batches) or "(?!)"


def smk_batch_realisations(wildcards):
    """The realisation labels of batch {batch} (params of the batch jobs)."""
    return BATCHES[wildcards.batch]


def smk_string_batch_maps(wildcards):
    """The string maps of batch {batch} (params of the strings jobs)."""
    return STRING_BATCHES[wildcards.batch]


def smk_batch_files(pattern, size):
    """pattern's files of realisations {batch}0 ... {batch}<size - 1>."""
    return [
        pattern.replace("{realisation}", f"{{batch}}{unit:0{BATCH_DIGITS}d}")
        for unit in range(size)
    ]


STRING_MAPS = smk_realisations(STUDY["strings"]["n_maps"])
# String maps go in batches too (rules strings, strings_last): a job's start-up and
# the string model's set-up are then paid once for ten maps.
STRING_BATCHES = smk_batches(STRING_MAPS)
FULL_STRING_BATCHES = [
    b for b, labels in STRING_BATCHES.items() if len(labels) == BATCH_SIZE
]
LAST_STRING_BATCH = next(
    (b for b, labels in STRING_BATCHES.items() if len(labels) < BATCH_SIZE), None
)
ALPHAS = [alpha_label(alpha) for alpha in STUDY["alphas"]]
# The components (nongauss.registry): one map per realisation, or a shared ensemble.
# Contaminants (point sources, tSZ residual) are drawn inside the mixture jobs.
STORED_COMPONENTS = [c for c in COMPONENTS if not COMPONENTS[c].contaminant]
REALISATION_COMPONENTS = [c for c in STORED_COMPONENTS if COMPONENTS[c].per_realisation]
ENSEMBLE_COMPONENTS = [
    c for c in STORED_COMPONENTS if not COMPONENTS[c].per_realisation
]
COMPONENT_REALISATIONS = {
    c: REALISATIONS if COMPONENTS[c].per_realisation else STRING_MAPS
    for c in STORED_COMPONENTS
}

SPECTRUM = f"{RESULTS}/spectrum/cmb_cl.h5"
COMPONENT_MAP = f"{RESULTS}/maps/{{component}}/{{realisation}}.h5"
STRING_NORMALISATION = f"{RESULTS}/maps/cs/normalisation.h5"
CLUSTER_MODEL = f"{RESULTS}/maps/ksz/cluster_model.h5"
COMPONENT_STATS = f"{RESULTS}/stats/{{component}}/{{realisation}}.h5"
D1_STATS = f"{RESULTS}/stats/d1/{{realisation}}.h5"
ALPHA_STATS = f"{RESULTS}/stats/{{mixture}}/alpha_{{alpha}}/{{realisation}}.h5"
KURTOSIS_TABLE = f"{RESULTS}/tables/kurtosis.h5"
PRODUCTS_TABLE = f"{RESULTS}/tables/products.h5"
DETECTION_TABLE = f"{RESULTS}/tables/detection.h5"
COMPARISON_TABLE = f"{RESULTS}/tables/comparison.h5"
COMPARISON_DOCUMENT = f"{RESULTS}/tables/comparison.md"
FINDINGS_BY_STUDY = f"{RESULTS}/tables/findings_by_study.md"
PAPER_TABLE = f"{RESULTS}/tables/{{name}}.{{extension}}"
PAPER_TABLES_DOCUMENT = f"{RESULTS}/tables/paper_tables.md"
PAPER_COMPARISON = f"{RESULTS}/tables/paper_comparison.{{extension}}"
SUMMARY = f"{RESULTS}/summary.md"
FALSE_DETECTION_LEVEL = f"{RESULTS}/stats/false_detections/{{level}}.h5"
FALSE_DETECTIONS = f"{RESULTS}/tables/false_detections.{{extension}}"
LIMIT_CASE = f"{RESULTS}/stats/limits/{{case}}.h5"
GMU_LIMITS = f"{RESULTS}/tables/gmu_limits.{{extension}}"
FIGURE = f"{RESULTS}/figures/{{name}}.png"
ALPHA_FIGURE = f"{RESULTS}/figures/{{name}}_alpha_{{alpha}}.png"


def smk_detection_table(folder):
    """The detection table of the study writing to results folder `folder`."""
    return smk_study_file(DETECTION_TABLE, folder)


def smk_study_file(path, folder):
    """This study's file `path` as the study writing to results folder `folder` has it."""
    return path.replace(RESULTS, folder.rstrip("/"), 1)


# Other studies to compare detection limits with: {label: results_dir}. Each must be
# this study or one already run (its config differs: another Snakemake run made it).
COMPARISON = STUDY["comparison"]
# The study's own digest (tables, summary): the comparison only adds outputs.
STUDY_DIGEST = config_digest(
    sections_used(
        STUDY, *(k for k in STUDY if k not in ("comparison", "ignore_memory_limit"))
    )
)
for label, folder in COMPARISON.items():
    missing = [
        smk_study_file(table, folder)
        for table in (DETECTION_TABLE, KURTOSIS_TABLE, PRODUCTS_TABLE)
        if not os.path.exists(smk_study_file(table, folder))
    ]
    if os.path.normpath(folder) != os.path.normpath(RESULTS) and missing:
        raise WorkflowError(
            f"invalid configuration: config key 'comparison.{label}' = {folder!r} names a "
            f"study that has not been run: expected {' and '.join(missing)} (run it "
            "first, e.g. snakemake --cores 2 --configfile config/sweep.yaml "
            "config/planck.yaml, as the README's 'Beyond the paper' says)"
        )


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


def smk_section(*keys):
    """The config sections a job depends on, as one dict (passed as params)."""
    return sections_used(STUDY, *keys)


# Config sections each kind of job depends on, passed as params so that editing
# a section reruns exactly the jobs that use it (docs/outputs.md, what reruns).
SKY_SECTIONS = {
    name: component.config_sections for name, component in COMPONENTS.items()
}
NORMALISATION_CONFIG = smk_section("map", "cosmology", "strings")
CLUSTER_MODEL_CONFIG = smk_section("map", "cosmology", "ksz")
ANALYSIS_CONFIG = smk_section("map", "root_seed", "boundary", "transforms", "mask")
# Mixtures also see the instrument (components are analysed as simulated).
# With contaminants, the mixture jobs draw them: their sections too.
CONTAMINANT_SECTIONS = sorted(
    {
        section
        for name in COMPONENTS
        if COMPONENTS[name].contaminant and COMPONENTS[name].is_enabled(STUDY_SETTINGS)
        for section in COMPONENTS[name].config_sections
    }
)
MIXTURE_CONFIG = smk_section(
    "map",
    "root_seed",
    "boundary",
    "transforms",
    "instrument",
    "mask",
    *CONTAMINANT_SECTIONS,
)
COMPONENT_TWINS = STUDY["statistics"]["component_twins"]
# The limits study's cases: {name: (instrument preset or None, with contaminants)}.
LIMIT_CASES = {
    f"{name}_{'with' if dirty else 'without'}": (
        None if name == "none" else name,
        dirty,
    )
    for name in STUDY["limits"]["instruments"]
    for dirty in STUDY["limits"]["contaminants"]
}
LIMIT_CONFIG = smk_section(
    "map",
    "root_seed",
    "boundary",
    "transforms",
    "mask",
    "cosmology",
    "ksz",
    "strings",
    "sources",
    "tsz",
    "limits",
)
# The false-detection skies (nongauss.contaminants) and what they depend on.
CONTAMINANT_LEVELS = list(CONTAMINANT_LEVEL_NAMES)
FALSE_DETECTION_CONFIG = smk_section(
    "map",
    "root_seed",
    "boundary",
    "transforms",
    "mask",
    "cosmology",
    "cmb",
    "ksz",
    "sources",
    "tsz",
    "instrument",
)
# The config's plugin modules: the jobs that read no settings import them themselves.
PLUGINS = STUDY.get("plugins", [])


def smk_sky_configs(components):
    """{component: the config sections its maps depend on} (params of a sky job)."""
    return {
        component: smk_section(*SKY_SECTIONS[component]) for component in components
    }


def smk_sky_digests(components):
    """{component: digest of its sections}, stamped on its maps."""
    return {
        c: config_digest(section) for c, section in smk_sky_configs(components).items()
    }


# What a mixture job checks each component map against (nongauss.study.map_identity).
MAP_IDENTITY = {
    "root_seed": STUDY["root_seed"],
    "n_string_maps": STUDY["strings"]["n_maps"],
    "digests": smk_sky_digests(list(COMPONENTS)),
}


def smk_component_outputs(components, size=None):
    """Named outputs of a sky job: <component>_map and <component>_stats per component.

    One file each for a {realisation} job; with ``size``, a list of that many for a
    {batch} job.
    """
    outputs = {}
    for component in components:
        for kind, pattern in (("map", COMPONENT_MAP), ("stats", COMPONENT_STATS)):
            pattern = pattern.replace("{component}", component)
            outputs[f"{component}_{kind}"] = (
                pattern if size is None else smk_batch_files(pattern, size)
            )
    return outputs


def smk_sky_outputs(size):
    """Named outputs of a sky job over a batch of ``size`` realisations."""
    return smk_component_outputs(REALISATION_COMPONENTS, size)


def smk_string_map(realisation):
    """The string map used by mixture realisation `realisation` (i mod n_maps)."""
    index = string_map_index(int(realisation), STUDY["strings"]["n_maps"])
    return COMPONENT_MAP.format(component="cs", realisation=f"{index:04d}")


def smk_mixture_files(mixtures, realisation):
    """Component maps (and string normalisation) that mixture realisations are made of."""
    inputs = {"cmb": COMPONENT_MAP.format(component="cmb", realisation=realisation)}
    if {"d1", "d3"} & set(mixtures):
        inputs["ksz"] = COMPONENT_MAP.format(component="ksz", realisation=realisation)
    if {"d2", "d3"} & set(mixtures):
        inputs["cs"] = smk_string_map(realisation)
        inputs["normalisation"] = STRING_NORMALISATION
    return inputs


def smk_batch_mixture_inputs(mixture, batch):
    """The component maps of a mixture job: lists parallel to its batch's realisations."""
    inputs = {}
    for realisation in BATCHES[batch]:
        for name, path in smk_mixture_files([mixture], realisation).items():
            inputs.setdefault(name, []).append(path)
    if "normalisation" in inputs:
        inputs["normalisation"] = STRING_NORMALISATION
    return inputs


def smk_d1_inputs(wildcards):
    return smk_batch_mixture_inputs("d1", wildcards.batch)


def smk_alpha_inputs(wildcards):
    return smk_batch_mixture_inputs(wildcards.mixture, wildcards.batch)


wildcard_constraints:
    component="|".join(COMPONENTS),
    mixture="d2|d3",
    realisation=r"\d\d\d\d+",
    batch=r"\d+",
    # The study's own α labels, exactly: "5e-05" is one (a character class was not).
    alpha="|".join(re.escape(alpha) for alpha in ALPHAS),
    name=r"[A-Za-z0-9_]+?",
    extension="csv|md",


def smk_all_stats():
    """Every per-map statistics file of the study."""
    files = []
    for component, realisations in COMPONENT_REALISATIONS.items():
        files += expand(COMPONENT_STATS, component=component, realisation=realisations)
    files += expand(D1_STATS, realisation=REALISATIONS)
    files += expand(
        ALPHA_STATS, mixture=["d2", "d3"], alpha=ALPHAS, realisation=REALISATIONS
    )
    return files


def smk_all_stats_identities():
    """What each file of smk_all_stats() must hold (same order): checked on reading."""
    analysis, mixture = config_digest(ANALYSIS_CONFIG), config_digest(MIXTURE_CONFIG)
    identities = []
    for component, realisations in COMPONENT_REALISATIONS.items():
        identities += [
            stats_identity(component, int(r), None, analysis, COMPONENT_TWINS)
            for r in realisations
        ]
    identities += [stats_identity("d1", int(r), None, mixture) for r in REALISATIONS]
    identities += [
        stats_identity(name, int(r), float(alpha), mixture)
        for name in ("d2", "d3")
        for alpha in ALPHAS
        for r in REALISATIONS
    ]
    return identities


FIGURES = [
    "fig1_maps",
    "fig2_spectra",
    "detection_vs_string_fraction",
    "roc_single_map",
    "single_map_vs_string_fraction",
]
ALPHA_FIGURES = ["kurtosis_bands", "normalised_kurtosis", "products"]


def smk_paper_tables():
    """Every rendered table of the paper (CSV and Markdown)."""
    return expand(PAPER_TABLE, name=paper_table_names(ALPHAS), extension=["csv", "md"])


def smk_final_targets():
    return (
        smk_paper_targets()
        + (
            expand(FALSE_DETECTIONS, extension=["csv", "md"])
            if STUDY["false_detections"]["enabled"]
            else []
        )
        + (
            expand(GMU_LIMITS, extension=["csv", "md"])
            + [FIGURE.format(name="gmu_limits")]
            if STUDY["limits"]["enabled"]
            else []
        )
    )


def smk_paper_targets():
    """The paper's study (config key paper_study)."""
    if not STUDY["paper_study"]:
        return []
    return (
        [
            KURTOSIS_TABLE,
            PRODUCTS_TABLE,
            DETECTION_TABLE,
            PAPER_TABLES_DOCUMENT,
            SUMMARY,
        ]
        + smk_paper_tables()
        + expand(FIGURE, name=FIGURES)
        + expand(ALPHA_FIGURE, name=ALPHA_FIGURES, alpha=ALPHAS)
        + (
            [
                COMPARISON_TABLE,
                COMPARISON_DOCUMENT,
                FIGURE.format(name="detection_by_study"),
            ]
            if COMPARISON
            else []
        )
    )


def smk_cores():
    """The --cores of this run (1 if not given)."""
    cores = workflow.global_resources.get("_cores")
    return max(1, int(getattr(cores, "value", cores) or 1))


def smk_check_memory():
    """Say what a large study costs, and refuse before any job one whose jobs at once
    would exceed this machine's available memory (unless ignore_memory_limit)."""
    side = STUDY["map"]["n_pixels"]
    n_maps = STUDY["realisations"] * (3 + 2 * (1 + 2 * len(STUDY["alphas"])))
    costs = [
        transform_cost(i.transform) for i in transform_instances(STUDY["transforms"])
    ]
    job, total = study_estimate((side, side), n_maps, costs)
    if side >= 1024 or STUDY["realisations"] >= 1000:
        print(
            f"nongauss: {n_maps} maps of {side}×{side}: about {total.seconds / 3600:.2g} "
            f"CPU-hours, {job.bytes / 1e9:.2g} GB a job (estimated)",
            file=sys.stderr,
        )
    if (
        workflow.is_main_process
        and workflow.local_exec
        and not STUDY["ignore_memory_limit"]
    ):
        try:
            check_memory(
                job.bytes,
                f"each job of the study on {side}×{side} maps",
                "run with fewer --cores, or --config ignore_memory_limit=true to go on anyway",
                in_parallel=smk_cores(),
            )
        except MemoryLimitError as error:
            raise WorkflowError(str(error)) from None


smk_check_memory()
