"""The accuracy study's tables and figures: every measure's pooled error at every setting
(damper_analysis.studies.accuracy_pooled), the recommendations, the unpooled per-setting
table (studies.accuracy), the figures (studies/figures/accuracy.py)."""

import numpy as np
import pandas as pd
import yaml

from damper_analysis.studies.accuracy import setting_table
from damper_analysis.studies.accuracy_pooled import HEADLINE, recommended_record, study_tables, summary_markdown
from damper_analysis.studies.figures.accuracy import accuracy_figure
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    runs = pd.concat([pd.read_csv(f) for f in sm.input.metrics], ignore_index=True)
    # Cost: the job's CPU time from its benchmark file (single-threaded runs: on a free
    # core it is the wall-clock, and unlike the wall-clock it does not grow with the load)
    bench = {
        tuple(k): pd.read_csv(f, sep="\t").iloc[-1] for k, f in zip(p.bench_keys, sm.input.benchmarks, strict=True)
    }
    keys = [(r.study, r.case, r.engine, int(r.seed)) for r in runs.itertuples()]
    runs["seconds"] = runs["bench_seconds"] = [float(bench[k]["cpu_time"]) for k in keys]
    runs["bench_wall"] = [float(bench[k]["s"]) for k in keys]
    setting = [p.settings[f"{s}/{c}"] for s, c in zip(runs["study"], runs["case"])]
    runs["fraction"] = [x["fraction"] for x in setting]
    runs["stiffness_scale"] = [x["stiffness_scale"] for x in setting]
    # the step's order from the deterministic comparison: its box error's at the earliest
    # tabulated time, the mean over its seeds
    det = yaml.safe_load(open(sm.input.deterministic))["summaries"] if sm.input.get("deterministic") else {}
    orders = {}
    for engine, by_seed in det.items():
        ps = [s["orders"][min(s["orders"], key=float)]["box"]["p"] for s in by_seed.values() if s["orders"]]
        orders[engine] = float(np.mean(ps)) if ps else None
    converged = tuple(p.converged)
    settings, recs, fits = study_tables(runs, converged, orders, list(p.targets), list(p.measures))
    settings.insert(3, "label", [p.labels[f"{s}/{c}"] for s, c in zip(settings["study"], settings["case"])])
    settings.to_csv(sm.output.settings, index=False)
    per_engine = {
        str(e): {
            "runs": len(g),
            "seeds": int(g["seed"].nunique()),
            "settings": int(g.groupby(["study", "case"]).ngroups),
            "cpu_hours": float(g["seconds"].sum() / 3600),
        }
        for e, g in runs.groupby("engine", sort=False)
    }
    rec = recommended_record(
        recs, settings, converged=converged, targets=p.targets, orders=orders, runs=per_engine, fits=fits
    )
    with open(sm.output.recommended, "w") as f:
        yaml.safe_dump(rec, f, sort_keys=False)
    with open(sm.output.summary, "w") as f:
        f.write(summary_markdown(recs, rec["all_engines"], p.labels, [m for m in HEADLINE if m in p.measures]))
    table = setting_table(runs, converged, reference=p.reference)
    table.to_csv(sm.output.table, index=False)
    kw = dict(
        labels=p.labels,
        targets=list(p.targets),
        paper_case=tuple(p.paper_case) if p.paper_case[0] else None,
        default_case=tuple(p.default_case) if p.default_case[0] else None,
    )
    head = [m for m in p.measures if m in HEADLINE]
    accuracy_figure(settings, recs, sm.output.plot, measures=head, **kw)
    accuracy_figure(settings, recs, sm.output.rates, measures=[m for m in p.measures if m not in head], **kw)
    print(settings.to_string())
    print(yaml.safe_dump(rec, sort_keys=False))
