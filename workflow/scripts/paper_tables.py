"""Rule paper_tables: the paper's tables as CSV and Markdown; its numbers beside ours."""

import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: SIM115 - lives as long as the job

from nongauss.registry import import_plugins

import_plugins(snakemake.params.plugins)  # the config's transforms, before any table

from pathlib import Path

from nongauss.paper import paper_comparison, render_comparison
from nongauss.study import read_study_tables_or_exit
from nongauss.tables import paper_tables, to_markdown

summary, products = read_study_tables_or_exit(
    "paper_tables", snakemake.input.kurtosis, snakemake.input.products
)
folder = Path(snakemake.output.document).parent
sections = ["# The paper's tables, from this run", ""]
for name, (title, table) in paper_tables(summary, products, snakemake.params.alphas).items():
    table.to_csv(folder / f"{name}.csv", index=False, float_format="%.6g")
    markdown = to_markdown(table, title)
    (folder / f"{name}.md").write_text(markdown)
    sections.append(markdown)
Path(snakemake.output.document).write_text("\n".join(sections))
comparison = paper_comparison(summary, products, snakemake.params.paper_alpha)
comparison.to_csv(snakemake.output.comparison_csv, index=False, float_format="%.6g")
Path(snakemake.output.comparison_md).write_text(
    render_comparison(comparison, snakemake.params.paper_alpha)
)
