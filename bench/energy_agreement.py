"""The energy the damper dissipates in its first 3 periods, on every engine and many packing
seeds, at one numerical setting: are the engines shown equivalent within a target?

Each seed's packing is run on every engine (the same scene, the engine settles its own bed);
the engine's relative difference to the reference is paired by seed, and its 90 % paired
t-CI over the seeds is printed beside the target (inside it: equivalence shown by the two
one-sided tests at 5 %). The run stops a little after
the third period (3.5 periods of the box alone): the energy in 3 periods is all it reads.
The setting is a resolved scene of a pipeline run (e.g. the accuracy study's converged
one, `results/scenes/timestep/f010/seed1.yaml`); the seed is set per run.

    .venv/bin/python bench/energy_agreement.py results/scenes/timestep/f010/seed1.yaml
        [--seeds 1 2 ... 12] [--engines reference liggghts yade] [--target 0.005] [--csv out.csv]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import pandas as pd

from damper_analysis.engines import get_engine
from damper_analysis.model.derived import natural_frequency
from damper_analysis.model.scene import load_scene, required
from damper_analysis.results.metrics import compute_metrics
from damper_analysis.results.statistics import paired_interval


def run_length(path: Path, periods: float) -> float:
    """`periods` periods of the box alone of the resolved scene at `path`, s."""
    c = load_scene(path).container
    return periods / natural_frequency(required(c.stiffness, "container.stiffness"), required(c.mass, "container.mass"))


def energy_3periods(engine: str, scene) -> float:
    """Energy dissipated in the first 3 periods, J (the metrics' e_diss_3periods)."""
    with tempfile.TemporaryDirectory() as tmp:
        trace = get_engine(engine).run(scene, Path(tmp))
    return float(compute_metrics(trace)["e_diss_3periods"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene", type=Path, help="a resolved scene of the setting (a pipeline run's results/scenes/...)")
    ap.add_argument("--seeds", nargs="+", type=int, default=list(range(1, 13)))
    ap.add_argument("--engines", nargs="+", default=["reference", "liggghts", "yade"])
    ap.add_argument("--target", type=float, default=0.005, help="relative agreement sought")
    ap.add_argument(
        "--periods",
        type=float,
        default=3.5,
        help="run length, periods of the box alone (the fill lengthens the period ~6 %)",
    )
    ap.add_argument("--csv", type=Path, help="write the per-run energies here")
    args = ap.parse_args()
    duration = run_length(args.scene, args.periods)
    rows = []
    for seed in args.seeds:
        scene = load_scene(args.scene, {"particles.seed": seed, "numerics.duration": duration})
        for engine in args.engines:
            e = energy_3periods(engine, scene)
            rows.append({"seed": seed, "engine": engine, "e_diss_3periods": e})
            print(f"seed {seed} {engine}: {e:.6g} J", flush=True)
        if args.csv:
            pd.DataFrame(rows).to_csv(args.csv, index=False)
    table = pd.DataFrame(rows).pivot(index="seed", columns="engine", values="e_diss_3periods")
    if "reference" not in table:
        print("no reference runs here: nothing to pair with (the energies are printed above)")
        return
    print(f"\n{args.scene}: energy dissipated in the first 3 periods, relative to the reference (paired by seed)")
    for engine in args.engines:
        if engine == "reference":
            continue
        d = (table[engine] / table["reference"] - 1.0).dropna()
        if len(d) < 2:
            print(f"  {engine}: {100 * d.iloc[0]:+.3f} % on one seed: no interval", flush=True)
            continue
        # equivalence within the target (two one-sided tests at 5 %: the 90 % interval inside)
        iv = paired_interval(d.to_numpy(), [0.0] * len(d), level=0.90)
        inside = iv.inside(args.target)
        print(
            f"  {engine}: {iv.format(3, unit='%', scale=100)}; "
            f"{'inside' if inside else 'not inside'} +-{100 * args.target:.2f} %: "
            f"{'shown within the target' if inside else 'not shown within the target'}",
            flush=True,
        )


if __name__ == "__main__":
    main()
