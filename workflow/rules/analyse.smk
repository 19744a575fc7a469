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
        digest=ANALYSIS_DIGEST,
    script:
        "../scripts/analyse_component.py"
