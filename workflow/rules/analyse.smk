# A mixture's job analyses one batch of realisations (ten; the *_last rules: the rest):
# each map and its twin, every transform, ~5.5 s at 500^2 (~0.27 s a map). Jobs stay
# under 15 s, the part of a job that Snakemake's benchmark samples every 0.5 s. They
# go before the figures of the simulated skies (priority 1 against 0): those then run
# beside the last analyses and the tables, on a core that would otherwise wait.


rule analyse_d1:
    """D1 = CMB + KSZ of the realisations of batch {batch}, each with its twin G1."""
    input:
        unpack(smk_d1_inputs),
    output:
        stats=smk_batch_files(D1_STATS, BATCH_SIZE),
    log:
        smk_log("analyse_d1", "batch"),
    benchmark:
        smk_benchmark("analyse_d1", "batch")
    wildcard_constraints:
        batch=smk_batch_constraint(FULL_BATCHES),
    priority: 1
    conda:
        ENV
    params:
        realisations=smk_batch_realisations,
        analysis=MIXTURE_CONFIG,
        digest=config_digest(MIXTURE_CONFIG),
        maps=MAP_IDENTITY,
        mixture="d1",
        alpha=None,
    script:
        "../scripts/analyse_mixtures.py"


rule analyse_mixtures:
    """{mixture} at alpha {alpha} of the realisations of batch {batch}, each with its twin."""
    input:
        unpack(smk_alpha_inputs),
    output:
        stats=smk_batch_files(ALPHA_STATS, BATCH_SIZE),
    log:
        smk_log("analyse_mixtures", "mixture", "alpha", "batch"),
    benchmark:
        smk_benchmark("analyse_mixtures", "mixture", "alpha", "batch")
    wildcard_constraints:
        batch=smk_batch_constraint(FULL_BATCHES),
    priority: 1
    conda:
        ENV
    params:
        realisations=smk_batch_realisations,
        analysis=MIXTURE_CONFIG,
        digest=config_digest(MIXTURE_CONFIG),
        maps=MAP_IDENTITY,
        mixture=lambda wildcards: wildcards.mixture,
        alpha=lambda wildcards: float(wildcards.alpha),
    script:
        "../scripts/analyse_mixtures.py"


if LAST_BATCH is not None:

    use rule analyse_d1 as analyse_d1_last with:
        output:
            stats=smk_batch_files(D1_STATS, len(BATCHES[LAST_BATCH])),
        wildcard_constraints:
            batch=LAST_BATCH,

    use rule analyse_mixtures as analyse_mixtures_last with:
        output:
            stats=smk_batch_files(ALPHA_STATS, len(BATCHES[LAST_BATCH])),
        wildcard_constraints:
            batch=LAST_BATCH,
