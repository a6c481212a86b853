"""Side-by-side cost of the engines on the baseline scene (70 steel 4 mm spheres), in
microseconds per time step of the run after release (no start-up, no settling).

    .venv/bin/python bench/bench_engines.py [--settling 0.05] [--duration 0.02] [--repeat 2]
                                            [--only NAME ...] [--mpi N]

Rows (BENCHES, name -> callable(scene, workdir) -> (us per step, dt, steps)):
- liggghts coupled: the real deck, box two-way coupled through the ghost atom;
- liggghts fixed mesh: the same deck with the mesh left in place (no fix move/mesh; the
  ghost still integrates its force), i.e. the cost of moving the mesh and its neighbour
  lists (results not physical: timing only);
- reference: the in-house numba DEM (its own timing of the released run, compile excluded);
- yade -j1 / -j2: bench/bench_yade.py `yade_us_per_step`, when YADE is installed. The timed
  run is all release phase, where the mid-step samples of YADE's tallies (a Python pass
  over the contacts every 3 steps, templates/yade/midstep.py.j2) cost most of a step:
  ~420 us a step at 70 spheres, where YADE's own step costs ~30.
Each row is run `--repeat` times, the rows in turn, and the fastest kept: the machine may be
shared, and the fastest run is the least disturbed one. LIGGGHTS' figure is its 'Loop time' of the
release run; the load average is printed so that a busy machine shows. Below the table:
each engine's cost relative to the reference, and the goal (the reference at least 5x
faster per step than LIGGGHTS' coupled deck).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))  # bench_yade beside this file

from damper_analysis.engines import get_engine
from damper_analysis.engines.liggghts.adapter import LiggghtsEngine
from damper_analysis.model.packaged import config_path
from damper_analysis.model.scene import Scene, load_scene

BASELINE = config_path("scenes", "baseline.yaml")

GOAL_RATIO = 5.0  # the reference at least 5x faster per step than LIGGGHTS' coupled deck
Result = tuple[float, float, int]  # us per step, dt (s), steps
Bench = Callable[[Scene, Path], Result]


def baseline_scene(settling: float = 0.05, duration: float = 0.02) -> Scene:
    """The baseline scene with a short settling stage and a short run after release."""
    return load_scene(BASELINE, {"numerics": {"settling_time": settling, "duration": duration}})


def liggghts(static_mesh: bool = False, mpi: int = 1) -> Bench:
    def bench(scene: Scene, workdir: Path) -> Result:
        meta = LiggghtsEngine().run(scene, workdir, static_mesh=static_mesh, mpi=mpi).meta
        return float(meta["us_per_step"]), meta["dt"], meta["steps"]

    return bench


def reference(scene: Scene, workdir: Path) -> Result:
    """The released run's elapsed time per step, as LIGGGHTS' Loop time of its release run
    (the solver's `us_per_step` also counts the settling, whose falling spheres are cheaper)."""
    meta = get_engine("reference").run(scene, workdir).meta
    info = meta["solver_info"]
    return 1e6 * float(info["run_seconds"]) / info["steps"], meta["dt"], meta["steps"]


def yade(threads: int) -> Bench:
    def bench(scene: Scene, workdir: Path) -> Result:
        from bench_yade import yade_run_meta

        meta = yade_run_meta(scene, threads, workdir)
        return float(meta["us_per_step"]), meta["dt"], meta["steps"]

    return bench


def benches(mpi: int | None = None) -> dict[str, Bench]:
    """name -> bench; add a row here (e.g. another engine or thread count)."""
    out: dict[str, Bench] = {
        "liggghts coupled": liggghts(),
        "liggghts fixed mesh": liggghts(static_mesh=True),
        "reference": reference,
    }
    if mpi and mpi > 1:
        out[f"liggghts coupled mpi {mpi}"] = liggghts(mpi=mpi)
    if shutil.which("yade"):
        out["yade -j1"] = yade(1)
        out["yade -j2"] = yade(2)
    return out


def measure(rows: dict[str, Bench], scene: Scene, repeat: int) -> dict[str, Result]:
    """The fastest of `repeat` runs of each row (each in a fresh directory), the rows taken
    in turn in every round: the host's slow spells (the same run varies by up to 1.5x from
    minute to minute on the 2-core KVM machine) then hit every row alike."""
    best: dict[str, Result] = {}
    for _ in range(repeat):
        for name, bench in rows.items():
            with tempfile.TemporaryDirectory(prefix="bench_engines_") as tmp:
                result = bench(scene, Path(tmp))
            if name not in best or result[0] < best[name][0]:
                best[name] = result
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--settling", type=float, default=0.05, help="settling time before the timed run, s")
    ap.add_argument("--duration", type=float, default=0.02, help="timed run after release, s")
    ap.add_argument("--repeat", type=int, default=2, help="runs per row; the fastest is kept")
    ap.add_argument("--only", nargs="+", help="run only these rows")
    ap.add_argument("--mpi", type=int, help="also time the coupled LIGGGHTS deck on N MPI processes")
    args = ap.parse_args(argv)
    scene = baseline_scene(args.settling, args.duration)
    rows = benches(args.mpi)
    if args.only:
        rows = {k: v for k, v in rows.items() if k in args.only}
    print(
        f"{scene.name}: {scene.particles.count} spheres, settling {args.settling} s, timed run {args.duration} s, "
        f"best of {args.repeat}; load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores"
    )
    print(f"{'engine':28s} {'dt (s)':>10s} {'steps':>8s} {'us/step':>9s}")
    measured: dict[str, float] = {}
    for name, (us, dt, steps) in measure(rows, scene, args.repeat).items():
        measured[name] = us
        print(f"{name:28s} {dt:10.3e} {steps:8d} {us:9.1f}", flush=True)
    if "reference" in measured:
        ref = measured["reference"]
        for name, us in measured.items():
            if name != "reference":
                print(f"{name} / reference: {us / ref:.2f}x")
        if "liggghts coupled" in measured:
            ratio = measured["liggghts coupled"] / ref
            print(
                f"goal: the reference {ratio:.2f}x faster per step than LIGGGHTS' coupled deck (goal >= {GOAL_RATIO})"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
