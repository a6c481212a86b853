"""Reproduce docs/results/calibration/synthetic_rig/: the synthetic rig's two traces made by
the reference solver at the truths (config/calibration/synthetic_rig.yaml), then the
calibration of that file, its tables and figures. Run from the repository root:

    nice -n 19 .venv/bin/python docs/results/calibration/run.py [WORKDIR]

WORKDIR (default results/calibration/synthetic_rig) keeps the run folders; a rerun reads
the finished ones. The tables, record and figures are copied here."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from damper_analysis.studies.joint_calibration import run_spec, write_figures
from damper_analysis.studies.tables import case_scene, compose
from damper_analysis.studies.trials import synthetic_trace

HERE = Path(__file__).resolve().parent
SPEC = HERE.parents[2] / "config" / "calibration" / "synthetic_rig.yaml"
TRUTH = {"container.damper": 0.4, "restitution": 0.7, "friction": 0.3}
KEYS = {
    "container.damper": ["container.damper"],
    "restitution": ["contact.restitution.particle_particle", "contact.restitution.particle_wall"],
    "friction": ["contact.friction.particle_particle", "contact.friction.particle_wall"],
}
RIGS = {"n30": (30, 1001), "n70": (70, 1002)}  # count, packing seed (no design point's)
NOISE = 0.01  # sensor noise, x the release amplitude


def main(workdir: Path) -> None:
    truth = {k: v for name, v in TRUTH.items() for k in KEYS[name]}
    for name, (count, seed) in RIGS.items():
        csv = HERE / "rig" / f"{name}.csv"
        if csv.is_file():
            continue
        over = {"stiffness_scale": 0.1, "numerics.timestep_fraction": 0.5, "numerics.duration": 1.8}
        scene = case_scene(
            SPEC.parent / "../scenes/baseline.yaml",
            compose(over, truth, {"particles.count": count, "particles.seed": seed}),
        )
        synthetic_trace(scene, "reference", workdir / "rig" / name, csv, NOISE, seed)
    results = run_spec(SPEC, workdir)
    out = HERE / "synthetic_rig"
    out.mkdir(exist_ok=True)
    for model, result in results.items():
        src = workdir / model
        write_figures(result, src, truths=TRUTH)
        for f in src.iterdir():
            if f.suffix in (".csv", ".yaml", ".png") and f.name != "cpu_seconds.csv":
                shutil.copy(f, out / f.name)


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("results/calibration/synthetic_rig"))
