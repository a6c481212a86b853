"""Decay curves of one study, as the paper's figures 3-5."""

import pandas as pd

from damper_analysis.studies.figures.paper import decay_grid
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    traces = {}
    for (case, engine, seed), path in zip(p.runs, sm.input.traces):
        traces[(case, engine, seed)] = pd.read_csv(path, usecols=["t", "box_x"])
    runs = pd.read_csv(sm.input.runs)
    decay_grid(traces, p.info, p.study, p.engines, p.seeds, runs, sm.output[0])
