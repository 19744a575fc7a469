rule cmb_spectrum:
    """The CAMB temperature spectrum of the study's cosmology, computed once."""
    output:
        SPECTRUM,
    log:
        smk_log("cmb_spectrum"),
    benchmark:
        smk_benchmark("cmb_spectrum")
    conda:
        ENV
    params:
        cosmology=STUDY["cosmology"],
        digest=config_digest(STUDY["cosmology"]),
    script:
        "../scripts/cmb_spectrum.py"


rule simulate:
    """One map of {component} (cmb, ksz or cs), realisation {realisation}."""
    input:
        unpack(smk_sky_inputs),
    output:
        COMPONENT_MAP,
    log:
        smk_log("simulate", "component", "realisation"),
    benchmark:
        smk_benchmark("simulate", "component", "realisation")
    conda:
        ENV
    params:
        sky=smk_sky_config,
        digest=lambda wildcards: config_digest(smk_sky_config(wildcards)),
    script:
        "../scripts/simulate.py"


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
    conda:
        ENV
    params:
        sky=NORMALISATION_CONFIG,
        digest=config_digest(NORMALISATION_CONFIG),
    script:
        "../scripts/string_normalisation.py"
