"""The seed plan's table: each case's pilot spread, the seeds its question needs, its count."""

import pandas as pd

from damper_analysis.studies.job import logged
from damper_analysis.studies.seeds import SeedPlan, plan_table

sm = snakemake
with logged(sm):
    plan = SeedPlan.from_config(sm.params.spec)
    table = plan_table(plan, pd.read_csv(plan.pilot), [tuple(c) for c in sm.params.cases])
    table.to_csv(sm.output[0], index=False)
    print(table.to_string())
