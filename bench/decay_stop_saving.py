"""What stopping each free decay once it has decayed would save (docs/results/cost/), read from the
traces and benchmark files of a pipeline run that ran every case to its full duration.

A run could stop once its half-cycle peak envelope is below the fit floor (FIT_FLOOR, 0.5 %
of the release: below the 1 % threshold of the sensitivity table, so every metric the
pipeline reports is read before it) plus one period (so the crossing is bracketed by peaks
on both sides, as `crossing_time` needs). For each run this prints the fraction of its
steps (settling included) that stopping there would skip, and the CPU seconds of its
benchmark file times that fraction (the cost per step is about uniform: the bed at rest
costs what the moving bed costs, to within the contact count). Runs that never reach the
floor save nothing.

    .venv/bin/python bench/decay_stop_saving.py [--directory .] [--studies number material size] [--floor 0.005]

`--floor 0.05` asks what a stop at the headline threshold alone would save (the threshold
sensitivity table and the envelope fit then lose their 2 %, 1 % and 0.5 % reads).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import pandas as pd

from damper_analysis.results.envelope import FIT_FLOOR, crossing_time
from damper_analysis.results.metrics import period
from damper_analysis.results.trace import read_trace


def stop_fraction(run: Path, floor: float = FIT_FLOOR) -> tuple[float, float, float]:
    """(fraction of the run's steps skipped, stop time s, duration s) of one run folder
    stopped one period after its envelope crosses floor x the release."""
    tab = read_trace(run).table
    t, x = tab["t"].to_numpy(), tab["box_x"].to_numpy()
    info = json.loads((run / "trace.json").read_text())
    duration = float(t[-1])
    t_floor = crossing_time(t, x, floor)
    if math.isnan(t_floor):
        return 0.0, math.nan, duration
    t_stop = min(duration, t_floor + period(t, x))
    settle, steps = int(info.get("settle_steps", 0)), int(info["steps"])
    kept = settle + steps * t_stop / duration
    return 1.0 - kept / (settle + steps), t_stop, duration


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--directory", type=Path, default=Path("."))
    ap.add_argument("--studies", nargs="*", default=["number", "material", "size"])
    ap.add_argument(
        "--floor", type=float, default=FIT_FLOOR,
        help=f"stop one period after this fraction of the release (default {FIT_FLOOR}, the fit floor)",
    )  # fmt: skip
    args = ap.parse_args()
    runs_root = args.directory / "results" / "runs"
    bench_root = args.directory / "results" / "benchmarks" / "run_case"
    rows = []
    for study in args.studies:
        for trace in sorted((runs_root / study).glob("*/*/seed*/trace.csv")):
            run = trace.parent
            case, engine, seed = run.parts[-3], run.parts[-2], run.name
            bench = bench_root / study / case / engine / f"{seed}.tsv"
            cpu = float(pd.read_csv(bench, sep="\t").iloc[-1]["cpu_time"]) if bench.exists() else math.nan
            frac, t_stop, duration = stop_fraction(run, args.floor)
            rows.append(
                {"study": study, "case": case, "engine": engine, "seed": seed, "duration": duration,
                 "t_stop": t_stop, "skipped": frac, "cpu_s": cpu, "cpu_saved_s": cpu * frac}
            )  # fmt: skip
    if not rows:
        raise SystemExit(f"no finished runs of {args.studies} under {runs_root}")
    tab = pd.DataFrame(rows)
    print(tab.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    per = tab.groupby(["study", "engine"])[["cpu_s", "cpu_saved_s"]].sum()
    per["saved_share"] = per["cpu_saved_s"] / per["cpu_s"]
    print("\nper study and engine (CPU seconds of the runs, and what the stop would save)")
    print(per.to_string(float_format=lambda v: f"{v:.3g}"))
    eng = tab.groupby("engine")[["cpu_s", "cpu_saved_s"]].sum()
    eng["saved_share"] = eng["cpu_saved_s"] / eng["cpu_s"]
    print("\nper engine")
    print(eng.to_string(float_format=lambda v: f"{v:.3g}"))
    total, saved = tab["cpu_s"].sum(), tab["cpu_saved_s"].sum()
    print(f"\nstop one period after {args.floor:g} x the release")
    print(f"all {len(tab)} runs: {total / 60:.1f} CPU min, the stop would save {saved / 60:.1f} ({saved / total:.0%})")


if __name__ == "__main__":
    main()
