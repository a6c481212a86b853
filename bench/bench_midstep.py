"""What thinning YADE's mid-step samples saves, and what it costs in accuracy (docs/results/cost/).

YADE's second-order tallies add a mid-step term sampled by a Python pass over the contacts
(templates/yade/midstep.py.j2). In a settled bed that pass is the run's largest cost, so
the samples thin out once the box's energy is below `midstep_thin_below` of its release
energy. This runs one resolved study scene (a run directory's `run_scene.yaml`) on YADE
for its full duration with each threshold (0: never thin) and prints, side by side: CPU
seconds of the YADE process, mid-step samples, the balance residual at the end and its
largest magnitude (of E0), the decay time and the energy dissipated in 3 periods; then
the CPU ratio and the metric differences against the first threshold.

    .venv/bin/python bench/bench_midstep.py results/runs/material/steel/yade/seed1/run_scene.yaml \
        [--thin-below 0 0.05]
"""

from __future__ import annotations

import argparse
import resource
import tempfile
from pathlib import Path

import numpy as np

from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene
from damper_analysis.runner import case_metrics


def children_cpu() -> float:
    """CPU seconds of the finished child processes so far (YADE runs as one)."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def measured(scene_path: Path, thin_below: float) -> dict:
    scene = load_scene(scene_path)
    cpu = children_cpu()
    with tempfile.TemporaryDirectory(prefix="bench_midstep_") as tmp:
        trace = get_engine("yade").run(scene, Path(tmp), midstep_thin_below=thin_below)
    cpu = children_cpu() - cpu
    e0 = trace.mechanical_energy()[0]
    residual = trace.balance_residual() / e0
    m = case_metrics(scene, trace)
    return {
        "thin_below": thin_below,
        "cpu_s": cpu,
        "samples": trace.meta["midstep_samples"],
        "residual_end": float(residual[-1]),
        "residual_max": float(np.max(np.abs(residual))),
        "decay_time": m["decay_time"],
        "e_diss_3periods": m["e_diss_3periods"],
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", type=Path, help="a resolved study scene (a run's run_scene.yaml)")
    ap.add_argument("--thin-below", type=float, nargs="+", default=[0.0, 0.05], help="thresholds (0: never thin)")
    args = ap.parse_args(argv)
    rows = [measured(args.scene, f) for f in args.thin_below]
    print(f"YADE, {args.scene}: the mid-step samples by thinning threshold (fraction of the box's release energy)")
    print("thin_below   CPU s   samples  residual end  |residual| max  decay time s  E 3 periods J")
    for r in rows:
        print(
            f"{r['thin_below']:10g}  {r['cpu_s']:6.1f}  {r['samples']:8d}  {r['residual_end']:+12.2e}"
            f"  {r['residual_max']:14.2e}  {r['decay_time']:12.4f}  {r['e_diss_3periods']:13.6e}"
        )
    base = rows[0]
    for r in rows[1:]:
        print(
            f"thin_below {r['thin_below']:g} against {base['thin_below']:g}: CPU x{base['cpu_s'] / r['cpu_s']:.2f} less, "
            f"residual end {r['residual_end'] - base['residual_end']:+.1e} of E0, decay time "
            f"{r['decay_time'] - base['decay_time']:+.2e} s, E 3 periods "
            f"{(r['e_diss_3periods'] / base['e_diss_3periods'] - 1) * 100:+.4f} %"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
