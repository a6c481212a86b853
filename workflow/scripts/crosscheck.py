"""Engine agreement with the reference as equivalence within the config's margins, and
each study's trend."""

import pandas as pd

from damper_analysis.studies.crosscheck import engine_agreement, trend
from damper_analysis.studies.job import logged

sm = snakemake
p = sm.params
with logged(sm):
    runs = pd.read_csv(sm.input.runs)
    cases = pd.read_csv(sm.input.cases)
    agree = engine_agreement(runs, p.reference, p.margins, known=p.known)
    agree.to_csv(sm.output.agreement, index=False)
    tr = trend(cases, p.info)
    tr.to_csv(sm.output.trend, index=False)
    print(agree.to_string())
    print(tr.to_string())
