rule analyse_component:
    """Every transform of component map {component}/{realisation}, per-band statistics."""
    input:
        map=COMPONENT_MAP,
    output:
        COMPONENT_STATS,
    log:
        smk_log("analyse_component", "component", "realisation"),
    benchmark:
        smk_benchmark("analyse_component", "component", "realisation")
    conda:
        ENV
    params:
        analysis=ANALYSIS_CONFIG,
        digest=config_digest(ANALYSIS_CONFIG),
        component_twins=COMPONENT_TWINS,
    script:
        "../scripts/analyse_component.py"


rule analyse_d1:
    """D1 = CMB + KSZ of realisation {realisation} and its Gaussian twin G1."""
    input:
        unpack(smk_mixture_inputs),
    output:
        D1_STATS,
    log:
        smk_log("analyse_d1", "realisation"),
    benchmark:
        smk_benchmark("analyse_d1", "realisation")
    conda:
        ENV
    params:
        analysis=MIXTURE_CONFIG,
        digest=config_digest(MIXTURE_CONFIG),
        mixture="d1",
        alpha=None,
    script:
        "../scripts/analyse_mixture.py"


rule analyse_mixture:
    """{mixture} (D2 or D3) at alpha {alpha}, realisation {realisation}, and its twin."""
    input:
        unpack(smk_mixture_inputs),
    output:
        ALPHA_STATS,
    log:
        smk_log("analyse_mixture", "mixture", "alpha", "realisation"),
    benchmark:
        smk_benchmark("analyse_mixture", "mixture", "alpha", "realisation")
    conda:
        ENV
    params:
        analysis=MIXTURE_CONFIG,
        digest=config_digest(MIXTURE_CONFIG),
        mixture=lambda wildcards: wildcards.mixture,
        alpha=lambda wildcards: float(wildcards.alpha),
    script:
        "../scripts/analyse_mixture.py"
