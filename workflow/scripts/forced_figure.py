"""results/report/forced_response.png: c_eff, m_eff / m_fill and the loss factor versus
Gamma, per frequency and engine (seed mean, bars: standard deviation)."""

import pandas as pd

from damper_analysis.studies.figures.forced import forced_plot
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    forced_plot(pd.read_csv(sm.input.summary), sm.output.figure)
