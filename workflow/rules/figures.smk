rule fig1_maps:
    """The paper's Fig. 1: CMB, KSZ, cosmic strings and D3 (first realisation, first alpha)."""
    input:
        **smk_mixture_files(["d3"], "0000"),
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
        cluster_model=CLUSTER_MODEL,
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
        sky=CLUSTER_MODEL_CONFIG,
    script:
        "../scripts/fig2_spectra.py"


rule band_figures:
    """K per band for every dataset, normalised K for D1-D3, and the products, at {alpha}."""
    input:
        kurtosis=KURTOSIS_TABLE,
        products=PRODUCTS_TABLE,
    output:
        kurtosis_bands=report(
            ALPHA_FIGURE.replace("{name}", "kurtosis_bands"),
            caption="../report/kurtosis_bands.rst",
            category="Kurtosis",
        ),
        normalised=report(
            ALPHA_FIGURE.replace("{name}", "normalised_kurtosis"),
            caption="../report/normalised_kurtosis.rst",
            category="Kurtosis",
        ),
        products=report(
            ALPHA_FIGURE.replace("{name}", "products"),
            caption="../report/products.rst",
            category="Kurtosis",
        ),
    log:
        smk_log("band_figures", "alpha"),
    benchmark:
        smk_benchmark("band_figures", "alpha")
    conda:
        ENV
    params:
        plugins=PLUGINS,
    script:
        "../scripts/band_figures.py"
