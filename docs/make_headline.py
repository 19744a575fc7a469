"""Copy the headline results of a full run into docs/, with their provenance.

    python docs/make_headline.py [--results results] [--alpha 0.82] [--beyond results]

Writes docs/headline.md (the maxima of D1-D3, the products table, the verdicts of
summary.md) and copies the normalised-kurtosis and products figures, stamped with
the git commit and the config digest of the run they came from; and, where the run
made them, the detection figures and the comparison of studies.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
from pathlib import Path

import h5py

DOCS = Path(__file__).resolve().parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default="results")
    parser.add_argument("--alpha", default="0.82")
    parser.add_argument(
        "--beyond", help="results folder of the sweep and comparison (default: --results)"
    )
    args = parser.parse_args()
    results = Path(args.results)
    tables = results / "tables"
    with h5py.File(tables / "kurtosis.h5") as handle:
        digest = handle.attrs["config_digest"]
        realisations = int(handle["d1/atrous/1"].attrs["n_realisations"])
    commit = subprocess.run(
        ["git", "-C", str(DOCS.parent), "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    figures = [f"normalised_kurtosis_alpha_{args.alpha}.png", f"products_alpha_{args.alpha}.png"]
    for name in figures:
        shutil.copy(results / "figures" / name, DOCS / name)
    # Beyond the paper, where the run has them (config/sweep.yaml, config/instruments.yaml).
    beyond = [
        "detection_vs_string_fraction.png",
        "single_map_vs_string_fraction.png",
        "detection_by_study.png",
    ]
    sweep = Path(args.beyond or args.results)
    for name in beyond:
        if (sweep / "figures" / name).exists():
            shutil.copy(sweep / "figures" / name, DOCS / name)
    if (sweep / "tables" / "comparison.md").exists():
        shutil.copy(sweep / "tables" / "comparison.md", DOCS / "comparison.md")
    verdicts = [
        line
        for line in (results / "summary.md").read_text().splitlines()
        if line.startswith("## (") or line.startswith("**")
    ]
    parts = [
        "# Headline results of a full default run",
        "",
        f"Commit {commit}, config digest {digest}, {realisations} realisations, α = {args.alpha}.",
        "Regenerate: `snakemake --cores 2 && python docs/make_headline.py`.",
        "",
        (tables / "table4_d1.md").read_text(),
        (tables / f"table5_d2_alpha_{args.alpha}.md").read_text(),
        (tables / f"table6_d3_alpha_{args.alpha}.md").read_text(),
        (tables / f"table7_products_alpha_{args.alpha}.md").read_text(),
        "## Findings",
        "",
        "\n\n".join(verdicts),
        "",
        *(f"![{name}]({name})" for name in figures),
        "",
    ]
    (DOCS / "headline.md").write_text("\n".join(parts))


if __name__ == "__main__":
    main()
