"""Markdown tables: the one place that lays out the tables of summary.md and the docs.

>>> print("\\n".join(markdown_table(["a", "b"], [[1, "x"], [2, "y"]])))
| a | b |
|---|---|
| 1 | x |
| 2 | y |
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

__all__ = ["markdown_table", "page_command"]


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


def page_command(page: Path, render: Callable[[], str], description: str) -> int:
    """The command line of a generated docs page: ``--check`` says whether ``page`` is
    what ``render()`` makes now (exit status 1 when stale, nothing written); without it
    the page is written."""
    import argparse

    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--check", action="store_true", help="only say whether it is current")
    text = render()
    if parser.parse_args().check:
        current = page.exists() and page.read_text() == text
        print(f"{page.name} is {'current' if current else 'stale'}")
        return 0 if current else 1
    page.write_text(text)
    print(f"wrote {page}")
    return 0
