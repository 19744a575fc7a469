"""Run the whole study from clean in a temporary folder and print what it cost.

    python bench/study.py [--config FILE] [--cores 2] [--keep DIR] [--then-config FILE]

Prints the wall time, the sum of job CPU seconds from the `benchmark:` files (per
rule), the workflow overhead (cores × wall − Σ job CPU) / (cores × wall), the peak
memory of the largest job, the number of jobs and, as its last line, the same
figures as one JSON object (wall_s, job_cpu_s, overhead, peak_rss_mb, n_jobs).
Beside them, the CPU of the whole run by the kernel (getrusage) and what of it the
benchmark files miss: Snakemake's own process, and the end of each job after the
benchmark's last sample (Snakemake samples a job every 0.5 s for its first 15 s, then
every 30 s: up to 0.5 s of a short job, everything after the 15th second of a longer
one), and the overhead with the jobs' CPU as the kernel counted it; and how long
Snakemake took to import (a plugin that probes a cluster at import shows there).

With ``--then-config FILE`` (e.g. ``alphas: [0.82, 0.85]``) the finished study is
then rerun with that file on top, as a user editing the config would, and the rerun
is timed too: its wall time as a fraction of the full run's, and its jobs' CPU as a
fraction of the full run's job CPU (the work it redoes: on the same cores the wall
fraction cannot go far below it). Its figures join the JSON line (``rerun_*``).
"""

from __future__ import annotations

import argparse
import csv
import json
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
WORKFLOW_FILES = ("Snakefile", "config", "workflow", "profiles")
SNAKEMAKE_CPU_FILE = "snakemake_cpu.json"
# `python -m snakemake`, which also writes the CPU of Snakemake's own process (its
# scheduler, bookkeeping and benchmark sampling, not its jobs) when it exits.
SNAKEMAKE_WITH_CPU = f"""
import atexit, json, resource, sys, time
started = time.perf_counter()
def _write():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    with open({SNAKEMAKE_CPU_FILE!r}, "w") as handle:
        json.dump({{"cpu_s": usage.ru_utime + usage.ru_stime, "import_s": imported}}, handle)
atexit.register(_write)
from snakemake.cli import main
imported = time.perf_counter() - started
sys.argv[0] = "snakemake"
main()
"""


def copy_workflow(target: Path) -> None:
    for name in WORKFLOW_FILES:
        source = REPO / name
        if source.is_dir():
            shutil.copytree(source, target / name)
        else:
            shutil.copy(source, target / name)


def results_folder(folder: Path, config_files: list[str]) -> Path:
    """The run's ``results_dir``: config/config.yaml's, or the last config file's that
    sets it (as Snakemake merges them)."""
    import yaml

    results_dir = "results"
    for name in ["config/config.yaml", *config_files]:
        with open(folder / name) as handle:
            results_dir = (yaml.safe_load(handle) or {}).get("results_dir", results_dir)
    return folder / results_dir


def read_benchmarks(results: Path, since: float = 0.0) -> list[tuple[str, float, float]]:
    """(rule, cpu seconds, max RSS in MB) of every job that left a benchmark file in the
    ``results`` folder of the run (:func:`results_folder`).

    ``since``: only the files written from that time on (time.time(): a rerun's jobs).
    """
    jobs = []
    top = results / "benchmarks"
    for path in sorted(top.rglob("*.tsv")):
        if path.stat().st_mtime < since:
            continue
        with open(path) as handle:
            row = next(csv.DictReader(handle, delimiter="\t"))
        rss = float(row["max_rss"]) if row["max_rss"] not in {"", "NA", "-"} else 0.0
        jobs.append((path.relative_to(top).parts[0], float(row["cpu_time"]), rss))
    return jobs


def run_snakemake(folder: Path, arguments: list[str]) -> tuple[float, float]:
    """Run Snakemake in ``folder``; (wall seconds, CPU of it and its jobs by getrusage)."""
    command = [sys.executable, "-c", SNAKEMAKE_WITH_CPU, *arguments]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    result = subprocess.run(command, cwd=folder, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if result.returncode != 0:
        sys.exit(f"the study failed in {folder}:\n{result.stderr[-3000:]}")
    # Snakemake itself and every job, as the kernel counted them (not sampled).
    return wall, (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", help="a config file on top of config/config.yaml")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--keep", help="run in this folder (kept) instead of a temporary one")
    parser.add_argument(
        "--then-config", help="then rerun with this config file on top, and time the rerun"
    )
    args = parser.parse_args()
    if args.cores < 1:
        parser.error(f"--cores must be >= 1, got {args.cores}")
    for option, path in (("--config", args.config), ("--then-config", args.then_config)):
        if path and not Path(path).is_file():
            parser.error(f"{option} {path}: no such file")

    folder = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="nongauss-study-"))
    if args.keep and folder.exists() and any(folder.iterdir()):
        sys.exit(f"--keep {folder}: the folder exists and is not empty; the study runs from clean")
    folder.mkdir(parents=True, exist_ok=True)
    copy_workflow(folder)
    arguments = ["--cores", str(args.cores)]
    config_files = []
    if args.config:
        shutil.copy(args.config, folder / "config" / "bench.yaml")
        config_files.append("config/bench.yaml")
    if config_files:
        arguments += ["--configfile", *config_files]
    wall, run_cpu = run_snakemake(folder, arguments)

    results = results_folder(folder, config_files)
    jobs = read_benchmarks(results)
    if not jobs:
        sys.exit(f"the study left no benchmark files in {results / 'benchmarks'}")
    per_rule: dict[str, list[float]] = defaultdict(list)
    for rule, cpu, _ in jobs:
        per_rule[rule].append(cpu)
    job_cpu = sum(cpu for _, cpu, _ in jobs)
    overhead = (args.cores * wall - job_cpu) / (args.cores * wall)
    peak_rule, _, peak_rss = max(jobs, key=lambda job: job[2])
    print(f"folder: {folder}")
    print(f"wall time: {wall:.1f} s on {args.cores} cores")
    print("job CPU seconds per rule:")
    for rule, values in sorted(per_rule.items(), key=lambda item: -sum(item[1])):
        print(
            f"  {rule:22s} {sum(values):8.1f} s  ({len(values)} jobs, "
            f"{sum(values) / len(values):.2f} s each)"
        )
    print(f"sum of job CPU: {job_cpu:.1f} s")
    print(
        f"CPU of the whole run (Snakemake and every job, getrusage): {run_cpu:.1f} s, "
        f"{run_cpu - job_cpu:.1f} s of it outside the benchmark records"
    )
    snakemake_record = json.loads((folder / SNAKEMAKE_CPU_FILE).read_text())
    snakemake_cpu = snakemake_record["cpu_s"]
    print(
        f"  of which Snakemake's own process: {snakemake_cpu:.1f} s; the jobs' CPU that "
        f"their benchmark sampling missed: {run_cpu - job_cpu - snakemake_cpu:.1f} s"
    )
    print(f"workflow overhead: {100 * overhead:.1f} %")
    # The same with the jobs' CPU as the kernel counted it: what the cores spent on
    # neither a job nor nothing is Snakemake's process and the idle cores.
    kernel_job_cpu = run_cpu - snakemake_cpu
    kernel_overhead = (args.cores * wall - kernel_job_cpu) / (args.cores * wall)
    print(
        f"  with the jobs' CPU by getrusage ({kernel_job_cpu:.1f} s) instead: "
        f"{100 * kernel_overhead:.1f} % (Snakemake {snakemake_cpu:.1f} s, idle cores "
        f"{args.cores * wall - run_cpu:.1f} s)"
    )
    print(f"Snakemake's import before it read the workflow: {snakemake_record['import_s']:.1f} s")
    print(f"peak memory of one job: {peak_rss:.0f} MB ({peak_rule})")
    print(f"jobs: {len(jobs)}")
    figures = {
        "wall_s": round(wall, 1),
        "job_cpu_s": round(job_cpu, 1),
        "overhead": round(overhead, 3),
        "kernel_overhead": round(kernel_overhead, 3),
        "peak_rss_mb": round(peak_rss, 1),
        "n_jobs": len(jobs),
    }
    if args.then_config:
        shutil.copy(args.then_config, folder / "config" / "then.yaml")
        edit_arguments = ["--cores", str(args.cores), "--configfile"]
        edit_arguments += [*config_files, "config/then.yaml"]
        since = time.time()
        rerun_wall, _ = run_snakemake(folder, edit_arguments)
        rerun_jobs = read_benchmarks(
            results_folder(folder, [*config_files, "config/then.yaml"]), since=since
        )
        rerun_cpu = sum(cpu for _, cpu, _ in rerun_jobs)
        rules = sorted({rule for rule, _, _ in rerun_jobs})
        print(f"rerun with {args.then_config} on top: {len(rerun_jobs)} jobs ({', '.join(rules)})")
        print(
            f"  wall time: {rerun_wall:.1f} s = {100 * rerun_wall / wall:.1f} % of the full run; "
            f"its jobs' CPU: {rerun_cpu:.1f} s = {100 * rerun_cpu / job_cpu:.1f} % of the "
            "full run's"
        )
        figures |= {
            "rerun_wall_s": round(rerun_wall, 1),
            "rerun_fraction": round(rerun_wall / wall, 3),
            "rerun_job_cpu_s": round(rerun_cpu, 1),
            "rerun_n_jobs": len(rerun_jobs),
        }
    print(json.dumps(figures))
    if not args.keep:
        shutil.rmtree(folder)


if __name__ == "__main__":
    main()
