"""results/summary.csv and Table 2 side by side (CSV and HTML)."""

import pandas as pd

from damper_analysis.studies.aggregate import summary_table, table2, table2_html
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    cases = pd.read_csv(sm.input.cases)
    agree = pd.read_csv(sm.input.agreement)
    try:
        tr = pd.read_csv(sm.input.trend)
    except pd.errors.EmptyDataError:  # no study with paper values: no trend to compare
        tr = pd.DataFrame()
    summary = summary_table(cases, agree, tr)
    summary.to_csv(sm.output.summary, index=False)
    t2 = table2(summary, sm.params.info, sm.params.engines, sm.params.reference)
    t2.to_csv(sm.output.table2, index=False)
    with open(sm.output.table2_html, "w") as f:
        f.write(table2_html(t2, sm.params.engines))
    print(t2.to_string())
