"""One row per calibrated study, and the figure of each search."""

import pandas as pd

from damper_analysis.studies.calibration import read_calibration_record
from damper_analysis.studies.figures.paper import calibration_plot
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    records = {}
    for path in sm.input:
        rec = read_calibration_record(path)
        records[rec["study"]] = rec
    cols = [
        "study",
        "case",
        "parameter",
        "value",
        "target_decay_time",
        "achieved_decay_time",
        "relative_error",
        "achieved_standard_error",
        "bracketed",
        "converged",
        "within_seed_noise",
        "engine",
        "seeds",
        "note",
    ]
    table = pd.DataFrame(
        [{k: r.get(k) for k in cols} | {"evaluations": len(r["evaluations"])} for r in records.values()]
    )
    table.to_csv(sm.output.table, index=False)
    calibration_plot(records, sm.output.plot)
    print(table.to_string())
