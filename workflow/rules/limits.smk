# The Gμ-limits study (config key limits; config/limits.yaml): one job per instrument and
# contaminants, then the table and the figure. Not part of the paper's study.


rule limit_case:
    """Strings injected at the Gμ grid into the {case} skies: curves and thresholds."""
    output:
        LIMIT_CASE,
    log:
        smk_log("limit_case", "case"),
    benchmark:
        smk_benchmark("limit_case", "case")
    wildcard_constraints:
        case="|".join(LIMIT_CASES),
    conda:
        ENV
    params:
        sky=LIMIT_CONFIG,
        digest=config_digest(LIMIT_CONFIG),
        cases=LIMIT_CASES,
    script:
        "../scripts/limit_case.py"


rule gmu_limits:
    """tables/gmu_limits.{csv,md} and figures/gmu_limits.png."""
    input:
        expand(LIMIT_CASE, case=LIMIT_CASES),
    output:
        csv=GMU_LIMITS.format(extension="csv"),
        md=GMU_LIMITS.format(extension="md"),
        figure=FIGURE.format(name="gmu_limits"),
    log:
        smk_log("gmu_limits"),
    benchmark:
        smk_benchmark("gmu_limits")
    conda:
        ENV
    script:
        "../scripts/gmu_limits.py"
