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

    .venv/bin/python bench/bench_reference.py [--sizes 70 700 7000 10000] [--steps 1000]
                                              [--settle 0.003] [--threads 1 2] [--repeat 8]
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from reference_solver import simulate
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


def fastest(n: int, bed: dict, steps: int, dt: float, threads: list[int], repeat: int) -> dict:
    """{threads: timed(...)} with each time the fastest of `repeat` rounds, every round
    running the thread counts in turn (so that a slow spell of the host hits them alike)."""
    best: dict = {}
    for _ in range(repeat):
        for th in threads:
            r = timed(n, bed, steps, dt, th)
            if th not in best:
                best[th] = r
            else:
                for key in ("cpu_us_step", "wall_us_step"):
                    best[th][key] = min(best[th][key], r[key])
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
    a = ap.parse_args(argv)
    for th in a.threads:  # compile (or load the cached kernels) untimed
        timed(10, settled_bed(10, 10 * a.dt, a.dt), 10, a.dt, th)
    print(
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; timed steps {a.steps} x max(1, 7000/n)",
        flush=True,
    )
    head = f"{'particles':>9} {'us/step':>9} {'us/(particle step)':>19} {'contacts/particle':>18}"
    head += "".join(f" {f'wall us/step {th}t':>17}" for th in a.threads)
    print(head + f" {'peak RSS MB':>12}", flush=True)
    rows = []
    all_runs = []
    for n in a.sizes:
        bed = settled_bed(n, a.settle, a.dt)
        # at least --steps x 7,000 / n steps, so that the driver's checks between chunks
        # (1 % of the steps each) stay a small part of the timed steps of a small bed
        steps = max(a.steps, a.steps * 7000 // n)
        counts = [th for th in a.threads if th == a.threads[0] or n in a.thread_sizes]
        runs = fastest(n, bed, steps, a.dt, counts, a.repeat)
        all_runs.append(runs)
        one = runs[a.threads[0]]
        row = dict(
            n=n,
            us_step=one["cpu_us_step"],
            contacts=one["contacts"],
            wall={t: runs[t]["wall_us_step"] if t in runs else math.nan for t in a.threads},
        )
        rows.append(row)
        line = f"{n:>9} {row['us_step']:>9.1f} {row['us_step'] / n:>19.4f} {row['contacts']:>18.2f}"
        line += "".join(f" {row['wall'][th]:>17.1f}" for th in a.threads)
        print(line + f" {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:>12.0f}", flush=True)
    print(
        f"(us columns: CPU time of the {a.threads[0]}-thread run; wall: elapsed time per thread count; "
        f"fastest of {a.repeat} rounds)"
    )
    layers = {r["layer"] for runs_n in all_runs for r in runs_n.values() if r["layer"]}
    if layers:
        print(f"numba threading layer of the threaded runs: {', '.join(sorted(layers))}")
    by_n = {r["n"]: r for r in rows}
    if 7000 in by_n:
        v = by_n[7000]["us_step"] / 7000
        print(f"goal: 7,000 spheres, one thread: {v:.4f} us per particle-step (goal <= {GOAL_US_PER_PARTICLE_STEP})")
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
    print(f"load average {os.getloadavg()[0]:.2f} at the end", flush=True)
    return rows


if __name__ == "__main__":
    main()
