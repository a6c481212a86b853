"""results/report/forced_frequency_response.png: the force-driven box's steady amplitude
versus frequency with and without particles, per engine (seed mean, bars: standard
deviation), the empty box's closed form and the natural frequencies beside it."""

import pandas as pd

from damper_analysis.studies.figures.forced import frequency_response_plot
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    frequency_response_plot(pd.read_csv(sm.input.summary), pd.read_csv(sm.input.reduction), sm.output.figure)
