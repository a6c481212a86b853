"""Bit-identity of the reference solver across a code change: the same scenes, before and after.

    nice .venv/bin/python bench/trace_identity.py --write before.npz      # on the old code
    nice .venv/bin/python bench/trace_identity.py --write after.npz       # on the new code
    .venv/bin/python bench/trace_identity.py --compare before.npz after.npz

Runs the project's baseline (70 steel spheres settling, then released in the free box on its
spring, friction and damper on) and the test scenes' combinations of effects (friction,
rolling, gravity, damper, fixed / free / harmonic box, a driven box, unequal spheres and
materials, a denser bed), each on one and on two threads, and keeps every trace column and
the spheres' final state. ``--compare`` says, per scene and array, whether the bits are the
same, and exits non-zero if any differ. ``--tree /path/to/old/tree`` (a folder holding an old ``reference_solver/``) runs that solver
instead of the installed one.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np


def scenes():
    """name -> (Problem factory taking threads)."""
    from reference_solver import Problem
    from reference_solver.scenes import STEEL, baseline_free_decay, lattice_positions

    # (as scenes.steel_spheres, written out: an old tree's scenes.py may not have it)
    def steel(n, box, threads, **kw):
        r = 2e-3
        base = dict(
            radius=np.full(n, r),
            density=np.full(n, STEEL["density"]),
            youngs=np.full(n, STEEL["youngs"]),
            poisson=np.full(n, STEEL["poisson"]),
            pos=lattice_positions(n, r, box),
            vel=np.zeros((n, 3)),
            omega=np.zeros((n, 3)),
            wall_youngs=STEEL["youngs"],
            wall_poisson=STEEL["poisson"],
            restitution_pp=0.5,
            restitution_pw=0.5,
            box_size=box,
            dt=2e-7,
            duration=1e-3,
            output_interval=1e-4,
            threads=threads,
        )
        base.update(kw)
        return Problem(**base)

    def harmonic_rolling(th):
        return steel(
            70, (0.04, 0.02, 0.02), th, restitution_pw=0.6, friction_pp=0.3, friction_pw=0.4, rolling_pp=0.02,
            rolling_pw=0.05, gravity=9.81, box_motion="harmonic", harmonic_amplitude=2e-3, harmonic_frequency=20.0,
            settle_time=0.004, duration=0.01, output_interval=1e-3,
        )  # fmt: skip

    def conservative(th):
        rng = np.random.default_rng(1)
        box = (0.04, 0.02, 0.02)
        return steel(
            40, box, th, pos=lattice_positions(40, 2e-3, box, seed=3, x_center=5e-3), vel=rng.normal(0, 0.3, (40, 3)),
            omega=rng.normal(0, 50.0, (40, 3)), restitution_pp=1.0, restitution_pw=1.0, box_motion="free",
            box_mass=0.1, box_stiffness=0.1 * (2 * math.pi * 10) ** 2, box_x0=5e-3, duration=0.005,
            output_interval=5e-4,
        )  # fmt: skip

    def driven(th):
        return baseline_free_decay(
            70, threads=th, settle_time=2e-3, duration=0.01, drive_force=0.5, drive_frequency=30.0, damper=None
        )

    def unequal(th):
        n, box = 60, (0.03, 0.02, 0.03)
        rng = np.random.default_rng(7)
        r = rng.uniform(1.2e-3, 2.0e-3, n)
        pos = lattice_positions(n, 2.0e-3, box, seed=5)
        return steel(
            n, box, th, radius=r, pos=pos, density=rng.uniform(2500, 8000, n), youngs=rng.uniform(7e10, 2.1e11, n),
            poisson=rng.uniform(0.2, 0.35, n), wall_youngs=7e10, wall_poisson=0.33, restitution_pp=0.7,
            restitution_pw=0.4, friction_pp=0.2, friction_pw=0.5, rolling_pp=0.01, rolling_pw=0.03, gravity=9.81,
            settle_time=3e-3, duration=3e-3, output_interval=3e-4,
        )  # fmt: skip

    def off(th):
        rng = np.random.default_rng(2)
        return steel(40, (0.04, 0.02, 0.02), th, vel=rng.normal(0, 0.5, (40, 3)), duration=3e-3, output_interval=3e-4)

    return {
        "baseline70": lambda th: baseline_free_decay(70, threads=th),
        "baseline70_rolling": lambda th: baseline_free_decay(70, threads=th, rolling=0.02, duration=0.02),
        # a dense bed of 700 (square layers 1 um apart, each in the hollows of the one below)
        "bed700": lambda th: baseline_free_decay(
            700, threads=th, settle_time=0.002, duration=0.002, lattice_gap=1e-6, stacking="fcc"
        ),
        "frictionless_damped": lambda th: baseline_free_decay(70, threads=th, friction=None, duration=0.02),
        "harmonic_rolling": harmonic_rolling,
        "conservative_free": conservative,
        "driven": driven,
        "unequal_materials": unequal,
        "effects_off": off,
    }


def run_all(only=None, threads=(1, 2), write=None):
    """Every scene (or those in `only`, in that order) on each thread count; with `write`,
    everything so far is saved after each run (a long set can be compared part way)."""
    from reference_solver import simulate

    out = {}
    table = scenes()
    names = only or list(table)
    for name in names:
        make = table[name]
        for th in threads:
            p = make(th)
            p.record_particles = True
            r = simulate(p)
            key = f"{name}/t{th}"
            for c, v in r.columns.items():
                out[f"{key}/col/{c}"] = np.asarray(v)
            for c, v in r.particles.items():  # the spheres' state at every row
                out[f"{key}/particles/{c}"] = np.asarray(v)
            print(f"{key}: {r.info['steps'] + r.info['settle_steps']} steps, "
                  f"{r.info['contacts_pp']} pp + {r.info['contacts_pw']} pw contacts at the end, "
                  f"{r.info['neighbour_builds']} list builds", flush=True)  # fmt: skip
            out[f"{key}/info/contacts"] = np.array([r.info["contacts_pp"], r.info["contacts_pw"]])
            out[f"{key}/info/builds"] = np.array([r.info["neighbour_builds"]])
            if write:
                np.savez(write, **out)
    return out


def compare(a_path, b_path):
    a, b = np.load(a_path), np.load(b_path)
    bad = 0
    runs = {"/".join(k.split("/")[:2]) for k in a.files} & {"/".join(k.split("/")[:2]) for k in b.files}
    print(f"runs in both: {len(runs)}; only in one: "
          f"{sorted({'/'.join(k.split('/')[:2]) for k in set(a.files) ^ set(b.files)})}")  # fmt: skip
    for k in sorted(k for k in set(a.files) | set(b.files) if "/".join(k.split("/")[:2]) in runs):
        if k not in a.files or k not in b.files:
            print(f"MISSING {k}: only in {'the first' if k in a.files else 'the second'}")
            bad += 1
            continue
        same = a[k].shape == b[k].shape and np.array_equal(a[k].view(np.uint8), b[k].view(np.uint8))
        if not same:
            d = np.max(np.abs(a[k] - b[k])) if a[k].shape == b[k].shape else float("nan")
            print(f"DIFFERS {k}: max |a - b| = {d:.3g}")
            bad += 1
    print(f"{sum(1 for k in a.files if '/'.join(k.split('/')[:2]) in runs)} arrays of {len(runs)} runs compared: "
          f"{bad} differ")  # fmt: skip
    return bad


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write", metavar="NPZ")
    ap.add_argument("--compare", nargs=2, metavar=("A", "B"))
    ap.add_argument("--only", nargs="*", help="scene names (default all)")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="thread counts (default 1 2)")
    ap.add_argument("--tree", help="a folder with the reference_solver/ to run (default: the installed one)")
    a = ap.parse_args(argv)
    if a.tree:  # before the editable install's finder, which would take precedence over sys.path
        sys.meta_path[:] = [f for f in sys.meta_path if not getattr(f, "__module__", "").startswith("__editable__")]
        sys.path.insert(0, a.tree)
    if a.compare:
        return 1 if compare(*a.compare) else 0
    if not a.write:
        ap.error("--write NPZ or --compare A B")
    import reference_solver

    print(f"reference_solver from {reference_solver.__file__}")
    run_all(a.only, a.threads, a.write)
    print(f"wrote {a.write}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
