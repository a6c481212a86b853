"""The ladder of scenes from one contact up: where do the engines start to differ?

Each rung is a scene a little closer to the baseline: one sphere in the free box; the
baseline fill frictionless without gravity; frictionless with gravity; the baseline; and
the baseline on YADE with its spring/damper PyRunner every step (N = 1) instead of every
`sdof_every` steps. Every rung runs on every engine asked for, the same packing, for a
short duration; printed: per engine, the energy dissipated by each mechanism (fraction of
E0), the balance residual, and the box motion's rms difference from the reference's
(fraction of the initial amplitude).

    .venv/bin/python bench/engine_ladder.py [--duration 0.1] [--engines reference liggghts yade] [--rungs 2 3]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

from damper_analysis.engines import get_engine
from damper_analysis.model.packaged import config_path
from damper_analysis.model.scene import load_scene

FRICTIONLESS = {"effects": {"friction": False}, "contact": {"friction": None}}
RUNGS = {
    "one sphere in the box": ("one_particle_box", {}),
    "fill, frictionless, no gravity": (
        "baseline",
        {
            **FRICTIONLESS,
            "effects": {"friction": False, "gravity": False, "settling": False},
            "numerics": {"settling_time": None},
        },
    ),
    "fill, frictionless": ("baseline", FRICTIONLESS),
    "baseline": ("baseline", {}),
}


def merged(a: dict, b: dict) -> dict:
    out = dict(a)
    for k, v in b.items():
        out[k] = merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def run(engine: str, name: str, overrides: dict, **options) -> pd.DataFrame:
    scene = load_scene(config_path("scenes", f"{name}.yaml"), overrides)
    with tempfile.TemporaryDirectory() as tmp:
        trace = get_engine(engine).run(scene, Path(tmp), **options)
    t = trace.table
    e0 = trace.mechanical_energy()[0]
    row = {c: t[c].iloc[-1] / e0 for c in t.columns if c.startswith("e_diss") and c not in ("e_diss_pp", "e_diss_pw")}
    row["residual_max"] = float(np.max(np.abs(trace.balance_residual())) / e0)
    return pd.Series(row), t.box_x.to_numpy(), scene.container.excitation.initial_displacement or 1.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=0.1, help="s of decay per rung (settling as the scene's)")
    ap.add_argument("--settling", type=float, default=0.02, help="s of settling for the fill rungs")
    ap.add_argument("--engines", nargs="+", default=["reference", "liggghts", "yade"])
    ap.add_argument("--rungs", nargs="+", type=int, help="run only these rungs (1 = one sphere, ...; default all)")
    args = ap.parse_args()
    for k, (rung, (name, over)) in enumerate(RUNGS.items(), start=1):
        if args.rungs and k not in args.rungs:
            continue
        numerics = {"duration": args.duration}
        if name == "baseline" and "settling_time" not in over.get("numerics", {}):
            numerics["settling_time"] = args.settling
        over = merged(over, {"numerics": numerics})
        rows, boxes = {}, {}
        cases = [(e, {}) for e in args.engines]
        if name == "baseline" and "yade" in args.engines and rung == "baseline":
            cases.append(("yade", {"sdof_every": 1}))
        for engine, options in cases:
            label = engine + (" N=1" if options else "")
            rows[label], boxes[label], x0 = run(engine, name, over, **options)
        table = pd.DataFrame(rows).T
        if "reference" in boxes:
            ref = boxes["reference"]
            table["box_rms_vs_reference"] = [
                float(np.sqrt(np.mean((boxes[k][: len(ref)] - ref[: len(boxes[k])]) ** 2)) / x0) for k in table.index
            ]
        print(
            f"\n== {rung} ({name}, {args.duration} s)\n{table.to_string(float_format=lambda v: f'{v:.4g}')}", flush=True
        )


if __name__ == "__main__":
    main()
