"""The energy budget over time of one run: stored, dissipated by mechanism, input."""

import pandas as pd

from damper_analysis.studies.figures.paper import energy_budget_plot
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    energy_budget_plot(pd.read_csv(sm.input.trace), sm.params.title, sm.output[0])
