"""Errors, cost, Pareto front and recommendation of the accuracy study (damper_analysis.studies.accuracy)."""

import pandas as pd
import yaml

from damper_analysis.studies.accuracy import measure_verdicts, pareto_front, recommend, setting_table
from damper_analysis.studies.figures.accuracy import accuracy_plot
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    runs = pd.concat([pd.read_csv(f) for f in sm.input.metrics], ignore_index=True)
    # Cost: the job's CPU time from its benchmark file. Every run is single-threaded, so on a
    # free core it equals the wall-clock; unlike the wall-clock it does not grow when other
    # jobs share the machine (column `s`, kept as bench_wall).
    bench = {
        tuple(k): pd.read_csv(f, sep="\t").iloc[-1] for k, f in zip(p.bench_keys, sm.input.benchmarks, strict=True)
    }
    keys = [(r.study, r.case, r.engine, int(r.seed)) for r in runs.itertuples()]
    runs["bench_seconds"] = [float(bench[k]["cpu_time"]) for k in keys]
    runs["bench_wall"] = [float(bench[k]["s"]) for k in keys]
    table = setting_table(runs, tuple(p.converged), reference=p.reference)
    table.insert(2, "label", [p.labels[s][c] for s, c in zip(table["study"], table["case"])])
    table.to_csv(sm.output.table, index=False)
    front = pareto_front(table)
    front.to_csv(sm.output.front, index=False)
    rec = recommend(table, list(p.targets))
    with open(sm.output.recommended, "w") as f:
        yaml.safe_dump(
            {"converged": list(p.converged), "targets": list(p.targets), "recommended": rec}, f, sort_keys=False
        )
    measures = measure_verdicts(table, list(p.targets), tuple(p.default_case))
    measures.to_csv(sm.output.measures, index=False)
    accuracy_plot(table, sm.output.plot, paper_case=tuple(p.paper_case), targets=list(p.targets))
    print(measures.to_string())
    print(table.to_string())
    print(yaml.safe_dump(rec, sort_keys=False))
