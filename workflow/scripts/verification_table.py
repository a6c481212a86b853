"""Achieved restitution of the single drop on every engine, against the scene's."""

from pathlib import Path

import pandas as pd

from damper_analysis.model.scene import load_scene
from damper_analysis.results.trace import read_trace
from damper_analysis.studies.crosscheck import bounces, drop_restitution
from damper_analysis.studies.figures.verification import verification_plot
from damper_analysis.studies.job import logged

sm = snakemake
with logged(sm):
    rows = []
    runs = iter(sm.input.traces)  # one per case and engine, in that order (verification_runs)
    for vcase, target in sm.params.cases.items():
        for engine in sm.params.engines:
            run = Path(next(runs)).parent
            trace = read_trace(run)
            scene = load_scene(run / "run_scene.yaml")
            e = drop_restitution(trace, scene)
            rows.append(
                {
                    "case": vcase,
                    "engine": engine,
                    "target": target,
                    "achieved": e,
                    "error": e - target,
                    "within_tolerance": abs(e - target) <= sm.params.tolerance,
                    "bounces": bounces(trace),
                    "wall_seconds": trace.meta["wall_seconds"],
                }
            )
    table = pd.DataFrame(rows)
    table.to_csv(sm.output.table, index=False)
    verification_plot(table, sm.params.engines, sm.output.plot)
    print(table.to_string())
