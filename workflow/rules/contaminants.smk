# The false-detection table (config key false_detections; config/contaminants.yaml): one
# job per string-free sky, then the table. Not part of the paper's study.


rule false_detections_level:
    """Kurtosis of every band of the {level} skies, their twins and their null."""
    output:
        FALSE_DETECTION_LEVEL,
    log:
        smk_log("false_detections_level", "level"),
    benchmark:
        smk_benchmark("false_detections_level", "level")
    wildcard_constraints:
        level="|".join(CONTAMINANT_LEVELS),
    conda:
        ENV
    params:
        sky=FALSE_DETECTION_CONFIG,
        digest=config_digest(FALSE_DETECTION_CONFIG),
        maps=STUDY["false_detections"]["maps"],
    script:
        "../scripts/false_detections_level.py"


rule false_detections:
    """results/tables/false_detections.{csv,md}: 𝒦 of string-free skies against
    Gaussian twins and against a realistic null."""
    input:
        expand(FALSE_DETECTION_LEVEL, level=CONTAMINANT_LEVELS),
    output:
        csv=FALSE_DETECTIONS.format(extension="csv"),
        md=FALSE_DETECTIONS.format(extension="md"),
    log:
        smk_log("false_detections"),
    benchmark:
        smk_benchmark("false_detections")
    conda:
        ENV
    params:
        levels=CONTAMINANT_LEVELS,
        sky=FALSE_DETECTION_CONFIG,
    script:
        "../scripts/false_detections.py"
