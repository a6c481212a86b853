"""results/forced/runs.csv (one row per run: the drive and the forced fit) and
results/summary/forced.csv (seed mean and spread per case and engine)."""

from damper_analysis.studies.forced import load_study, run_row, runs_table, summary
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    study = load_study(sm.input.study)
    runs = runs_table(study, run_row, sm.input.metrics, sm.params.runs)
    runs.to_csv(sm.output.runs, index=False)
    table = summary(runs)
    table.to_csv(sm.output.summary, index=False)
    print(table.to_string())
