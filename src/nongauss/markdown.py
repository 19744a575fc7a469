"""Markdown tables: the one place that lays out the tables of summary.md and the docs.

>>> print("\\n".join(markdown_table(["a", "b"], [[1, "x"], [2, "y"]])))
| a | b |
|---|---|
| 1 | x |
| 2 | y |
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

__all__ = ["markdown_table"]


def markdown_table(headers: Sequence[str], rows: Iterable[Sequence[object]]) -> list[str]:
    """The lines of a Markdown table: a header row, its rule and one line per row.

    Cells are written with ``str`` (format numbers before); a ``|`` inside a cell is
    escaped so that it cannot split the row.
    """

    def line(cells: Iterable[object]) -> str:
        return "| " + " | ".join(str(cell).replace("|", "\\|") for cell in cells) + " |"

    lines = [line(headers), "|" + "---|" * len(headers)]
    for row in rows:
        if len(row) != len(headers):
            raise ValueError(f"a row of {len(row)} cells under {len(headers)} headers: {row!r}")
        lines.append(line(row))
    return lines
