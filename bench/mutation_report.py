"""Every mutant of a kept mutmut run that was not killed, with the line(s) it changed.

    python bench/mutation_report.py FOLDER [FOLDER ...] [--equivalent docs/mutation_equivalent.txt]

FOLDER is a run kept by ``MUTMUT_KEEP=FOLDER bash bench/mutation.sh <package> [pattern]``;
several folders (runs of one package by parts, e.g. one module each) are scored as one
run, each mutant by the last folder that ran it. Prints
a Markdown table (mutant, outcome, the original and the mutated line) and the score
twice: killed / all, and killed / (all − the mutants listed as equivalent in the
``--equivalent`` file, one "name: reason" a line, each that was run checked to be a
survivor). The
diffs are read from mutmut's own mutated sources (each mutant is a function beside the
original), so no ``mutmut show`` is needed.
"""

from __future__ import annotations

import argparse
import ast
import difflib
import json
import re
import sys
from collections import Counter
from pathlib import Path

#: mutmut's exit codes in its .meta files.
#: −24: the child killed by its CPU limit (SIGXCPU), mutmut's timeout.
OUTCOMES = {
    1: "killed",
    0: "survived",
    33: "no tests",
    34: "skipped",
    36: "timeout",
    -24: "timeout",
}


def outcomes(folder: Path) -> dict[str, str]:
    """{mutant: outcome} of every mutant of the run (None: not run)."""
    found = {}
    for meta in sorted((folder / "mutants" / "src").rglob("*.py.meta")):
        for mutant, code in json.loads(meta.read_text())["exit_code_by_key"].items():
            found[mutant] = "not run" if code is None else OUTCOMES.get(code, f"exit {code}")
    return found


def _functions(source_file: Path) -> dict[str, str]:
    text = source_file.read_text()
    lines = text.splitlines()
    return {
        node.name: "\n".join(lines[node.lineno - 1 : node.end_lineno])
        for node in ast.walk(ast.parse(text))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
    }


def changed_lines(folder: Path, mutant: str, cache: dict) -> tuple[str, str]:
    """(original line(s), mutated line(s)) of ``mutant``, stripped."""
    module, function = mutant.rsplit(".", 1)
    path = folder / "mutants" / "src" / (module.replace(".", "/") + ".py")
    if not path.exists():
        path = path.with_suffix("") / "__init__.py"
    if path not in cache:
        cache[path] = _functions(path)
    functions = cache[path]
    original = re.sub(r"__mutmut_\d+$", "__mutmut_orig", function)
    before = functions.get(original, "").splitlines()
    after = functions.get(function, "").splitlines()
    removed, added = [], []
    for line in difflib.ndiff(before[1:], after[1:]):  # the def lines differ by name
        if line.startswith("- "):
            removed.append(line[2:].strip())
        elif line.startswith("+ "):
            added.append(line[2:].strip())
    return " / ".join(removed), " / ".join(added)


def read_equivalent(path: Path | None) -> dict[str, str]:
    if path is None:
        return {}
    listed = {}
    for line in path.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, _, reason = line.partition(":")
            listed[name.strip()] = reason.strip()
    return listed


def _cell(text: str) -> str:
    return "`" + text.replace("|", "\\|").replace("`", "'") + "`" if text else ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", type=Path, nargs="+", metavar="folder")
    parser.add_argument("--equivalent", type=Path, help="file of 'mutant: reason' lines")
    args = parser.parse_args()
    found: dict[str, str] = {}
    folder_of: dict[str, Path] = {}
    for folder in args.folders:
        if not (folder / "mutants").is_dir():
            parser.error(f"{folder}: no mutants/ folder (keep a run with MUTMUT_KEEP=folder)")
        for mutant, outcome in outcomes(folder).items():
            if outcome != "not run" or mutant not in found:
                found[mutant], folder_of[mutant] = outcome, folder
    # the listed mutants that these runs ran (a run of one module leaves the rest unrun)
    equivalent = {
        name: reason
        for name, reason in read_equivalent(args.equivalent).items()
        if found.get(name, "not run") != "not run"
    }
    wrong = [name for name in equivalent if found.get(name) != "survived"]
    if wrong:
        parser.error(f"listed as equivalent but not survivors of this run: {wrong}")
    cache: dict = {}
    print("| mutant | outcome | original | mutated | equivalent because |")
    print("|---|---|---|---|---|")
    for mutant, outcome in found.items():
        if outcome in ("killed", "not run", "timeout"):
            continue
        removed, added = changed_lines(folder_of[mutant], mutant, cache)
        reason = equivalent.get(mutant, "")
        print(f"| {mutant} | {outcome} | {_cell(removed)} | {_cell(added)} | {reason} |")
    counts = Counter(found.values())
    decided = sum(n for outcome, n in counts.items() if outcome != "not run")
    # a timeout is caught: the tests of such a mutant never pass
    killed = counts["killed"] + counts["timeout"]
    print()
    print("counts: " + ", ".join(f"{k} {v}" for k, v in counts.most_common()))
    print(
        f"score (killed or timed out): {killed}/{decided} = "
        f"{100 * killed / max(decided, 1):.1f} % of all run"
    )
    if equivalent:
        rest = decided - len(equivalent)
        print(
            f"score without the {len(equivalent)} equivalent: {killed}/{rest} = "
            f"{100 * killed / max(rest, 1):.1f} %"
        )


if __name__ == "__main__":
    sys.exit(main())
