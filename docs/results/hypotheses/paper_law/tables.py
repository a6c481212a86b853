"""The tables of hypothesis sets from their finished run folders, complete or not, on every
engine that ran them (the calls of workflow/scripts/hypothesis_metrics.py and
hypothesis_tables.py on the runs that finished; a case is scored on the seeds it has, n in
cases.csv; release_amplitude/ and paper_law_liggghts/ are made by it too). Run from the
root of the tree that ran them:
    python docs/results/hypotheses/paper_law/tables.py OUT SET [SET ...]"""

import glob
import sys
from pathlib import Path

import pandas as pd
import yaml

from damper_analysis.model.scene import load_scene
from damper_analysis.results.trace import read_trace
from damper_analysis.runner import case_metrics
from damper_analysis.studies import hypotheses as H
from damper_analysis.studies.aggregate import run_row
from damper_analysis.studies.calibration import read_calibration_record

ENGINES = ("reference", "liggghts")
out, names = Path(sys.argv[1]), sys.argv[2:]
cfg = yaml.safe_load(open("config/config.yaml"))
hs = H.load_hypotheses("config/studies/hypotheses.yaml", cfg["overrides"], only=names)
rows = []
for name in names:
    s = hs.set(name)
    for st, study in s.studies.items():
        for case in study.cases:
            for engine, seed in ((e, seed) for e in ENGINES for seed in hs.seeds):
                run = Path(f"results/hypotheses/runs/{name}/{st}/{case}/{engine}/seed{seed}")
                if not (run / "trace.json").exists():
                    continue
                trace = read_trace(run)
                m = case_metrics(load_scene(run / "run_scene.yaml"), trace, cfg["metrics"]["threshold"], s.measure)
                keys = {"set": name, "study": st, "case": case, "engine": engine, "seed": seed}
                rows.append(run_row(m, load_scene(run / "run_scene.yaml"), parameter="container.damper",
                                    meta=trace.meta, owner=name, **keys))  # fmt: skip
runs = pd.DataFrame(rows)
out.mkdir(parents=True, exist_ok=True)
runs.to_csv(out / "runs.csv", index=False)
cals: dict = {}
for name in names:
    for f in sorted(glob.glob(f"results/hypotheses/calibration/{name}/*.yaml")):
        cals.setdefault(name, {})[Path(f).stem] = read_calibration_record(f)
H.case_table(runs).to_csv(out / "cases.csv", index=False)
H.scores_table(hs, runs).to_csv(out / "scores.csv", index=False)
H.verdicts(hs, runs, cals).to_csv(out / "verdicts.csv", index=False)
keys = ("value", "achieved_decay_time", "target_decay_time", "converged", "bracketed", "within_seed_noise")
head = {
    "calibrations": {n: {st: {k: r.get(k) for k in keys} for st, r in v.items()} for n, v in cals.items()},
    "runs": {n: int((runs["set"] == n).sum()) for n in names},
}
(out / "headline.yaml").write_text(yaml.safe_dump(H.plain(head), sort_keys=False))
print(runs.groupby(["set", "study", "case"]).size().to_string())
