"""How D1 and the findings move with the KSZ model: the presets of config/ksz/.

    python docs/ksz_models.py [--realisations 30] [--bootstrap 300]

For the study's defaults and each preset, simulates D1 = CMB + KSZ for realisations
0..n-1 (the study's own seeds: the default row is the study's first n realisations),
analyses every map and its Gaussian twin with the five transforms, and writes
docs/ksz_models.md: the KSZ's share of the variance of D1's first à trous scale,
the KSZ-alone first-scale kurtosis, and D1's normalised kurtosis 𝒦 (bootstrap
errors) for the à trous scale 1, the OWT diagonal band 1,3 and the best curvelet
band, beside the paper's D1 numbers (its Tables 2, 4 and A1); and, with D3 and the
KSZ alone of the preset and the study's strings and D2, which of the paper's findings
a-g each preset reproduces.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from nongauss.markdown import markdown_table
from nongauss.settings import settings_from_config
from nongauss.sims import (
    compute_cmb_spectrum,
    expected_pixel_variance,
    string_map_index,
    string_normalisation,
)
from nongauss.sims.ksz import cluster_model, map_solid_angle
from nongauss.stats import excess_kurtosis
from nongauss.stats.findings import judge_findings
from nongauss.stats.reduce import study_tables
from nongauss.study import component_statistics, mixture_statistics, simulate
from nongauss.transforms import atrous

DOCS = Path(__file__).resolve().parent
PRESETS = DOCS.parent / "config" / "ksz"
#: The paper's D1 = CMB+KSZ and KSZ-alone numbers (Tables 2, 4 and A1).
PAPER = {
    "atrous 1 𝒦": 65.793,
    "OWT 1,3 𝒦": 1106.586,
    "curvelet best 𝒦": 10.120,
    "KSZ à trous 1 K̄": 80.380,
    "share": (0.731 / 80.380) ** 0.5,  # K(D1) = K(KSZ)·share² (a Gaussian CMB adds none)
}


ALPHA = 0.82


def string_rows(settings, spectrum, n_realisations: int) -> tuple[pd.DataFrame, dict]:
    """The rows the KSZ model does not change: CS alone and D2, with the string maps."""
    geometry = (settings.map.n_pixels, settings.map.pixel_arcmin)
    strings = [simulate("cs", k, settings) for k in range(settings.n_string_maps)]
    factor = string_normalisation(
        np.array([m.var() for m in strings]), expected_pixel_variance(spectrum, *geometry)
    )
    normalised = [m * factor for m in strings]
    rows = [
        pd.DataFrame(component_statistics("cs", m, k, settings, twin=False))
        for k, m in enumerate(strings)
    ]
    for realisation in range(n_realisations):
        cmb = simulate("cmb", realisation, settings, spectrum=spectrum)
        maps = {"cmb": cmb, "cs": normalised[string_map_index(realisation, len(strings))]}
        rows.append(pd.DataFrame(mixture_statistics("d2", maps, ALPHA, realisation, settings)))
    return pd.concat(rows, ignore_index=True), {"maps": normalised}


def preset_row(
    name: str, overrides: dict, n_realisations: int, n_bootstrap: int, strings: tuple
) -> dict:
    """D1, D3 and the KSZ alone for a preset; with the strings' rows, the findings a-g."""
    settings = settings_from_config(overrides)
    spectrum = compute_cmb_spectrum(settings.cosmology)
    geometry = (settings.map.n_pixels, settings.map.pixel_arcmin)
    model = cluster_model(settings.cosmology, settings.ksz, map_solid_angle(*geometry))
    string_table, string_maps = strings
    rows, ksz_variance, d1_variance, ksz_kurtosis, pixel_kurtosis = [string_table], [], [], [], []
    for realisation in range(n_realisations):
        cmb = simulate("cmb", realisation, settings, spectrum=spectrum)
        ksz = simulate("ksz", realisation, settings, cluster_model=model)
        ksz_scale_1 = atrous(ksz, boundary=settings.boundary)[0].coefficients
        d1_scale_1 = atrous(cmb + ksz, boundary=settings.boundary)[0].coefficients
        ksz_variance.append(ksz_scale_1.var())
        d1_variance.append(d1_scale_1.var())
        ksz_kurtosis.append(excess_kurtosis(ksz_scale_1))
        pixel_kurtosis.append(excess_kurtosis(ksz))
        cs = string_maps["maps"][string_map_index(realisation, len(string_maps["maps"]))]
        maps = {"cmb": cmb, "ksz": ksz, "cs": cs}
        rows.append(pd.DataFrame(component_statistics("ksz", ksz, realisation, settings, False)))
        rows.append(pd.DataFrame(mixture_statistics("d1", maps, None, realisation, settings)))
        rows.append(pd.DataFrame(mixture_statistics("d3", maps, ALPHA, realisation, settings)))
    per_map = pd.concat(rows, ignore_index=True)
    summary, products = study_tables(per_map, settings.root_seed, n_bootstrap)
    findings = judge_findings(summary, products, f"{ALPHA:g}")
    d1 = summary[summary["group"] == "d1"].set_index(["transform", "band"])

    def value(transform: str, band: str) -> tuple[float, float]:
        row = d1.loc[(transform, band)]
        return row["normalised_kurtosis"], row["normalised_kurtosis_error"]

    curvelet = d1.loc["curvelet"]
    best = curvelet["normalised_kurtosis"].idxmax()
    return {
        "preset": name,
        "ksz": overrides.get("ksz", {}),
        "mass_min": settings.ksz.mass_min,
        "share": float(np.mean(ksz_variance) / np.mean(d1_variance)),
        "KSZ à trous 1 K̄": float(np.mean(ksz_kurtosis)),
        "KSZ pixel K̄": float(np.mean(pixel_kurtosis)),
        "atrous 1 𝒦": value("atrous", "1"),
        "OWT 1,3 𝒦": value("owt", "1,3"),
        "curvelet best 𝒦": (*value("curvelet", best), best),
        "findings": {f.key: f.holds for f in findings},
    }


def render(rows: list[dict], n_realisations: int, seconds: float) -> str:
    from make_headline import git_commit  # the docs scripts' one provenance helper

    commit = git_commit()
    lines = [
        "# The KSZ model and D1's non-Gaussianity",
        "",
        f"Commit {commit}; {n_realisations} realisations of D1 = CMB + KSZ per preset, "
        f"each with its Gaussian twin ({seconds:.0f} s). Regenerate: "
        "`python docs/ksz_models.py`. The presets are in `config/ksz/`; each is also a "
        "whole study: `snakemake --cores 2 --configfile config/ksz/<preset>.yaml`.",
        "",
        "*share*: the KSZ's part of the variance of D1's first à trous scale. For a "
        "Gaussian CMB, K̄(D1) = K̄(KSZ)·share², so the share and the KSZ's own kurtosis "
        "set how non-Gaussian D1 looks. 𝒦 errors are bootstrap errors over the "
        "realisations.",
        "",
        "*What sets the KSZ's kurtosis*: the lightest clusters, not their shapes. Its "
        "first-scale K̄ is the fourth moment of a sum of cluster profiles over the square "
        "of their second: the many light clusters (mass_min, 10¹³ M⊙/h by default) make "
        "it Gaussian-like; raising mass_min leaves the few massive ones, each a bright "
        "spot. Measured (8 maps, f_gas irrelevant to K̄): mass_min 10¹³ gives à trous 1 "
        "K̄ = 10 and OWT 1,3 3; 5·10¹³: 64 and 27; 6·10¹³: 85; 7·10¹³: 106 and 49; 10¹⁴: "
        "202 and 100 (the paper: 80.4 and 46.7). Profile and mass-function presets move "
        "it by 30-40 % at most. `paper_kurtosis` (mass_min 6·10¹³, f_gas 0.44 for the "
        "paper's share) is that calibration: the paper's regime, not a physical sky.",
        "",
    ]
    cells = []
    for row in rows:
        settings = ", ".join(f"{k}: {v}" for k, v in row["ksz"].items()) or "the study's"
        curvelet = row["curvelet best 𝒦"]
        cells.append(
            [
                row["preset"],
                settings,
                f"{row['mass_min']:.1e}",
                f"{row['share']:.3f}",
                f"{row['KSZ à trous 1 K̄']:.1f}",
                f"{row['KSZ pixel K̄']:.1f}",
                f"{row['atrous 1 𝒦'][0]:.2f} ± {row['atrous 1 𝒦'][1]:.2f}",
                f"{row['OWT 1,3 𝒦'][0]:.1f} ± {row['OWT 1,3 𝒦'][1]:.1f}",
                f"{curvelet[0]:.2f} ± {curvelet[1]:.2f} ({curvelet[2]})",
            ]
        )
    cells.append(
        [
            "the paper",
            "(Aghanim et al. 2001 maps)",
            "–",
            f"{PAPER['share']:.3f}",
            f"{PAPER['KSZ à trous 1 K̄']:.1f}",
            "–",
            f"{PAPER['atrous 1 𝒦']:.2f}",
            f"{PAPER['OWT 1,3 𝒦']:.1f}",
            f"{PAPER['curvelet best 𝒦']:.2f} (1,1)",
        ]
    )
    headers = ["preset", "ksz settings", "mass_min (M⊙/h)", "share", "KSZ à trous 1 K̄"]
    headers += ["KSZ pixel K̄"]
    headers += ["D1 à trous 1 𝒦", "D1 OWT 1,3 𝒦", "D1 best curvelet 𝒦 (band)"]
    lines += markdown_table(headers, cells)
    keys = list(rows[0]["findings"])
    lines += [
        "",
        f"The paper's findings a–g (`summary.md`'s rules) judged for each preset, from the "
        f"same {n_realisations} realisations of D1, D3 = CMB + KSZ + CS and the KSZ alone "
        f"(α = {ALPHA:g}; the strings and D2 do not depend on the KSZ model): ✓ reproduced.",
        "",
    ]
    lines += markdown_table(
        ["preset", *(f"({k})" for k in keys)],
        [[row["preset"], *("✓" if row["findings"][k] else "✗" for k in keys)] for row in rows],
    )
    lines.append("")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--realisations", type=int, default=30)
    parser.add_argument("--bootstrap", type=int, default=300)
    args = parser.parse_args()
    if args.realisations < 3 or args.bootstrap < 10:
        parser.error("--realisations must be >= 3 and --bootstrap >= 10")
    start = time.perf_counter()
    presets = [("study default", {})]
    for path in sorted(PRESETS.glob("*.yaml")):
        overrides = yaml.safe_load(path.read_text())
        overrides.pop("results_dir", None)
        presets.append((path.stem, overrides))
    default = settings_from_config({})
    strings = string_rows(default, compute_cmb_spectrum(default.cosmology), args.realisations)
    rows = []
    for name, overrides in presets:
        rows.append(preset_row(name, overrides, args.realisations, args.bootstrap, strings))
        print(f"{name}: share {rows[-1]['share']:.3f}, {time.perf_counter() - start:.0f} s")
    text = render(rows, args.realisations, time.perf_counter() - start)
    (DOCS / "ksz_models.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
