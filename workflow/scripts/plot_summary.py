"""Table 2, dissipation by mechanism, engine agreement and cost figures."""

import pandas as pd

from damper_analysis.studies.figures import paper as plots
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    summary = pd.read_csv(sm.input.summary)
    runs = pd.read_csv(sm.input.runs)
    agreement = pd.read_csv(sm.input.agreement)
    plots.table2_plot(summary, p.info, p.engines, sm.output.table2)
    plots.dissipation_plot(summary, p.info, p.engines, sm.output.dissipation)
    plots.agreement_plot(agreement, p.info, p.engines, p.reference, sm.output.agreement)
    plots.cost_plot(runs, p.engines, sm.output.cost)
