"""Paper-case runs per CPU-hour on the reference: one `damper run` process a seed (before)
against the seeds of a case batched in one process (`damper run --seeds`, after).

For each case of the studies named (default: the number and size studies of
config/studies/paper.yaml, their own durations, uncalibrated box damper: the calibration
changes C, not the cost) and each of --seeds: before, a `damper run` per seed, as the
pipeline's run rule starts one job a run; after, one `damper run --seeds ...` for the case.
Each process's CPU time (user + system, its threads included) is read from the kernel
(os.wait4), so the machine's other load costs wall-clock time but not the figure. The
rounds interleave before and after, case by case, and each figure is the fastest of
--repeat rounds. Every trace of a batch is checked to be bit-identical to the single run of
its seed. Prints CPU-s per run before and after, per case and in all, runs per CPU-hour and
their ratio (the goal: at least 2x), and the load average.

    nice .venv/bin/python bench/bench_batch.py [--studies number size] [--seeds 1 2 3] [--repeat 1]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
DAMPER = str(Path(sys.executable).with_name("damper"))
GOAL = 2.0


def dotted(overrides: dict, prefix: str = "") -> list[str]:
    """A nested override mapping as `--set key=value` arguments."""
    out = []
    for k, v in overrides.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out += dotted(v, key + ".")
        else:
            out += ["--set", f"{key}={yaml.safe_dump(v, default_flow_style=True).strip().removesuffix('...').strip()}"]
    return out


def cpu_seconds(cmd: list[str]) -> float:
    """Run cmd to the end; its CPU time (user + system), s. Fails loudly on a failed run."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    err = proc.stderr.read() if proc.stderr else ""
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {err[-2000:]}")
    return usage.ru_utime + usage.ru_stime


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--studies", nargs="+", default=["number", "size"])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--repeat", type=int, default=1, help="rounds; each figure is the fastest round's")
    ap.add_argument("--study-file", default=str(ROOT / "config" / "studies" / "paper.yaml"))
    a = ap.parse_args(argv)
    from damper_analysis.studies.tables import study_table

    table = study_table(a.study_file)
    cases = [(s, c, table.study(s)) for s in a.studies for c in table.study(s).cases]
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; seeds {a.seeds}; {a.repeat} round(s)")
    # the kernels of every case compiled (or loaded) once, untimed, so that neither side pays a compilation
    with tempfile.TemporaryDirectory(prefix="bench_batch_") as tmp:
        for _, c, study in cases:
            args = [*dotted(study.case(c).overrides), "--set", "numerics.duration=0.001"]
            cpu_seconds([DAMPER, "run", str(study.base), "-e", "reference", "-q", "-o", f"{tmp}/warm", *args])
    best: dict = {}
    start = time.time()
    for _ in range(a.repeat):
        for s, c, study in cases:
            args = dotted(study.case(c).overrides)
            base = [DAMPER, "run", str(study.base), "-e", "reference", "-q", *args]
            with tempfile.TemporaryDirectory(prefix="bench_batch_") as tmp:
                before = sum(
                    cpu_seconds([*base, "-o", f"{tmp}/single{seed}", "--set", f"particles.seed={seed}"])
                    for seed in a.seeds
                )
                after = cpu_seconds([*base, "-o", f"{tmp}/batch{{seed}}", "--seeds", *map(str, a.seeds)])
                for seed in a.seeds:
                    one = (Path(tmp) / f"single{seed}" / "trace.csv").read_bytes()
                    if one != (Path(tmp) / f"batch{seed}" / "trace.csv").read_bytes():
                        raise SystemExit(f"{s}/{c} seed {seed}: the batch's trace differs from the single run's")
            key = (s, c)
            b0, a0 = best.get(key, (float("inf"), float("inf")))
            best[key] = (min(b0, before), min(a0, after))
            n_seeds = len(a.seeds)
            print(
                f"  {s}/{c}: {before / n_seeds:.2f} CPU-s a run alone, {after / n_seeds:.2f} in the batch", flush=True
            )
    n = len(a.seeds)
    print(f"{'study/case':>14} {'before CPU-s/run':>17} {'after CPU-s/run':>16} {'ratio':>6}")
    for (s, c), (before, after) in best.items():
        print(f"{s + '/' + c:>14} {before / n:>17.2f} {after / n:>16.2f} {before / after:>5.2f}x")
    tb = sum(b for b, _ in best.values())
    ta = sum(x for _, x in best.values())
    runs = n * len(best)
    print(
        f"{'all':>14} {tb / runs:>17.2f} {ta / runs:>16.2f} {tb / ta:>5.2f}x   "
        f"runs per CPU-hour: {3600 * runs / tb:.0f} before, {3600 * runs / ta:.0f} after (goal: >= {GOAL}x)"
    )
    print("every batch trace bit-identical to its single run; " f"load average {os.getloadavg()[0]:.2f} at the end, "
          f"{(time.time() - start) / 60:.1f} min")  # fmt: skip


if __name__ == "__main__":
    main()
