"""One study case on two engines, varied one numerical choice at a time: where does a
disagreement come from?

The particle dissipation (total less the damper's, fraction of E0) over a short run of a
resolved study scene (a run directory's `run_scene.yaml`, the seed set per run), per
variant and packing seed, and the engine's paired relative difference to the reference
with its standard error over the seeds. Variants: the scene as resolved (`as_run`); its
step halved or quartered (`half_step`, `quarter_step`); the fill starting where it was
generated, without settling (`no_settling`); frictionless (`frictionless`).

    .venv/bin/python bench/case_ladder.py results/runs/material/resin/reference/seed1/run_scene.yaml \
        [--seeds 1 2 3] [--duration 0.21] [--engine liggghts] [--variants as_run half_step]

The measurement of docs/results/agreement/README.md ("resin") was made with it.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene
from damper_analysis.results.statistics import paired_interval

# Scene overrides of each variant (dotted keys); the step variants scale the scene's own
# step fraction by STEP_SCALE.
VARIANTS = {
    "as_run": {},
    "half_step": {},
    "quarter_step": {},
    "no_settling": {"effects.settling": False, "numerics.settling_time": None},
    "frictionless": {"effects.friction": False, "contact.friction": None},
}
STEP_SCALE = {"half_step": 0.5, "quarter_step": 0.25}


def overrides(variant: str, fraction: float, seed: int, duration: float) -> dict:
    """Scene overrides of one variant for one packing seed and run length (`fraction`: the
    scene's step as a fraction of the critical one)."""
    over = {"particles.seed": seed, "numerics.duration": duration, **VARIANTS[variant]}
    if variant in STEP_SCALE:
        over["numerics.timestep_fraction"] = fraction * STEP_SCALE[variant]
    return over


def particle_dissipation(engine: str, scene_path: Path, over: dict) -> float:
    """Energy the particles dissipated in the run (all tallies less the box damper's), of E0."""
    scene = load_scene(scene_path, over)
    with tempfile.TemporaryDirectory() as tmp:
        trace = get_engine(engine).run(scene, Path(tmp))
    t = trace.table
    damper = t.e_diss_damper.iloc[-1] if "e_diss_damper" in t else 0.0
    return float((t.e_diss_total.iloc[-1] - damper) / trace.mechanical_energy()[0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", type=Path, help="a resolved study scene (a run's run_scene.yaml)")
    ap.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    ap.add_argument("--duration", type=float, default=0.21, help="s after the release (0.21: 2 periods)")
    ap.add_argument("--engine", default="liggghts", help="the engine compared with the reference")
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    args = ap.parse_args()
    fraction = load_scene(args.scene).numerics.timestep_fraction
    for variant in args.variants:
        diffs = []
        for seed in args.seeds:
            over = overrides(variant, fraction, seed, args.duration)
            ref = particle_dissipation("reference", args.scene, over)
            other = particle_dissipation(args.engine, args.scene, over)
            diffs.append(other / ref - 1.0)
            print(
                f"{variant} seed {seed}: reference {ref:.5f}, {args.engine} {other:.5f} ({diffs[-1]:+.4f})", flush=True
            )
        if len(diffs) > 1:
            summary = paired_interval(diffs, [0.0] * len(diffs)).format(2, unit="%", scale=100)
        else:
            summary = f"{100 * diffs[0]:+.2f} % (one seed, no interval)"
        print(f"== {variant}: {args.engine} / reference - 1 = {summary}", flush=True)


if __name__ == "__main__":
    main()
