"""Copy the headline results of a full run into docs/, with their provenance.

    python docs/make_headline.py [--results results] [--alpha 0.82]
        [--beyond results/sweep] [--paper results/paper]

Writes docs/headline.md (the maxima of D1-D3, the products table, the verdicts of
summary.md) and copies the normalised-kurtosis and products figures, stamped with
the git commit and the config digest of the run they came from; where the runs made
them, the detection figures and the comparison of studies (``--beyond``); and, with
the paper's block layout run (``--paper``, config/paper.yaml), docs/layouts.md: both
layouts' headline numbers and their comparison with the paper side by side.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
from pathlib import Path

import h5py

DOCS = Path(__file__).resolve().parent


def git_commit() -> str:
    """The short commit of the checkout (stamped on every generated page)."""
    return subprocess.run(
        ["git", "-C", str(DOCS.parent), "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default="results")
    parser.add_argument("--alpha", default="0.82")
    parser.add_argument(
        "--beyond", help="results folder of the sweep and comparison (default: --results)"
    )
    parser.add_argument("--paper", help="results folder of config/paper.yaml (block layout)")
    args = parser.parse_args()
    results = Path(args.results)
    tables = results / "tables"
    with h5py.File(tables / "kurtosis.h5") as handle:
        digest = handle.attrs["config_digest"]
        realisations = int(handle["d1/atrous/1"].attrs["n_realisations"])
        g_mu = float(handle[f"d2/alpha_{args.alpha}/atrous/1"].attrs["g_mu"])
    commit = git_commit()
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
    shutil.copy(results / "tables" / "paper_comparison.md", DOCS / "paper_comparison.md")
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
        f"The strings of α = {args.alpha} are those of Gμ = {g_mu:.2e}.",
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
    if args.paper:
        write_layouts(results, Path(args.paper), args.alpha, commit)


def _comparison_rows(folder: Path, tables: tuple[str, ...]) -> dict[tuple, tuple]:
    import pandas as pd

    frame = pd.read_csv(
        folder / "tables" / "paper_comparison.csv", dtype={"table": str, "band": str}
    )
    frame = frame[frame["table"].isin(tables)]
    return {
        (r.table, r.dataset, r.transform, r.band, r.quantity): (r.paper, r.ours, r.error, r.pull)
        for r in frame.itertuples(index=False)
    }


def write_layouts(overlap: Path, side_by_side: Path, alpha: str, commit: str) -> None:
    """docs/layouts.md: overlapping blocks (the study) and side-by-side blocks (the paper's
    tables), against the paper, Tables 1 (CMB), 5-7 and A1."""
    from nongauss.markdown import markdown_table
    from nongauss.paper import KEY_COLUMNS

    tables = ("1", "5", "6", "7", "A1")
    ours = _comparison_rows(overlap, tables)
    theirs = _comparison_rows(side_by_side, tables)

    def cell(values: tuple) -> str:
        _, value, error, pull = values
        if value != value:
            return ""
        return f"{value:.4g} ± {error:.2g} (pull {pull:.1f})" if error == error else f"{value:.4g}"

    keep = [
        key
        for key in ours
        if key[0] != "A1"
        or (key[2].startswith(("ridgelet", "curvelet")) and key[4] != "kurtosis_std")
    ]
    cells = [
        [
            f"Table {k[0]}",
            k[1].upper(),
            k[2],
            k[3],
            k[4],
            f"{ours[k][0]:.4g}",
            cell(ours[k]),
            cell(theirs.get(k, (float("nan"),) * 4)),
        ]
        for k in keep
        if k[4] != "kurtosis_std"
    ]
    headers = [*KEY_COLUMNS, "paper", "overlapping blocks (the study)"]
    headers.append("side-by-side blocks (config/paper.yaml)")
    text = [
        "# Block layouts: the study's overlapping blocks, the paper's side-by-side ones",
        "",
        f"Commit {commit}; 100 realisations each, α = {alpha}. Regenerate: "
        "`snakemake --cores 2 && snakemake --cores 2 --configfile config/paper.yaml && "
        "python docs/make_headline.py --paper results/paper`.",
        "",
        "The paper's text describes overlapping ridgelet blocks (its section 2.3: \"smoothly "
        'overlapping blocks [...] we use an overlap to avoid blocking artifacts"), and the '
        "study keeps them; but the MAD renormalisation over n blocks gives a Gaussian "
        "field an excess kurtosis of about 16.2/n, and the paper's CMB-only values "
        "(ridgelet B = 32 band 1: 0.061; curvelets j = 4, 5: 0.26-0.29) are those of "
        "side-by-side blocks. Tables 1 and A1 below show it; Tables 5-7 show what the "
        "layout does to 𝒦 and the products. Pulls are (ours − paper)/error.",
        "",
        *markdown_table(headers, cells),
        "",
    ]
    (DOCS / "layouts.md").write_text("\n".join(text))


if __name__ == "__main__":
    main()
