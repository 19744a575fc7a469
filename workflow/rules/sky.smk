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


rule simulate_cmb:
    """One Gaussian CMB realisation {realisation} on the periodic torus."""
    input:
        spectrum=SPECTRUM,
    output:
        COMPONENT_MAP.replace("{component}", "cmb"),
    log:
        smk_log("simulate_cmb", "realisation"),
    benchmark:
        smk_benchmark("simulate_cmb", "realisation")
    conda:
        ENV
    params:
        sky=SKY_CONFIG,
        digest=SKY_DIGEST,
    script:
        "../scripts/simulate_cmb.py"
