"""Cost of the reference solver on the free-decay baseline scene, against the goals of
issue 13 (printed with the numbers they judge).

Steel 4 mm spheres (45Mn2), box scaled with n^(1/3) so the fill fraction stays at ~15 %
(40 x 20 x 20 mm for 70), M = 0.1 kg x n/70, f = 10 Hz, X0 = 5 mm, e = 0.5, mu = 0.3,
gravity, C = 0.5 N s/m x n/70, dt = 2e-7 s: see reference_solver.scenes.baseline_free_decay.

For each size: one untimed settling run, then, from the settled bed, --steps x
max(1, 7000/n) timed steps on each of --threads.  The bed: square layers with 1 um gaps,
each shifted by half a pitch so that a sphere sits in the hollow of the four below
(lattice_positions(stacking="fcc")), settled for --settle s under gravity: a dense bed
with about 2.5 open contacts per sphere (a coordination of about 5, as a random close
packing's 5-6; 7,000 spheres: 2.46 after 0.003 s, 2.64 after 0.01 s), five pairs per
sphere in the Verlet list.  (A simple cubic lattice settles into standing columns, one
contact per sphere: not the scene the goal names.)
Prints one table: microseconds per step and per particle-step (CPU time of the one-thread
run; elapsed time per thread count, which grows on a busy machine), open contacts per
particle, the process peak RSS; then the goals: us per particle-step at 7,000 (<= 0.06),
the two-thread speed-up (>= 1.7, elapsed time), the cost exponent from the smallest to the
largest size (<= 1.05).  The load average is printed: on a machine shared with other jobs
the thread speed-up measures the sharing, not the kernels.  Each timing is the fastest of
--repeat runs, the thread counts taken in turn in every round: on the 2-core KVM machine
the same run's time varies by up to 1.5x from minute to minute (the host's other guests),
so one run each would compare the host's moments, not the thread counts.

LIGGGHTS on the same bed (--liggghts, on by default): for each size the settled bed's
positions become an explicit-positions scene (baseline.yaml's steel 45Mn2, the same box, dt),
run through the package's LIGGGHTS deck (damper_analysis.engines.liggghts; one process, the
box held for --liggghts-settle s, then --steps steps after release, all of them timed by
LIGGGHTS' own Loop time, which includes the deck's energy computes as the reference's time
includes its tallies). A scene's explicit positions must not overlap, so the bed is first
spread by 3e-5 about the floor (gaps of ~0.1 um a contact); held for 2 ms, LIGGGHTS' bed
closes them again (7,000 spheres: 2.31 open contacts per sphere at the end, the reference's
2.23; held for 0.5 ms, 1.60, and 4-10 % cheaper than held 2-4 ms). The contacts per sphere are printed beside
the reference's, so that a different bed shows.  The goal of 0.06
us per particle-step was read from LIGGGHTS runs of spheres falling into a box (issue 13),
not from this bed: the row says what LIGGGHTS costs on the bed the goal is judged on.

    .venv/bin/python bench/bench_reference.py [--sizes 70 700 7000 10000] [--steps 1000]
                                              [--settle 0.003] [--threads 1 2] [--repeat 8]
                                              [--no-liggghts] [--liggghts-settle 0.002] [--no-parts]

--parts (on by default): where one serial step's time goes at the --thread-sizes (step_parts):
the pair pass, the walls, gather and kick, the power samples and the rest, and what a step
would cost without any pair pass.
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import shutil
import sys
import tempfile
from functools import partial
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from reference_solver import kernels, simulate
from reference_solver.scenes import baseline_free_decay

GOAL_US_PER_PARTICLE_STEP = 0.06  # at 7,000 spheres, one thread
GOAL_SPEEDUP_TWO_THREADS = 1.7
GOAL_EXPONENT = 1.05


def settled_bed(n: int, settle: float, dt: float) -> dict:
    """Positions, velocities and spins of the dense bed after `settle` s of settling (one
    step after release); see the module docstring."""
    p = baseline_free_decay(
        n,
        dt=dt,
        settle_time=settle,
        duration=dt,
        output_interval=dt,
        lattice_gap=1e-6,
        stacking="fcc",
        record_particles=True,
    )
    r = simulate(p)
    return {k: r.particles[k][-1] for k in ("pos", "vel", "omega")}


def timed(n: int, bed: dict, steps: int, dt: float, threads: int) -> dict:
    p = baseline_free_decay(
        n,
        dt=dt,
        settle_time=None,
        duration=steps * dt,
        output_interval=steps * dt,
        damper=0.5 * n / 70.0,
        threads=threads,
        **bed,
    )
    info = simulate(p).info
    return dict(
        cpu_us_step=1e6 * info["run_cpu_seconds"] / info["steps"],
        wall_us_step=1e6 * info["run_seconds"] / info["steps"],
        contacts=(info["contacts_pp"] + info["contacts_pw"]) / n,
        builds=info["neighbour_builds"],
        layer=info["threading_layer"],
    )


def liggghts_scene(n: int, bed: dict, steps: int, dt: float, settle: float):
    """The bed as an explicit-positions scene for the package's LIGGGHTS deck: the box and
    spheres of baseline_free_decay(n), dt fixed, the box held for `settle` s, then `steps`
    steps of free decay. The positions are spread by 3e-5 about the floor (a scene's
    explicit positions must not overlap; the settled bed overlaps by ~1e-8 m)."""
    from damper_analysis.model.packaged import config_path
    from damper_analysis.model.scene import load_scene

    p = baseline_free_decay(n, dt=dt)
    r = float(p.radius[0])
    size = np.array(p.box_size)
    centre = np.array([p.box_x0, 0.0, 0.0])
    lo = centre + np.array([-size[0] / 2, -size[1] / 2, 0.0]) + r
    hi = centre + np.array([size[0] / 2, size[1] / 2, size[2]]) - r
    pos = np.clip(centre + (bed["pos"] - centre) * (1.0 + 3e-5), lo + 1e-9, hi - 1e-9)
    override = {
        "container": {"inner_size": size.tolist(), "mass": p.box_mass, "stiffness": p.box_stiffness},
        "particles": {"count": None, "positions": pos.tolist()},
        "numerics": {
            "timestep": dt,
            "timestep_fraction": None,
            "settling_time": settle,
            "duration": steps * dt,
            "output_interval": steps * dt / 4,
        },
    }
    return load_scene(config_path("scenes", "baseline.yaml"), override)


def liggghts_timed(n: int, bed: dict, steps: int, dt: float, settle: float) -> dict:
    """LIGGGHTS' Loop time per step of the run after release on the bed, and its open
    contacts per sphere at the end (the entries of the last step in its contact dumps)."""
    from damper_analysis.engines.liggghts.adapter import LiggghtsEngine
    from damper_analysis.engines.liggghts.deck import CONTACTS_LAST
    from damper_analysis.engines.liggghts.reader import read_local_dump

    with tempfile.TemporaryDirectory(prefix="bench_reference_liggghts_") as tmp:
        meta = LiggghtsEngine().run(liggghts_scene(n, bed, steps, dt, settle), Path(tmp)).meta
        contacts = 0
        for every, last in CONTACTS_LAST.items():  # the last step has its own file when off the row grid
            dumps = {**read_local_dump(Path(tmp) / last), **read_local_dump(Path(tmp) / every)}
            contacts += len(dumps[max(dumps)])
    return dict(us_step=float(meta["us_per_step"]), contacts=contacts / n)


def step_parts(n: int, bed: dict, dt: float, calls: int, repeat: int) -> dict:
    """Where one serial step's time goes, in us: the whole step, the force pass (its pair
    pass, and the rest: walls, gather, kick), the power samples of the tallies, and what is
    left (drift, box, block sums). The kernels and structures are caught from the solver's
    own run (make_stepper wrapped for its length), CPU time as the table's first column. The step is timed as `calls` steps in
    one call; each part is called `calls` times from Python, less the cost of a call that
    does nothing (run_steps of 0 steps: numba unboxing the structures, ~20-100 us, more
    than a small bed's step). Fastest of `repeat` rounds. The force pass is called without
    the kick (dth = 0) so that the bed stays as it is; the pairs are left out by setting
    the list's length to 0 for the call."""
    import time

    caught: dict = {}
    make = kernels.make_stepper

    def catching(*flags, **kw):
        kern = make(*flags, **kw)

        def run_steps(nsteps, *state):
            caught["kern"], caught["state"] = kern, state
            return kern.run_steps(nsteps, *state)

        return kern._replace(run_steps=run_steps)

    kernels.make_stepper = catching
    try:
        timed(n, bed, 10, dt, 1)
    finally:
        kernels.make_stepper = make
    kern = caught["kern"]
    hold, bodies, nb, walls, prm, box, tallies = caught["state"]
    npair = int(nb.meta[0])

    def no_pairs():
        nb.meta[0] = 0
        kern.forces(dt, 0.0, hold, bodies, nb, walls, prm, box, tallies)
        nb.meta[0] = npair

    calls_of = {
        "call": lambda: kern.run_steps(0, hold, bodies, nb, walls, prm, box, tallies),
        "forces": lambda: kern.forces(dt, 0.0, hold, bodies, nb, walls, prm, box, tallies),
        "forces without pairs": no_pairs,
        "powers": lambda: kern.sample_powers(hold, bodies, nb, prm, box, tallies, tallies.pnow),
    }
    for call in calls_of.values():  # compile the parts' own entry points untimed
        call()
    best = dict.fromkeys(calls_of, math.inf)
    best["step"] = math.inf
    for _ in range(repeat):
        t0 = time.process_time()
        kern.run_steps(calls, hold, bodies, nb, walls, prm, box, tallies)
        best["step"] = min(best["step"], 1e6 * (time.process_time() - t0) / calls)
        for name, call in calls_of.items():
            t0 = time.process_time()
            for _ in range(calls):
                call()
            best[name] = min(best[name], 1e6 * (time.process_time() - t0) / calls)
    for name in ("forces", "forces without pairs", "powers"):
        best[name] -= best["call"]
    return dict(best, pairs=npair, touching=int(np.count_nonzero(nb.active[:npair])))


def fastest(runs: dict, repeat: int) -> dict:
    """{name: result of runs[name]()} with each timing (the keys ending in "us_step") the
    fastest of `repeat` rounds, every round running the rows in turn (so that a slow spell
    of the host hits them alike)."""
    best: dict = {}
    for _ in range(repeat):
        for name, run in runs.items():
            r = run()
            if name not in best:
                best[name] = r
            else:
                for key in r:
                    if key.endswith("us_step"):
                        best[name][key] = min(best[name][key], r[key])
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[70, 700, 7000, 10000])
    ap.add_argument("--steps", type=int, default=1000, help="timed steps at 7,000 spheres and above (x 7,000/n below)")
    ap.add_argument("--settle", type=float, default=0.003, help="untimed settling time (s)")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument(
        "--thread-sizes", type=int, nargs="+", default=[7000], help="sizes also timed on the further thread counts"
    )
    ap.add_argument("--dt", type=float, default=2e-7)
    ap.add_argument("--repeat", type=int, default=8, help="rounds; each time is the fastest round's")
    ap.add_argument(
        "--liggghts",
        action=argparse.BooleanOptionalAction,
        default=bool(shutil.which("liggghts")),
        help="also time LIGGGHTS on each bed (default: when liggghts is installed)",
    )
    ap.add_argument("--liggghts-settle", type=float, default=0.002, help="LIGGGHTS' held settling on the bed (s)")
    ap.add_argument(
        "--parts",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="print where a serial step's time goes at the --thread-sizes",
    )
    a = ap.parse_args(argv)
    for th in a.threads:  # compile (or load the cached kernels) untimed
        timed(10, settled_bed(10, 10 * a.dt, a.dt), 10, a.dt, th)
    print(
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; timed steps {a.steps} x max(1, 7000/n)",
        flush=True,
    )
    head = f"{'particles':>9} {'us/step':>9} {'us/(particle step)':>19} {'contacts/particle':>18}"
    head += "".join(f" {f'wall us/step {th}t':>17}" for th in a.threads)
    if a.liggghts:
        head += f" {'LIGGGHTS us/(particle step)':>27} {'its contacts/particle':>21} {'LIGGGHTS/reference':>18}"
    print(head + f" {'peak RSS MB':>12}", flush=True)
    rows = []
    all_runs = []
    beds = {}
    for n in a.sizes:
        bed = beds[n] = settled_bed(n, a.settle, a.dt)
        # at least --steps x 7,000 / n steps, so that the driver's checks between chunks
        # (1 % of the steps each) stay a small part of the timed steps of a small bed
        steps = max(a.steps, a.steps * 7000 // n)
        counts = [th for th in a.threads if th == a.threads[0] or n in a.thread_sizes]
        jobs = {th: partial(timed, n, bed, steps, a.dt, th) for th in counts}
        if a.liggghts:
            jobs["liggghts"] = partial(liggghts_timed, n, bed, steps, a.dt, a.liggghts_settle)
        runs = fastest(jobs, a.repeat)
        lig = runs.pop("liggghts", None)
        all_runs.append(runs)
        one = runs[a.threads[0]]
        row = dict(
            n=n,
            us_step=one["cpu_us_step"],
            contacts=one["contacts"],
            wall={t: runs[t]["wall_us_step"] if t in runs else math.nan for t in a.threads},
            liggghts=lig,
        )
        rows.append(row)
        line = f"{n:>9} {row['us_step']:>9.1f} {row['us_step'] / n:>19.4f} {row['contacts']:>18.2f}"
        line += "".join(f" {row['wall'][th]:>17.1f}" for th in a.threads)
        if lig:
            line += f" {lig['us_step'] / n:>27.4f} {lig['contacts']:>21.2f} {lig['us_step'] / row['us_step']:>17.2f}x"
        print(line + f" {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:>12.0f}", flush=True)
    print(
        f"(us columns: CPU time of the {a.threads[0]}-thread run; wall: elapsed time per thread count; "
        f"fastest of {a.repeat} rounds" + ("; LIGGGHTS: its Loop time, one process)" if a.liggghts else ")")
    )
    if a.parts:
        print("where one serial step's time goes (us; fastest of the rounds, 100 calls each, less a call's cost):")
        for n in a.thread_sizes:
            if n not in a.sizes:
                continue
            q = step_parts(n, beds[n], a.dt, 100, a.repeat)
            pair = q["forces"] - q["forces without pairs"]
            rest = q["step"] - q["forces"] - q["powers"]
            print(
                f"  {n} spheres: step {q['step']:.0f} = pair pass {pair:.0f} ({q['touching']} touching of "
                f"{q['pairs']} listed pairs: {1e3 * pair / q['touching']:.0f} ns per touching pair) "
                f"+ walls, gather and kick {q['forces without pairs']:.0f} + power samples {q['powers']:.0f} "
                f"+ drift and the rest {rest:.0f}"
            )
            print(
                f"  without any pair pass: {(q['step'] - pair) / n:.4f} us per particle-step "
                f"(goal <= {GOAL_US_PER_PARTICLE_STEP} with the pairs)"
            )
    layers = {r["layer"] for runs_n in all_runs for r in runs_n.values() if r["layer"]}
    if layers:
        print(f"numba threading layer of the threaded runs: {', '.join(sorted(layers))}")
    by_n = {r["n"]: r for r in rows}
    if 7000 in by_n:
        v = by_n[7000]["us_step"] / 7000
        print(f"goal: 7,000 spheres, one thread: {v:.4f} us per particle-step (goal <= {GOAL_US_PER_PARTICLE_STEP})")
        lig7 = by_n[7000]["liggghts"]
        if lig7:
            print(
                f"      LIGGGHTS on the same bed: {lig7['us_step'] / 7000:.4f} us per particle-step, "
                f"{lig7['us_step'] / by_n[7000]['us_step']:.2f}x the reference's time"
            )
    if 1 in a.threads and 2 in a.threads:
        for r in rows:
            if r["n"] not in a.thread_sizes:
                continue
            s = r["wall"][1] / r["wall"][2]
            print(f"goal: two threads at {r['n']}: {s:.2f}x one thread, elapsed (goal >= {GOAL_SPEEDUP_TWO_THREADS})")
    if len(rows) >= 2:
        lo, hi = rows[0], rows[-1]
        k = math.log(hi["us_step"] / lo["us_step"]) / math.log(hi["n"] / lo["n"])
        print(f"goal: cost exponent from {lo['n']} to {hi['n']} spheres: {k:.3f} (goal <= {GOAL_EXPONENT})")
        if lo["liggghts"] and hi["liggghts"]:
            kl = math.log(hi["liggghts"]["us_step"] / lo["liggghts"]["us_step"]) / math.log(hi["n"] / lo["n"])
            print(f"      LIGGGHTS' on the same beds: {kl:.3f}")
    print(f"load average {os.getloadavg()[0]:.2f} at the end", flush=True)
    return rows


if __name__ == "__main__":
    main()
