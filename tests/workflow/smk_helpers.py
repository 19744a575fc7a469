"""Helpers of the end-to-end tests: copy the workflow, run Snakemake, read its dry runs."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

WORKFLOW_FILES = ("Snakefile", "config", "workflow", "profiles")


def copy_workflow(repo: Path, target: Path) -> Path:
    target.mkdir(parents=True, exist_ok=True)
    for name in WORKFLOW_FILES:
        source = repo / name
        if source.is_dir():
            shutil.copytree(source, target / name)
        else:
            shutil.copy(source, target / name)
    return target


def run_snakemake(
    folder: Path, *args: str, check: bool = True, env: dict | None = None
) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "snakemake", *args]
    result = subprocess.run(
        command, cwd=folder, capture_output=True, text=True, timeout=600, env=env
    )
    if check and result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed:\n{result.stdout}\n{result.stderr}")
    return result


def scheduled_jobs(folder: Path, *configfiles: str) -> dict[str, int]:
    """The dry run's job counts per rule."""
    result = run_snakemake(folder, "-n", "--configfile", *configfiles)
    counts, inside = {}, False
    for line in result.stdout.splitlines():
        if line.startswith("Job stats:"):
            inside, counts = True, {}
            continue
        fields = line.split()
        if inside and len(fields) == 2 and fields[1].isdigit() and fields[0] != "total":
            counts[fields[0]] = int(fields[1])
        elif inside and counts and not fields:
            inside = False
    return counts
