"""Issue 30: src/nongauss in acyclic layers (pyproject.toml's import-linter contract), and
no import of the package's own modules hidden inside a function."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[1] / "src" / "nongauss"


def test_every_module_imports_only_the_layers_below_it(repo):
    linter = Path(sys.executable).with_name("lint-imports")
    result = subprocess.run(
        [str(linter), "--no-cache"], cwd=repo, capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    assert "1 kept, 0 broken" in result.stdout


def _inner_imports(path: Path) -> list[str]:
    tree = ast.parse(path.read_text())
    found = []
    for function in ast.walk(tree):
        if not isinstance(function, ast.FunctionDef | ast.AsyncFunctionDef):
            continue
        for node in ast.walk(function):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("nongauss"):
                found.append(f"{path.relative_to(SOURCE.parent)}:{node.lineno} {node.module}")
            elif isinstance(node, ast.Import):
                found += [
                    f"{path.relative_to(SOURCE.parent)}:{node.lineno} {alias.name}"
                    for alias in node.names
                    if alias.name.startswith("nongauss")
                ]
    return found


def test_no_module_imports_one_of_the_package_inside_a_function():
    # an import inside a function is how a cycle hides from the layers (63 of them were);
    # only optional or heavy third-party packages are imported there
    inner = [hit for path in sorted(SOURCE.rglob("*.py")) for hit in _inner_imports(path)]
    assert inner == []


def test_the_contract_catches_an_import_back_up(tmp_path, repo):
    # the contract bites: a transform that imports the registry breaks it
    import shutil

    copy = tmp_path / "project"
    shutil.copytree(repo / "src", copy / "src")
    shutil.copy(repo / "pyproject.toml", copy / "pyproject.toml")
    owt = copy / "src" / "nongauss" / "transforms" / "owt.py"
    owt.write_text(owt.read_text() + "\nfrom nongauss.registry import TRANSFORMS  # noqa\n")
    linter = Path(sys.executable).with_name("lint-imports")
    result = subprocess.run(
        [str(linter), "--no-cache"],
        cwd=copy,
        capture_output=True,
        text=True,
        check=False,
        env={"PYTHONPATH": str(copy / "src"), "PATH": ""},
    )
    assert result.returncode != 0 and "nongauss.transforms.owt -> nongauss.registry" in (
        result.stdout
    ), result.stdout[-2000:]
