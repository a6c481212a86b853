"""Where a pipeline run's time goes: the per-rule split of a Snakemake run (docs/results/cost/).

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

With --before DIR (the working directory of an earlier run, e.g. a clone of an older
commit), every table gets that run's figures beside this one's (columns `before`,
`after`), and the elapsed times and per-engine CPU minutes are printed for both.

The log read is the newest one under .snakemake/log/ in which jobs finished (the
`--report` call that scripts/main.sh makes after the run writes a newer log without jobs).

    .venv/bin/python bench/pipeline_time.py [--directory .] [--log LOG] [--benchmarks results/benchmarks]
                                            [--before DIR]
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
    one, if any; the calibrations are the reference's), study (the second folder for
    run_case), cpu and wall seconds."""
    engines = {"reference", "liggghts", "yade"}
    rows = []
    for f in sorted(root.rglob("*.tsv")):
        parts = f.relative_to(root).parts
        b = pd.read_csv(f, sep="\t").iloc[-1]
        # a folder or the file names the engine; the calibrations run the reference
        engine = next((p for p in (*parts, f.stem) if p in engines), "reference" if parts[0] == "calibrate" else "-")
        study = parts[1] if parts[0] == "run_case" and len(parts) > 2 else "-"
        rows.append({"rule": parts[0], "study": study, "engine": engine, "cpu": b["cpu_time"], "wall": b["s"]})
    return pd.DataFrame(rows, columns=["rule", "study", "engine", "cpu", "wall"])


def newest_log(directory: Path) -> Path:
    """The newest Snakemake log of `directory` in which jobs finished."""
    logs = sorted((directory / ".snakemake" / "log").glob("*.snakemake.log"))
    with_jobs = [f for f in logs if "Finished jobid" in f.read_text(errors="replace")]
    if not with_jobs:
        raise SystemExit(f"no Snakemake log with finished jobs under {directory / '.snakemake' / 'log'}")
    return with_jobs[-1]


def run_tables(log: Path, benchmarks: Path) -> dict:
    """One run's figures: per_rule (jobs, job_seconds, share), engine_runs (per rule, study
    and engine: runs, cpu_s, wall_s, cpu_share), per_engine (CPU min), elapsed and job
    seconds."""
    jobs, elapsed = job_times(log)
    total = jobs["seconds"].sum()
    per_rule = jobs.groupby("rule")["seconds"].agg(jobs="count", job_seconds="sum")
    per_rule["share"] = per_rule["job_seconds"] / total
    bench = benchmark_table(benchmarks)
    split = defaultdict(list)
    for key, g in bench.groupby(["rule", "study", "engine"]):
        for name, value in zip(("rule", "study", "engine"), key, strict=True):
            split[name].append(value)
        split["runs"].append(len(g))
        split["cpu_s"].append(g["cpu"].sum())
        split["wall_s"].append(g["wall"].sum())
    engine_runs = pd.DataFrame(split, columns=["rule", "study", "engine", "runs", "cpu_s", "wall_s"])
    engine_runs = engine_runs.set_index(["rule", "study", "engine"])
    engine_runs["cpu_share"] = engine_runs["cpu_s"] / engine_runs["cpu_s"].sum()
    per_engine = bench.groupby("engine")["cpu"].sum() / 60.0
    return dict(
        log=log, per_rule=per_rule, engine_runs=engine_runs, per_engine=per_engine, elapsed=elapsed, job_seconds=total
    )


def side_by_side(after: pd.DataFrame, before: pd.DataFrame | None) -> pd.DataFrame:
    """`after` alone, or each column as (before, after) pairs."""
    if before is None:
        return after
    both = pd.concat({"before": before, "after": after}, axis=1).swaplevel(axis=1)
    return both.reindex(columns=pd.MultiIndex.from_product([after.columns, ["before", "after"]]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--directory", type=Path, default=Path("."))
    ap.add_argument("--log", type=Path, default=None, help="a Snakemake log (default: the newest with jobs)")
    ap.add_argument("--benchmarks", type=Path, default=None, help="default: DIRECTORY/results/benchmarks")
    ap.add_argument("--before", type=Path, default=None, help="an earlier run's directory, shown beside this one")
    args = ap.parse_args()
    now = run_tables(
        args.log or newest_log(args.directory), args.benchmarks or args.directory / "results" / "benchmarks"
    )
    old = run_tables(newest_log(args.before), args.before / "results" / "benchmarks") if args.before else None
    print(f"log: {now['log']}" + (f"\nbefore: {old['log']}" if old else ""))
    fmt = {"float_format": lambda v: f"{v:.3g}"}
    labelled = (("before", old), ("after", now)) if old else (("", now),)

    def this_run(column: str):  # the column of this run in a table from side_by_side
        return (column, "after") if old else column

    per_rule = side_by_side(now["per_rule"], old["per_rule"] if old else None)
    per_rule = per_rule.sort_values(this_run("job_seconds"), ascending=False)
    print("\nper rule (job-seconds from the log's start and finish stamps)")
    print(per_rule.to_string(**fmt))
    if not now["engine_runs"].empty:
        runs = side_by_side(now["engine_runs"], old["engine_runs"] if old else None)
        runs = runs.sort_values(this_run("cpu_s"), ascending=False)
        print("\nengine runs (benchmark files: CPU and wall seconds)")
        print(runs.to_string(**fmt))
        for label, r in labelled:
            print(
                f"\nper engine, all rules{' ' + label if label else ''}: "
                + ", ".join(f"{e} {m:.1f} CPU min" for e, m in r["per_engine"].items())
                + f"; total {r['per_engine'].sum():.1f}"
            )
    load = os.getloadavg()
    for label, r in labelled:
        print(
            f"\n{label + ': ' if label else ''}elapsed {r['elapsed'] / 60:.1f} min; job-seconds "
            f"{r['job_seconds'] / 60:.1f} min, {r['job_seconds'] / r['elapsed'] if r['elapsed'] else float('nan'):.2f} "
            "jobs busy on average"
        )
    print(f"load average now {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


if __name__ == "__main__":
    main()
