"""Restitution achieved by one wall impact at the step a damper run actually uses.

Each engine's law is mapped so that a contact achieves the scene's restitution e as
dt -> 0; at a finite step the achieved value drifts (docs/results/agreement/). For each material of the
paper's material study this takes the run's setting (the pipeline's `overrides` of
config/config.yaml: softening and step fraction) on the baseline scene with that material,
reads the run's time step and expected impact speed, and runs one normal impact of a
sphere on a held wall at exactly that step and speed (no gravity, no friction), on every
engine. The achieved restitution is sqrt(KE after / KE before), averaged over impacts whose
first touch falls at PHASES evenly spread points of a step (the drift depends on that phase).

    .venv/bin/python bench/restitution_at_step.py [--engines reference liggghts yade]
        [--materials steel_45Mn2 lead ...] [--out results/benchmarks/restitution_at_step.csv]
"""

from __future__ import annotations

import argparse
import math
import tempfile
from pathlib import Path

import pandas as pd
import yaml

from damper_analysis.engines import get_engine
from damper_analysis.model.derived import stable_derived
from damper_analysis.model.packaged import config_path
from damper_analysis.model.scene import load_scene
from damper_analysis.model.softening import KEY as SOFTENING
from damper_analysis.model.softening import softened

MATERIALS = ["steel_45Mn2", "ceramic", "lead", "polyacrylic_resin"]


def nested(dotted: dict) -> dict:
    """{'a.b': 1} -> {'a': {'b': 1}}."""
    out: dict = {}
    for key, value in dotted.items():
        d = out
        *head, last = key.split(".")
        for k in head:
            d = d.setdefault(k, {})
        d[last] = value
    return out


def run_setting(material: str) -> tuple[float, float, float, dict]:
    """(dt, impact speed, the scene's wall restitution, softening) of the baseline with this
    material under the pipeline's overrides."""
    cfg = yaml.safe_load(config_path("config.yaml").read_text())
    over = dict(cfg.get("overrides") or {})
    scale = over.pop(SOFTENING, None)
    over["particles.material"] = material
    base = load_scene(config_path("scenes", "baseline.yaml"), nested(over))
    if scale is not None:
        base = softened(base, scale)
    d = stable_derived(base)
    e = base.achieved_restitution.particle_wall
    return d.timestep, d.max_impact_speed, e, {SOFTENING: scale}


PHASES = 4  # impacts per setting, their first touch spread evenly over one step


def impact_restitution(engine: str, material: str, dt: float, speed: float, scale: float | None, phase: float) -> float:
    """Achieved restitution of one impact whose first touch falls `phase` (0..1) into a step."""
    r = 0.002  # the single_drop sphere: 4 mm
    gap = (2 + phase) * speed * dt
    over = {
        "particles": {"material": material, "positions": [[0.0, 0.0, r + gap]], "velocities": [[0.0, 0.0, -speed]]},
        "effects": {"gravity": False},
        "numerics": {"timestep": dt, "timestep_fraction": None, "duration": 2e-4, "output_interval": 1e-5},
    }
    scene = load_scene(config_path("scenes", "single_drop.yaml"), over)
    if scale is not None:
        scene = softened(scene, scale)
    with tempfile.TemporaryDirectory() as tmp:
        table = get_engine(engine).run(scene, Path(tmp)).table
    return math.sqrt(table.e_part_kin.iloc[-1] / table.e_part_kin.iloc[0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engines", nargs="+", default=["reference", "liggghts", "yade"])
    ap.add_argument("--materials", nargs="+", default=MATERIALS)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    rows = []
    for material in args.materials:
        dt, speed, e, soft = run_setting(material)
        for engine in args.engines:
            each = [impact_restitution(engine, material, dt, speed, soft[SOFTENING], k / PHASES) for k in range(PHASES)]
            achieved = sum(each) / PHASES
            rows.append(
                dict(material=material, engine=engine, dt=dt, impact_speed=speed, e_input=e, e_achieved=achieved)
            )
            rows[-1]["drift_percent"] = 100 * (achieved / e - 1)
            rows[-1]["phase_spread_percent"] = 100 * (max(each) - min(each)) / e
            print(pd.DataFrame([rows[-1]]).to_string(index=False, header=len(rows) == 1), flush=True)
    table = pd.DataFrame(rows)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        table.to_csv(args.out, index=False)


if __name__ == "__main__":
    main()
