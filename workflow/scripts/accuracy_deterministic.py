"""The deterministic comparison of the accuracy study: every setting of each engine from
one bed per seed (damper_analysis.studies.accuracy_deterministic), its table, summary
(the step horizon, the parting, the order of the step's error) and figure."""

from pathlib import Path

import pandas as pd
import yaml

from damper_analysis.model.derived import stable_derived
from damper_analysis.model.scene import load_scene
from damper_analysis.results.trace import read_trace
from damper_analysis.studies.accuracy_deterministic import deterministic_tables
from damper_analysis.studies.figures.accuracy import deterministic_figure
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    runs = {}
    critical = {}
    for key, trace_file, bench, scene in zip(
        p.runs, sm.input.traces, sm.input.benchmarks, sm.input.scenes, strict=True
    ):
        if scene not in critical:
            critical[scene] = stable_derived(load_scene(scene)).critical_step
        trace = read_trace(Path(trace_file).parent)
        cpu = float(pd.read_csv(bench, sep="\t").iloc[-1]["cpu_time"])
        runs[tuple(key)] = (trace, float(trace.meta["dt"]) / critical[scene], cpu)
    table, variants, summaries, curves = deterministic_tables(runs, p.scales, p.parting, list(p.times), p.default_case)
    table.to_csv(sm.output.table, index=False)
    with open(sm.output.summary, "w") as f:
        yaml.safe_dump({"summaries": summaries, "variants": variants.to_dict(orient="records")}, f, sort_keys=False)
    first = {e: s[min(s)] for e, s in summaries.items()}
    deterministic_figure(
        {e: table[(table["engine"] == e) & (table["seed"] == min(s))] for e, s in summaries.items()},
        curves,
        first,
        sm.output.plot,
        labels=p.labels,
    )
    print(table.to_string())
    print(variants.to_string())
    print(yaml.safe_dump(summaries, sort_keys=False))
