rule analyse_mixtures:
    """D2 and D3 at alpha {alpha} of the realisations of batch {batch} (ten;
    analyse_mixtures_last: the rest), each with its twin."""
    input:
        unpack(smk_alpha_inputs),
    output:
        **smk_alpha_outputs(ALPHA_MIXTURES, BATCH_SIZE),
    log:
        smk_log("analyse_mixtures", "alpha", "batch"),
    benchmark:
        smk_benchmark("analyse_mixtures", "alpha", "batch")
    wildcard_constraints:
        batch=smk_batch_constraint(FULL_BATCHES),
    conda:
        ENV
    params:
        realisations=smk_batch_realisations,
        analysis=MIXTURE_CONFIG,
        digest=config_digest(MIXTURE_CONFIG),
        mixtures=ALPHA_MIXTURES,
        alpha=lambda wildcards: float(wildcards.alpha),
    script:
        "../scripts/analyse_mixtures.py"


if LAST_BATCH is not None:

    use rule analyse_mixtures as analyse_mixtures_last with:
        output:
            **smk_alpha_outputs(ALPHA_MIXTURES, len(BATCHES[LAST_BATCH])),
        wildcard_constraints:
            batch=LAST_BATCH,
