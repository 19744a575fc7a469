rule kurtosis_table:
    """Means and scatters over realisations of every band's kurtosis and skewness."""
    input:
        smk_all_stats(),
    output:
        KURTOSIS_TABLE,
    log:
        smk_log("kurtosis_table"),
    benchmark:
        smk_benchmark("kurtosis_table")
    conda:
        ENV
    params:
        digest=config_digest(STUDY),
    script:
        "../scripts/kurtosis_table.py"
