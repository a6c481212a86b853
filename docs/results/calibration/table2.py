"""Reproduce docs/results/calibration/table2/: Table 2 of the paper calibrated jointly over
its three studies (config/calibration/table2.yaml: C per study, restitution and friction
shared), each model choice on its own runs, both of Table 2's columns from the same runs;
then the tables, the record and the figures of each model. Run from the repository root:

    nice -n 19 .venv/bin/python docs/results/calibration/table2.py [WORKDIR] [MODEL ...]

WORKDIR (default results/calibration/table2) keeps the run folders; a rerun reads the
finished ones. The tables, records and figures are copied to table2/<model>/ here."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from damper_analysis.studies.joint_calibration import run_spec, write_figures

HERE = Path(__file__).resolve().parent
SPEC = HERE.parents[2] / "config" / "calibration" / "table2.yaml"


def main(workdir: Path, models: list[str] | None) -> None:
    for model, result in run_spec(SPEC, workdir, models).items():
        src = workdir / model
        write_figures(result, src)
        out = HERE / "table2" / model
        out.mkdir(parents=True, exist_ok=True)
        for f in src.iterdir():
            if f.suffix in (".csv", ".yaml", ".png", ".html") and f.name != "cpu_seconds.csv":
                shutil.copy(f, out / f.name)


if __name__ == "__main__":
    args = sys.argv[1:]
    main(Path(args[0]) if args else Path("results/calibration/table2"), args[1:] or None)
