"""The recovery study of docs/results/calibration/README.md: the calibration's method on the
closed-form model (studies/trials.py ClosedFormSimulator: known truths, a packing noise of
5 % in log time shared 0.64 by a run's three crossing times), N truths drawn uniformly from
the inner 80 % of the box, each calibrated as a DEM calibration is (a 10-point Latin
hypercube x 2 seeds, one refinement round of 4 points, emcee on the emulators) from one rig
run at a seed never designed; the coverage of the 90 % credible intervals, with its 95 %
Clopper-Pearson CI. Run from the repository root:

    nice -n 19 .venv/bin/python docs/results/calibration/recovery.py [N]

writes recovery.csv and recovery.yaml beside this file."""

from __future__ import annotations

import csv
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from damper_analysis.results import inference as inf
from damper_analysis.results.statistics import proportion_interval
from damper_analysis.studies.joint_calibration import Column, Problem, calibrate_jointly
from damper_analysis.studies.trials import ClosedFormSimulator

HERE = Path(__file__).resolve().parent
THRESHOLDS = [0.5, 0.2, 0.05]
SPACE = inf.Space((inf.Unknown("lambda", 0.5, 5.0), inf.Unknown("r", 0.001, 0.02)))


def one(truth: np.ndarray, k: int, workdir: Path) -> list[dict]:
    sim = ClosedFormSimulator(THRESHOLDS, SPACE.names, sd_log=0.05, base_seed=k)
    rig = sim.evaluate(truth[None, :], [10_000])[0, 0]
    col = Column("rig", rig, np.zeros(3), np.ones(3, bool))
    mcmc = {"walkers": 32, "steps": 2000, "burn": 600, "thin": 5, "seed": k}
    p = Problem(SPACE, sim, [col], [1, 2], None, 10, k, 1, 4, mcmc, 0.9, loo=False)
    res = calibrate_jointly(p, workdir, log=lambda m: None)
    c = res.columns[0]
    rows = []
    for r, value in zip(c.summary, truth):
        rows.append(
            {
                "truth_index": k,
                "unknown": r["unknown"],
                "truth": float(value),
                "median": r["median"],
                "low": r["low"],
                "high": r["high"],
                "interval": r["interval"],
                "interval_kind": r["interval_kind"],
                "n_draws": r["n_draws"],
                "width_share": r["width_share"],
                "inside": bool(r["low"] <= value <= r["high"]),
                "converged": c.posterior.converged,
            }
        )
    return rows


def main(n: int) -> None:
    rng = np.random.default_rng(2026)
    rows: list[dict] = []
    c0 = time.process_time()
    for k in range(n):
        truth = SPACE.from_unit(0.1 + 0.8 * rng.random(SPACE.dim))
        with tempfile.TemporaryDirectory() as tmp:
            rows += one(truth, k, Path(tmp))
        print(f"truth {k + 1}/{n}: {[(r['unknown'], r['inside']) for r in rows[-SPACE.dim :]]}", flush=True)
    with (HERE / "recovery.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    record: dict = {"truths": n, "cpu_seconds": round(time.process_time() - c0, 1), "coverage": {}}
    for name in [*SPACE.names, "all"]:
        sel = [r for r in rows if name in ("all", r["unknown"])]
        k = sum(r["inside"] for r in sel)
        iv = proportion_interval(k, len(sel), 0.95)
        record["coverage"][name] = {
            "inside": k,
            "intervals": len(sel),
            "coverage": round(iv.estimate, 3),
            "ci": [round(iv.low, 3), round(iv.high, 3)],
            "ci_label": iv.label(),
            "median_width_share": round(float(np.median([r["width_share"] for r in sel])), 3),
        }
    record["unconverged_chains"] = sum(1 for r in rows if not r["converged"]) // SPACE.dim
    (HERE / "recovery.yaml").write_text(yaml.safe_dump(record, sort_keys=False))
    print(yaml.safe_dump(record, sort_keys=False))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 30)
