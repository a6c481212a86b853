"""Damping ratio and log decrement versus amplitude of one study (every engine and seed)."""

import json

from damper_analysis.studies.figures.paper import damping_plot
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    metrics = {tuple(key): json.loads(open(path).read()) for key, path in zip(p.runs, sm.input.metrics)}
    damping_plot(metrics, p.info, p.study, p.engines, sm.output[0])
