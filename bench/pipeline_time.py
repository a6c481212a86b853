"""Where a pipeline run's time goes: the per-rule split of a Snakemake run (issue 13).

Reads one Snakemake log (default: the newest under .snakemake/log/ of --directory) and the
benchmark files the rules write (results/benchmarks/**.tsv, the CPU time of each engine
run). Prints, side by side in one table:

- per rule: jobs, job-seconds (the sum of each job's start-to-finish time from the log, so
  two jobs side by side count twice) and their share of all job-seconds;
- per rule and engine for the rules with benchmark files (run_case, run_verification,
  calibrate): runs, CPU seconds (`cpu_time` column), wall seconds (`s`);
- the run's elapsed wall-clock, the job-seconds divided by it (the cores kept busy on
  average), and the load average now (on a shared machine the wall-clock measures the
  sharing too).

    .venv/bin/python bench/pipeline_time.py [--directory .] [--log LOG] [--benchmarks results/benchmarks]
"""

from __future__ import annotations

import argparse
import os
import re
from collections import defaultdict
from datetime import datetime
from pathlib import Path

import pandas as pd

STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
START = re.compile(r"^(?:local)?rule (\w+):$")
JOBID = re.compile(r"^\s+jobid: (\d+)$")
FINISHED = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")


def job_times(log: Path) -> tuple[pd.DataFrame, float]:
    """(one row per finished job: rule, jobid, start, end, seconds; the elapsed seconds
    from the log's first to its last time stamp)."""
    stamp: datetime | None = None
    first = last = None
    pending_rule: str | None = None
    started: dict[str, tuple[str, datetime]] = {}
    rows = []
    for line in log.read_text(errors="replace").splitlines():
        if m := STAMP.match(line):
            stamp = datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
            first = first or stamp
            last = stamp
        elif (m := START.match(line)) and stamp is not None:
            pending_rule = m.group(1)
        elif (m := JOBID.match(line)) and pending_rule is not None and stamp is not None:
            started[m.group(1)] = (pending_rule, stamp)
            pending_rule = None
        elif (m := FINISHED.match(line)) and stamp is not None and m.group(1) in started:
            rule, t0 = started.pop(m.group(1))
            rows.append({"rule": rule, "jobid": int(m.group(1)), "seconds": (stamp - t0).total_seconds()})
    elapsed = (last - first).total_seconds() if first and last else float("nan")
    return pd.DataFrame(rows, columns=["rule", "jobid", "seconds"]), elapsed


def benchmark_table(root: Path) -> pd.DataFrame:
    """One row per benchmark file: rule (the first folder), engine (the folder that names
    one, if any), study (the second folder for run_case), cpu and wall seconds."""
    engines = {"reference", "liggghts", "yade"}
    rows = []
    for f in sorted(root.rglob("*.tsv")):
        parts = f.relative_to(root).parts
        b = pd.read_csv(f, sep="\t").iloc[-1]
        engine = next((p for p in (*parts, f.stem) if p in engines), "-")  # a folder or the file
        study = parts[1] if parts[0] == "run_case" and len(parts) > 2 else "-"
        rows.append({"rule": parts[0], "study": study, "engine": engine, "cpu": b["cpu_time"], "wall": b["s"]})
    return pd.DataFrame(rows, columns=["rule", "study", "engine", "cpu", "wall"])


def newest_log(directory: Path) -> Path:
    logs = sorted((directory / ".snakemake" / "log").glob("*.snakemake.log"))
    if not logs:
        raise SystemExit(f"no Snakemake log under {directory / '.snakemake' / 'log'}")
    return logs[-1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--directory", type=Path, default=Path("."))
    ap.add_argument("--log", type=Path, default=None, help="a Snakemake log (default: the newest)")
    ap.add_argument("--benchmarks", type=Path, default=None, help="default: DIRECTORY/results/benchmarks")
    args = ap.parse_args()
    log = args.log or newest_log(args.directory)
    jobs, elapsed = job_times(log)
    print(f"log: {log}")
    total = jobs["seconds"].sum()
    per_rule = (
        jobs.groupby("rule")["seconds"].agg(jobs="count", job_seconds="sum").sort_values("job_seconds", ascending=False)
    )
    per_rule["share"] = per_rule["job_seconds"] / total
    print("\nper rule (job-seconds from the log's start and finish stamps)")
    print(per_rule.to_string(float_format=lambda v: f"{v:.3g}"))
    bench = benchmark_table(args.benchmarks or args.directory / "results" / "benchmarks")
    if not bench.empty:
        split = defaultdict(list)
        for key, g in bench.groupby(["rule", "study", "engine"]):
            split["rule"].append(key[0])
            split["study"].append(key[1])
            split["engine"].append(key[2])
            split["runs"].append(len(g))
            split["cpu_s"].append(g["cpu"].sum())
            split["wall_s"].append(g["wall"].sum())
        table = pd.DataFrame(split).sort_values("cpu_s", ascending=False)
        table["cpu_share"] = table["cpu_s"] / table["cpu_s"].sum()
        print("\nengine runs (benchmark files: CPU and wall seconds)")
        print(table.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
        by_engine = bench.groupby("engine")[["cpu", "wall"]].sum()
        print("\nper engine, all rules: " + ", ".join(f"{e} {r.cpu / 60:.1f} CPU min" for e, r in by_engine.iterrows()))
    load = os.getloadavg()
    print(
        f"\nelapsed {elapsed / 60:.1f} min; job-seconds {total / 60:.1f} min, "
        f"{total / elapsed if elapsed else float('nan'):.2f} jobs busy on average; "
        f"load average now {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}"
    )


if __name__ == "__main__":
    main()
