rule fig1_maps:
    """The paper's Fig. 1: CMB, KSZ, cosmic strings and D3 (first realisation, first alpha)."""
    input:
        **smk_mixture_files("d3", "0000"),
    output:
        report(
            FIGURE.format(name="fig1_maps"),
            caption="../report/fig1_maps.rst",
            category="Simulated skies",
        ),
    log:
        smk_log("fig1_maps"),
    benchmark:
        smk_benchmark("fig1_maps")
    conda:
        ENV
    params:
        alpha=float(ALPHAS[0]),
        pixel_arcmin=STUDY["map"]["pixel_arcmin"],
    script:
        "../scripts/fig1_maps.py"


rule fig2_spectra:
    """The paper's Fig. 2: l(l+1)C_l/2pi of CMB, KSZ and alpha-weighted strings."""
    input:
        spectrum=SPECTRUM,
        normalisation=STRING_NORMALISATION,
        cmb=expand(COMPONENT_MAP, component="cmb", realisation=REALISATIONS),
        ksz=expand(COMPONENT_MAP, component="ksz", realisation=REALISATIONS),
        cs=expand(COMPONENT_MAP, component="cs", realisation=STRING_MAPS),
    output:
        report(
            FIGURE.format(name="fig2_spectra"),
            caption="../report/fig2_spectra.rst",
            category="Simulated skies",
        ),
    log:
        smk_log("fig2_spectra"),
    benchmark:
        smk_benchmark("fig2_spectra")
    conda:
        ENV
    params:
        alpha=float(ALPHAS[0]),
        pixel_arcmin=STUDY["map"]["pixel_arcmin"],
    script:
        "../scripts/fig2_spectra.py"
