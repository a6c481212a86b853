"""Cost of the reference solver on a settled bed, beside LIGGGHTS and LAMMPS on the same
bed, against the project's speed goals (printed with the numbers they judge).

Steel 4 mm spheres (45Mn2), box scaled with n^(1/3) so the fill fraction stays at ~15 %
(40 x 20 x 20 mm for 70), M = 0.1 kg x n/70, f = 10 Hz, X0 = 5 mm, e = 0.5, mu = 0.3,
gravity, C = 0.5 N s/m x n/70, dt = 2e-7 s: see reference_solver.scenes.baseline_free_decay.

For each size: one untimed settling run, then, from the settled bed, --steps x
max(1, 7000/n) timed steps on each of --threads.  The bed: square layers with 1 um gaps,
each shifted by half a pitch so that a sphere sits in the hollow of the four below
(lattice_positions(stacking="fcc")), settled for --settle s under gravity: a dense bed
with about 2.2-2.5 open contacts per sphere (a coordination of about 5, as a random close
packing's 5-6), five pairs per sphere in the Verlet list.  (A simple cubic lattice settles
into standing columns, one contact per sphere: not the scene the goals name.)
Prints one table: microseconds per step and per particle-step (CPU time of the one-thread
run; elapsed time per thread count, which grows on a busy machine), open contacts per
particle, the process peak RSS ("-": a thread count not timed at that size, see
--thread-sizes); then the goals side by side, each with its measured value: at 7,000
spheres us per particle-step (<= 0.12), LAMMPS gran/hertz/history's time over the
reference's (>= 1.5), all but the pair pass (<= 0.03 us per particle-step, --parts), the
two-thread speed-up (>= 1.7, elapsed time, at the --thread-sizes); at 70 spheres LIGGGHTS'
time over the reference's (bench_engines' goal of 5x, here on the settled bed).  The load
average is printed: on a machine shared with other jobs the thread speed-up measures the
sharing, not the kernels.  Each timing is the fastest of --repeat
runs, the rows taken in turn in every round: on the 2-core KVM machine the same run's time
varies by up to 1.5x from minute to minute (the host's other guests), so one run each
would compare the host's moments, not the rows.

LIGGGHTS on the same bed (--liggghts, on when `liggghts` is installed): for each size the
settled bed's positions become an explicit-positions scene (baseline.yaml's steel 45Mn2,
the same box, dt), run through the package's LIGGGHTS deck (damper_analysis.engines.liggghts;
one process, the box held for --liggghts-settle s, then --steps steps after release, all of
them timed, their CPU time as the reference's: the difference of two runs' process CPU
times, with --steps and twice as many (liggghts_timed); it includes the deck's energy
computes as the reference's time includes its tallies). A scene's explicit positions must not overlap, so
the bed is first spread by 3e-5 about the floor (gaps of ~0.1 um a contact); held for 2 ms,
LIGGGHTS' bed closes them again (7,000 spheres: 2.31 open contacts per sphere at the end,
the reference's 2.23; held for 0.5 ms, 1.60, and 4-10 % cheaper than held 2-4 ms).

LAMMPS on the same bed (--lammps, on when `lmp` is installed: Debian's package `lammps`,
which the project's set-up does not install; `apt-get install lammps`): the settled bed as
a LAMMPS data file (positions, velocities, spins), walls fixed at the box's rest position,
--lammps-settle untimed steps under LAMMPS' own law, then the timed steps, LAMMPS' Loop time
of one process: `pair_style gran/hertz/history` (its fastest Hertz style, the goal's
yardstick) and `pair_style granular` (hertz/material, Mindlin history tangential), walls by
`fix wall/gran` of the same law (lammps_input). The contacts per sphere of every engine are
printed beside the reference's, so that a different bed shows.

    .venv/bin/python bench/bench_reference.py [--sizes 70 700 7000 10000] [--steps 1000]
                                              [--settle 0.003] [--threads 1 2] [--repeat 8]
                                              [--thread-sizes 7000]
                                              [--no-liggghts] [--liggghts-settle 0.002]
                                              [--no-lammps] [--lammps-settle 2000] [--no-parts]

--parts (on by default): where one serial step's time goes at every size (step_parts, each
part in a compiled loop, CPU time): the pair pass, the walls (with the gather and the closing
kick), the power samples, the list builds (a build's cost times builds a step) and the rest
(half kick, drift, box, neighbour check, trapezoid), and what all but the pair pass costs
per particle-step.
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
from reference_solver.solver import SKIN_FRACTION

GOAL_US_PER_PARTICLE_STEP = 0.12  # at 7,000 spheres, one thread
GOAL_REST_US_PER_PARTICLE_STEP = 0.03  # the same, all but the pair pass
GOAL_SPEEDUP_TWO_THREADS = 1.7
GOAL_LAMMPS_RATIO = 1.5  # LAMMPS gran/hertz/history's time over the reference's, same bed
GOAL_LIGGGHTS_RATIO_70 = 5.0  # bench_engines.GOAL_RATIO's goal, here on the settled 70-sphere bed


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


def liggghts_scene(n: int, bed: dict, steps: int, dt: float, settle: float, rows_every: int | None = None):
    """The bed as an explicit-positions scene for the package's LIGGGHTS deck: the box and
    spheres of baseline_free_decay(n), dt fixed, the box held for `settle` s, then `steps`
    steps of free decay, a row every `rows_every` steps (default steps / 4). The positions are spread by 3e-5 about the floor (a scene's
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
            "output_interval": (rows_every or steps / 4) * dt,
        },
    }
    return load_scene(config_path("scenes", "baseline.yaml"), override)


def liggghts_timed(n: int, bed: dict, steps: int, dt: float, settle: float) -> dict:
    """LIGGGHTS' CPU time per step of the run after release on the bed (us_step), its Loop
    time per step as logged (wall_us_step), and its open contacts per sphere at the end (the
    entries of the last step in its contact dumps).

    LIGGGHTS 3.8 logs elapsed time only, which a loaded machine inflates against the
    reference's CPU time. So the deck runs twice, with `steps` and 2 x `steps` after the same
    hold, and the difference of the two processes' CPU times (the kernel's account of the
    child, user + system) is the CPU time of `steps` steps: start-up, hold and the reading of
    the deck cancel."""
    from damper_analysis.engines.liggghts.adapter import LiggghtsEngine
    from damper_analysis.engines.liggghts.deck import CONTACTS_LAST
    from damper_analysis.engines.liggghts.reader import read_local_dump

    def child_cpu() -> float:
        u = resource.getrusage(resource.RUSAGE_CHILDREN)
        return u.ru_utime + u.ru_stime

    cpu = {}
    for k in (1, 2):
        with tempfile.TemporaryDirectory(prefix="bench_reference_liggghts_") as tmp:
            c0 = child_cpu()
            # the rows of the `steps` run in both (the longer run's 4 rows a box period would be refused)
            scene = liggghts_scene(n, bed, k * steps, dt, settle, rows_every=steps / 4)
            meta = LiggghtsEngine().run(scene, Path(tmp)).meta
            cpu[k] = child_cpu() - c0
            if k == 1:
                loop_us = float(meta["us_per_step"])
                contacts = 0
                for every, last in CONTACTS_LAST.items():  # the last step has its own file when off the row grid
                    dumps = {**read_local_dump(Path(tmp) / last), **read_local_dump(Path(tmp) / every)}
                    contacts += len(dumps[max(dumps)])
    return dict(us_step=1e6 * (cpu[2] - cpu[1]) / steps, wall_us_step=loop_us, contacts=contacts / n)


LAMMPS = "lmp"  # Debian's `lammps` package (its GRANULAR package): apt-get install lammps
# LAMMPS' two styles timed beside the reference: its fastest Hertz style and its general one
LAMMPS_STYLES = ("gran/hertz/history", "granular")


def lammps_input(style: str, p, settle_steps: int, steps: int) -> str:
    """A LAMMPS deck for the bed in bed.data (written by lammps_timed): baseline_free_decay's
    steel spheres and box (walls fixed at the box's rest position), gravity, dt, the
    reference's skin and rebuild rule, fix nve/sphere; `settle_steps` untimed, then `steps`
    timed (LAMMPS' Loop time of the second run).

    gran/hertz/history: Fn = sqrt(Reff delta) (Kn delta - meff gamma_n vn), Ft likewise with
    the history spring Kt and gamma_t, Coulomb cap xmu: Kn = 4/3 Y*, Kt = 8 G* give the
    reference's stiffnesses; its dashpot grows as delta^(1/2), not the reference's delta^(1/4),
    so gamma_n is set to match the reference's at a typical overlap of the bed (5e-9 m), the
    cost being the question here, not the physics. granular: hertz/material with Tsuji's
    damping from the restitution, Mindlin's history tangential (the reference's law, but for
    the damping's form), the same walls."""
    from reference_solver.restitution import beta_from_coefficient

    E, nu = float(p.youngs[0]), float(p.poisson[0])
    e, mu = p.restitution_pp, p.friction_pp
    yeff = 1.0 / (2.0 * (1.0 - nu**2) / E)
    geff = 1.0 / (2.0 * 2.0 * (2.0 - nu) * (1.0 + nu) / E)
    r = float(p.radius[0])
    m = float(p.mass[0])
    reff, meff, delta = r / 2.0, m / 2.0, 5e-9
    beta = abs(beta_from_coefficient(e))
    gamma_n = 2.0 * math.sqrt(5.0 / 6.0) * beta * math.sqrt(2.0 * yeff / (meff * math.sqrt(reff * delta)))
    if style == "gran/hertz/history":
        pair = (
            f"pair_style gran/hertz/history {4 / 3 * yeff:.6e} {8 * geff:.6e} {gamma_n:.6e} {gamma_n / 2:.6e} {mu} 1\n"
        )
        pair += "pair_coeff * *\n"
        wall_law = f"hertz/history {4 / 3 * yeff:.6e} {8 * geff:.6e} {gamma_n:.6e} {gamma_n / 2:.6e} {mu} 1"
    elif style == "granular":
        law = f"hertz/material {E:.6e} {e} {nu} tangential mindlin NULL 1.0 {mu} damping tsuji"
        pair = f"pair_style granular\npair_coeff * * {law}\n"
        wall_law = f"granular {law}"
    else:
        raise ValueError(f"style={style!r}: must be one of {LAMMPS_STYLES}")
    lx, ly, lz = p.box_size
    x0 = p.box_x0
    walls = "".join(
        f"fix w{k} all wall/gran {wall_law} {plane} {lo:.9e} {hi:.9e}\n"
        for k, (plane, lo, hi) in enumerate(
            (("xplane", x0 - lx / 2, x0 + lx / 2), ("yplane", -ly / 2, ly / 2), ("zplane", 0.0, lz))
        )
    )
    return (
        "units si\natom_style sphere\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
        "read_data bed.data\n"
        f"{pair}"
        f"neighbor {SKIN_FRACTION * 2 * r:.6e} bin\nneigh_modify delay 0 every 1 check yes\n"
        f"{walls}"
        f"fix g all gravity {p.gravity} vector 0 0 -1\nfix i all nve/sphere\n"
        f"timestep {p.dt:.6e}\n"
        "compute ca all contact/atom\ncompute nc all reduce sum c_ca\n"
        f"thermo_style custom step atoms c_nc\nthermo {max(1, steps)}\n"
        f"run {settle_steps}\nrun {steps}\n"
        "write_dump all custom final.dump id x y z radius modify sort id\n"
    )


def lammps_timed(n: int, bed: dict, steps: int, dt: float, settle_steps: int, style: str) -> dict:
    """LAMMPS' Loop time per step of `steps` steps on the bed (after `settle_steps` untimed
    ones under its own law), and its open contacts per sphere at the end: pairs from compute
    contact/atom (each pair counted at both spheres), walls from the final positions."""
    import subprocess

    p = baseline_free_decay(n, dt=dt)
    with tempfile.TemporaryDirectory(prefix="bench_reference_lammps_") as tmp:
        d = Path(tmp)
        lx, ly, lz = p.box_size
        x0 = p.box_x0
        rad, rho = p.radius, p.density
        lines = [
            "bed of bench_reference.py\n",
            f"{n} atoms\n1 atom types\n",
            f"{x0 - lx / 2:.9e} {x0 + lx / 2:.9e} xlo xhi\n{-ly / 2:.9e} {ly / 2:.9e} ylo yhi\n0 {lz:.9e} zlo zhi\n",
            "\nAtoms # sphere\n\n",
            *(
                f"{k + 1} 1 {2 * rad[k]:.9e} {rho[k]:.9e} {x:.12e} {y:.12e} {z:.12e}\n"
                for k, (x, y, z) in enumerate(bed["pos"])
            ),
            "\nVelocities\n\n",
            *(
                f"{k + 1} {v[0]:.12e} {v[1]:.12e} {v[2]:.12e} {w[0]:.12e} {w[1]:.12e} {w[2]:.12e}\n"
                for k, (v, w) in enumerate(zip(bed["vel"], bed["omega"]))
            ),
        ]
        (d / "bed.data").write_text("".join(lines))
        (d / "in.bench").write_text(lammps_input(style, p, settle_steps, steps))
        out = subprocess.run(
            [LAMMPS, "-in", "in.bench", "-log", "log.lammps", "-screen", "none"], cwd=d, capture_output=True, text=True
        )
        log = (d / "log.lammps").read_text() if (d / "log.lammps").is_file() else ""
        if out.returncode != 0:
            raise RuntimeError(f"lammps ({style}) failed, rc {out.returncode}: {log[-2000:]}{out.stderr[-2000:]}")
        lines = log.splitlines()
        loops = [k for k, ln in enumerate(lines) if ln.startswith("Loop time of")]
        seconds = float(lines[loops[-1]].split()[3])
        # "97.6% CPU use with 1 MPI tasks x 1 OpenMP threads": its CPU time, as the reference's
        cpu_use = [ln for ln in lines[loops[-1] :] if "% CPU use with" in ln]
        cpu_seconds = seconds * float(cpu_use[0].split("%")[0]) / 100.0 if cpu_use else seconds
        # the thermo line at the end of the timed run: step atoms c_nc
        rows = [ln.split() for ln in log.splitlines() if ln.strip().split()[:1] == [str(settle_steps + steps)]]
        pair_contacts = float(rows[-1][2]) / 2.0
        final = np.loadtxt(d / "final.dump", skiprows=9)
        x, y, z, r = final[:, 1], final[:, 2], final[:, 3], final[:, 4]
        wall_contacts = sum(
            int(np.count_nonzero(dist < r))
            for dist in (x - (x0 - lx / 2), (x0 + lx / 2) - x, y + ly / 2, ly / 2 - y, z, lz - z)
        )
    return dict(
        us_step=1e6 * cpu_seconds / steps,
        wall_us_step=1e6 * seconds / steps,
        contacts=(pair_contacts + wall_contacts) / n,
    )


def in_loop(fn, arity: int):
    """A compiled loop that calls the compiled `fn` (arity arguments) `calls` times: a
    part's time without numba's unboxing of the structures at every call from Python
    (~20-100 us, more than a small bed's whole step)."""
    from numba import njit

    names = ", ".join(f"a{k}" for k in range(arity))
    scope = {"fn": fn}
    exec(f"def loop(calls, {names}):\n    for _ in range(calls):\n        fn({names})\n", scope)
    return njit(scope["loop"])


def step_parts(n: int, bed: dict, dt: float, repeat: int) -> dict:
    """Where one serial step's time goes, in us: the whole step (run_steps) and its parts,
    the pair pass, the walls (with the gather and the closing half kick), the power samples
    of the tallies and a neighbour-list build, each called in a compiled loop (in_loop), CPU
    time, fastest of `repeat` rounds; what is left is the half kick and drift, the box, the
    neighbour check and the trapezoid. The kernels and structures are caught from the
    solver's own run (make_stepper wrapped for its length). The parts are called with no
    history increment and the walls without the kick (dt_history = dth = 0), so that the
    bed stays as it is; each timing runs ~2e6 / n calls."""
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
    hold, bodies, nb, walls, pc, wc, prm, box, tallies = caught["state"]
    state = caught["state"]
    calls = max(100, 2_000_000 // n)
    parts = {
        "pair pass": (kern.pair_pass, (0.0, bodies, nb, pc, prm, tallies)),
        "walls": (kern.wall_pass, (0.0, 0.0, bodies, nb, walls, wc, prm, box, tallies)),
        "powers": (kern.sample_powers, (hold, bodies, nb, pc, wc, prm, box, tallies, tallies.pnow)),
        "build": (kern.neighbours, (bodies, nb, prm, box, tallies.st)),
    }
    loops = {name: (in_loop(fn, len(args)), args) for name, (fn, args) in parts.items()}
    for loop, args in loops.values():  # compile untimed
        loop(1, *args)
    best = dict.fromkeys(["step", *loops], math.inf)
    builds, stepped = 0, 0  # the steps' own list builds (not the timed builds' below)
    for _ in range(repeat):
        before = int(nb.meta[1])
        t0 = time.process_time()
        kern.run_steps(calls, *state)
        builds += int(nb.meta[1]) - before
        stepped += calls
        best["step"] = min(best["step"], 1e6 * (time.process_time() - t0) / calls)
        for name, (loop, args) in loops.items():
            m = max(1, calls // 20) if name == "build" else calls
            t0 = time.process_time()
            loop(m, *args)
            best[name] = min(best[name], 1e6 * (time.process_time() - t0) / m)
    return dict(
        best,
        builds_per_step=builds / stepped,
        pairs=int(nb.meta[0]),
        touching=int(pc.count.sum()),
        wall_contacts=int(wc.count.sum()),
        calls=calls,
    )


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
        "--thread-sizes",
        type=int,
        nargs="+",
        help="sizes also timed on the further thread counts (default: 7,000 if among --sizes, else the largest)",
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
        "--lammps",
        action=argparse.BooleanOptionalAction,
        default=bool(shutil.which(LAMMPS)),
        help=f"also time LAMMPS' {' and '.join(LAMMPS_STYLES)} on each bed (default: when lmp is installed; "
        "Debian's package `lammps`)",
    )
    ap.add_argument("--lammps-settle", type=int, default=2000, help="LAMMPS' untimed steps on the bed first")
    ap.add_argument(
        "--parts",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="print where a serial step's time goes at every size",
    )
    a = ap.parse_args(argv)
    if a.thread_sizes is None:  # a column of a thread count is timed at these sizes only ("-" elsewhere)
        a.thread_sizes = [7000] if 7000 in a.sizes else [max(a.sizes)]
    if not shutil.which(LAMMPS):
        print(f"LAMMPS rows: no `{LAMMPS}` here; they need Debian's package lammps (apt-get install lammps)")
        a.lammps = False
    for th in a.threads:  # compile (or load the cached kernels) untimed
        timed(10, settled_bed(10, 10 * a.dt, a.dt), 10, a.dt, th)
    print(
        f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; timed steps {a.steps} x max(1, 7000/n)",
        flush=True,
    )
    head = f"{'particles':>9} {'us/step':>9} {'us/(particle step)':>19} {'contacts/particle':>18}"
    head += "".join(f" {f'wall us/step {th}t':>17}" for th in a.threads)
    if a.liggghts:
        head += f" {'LIGGGHTS us/(particle step)':>27} {'its Loop time':>13} {'its contacts/particle':>21}"
        head += f" {'LIGGGHTS/reference':>18}"
    if a.lammps:
        for style in LAMMPS_STYLES:
            head += f" {f'LAMMPS {style} us/(p. step)':>36} {'its contacts/particle':>21} {'it/reference':>12}"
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
        if a.lammps:
            for style in LAMMPS_STYLES:
                jobs[style] = partial(lammps_timed, n, bed, steps, a.dt, a.lammps_settle, style)
        runs = fastest(jobs, a.repeat)
        lig = runs.pop("liggghts", None)
        lmp = {style: runs.pop(style) for style in LAMMPS_STYLES if style in runs}
        all_runs.append(runs)
        one = runs[a.threads[0]]
        row = dict(
            n=n,
            us_step=one["cpu_us_step"],
            contacts=one["contacts"],
            wall={t: runs[t]["wall_us_step"] for t in a.threads if t in runs},
            liggghts=lig,
            lammps=lmp,
        )
        rows.append(row)
        line = f"{n:>9} {row['us_step']:>9.1f} {row['us_step'] / n:>19.4f} {row['contacts']:>18.2f}"
        line += "".join(f" {row['wall'][th]:>17.1f}" if th in runs else f" {'-':>17}" for th in a.threads)
        if lig:
            line += f" {lig['us_step'] / n:>27.4f} {lig['wall_us_step'] / n:>13.4f} {lig['contacts']:>21.2f}"
            line += f" {lig['us_step'] / row['us_step']:>17.2f}x"
        for q in lmp.values():
            line += f" {q['us_step'] / n:>36.4f} {q['contacts']:>21.2f} {q['us_step'] / row['us_step']:>11.2f}x"
        print(line + f" {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:>12.0f}", flush=True)
    print(
        f"(us columns: CPU time of the {a.threads[0]}-thread run; wall: elapsed time per thread count; "
        f"fastest of {a.repeat} rounds"
        + ("; LIGGGHTS: CPU time, one process, two runs differenced; its Loop time: elapsed" if a.liggghts else "")
        + (
            f"; LAMMPS: the CPU time of its Loop time, one process, after {a.lammps_settle} untimed steps"
            if a.lammps
            else ""
        )
        + ")"
    )
    parts = {}
    if a.parts:
        print(
            "where one serial step's time goes (us; CPU time, fastest of the rounds, each part in a compiled loop; "
            "the rest: half kick, drift, box, neighbour check, trapezoid):"
        )
        for n in a.sizes:
            q = parts[n] = step_parts(n, beds[n], a.dt, a.repeat)
            pair = q["pair pass"]
            build = q["build"] * q["builds_per_step"]
            rest = q["step"] - pair - q["walls"] - q["powers"] - build
            print(
                f"  {n} spheres: step {q['step']:.2f} = pair pass {pair:.2f} ({q['touching']} touching of "
                f"{q['pairs']} listed pairs: {1e3 * pair / max(1, q['touching']):.0f} ns per touching pair, "
                f"{1e3 * pair / max(1, q['pairs']):.1f} per listed) "
                f"+ walls, gather and closing kick {q['walls']:.2f} ({q['wall_contacts']} wall contacts) "
                f"+ power samples {q['powers']:.2f} + list builds {build:.2f} ({q['build']:.0f} a build, "
                f"{q['builds_per_step']:.2g} a step) + the rest {rest:.2f}",
                flush=True,
            )
            print(
                f"  {n} spheres: all but the pair pass {(q['step'] - pair) / n:.4f} us per particle-step"
                + (f" (goal <= {GOAL_REST_US_PER_PARTICLE_STEP})" if n == 7000 else "")
                + f"; the pair pass and its power samples {(pair + q['powers']) / n:.4f}",
                flush=True,
            )
    layers = {r["layer"] for runs_n in all_runs for r in runs_n.values() if r["layer"]}
    if layers:
        print(f"numba threading layer of the threaded runs: {', '.join(sorted(layers))}")
    by_n = {r["n"]: r for r in rows}
    # the goals, side by side: (what, measured, goal, True if the goal is an upper bound)
    goals = []
    if 7000 in by_n:
        ref7 = by_n[7000]["us_step"]
        goals.append(("7,000 spheres, one thread: us per particle-step", ref7 / 7000, GOAL_US_PER_PARTICLE_STEP, True))
        q = by_n[7000]["lammps"].get("gran/hertz/history")
        if q:
            goals.append(
                ("LAMMPS gran/hertz/history's time / the reference's", q["us_step"] / ref7, GOAL_LAMMPS_RATIO, False)
            )
        if 7000 in parts:
            rest = (parts[7000]["step"] - parts[7000]["pair pass"]) / 7000
            goals.append(("all but the pair pass: us per particle-step", rest, GOAL_REST_US_PER_PARTICLE_STEP, True))
    for r in rows:
        if 1 in r["wall"] and 2 in r["wall"]:
            goals.append(
                (
                    f"{r['n']} spheres: two threads' speed-up (elapsed)",
                    r["wall"][1] / r["wall"][2],
                    GOAL_SPEEDUP_TWO_THREADS,
                    False,
                )
            )
    if 70 in by_n and by_n[70]["liggghts"]:
        goals.append(
            (
                "70 spheres: LIGGGHTS' time / the reference's (its deck, this bed)",
                by_n[70]["liggghts"]["us_step"] / by_n[70]["us_step"],
                GOAL_LIGGGHTS_RATIO_70,
                False,
            )
        )
    if goals:
        print(
            f"the goals (load average {os.getloadavg()[0]:.2f}; the thread speed-up is elapsed time, which the load shares):"
        )
        for what, value, goal, upper in goals:
            met = value <= goal if upper else value >= goal
            print(f"  {what:<66} {value:>8.4g}  goal {'<=' if upper else '>='} {goal:<5} {'met' if met else 'NOT met'}")
    if len(rows) >= 2:
        lo, hi = rows[0], rows[-1]
        k = math.log(hi["us_step"] / lo["us_step"]) / math.log(hi["n"] / lo["n"])
        print(f"cost exponent from {lo['n']} to {hi['n']} spheres: {k:.3f}")
        if lo["liggghts"] and hi["liggghts"]:
            kl = math.log(hi["liggghts"]["us_step"] / lo["liggghts"]["us_step"]) / math.log(hi["n"] / lo["n"])
            print(f"      LIGGGHTS' on the same beds: {kl:.3f}")
    print(f"load average {os.getloadavg()[0]:.2f} at the end", flush=True)
    return rows


if __name__ == "__main__":
    main()
