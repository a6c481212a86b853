"""The hypothesis study's tables, verdicts, headline choice, cost and figure
(damper_analysis.studies.hypotheses)."""

import pandas as pd
import yaml

from damper_analysis.studies import hypotheses as H
from damper_analysis.studies import verdicts as V
from damper_analysis.studies.calibration import read_calibration_record
from damper_analysis.studies.figures.hypotheses import hypotheses_plot
from damper_analysis.studies.job import logged
from damper_analysis.studies.thresholds import threshold_orders

sm = snakemake
p = sm.params


def tables() -> None:
    hs = H.load_hypotheses(sm.input.study, p.extra)
    runs = pd.concat([pd.read_csv(f) for f in sm.input.metrics], ignore_index=True)
    runs.to_csv(sm.output.runs, index=False)
    cases = H.case_table(runs)
    cases.to_csv(sm.output.cases, index=False)
    scores = H.scores_table(hs, runs)
    scores.to_csv(sm.output.scores, index=False)
    calibrations: dict = {}
    for (name, study), path in zip(p.calibration_sets, sm.input.calibrations):
        calibrations.setdefault(name, {})[study] = read_calibration_record(path)
    verdicts = H.verdicts(hs, runs, calibrations)
    verdicts.to_csv(sm.output.verdicts, index=False)
    # a first seed sample's verdicts beside these (config hypotheses.replicate_of): which replicate
    first = pd.read_csv(sm.input.first_sample) if sm.input.first_sample else verdicts.iloc[0:0]
    V.replication(first, verdicts).to_csv(sm.output.replication, index=False)
    thresholds = []
    for name, g in runs.groupby("set", sort=False):
        t = threshold_orders(g, H.study_info(hs.set(name)), list(p.thresholds))
        t.insert(0, "set", name)
        thresholds.append(t)
    pd.concat(thresholds, ignore_index=True).to_csv(sm.output.thresholds, index=False)
    cost = H.cpu_seconds(list(sm.input.benchmarks), list(sm.input.cal_benchmarks))
    headline = {
        **(H.headline_choice(cases, hs.baseline) if hs.baseline else {}),
        "cpu_seconds": cost,
        "calibrations": {
            n: {
                st: {
                    k: r.get(k)
                    for k in (
                        "value",
                        "achieved_decay_time",
                        "target_decay_time",
                        "converged",
                        "bracketed",
                        "within_seed_noise",
                        "measure",
                    )
                }
                for st, r in v.items()
            }
            for n, v in calibrations.items()
        },
        "refused": {
            n: {f"{st}/{c}": msg for (st, c), msg in s.refused.items()} for n, s in hs.sets.items() if s.refused
        },
        "damping_constants": {n: s.damping_constant for n, s in hs.sets.items() if s.damping_constant},
    }
    with open(sm.output.headline, "w") as f:
        yaml.safe_dump(H.plain(headline), f, sort_keys=False)
    with open(sm.output.html, "w") as f:
        f.write(H.html_table(hs, scores, verdicts, headline))
    hypotheses_plot(hs, scores, runs, sm.output.plot)
    print(scores.to_string())
    print(verdicts.to_string())
    print(yaml.safe_dump(H.plain(headline), sort_keys=False))


with logged(sm):
    tables()
