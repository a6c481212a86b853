"""Rescore the 2026-12-24 runs (docs/results/hypotheses/runs.csv) with the 2026-12-25 rules:
paired t-tests Holm-corrected per set, verdicts on the set's measure and on the crossing,
studies whose calibration did not converge not scored, thresholds and scores censored. Run from the
repository root: python docs/results/hypotheses/rescored/rescore.py docs/results/hypotheses/rescored"""

import dataclasses
import sys
from pathlib import Path

import pandas as pd
import yaml

from damper_analysis.studies import hypotheses as H
from damper_analysis.studies.thresholds import threshold_orders

OLD_SETS = ["today", "cn05", "cn07", "cn09", "literature", "size_box", "rolling_low", "rolling_high", "knee",
            "ceramic_sweep", "cn07_box"]  # fmt: skip
old = Path("docs/results/hypotheses")
out = Path(sys.argv[1])
cfg = yaml.safe_load(open("config/config.yaml"))
hs = H.load_hypotheses("config/studies/hypotheses.yaml", cfg["overrides"], only=OLD_SETS)
runs = pd.read_csv(old / "runs.csv")
cals = yaml.safe_load(open(old / "headline.yaml"))["calibrations"]
# the knee read today's runs at today's C then: its calibration decides only its `calibrated` tests
knee = hs.set("knee")
shared = {(st, c): "today" for st, s in knee.studies.items() for c in s.cases}
hs = dataclasses.replace(hs, sets={**hs.sets, "knee": dataclasses.replace(knee, shared=shared)})
v = H.verdicts(hs, runs, cals)
v.to_csv(out / "verdicts.csv", index=False)
H.scores_table(hs, runs).to_csv(out / "scores.csv", index=False)
th = []
for name, g in runs.groupby("set", sort=False):
    t = threshold_orders(g, H.study_info(hs.set(name)), [0.2, 0.1, 0.05, 0.02, 0.01])
    t.insert(0, "set", name)
    th.append(t)
th = pd.concat(th, ignore_index=True)
th.to_csv(out / "thresholds.csv", index=False)
o = v[v.test == "overall"]
print(o.pivot_table(index=["set", "engine"], columns="measure", values="verdict", aggfunc="first").to_string())
oldth = pd.read_csv(old / "thresholds.csv")
undecayed = ~oldth.all_decayed.astype(bool)
print(
    "before: rows matching the paper with a case not decayed:",
    int((oldth.matches_paper.astype(bool) & undecayed).sum()),
    "| tau = +-1 with a case not decayed:",
    int(((oldth.kendall_tau.abs() == 1) & undecayed).sum()),
    "of",
    len(oldth),
)
print(
    "after: rows with an order:",
    int(th.order.notna().sum()),
    "of",
    len(th),
    "; not decayed:",
    int(th.not_decayed.notna().sum()),
)
