"""results/forced/resonance_runs.csv (one row per run of the forced study's resonance sweep:
the drive and the steady amplitude and phase), results/summary/forced_resonance.csv (seed
mean and spread per frequency, fill and engine) and results/summary/forced_amplitude_reduction.csv
(the resonant peaks with and without the fill and the fill's reduction of it)."""

from damper_analysis.studies.forced import (
    amplitude_reduction_table,
    load_study,
    resonance_row,
    resonance_summary,
    runs_table,
)
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    study = load_study(sm.input.study)
    runs = runs_table(study, resonance_row, sm.input.metrics, sm.params.runs)
    runs.to_csv(sm.output.runs, index=False)
    table = resonance_summary(runs)
    table.to_csv(sm.output.summary, index=False)
    reduction = amplitude_reduction_table(table, study.natural_frequencies(), study.resonance_box())
    reduction.to_csv(sm.output.reduction, index=False)
    print(table.to_string())
    print(reduction.to_string())
