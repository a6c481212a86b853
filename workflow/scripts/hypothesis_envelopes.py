"""The two regimes of the baseline set's runs (studies/figures/hypotheses.py envelopes_plot)."""

import pandas as pd

from damper_analysis.studies.figures.hypotheses import envelopes_plot
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    traces = {}
    # input.traces[k] belongs to params.reads[k]: (study, case, engine, seed, owner)
    for (study, case, engine, seed, _), path in zip(p.reads, sm.input.traces, strict=True):
        if engine == p.engine:
            traces[(study, case, int(seed))] = pd.read_csv(path, usecols=["t", "box_x"])
    runs = pd.read_csv(sm.input.metrics)
    runs = runs[runs["engine"] == p.engine]
    envelopes_plot(traces, runs, p.info, list(p.thresholds), sm.output[0])
