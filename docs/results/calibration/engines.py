"""Confirm a calibration's posterior on LIGGGHTS: at the posterior mean of one model and
column (the docs folder's summary_<column>.csv; unknowns the screening dropped at their held
values), the named targets' cases run on the reference and on LIGGGHTS on the same packing
seeds; per target the paired difference tested for equivalence within the project's
decay-time margin (config/config.yaml crosscheck.margins.decay_time: 5 % of the reference's
mean, stated before these runs; Bonferroni over the targets run: each TOST at 5 % / targets,
its 1 - 2 x that interval inside the margin), and each engine's seed mean beside the target's posterior
predictive interval and its observed value. Run from the repository root:

    nice -n 19 .venv/bin/python docs/results/calibration/engines.py SPEC FOLDER WORKDIR MODEL COLUMN CASE...

e.g. config/calibration/synthetic_rig.yaml docs/results/calibration/synthetic_rig
results/calibration/synthetic_rig default measured n30 n70. WORKDIR/MODEL/engines keeps the
run folders (a rerun reads the finished ones); engines.csv and engines.yaml go to FOLDER."""

from __future__ import annotations

import csv
import math
import sys
import time
from pathlib import Path

import numpy as np
import yaml

from damper_analysis.results import statistics as st
from damper_analysis.studies.calibration_spec import load_calibration
from damper_analysis.studies.joint_calibration import problem_from_spec
from damper_analysis.studies.trials import DemSimulator, cpu_time, untransformed

SEEDS = [1, 2, 3]
MARGIN = 0.05  # relative, config/config.yaml crosscheck.margins.decay_time


def read_rows(path: Path, key: str) -> dict[str, dict]:
    with path.open() as fh:
        return {r[key]: r for r in csv.DictReader(fh)}


def main(spec: Path, folder: Path, workdir: Path, model: str, column: str, names: list[str]) -> None:
    problem = problem_from_spec(load_calibration(spec), spec, model, workdir / model, log=lambda m: None)
    sim = problem.simulator
    assert isinstance(sim, DemSimulator)
    summary = read_rows(folder / f"summary_{column}.csv", "unknown")
    point = np.array([[float(summary[n]["mean"] or summary[n]["median"]) for n in problem.space.names]])
    predictive = read_rows(folder / f"predictive_{column}.csv", "target")
    cases = [c for c in sim.cases if c.name in names]
    values, cpu = {}, {}
    for engine in ("reference", "liggghts"):
        engine_sim = DemSimulator(cases, sim.applied, engine, workdir / model / "engines", log=print)
        c0 = cpu_time()
        values[engine] = engine_sim.evaluate(point, SEEDS)[0]  # seeds x targets, transformed
        cpu[engine] = cpu_time() - c0
        targets = engine_sim.targets
    alpha = 0.05 / len(targets)  # the family: every target of this check
    rows = []
    for j, target in enumerate(targets):
        feature = target.split(":")[1]
        ref = np.asarray(untransformed(feature, values["reference"][:, j]))
        lig = np.asarray(untransformed(feature, values["liggghts"][:, j]))
        ok = np.isfinite(ref) & np.isfinite(lig)
        pred = predictive[target]
        row: dict[str, object] = {
            "target": target,
            "reference_s": " ".join(f"{v:.3f}" for v in ref),
            "liggghts_s": " ".join(f"{v:.3f}" for v in lig),
            "observed_s": float(pred["observed"]),
            "predictive": f"[{float(pred['low']):.3f}, {float(pred['high']):.3f}] ({pred['interval']})",
            # the kind and n of the table's intervals, as columns (tests/test_intervals_labelled.py)
            "interval_kind": "t-CI of each engine's mean (95 %); paired t-CI of the difference (1 - 2 alpha)",
            "n": int(ok.sum()),
        }
        for engine, v in (("reference", ref), ("liggghts", lig)):
            good = v[np.isfinite(v)]
            iv = st.t_interval(good, 0.95) if len(good) >= 2 else None
            row[f"{engine}_mean"] = float(np.mean(good)) if len(good) else math.nan
            row[f"{engine}_ci"] = f"[{iv.low:.3f}, {iv.high:.3f}] ({iv.label()})" if iv else "-"
            row[f"{engine}_mean_inside_predictive"] = bool(
                float(pred["low"]) <= row[f"{engine}_mean"] <= float(pred["high"])
            )
        if ok.sum() >= 2:
            m = MARGIN * float(np.mean(ref[ok]))
            narrow = st.paired_interval(lig[ok], ref[ok], 1 - 2 * alpha)
            wide = st.paired_interval(lig[ok], ref[ok], 1 - alpha)
            row["difference_s"] = narrow.estimate
            row["difference_ci"] = f"[{narrow.low:.3f}, {narrow.high:.3f}] ({narrow.label()})"
            row["margin_s"] = m
            row["verdict"] = st.equivalence(narrow, wide, m)
            sd = float(np.std(lig[ok] - ref[ok], ddof=1))
            row["seeds_to_settle"] = (
                st.seeds_to_settle(narrow.estimate, sd, m, alpha) if row["verdict"] == "inconclusive" else ""
            )
        rows.append(row)
    with (folder / "engines.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(dict.fromkeys(k for r in rows for k in r)))
        w.writeheader()
        w.writerows(rows)
    record = {
        "spec": spec.name,
        "model": model,
        "column": column,
        "point": "posterior mean (held unknowns at their held values)",
        "values": dict(zip(problem.space.names, map(float, point[0]))),
        "seeds": SEEDS,
        "margin_relative": MARGIN,
        "tost_alpha_per_target": alpha,
        "cpu_seconds_now": {k: round(v, 1) for k, v in cpu.items()},  # this invocation (finished runs are read)
        "when": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
    }
    (folder / "engines.yaml").write_text(yaml.safe_dump(record, sort_keys=False))
    print(yaml.safe_dump(record, sort_keys=False))
    for r in rows:
        print(r)


if __name__ == "__main__":
    a = sys.argv[1:]
    main(Path(a[0]), Path(a[1]), Path(a[2]), a[3], a[4], a[5:])
