# Priorities: CAMB first (everything waits for it), then the cluster model, then the
# maps before the mixtures, so that what reads the maps (Figs. 1-2) does not wait for
# the end of the run (2 cores idle less: bench/study.py).


rule cmb_spectrum:
    """The CAMB temperature spectrum of the study's cosmology, computed once."""
    output:
        SPECTRUM,
    log:
        smk_log("cmb_spectrum"),
    benchmark:
        smk_benchmark("cmb_spectrum")
    priority: 3
    conda:
        ENV
    params:
        cosmology=STUDY["cosmology"],
        digest=config_digest(STUDY["cosmology"]),
    script:
        "../scripts/cmb_spectrum.py"


rule cluster_model:
    """Expected cluster counts and the tables to draw clusters, once for every KSZ map."""
    output:
        CLUSTER_MODEL,
    log:
        smk_log("cluster_model"),
    benchmark:
        smk_benchmark("cluster_model")
    priority: 2
    conda:
        ENV
    params:
        sky=CLUSTER_MODEL_CONFIG,
        digest=config_digest(CLUSTER_MODEL_CONFIG),
    script:
        "../scripts/cluster_model.py"


rule sky:
    """CMB and KSZ maps of the realisations of batch {batch} (ten; sky_last: the rest),
    and every transform of each."""
    input:
        spectrum=SPECTRUM,
        cluster_model=CLUSTER_MODEL,
    output:
        **smk_sky_outputs(BATCH_SIZE),
    log:
        smk_log("sky", "batch"),
    benchmark:
        smk_benchmark("sky", "batch")
    wildcard_constraints:
        batch=smk_batch_constraint(FULL_BATCHES),
    priority: 1
    conda:
        ENV
    params:
        realisations=smk_batch_realisations,
        components=REALISATION_COMPONENTS,
        sky=smk_sky_configs(REALISATION_COMPONENTS),
        sky_digests=smk_sky_digests(REALISATION_COMPONENTS),
        analysis=ANALYSIS_CONFIG,
        digest=config_digest(ANALYSIS_CONFIG),
        component_twins=COMPONENT_TWINS,
    script:
        "../scripts/sky.py"


if LAST_BATCH is not None:

    use rule sky as sky_last with:
        output:
            **smk_sky_outputs(len(BATCHES[LAST_BATCH])),
        wildcard_constraints:
            batch=LAST_BATCH,


rule strings:
    """String maps of batch {batch} (ten of strings.n_maps; strings_last: the rest),
    and every transform of each."""
    output:
        **smk_component_outputs(ENSEMBLE_COMPONENTS, BATCH_SIZE),
    log:
        smk_log("strings", "batch"),
    benchmark:
        smk_benchmark("strings", "batch")
    wildcard_constraints:
        batch=smk_batch_constraint(FULL_STRING_BATCHES),
    priority: 1
    conda:
        ENV
    params:
        realisations=smk_string_batch_maps,
        components=ENSEMBLE_COMPONENTS,
        sky=smk_sky_configs(ENSEMBLE_COMPONENTS),
        sky_digests=smk_sky_digests(ENSEMBLE_COMPONENTS),
        analysis=ANALYSIS_CONFIG,
        digest=config_digest(ANALYSIS_CONFIG),
        component_twins=COMPONENT_TWINS,
    script:
        "../scripts/sky.py"


if LAST_STRING_BATCH is not None:

    use rule strings as strings_last with:
        output:
            **smk_component_outputs(
                ENSEMBLE_COMPONENTS, len(STRING_BATCHES[LAST_STRING_BATCH])
            ),
        wildcard_constraints:
            batch=LAST_STRING_BATCH,


rule string_normalisation:
    """One factor for the whole string ensemble (its mean variance = the CMB's)."""
    input:
        spectrum=SPECTRUM,
        strings=expand(COMPONENT_MAP, component="cs", realisation=STRING_MAPS),
    output:
        STRING_NORMALISATION,
    log:
        smk_log("string_normalisation"),
    benchmark:
        smk_benchmark("string_normalisation")
    priority: 1
    conda:
        ENV
    params:
        sky=NORMALISATION_CONFIG,
        digest=config_digest(NORMALISATION_CONFIG),
    script:
        "../scripts/string_normalisation.py"
