rule analyse_mixtures:
    """D2 and D3 at alpha {alpha}, realisation {realisation}, each with its twin."""
    input:
        unpack(smk_alpha_inputs),
    output:
        **smk_alpha_outputs(ALPHA_MIXTURES),
    log:
        smk_log("analyse_mixtures", "alpha", "realisation"),
    benchmark:
        smk_benchmark("analyse_mixtures", "alpha", "realisation")
    conda:
        ENV
    params:
        analysis=MIXTURE_CONFIG,
        digest=config_digest(MIXTURE_CONFIG),
        mixtures=ALPHA_MIXTURES,
        alpha=lambda wildcards: float(wildcards.alpha),
    script:
        "../scripts/analyse_mixtures.py"
