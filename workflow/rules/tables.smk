rule kurtosis_table:
    """Means, scatters, normalised kurtosis (bootstrap errors) and products, all bands."""
    input:
        stats=smk_all_stats(),
        normalisation=STRING_NORMALISATION,
    output:
        kurtosis=KURTOSIS_TABLE,
        products=PRODUCTS_TABLE,
    log:
        smk_log("kurtosis_table"),
    benchmark:
        smk_benchmark("kurtosis_table")
    conda:
        ENV
    params:
        plugins=PLUGINS,
        root_seed=STUDY["root_seed"],
        n_bootstrap=STUDY["statistics"]["n_bootstrap"],
        n_string_maps=STUDY["strings"]["n_maps"],
        g_mu=STUDY["strings"]["g_mu"],
        digest=STUDY_DIGEST,
        identities=smk_all_stats_identities(),
    script:
        "../scripts/kurtosis_table.py"


rule paper_tables:
    """The paper's Tables 1-7 and A1-A4 as CSV and Markdown, from the HDF5 tables."""
    input:
        kurtosis=KURTOSIS_TABLE,
        products=PRODUCTS_TABLE,
    output:
        document=report(
            PAPER_TABLES_DOCUMENT,
            caption="../report/paper_tables.rst",
            category="Tables",
        ),
        tables=smk_paper_tables(),
        comparison_csv=PAPER_COMPARISON.format(extension="csv"),
        comparison_md=PAPER_COMPARISON.format(extension="md"),
    log:
        smk_log("paper_tables"),
    benchmark:
        smk_benchmark("paper_tables")
    conda:
        ENV
    params:
        plugins=PLUGINS,
        alphas=ALPHAS,
        paper_alpha=PAPER_ALPHA if PAPER_ALPHA in ALPHAS else ALPHAS[0],
    script:
        "../scripts/paper_tables.py"


rule summary:
    """results/summary.md: the paper's findings a-g judged from this run's tables."""
    input:
        kurtosis=KURTOSIS_TABLE,
        products=PRODUCTS_TABLE,
        detection=DETECTION_TABLE,
    output:
        report(SUMMARY, caption="../report/summary.rst", category="Tables"),
    log:
        smk_log("summary"),
    benchmark:
        smk_benchmark("summary")
    conda:
        ENV
    params:
        plugins=PLUGINS,
        alpha=ALPHAS[0],
        digest=STUDY_DIGEST,
    script:
        "../scripts/summary.py"


rule detection:
    """Detection against the string fraction (every alpha), single-map rates and ROC."""
    input:
        kurtosis=KURTOSIS_TABLE,
        products=PRODUCTS_TABLE,
        normalisation=STRING_NORMALISATION,
    output:
        table=DETECTION_TABLE,
        curves=report(
            FIGURE.format(name="detection_vs_string_fraction"),
            caption="../report/detection.rst",
            category="Detection",
        ),
        roc=report(
            FIGURE.format(name="roc_single_map"),
            caption="../report/roc.rst",
            category="Detection",
        ),
        rates=report(
            FIGURE.format(name="single_map_vs_string_fraction"),
            caption="../report/single_map_rates.rst",
            category="Detection",
        ),
    log:
        smk_log("detection"),
    benchmark:
        smk_benchmark("detection")
    conda:
        ENV
    params:
        plugins=PLUGINS,
        alphas=ALPHAS,
        g_mu=STUDY["strings"]["g_mu"],
        root_seed=STUDY["root_seed"],
        n_bootstrap=STUDY["statistics"]["n_bootstrap"],
        n_string_maps=STUDY["strings"]["n_maps"],
    script:
        "../scripts/detection.py"


rule compare_studies:
    """Each study of `comparison` side by side: the smallest detected string fraction per
    estimator, and the paper's findings a-g as each judges them."""
    input:
        detection=[smk_detection_table(folder) for folder in COMPARISON.values()],
        kurtosis=[
            smk_study_file(KURTOSIS_TABLE, folder) for folder in COMPARISON.values()
        ],
        products=[
            smk_study_file(PRODUCTS_TABLE, folder) for folder in COMPARISON.values()
        ],
    output:
        table=COMPARISON_TABLE,
        markdown=COMPARISON_DOCUMENT,
        findings=FINDINGS_BY_STUDY,
        figure=report(
            FIGURE.format(name="detection_by_study"),
            caption="../report/comparison.rst",
            category="Detection",
        ),
    log:
        smk_log("compare_studies"),
    benchmark:
        smk_benchmark("compare_studies")
    conda:
        ENV
    params:
        labels=list(COMPARISON),
        folders=COMPARISON,
        alpha=PAPER_ALPHA if PAPER_ALPHA in ALPHAS else ALPHAS[0],
    script:
        "../scripts/compare_studies.py"
