"""Put the study with and without its mask side by side in docs/masks.md.

    python docs/make_masks.py [--unmasked results] [--masked results/masked]

Both studies must have been run (``snakemake --cores 2`` and ``snakemake --cores 2
--configfile config/masked.yaml``). The section between the markers of docs/masks.md
is replaced; the rest of the page is kept.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from make_headline import git_commit

from nongauss.io import read_kurtosis_table
from nongauss.markdown import markdown_table
from nongauss.tables import mask_comparison, transform_title

DOCS = Path(__file__).resolve().parent
PAGE = DOCS / "masks.md"
START, END = "<!-- masked-study:start -->", "<!-- masked-study:end -->"
GROUPS = ("d1", "d2/alpha_0.82", "d3/alpha_0.82")


def _value(value: float, error: float) -> str:
    return "NaN" if value != value else f"{value:.3g} ± {error:.2g}"


def section(unmasked: str, masked: str) -> str:
    table = mask_comparison(
        read_kurtosis_table(Path(unmasked) / "tables" / "kurtosis.h5"),
        read_kurtosis_table(Path(masked) / "tables" / "kurtosis.h5"),
        GROUPS,
    )
    rows = [
        (
            row.group,
            transform_title(row.transform),
            row.band,
            _value(row.unmasked, row.unmasked_error),
            _value(row.masked, row.masked_error),
            f"{row.kept:.0%}" if row.unmasked > 3 * row.unmasked_error else "—",
            f"{row.masked_best_band}: {row.masked_best:.3g}" if row.masked_best_band else "—",
        )
        for row in table.itertuples()
    ]
    headers = ("mixture", "transform", "best band", "𝒦 unmasked", "𝒦 masked", "kept", "masked best")
    lines = [
        START,
        f"Made by `python docs/make_masks.py` from `{unmasked}` and `{masked}` at commit "
        f"{git_commit()}: per mixture and transform, the unmasked study's best band, its 𝒦 "
        "(± bootstrap error) without and with the mask, the share the mask keeps (of a "
        "detection, > 3 errors), and the masked study's own best band.",
        "",
        *markdown_table(headers, rows),
        END,
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--unmasked", default="results")
    parser.add_argument("--masked", default="results/masked")
    args = parser.parse_args()
    text = PAGE.read_text()
    before, rest = text.split(START)
    _, after = rest.split(END)
    PAGE.write_text(before + section(args.unmasked, args.masked) + after)
    print(f"wrote {PAGE}")


if __name__ == "__main__":
    main()
