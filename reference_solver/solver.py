"""Driver: allocate the state, pick the compiled kernel for the scene's effects, run the
settling stage and the released run, and write the energy trace."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numba
import numpy as np

from . import kernels as K
from .contact import ROLLING, TANGENTIAL
from .problem import Problem

MAX_INITIAL_OVERLAP = 0.05  # delta / r allowed at the start
# The energy-growth guard: a run stops once the energy outside the contacts exceeds E(0) +
# work input by more than this fraction of max(|E(0)|, |work input|) (see `simulate`);
# damper_analysis applies the same guard to every engine's trace (engines/base.py).
ENERGY_GROWTH_TOLERANCE = 0.01
# Verlet-list skin, as a fraction of the largest diameter (LIGGGHTS' neighbor skin).  It
# sets only the cost (more candidate pairs against fewer rebuilds), not the result: the
# list holds every pair that can touch before the next rebuild.
SKIN_FRACTION = 0.1
# numba's threading layer for the threaded build: OpenMP before TBB. A threaded step is four
# parallel regions (drift, pair pass, sphere pass, powers), and on the 2-core KVM machine a
# region costs ~4 us with OpenMP's spinning workers but ~150 us with TBB's, which sleep
# between regions (70 spheres, two threads: 25 against 650 us a step; 7,000 spheres: TBB
# left two threads 1.13-1.25x one, OpenMP 1.5-1.77x). Read when the first threaded kernel starts;
# NUMBA_THREADING_LAYER, if set, still wins.
numba.config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]


class InstabilityError(RuntimeError):
    """The run blew up: NaN/inf in the state, a particle outside the box, energy growth,
    or a contact count that only huge overlaps can produce."""


@dataclass
class Result:
    columns: dict
    info: dict
    particles: dict | None = None


def _max_contacts_per_row(radius: np.ndarray) -> int:
    """Capacity of the per-particle history rows (contacts with higher-index partners).

    Equal spheres touch at most 12 neighbours; a sphere of radius R touched by spheres of
    radius r has at most ~ 4 pi (R+r)^2 / (pi r^2) * 0.91 neighbours.  Twice that is
    headroom for the transient overlaps of a run; overflow is detected and reported.
    """
    q = float(np.max(radius) / np.min(radius))
    est = 4.0 * (q + 1.0) ** 2 * 0.91
    return int(min(256, max(16, math.ceil(1.5 * est))))


def _grid(box_size, cell_min):
    n = [max(1, int(L / cell_min)) for L in box_size]
    # guard the floor against L/cell_min landing just below an integer
    n = [k if L / k >= cell_min else max(1, k - 1) for k, L in zip(n, box_size)]
    return np.array(n, dtype=np.int64), np.array([L / k for L, k in zip(box_size, n)])


def simulate(p: Problem, progress=None) -> Result:
    """Run problem ``p``; ``progress(fraction)`` is called about every 1 % if given."""
    t_start = time.perf_counter()
    flags = p.flags
    n = p.n_particles
    dt = p.dt
    free = p.box_motion == "free"
    harmonic = p.box_motion == "harmonic"

    # ---------------------------------------------------------------- state
    pos = p.pos.copy()
    vel = p.vel.copy()
    omega = p.omega.copy()
    force = np.zeros((n, 3))
    torque = np.zeros((n, 3))
    radius = p.radius.copy()
    mass = p.mass
    inv_mass = 1.0 / mass
    inertia = 0.4 * mass * radius**2  # solid spheres (fix nve/sphere INERTIA 0.4)
    inv_inertia = 1.0 / inertia
    amat = (1.0 - p.poisson**2) / p.youngs
    bmat = 2.0 * (2.0 - p.poisson) * (1.0 + p.poisson) / p.youngs

    from .contact import effective_moduli
    from .restitution import beta_from_coefficient

    r_max = float(np.max(radius))
    skin = SKIN_FRACTION * 2.0 * r_max
    prm = K.Params(
        dt=dt,
        lx=p.box_size[0],
        ly=p.box_size[1],
        lz=p.box_size[2],
        gravity=p.gravity or 0.0,
        beta_pp=beta_from_coefficient(p.restitution_pp),
        beta_pw=beta_from_coefficient(p.restitution_pw),
        mu_pp=p.friction_pp or 0.0,
        mu_pw=p.friction_pw or 0.0,
        mur_pp=p.rolling_pp or 0.0,
        mur_pw=p.rolling_pw or 0.0,
        gamma_pp=p.tangential_damping_pp or 0.0,
        gamma_pw=p.tangential_damping_pw or 0.0,
        a_wall=(1.0 - p.wall_poisson**2) / p.wall_youngs,
        b_wall=2.0 * (2.0 - p.wall_poisson) * (1.0 + p.wall_poisson) / p.wall_youngs,
        box_mass=p.box_mass or 0.0,
        box_stiffness=p.box_stiffness or 0.0,
        box_damper=p.box_damper or 0.0,
        amplitude=p.harmonic_amplitude or 0.0,
        omega_h=2.0 * math.pi * (p.harmonic_frequency or 0.0),
        drive_force=p.drive_force or 0.0,
        omega_d=2.0 * math.pi * (p.drive_frequency or 0.0),
        skin=skin,
        damping=p.global_damping_coefficient or 0.0,
    )
    yeff_wall, geff_wall = effective_moduli(amat, prm.a_wall, bmat, prm.b_wall)  # (n,) each
    damped = p.global_damping != "off"
    nd = n if damped else 1  # the global damping's force and torque: one row when it is off
    bodies = K.Bodies(
        pos, vel, omega, force, torque, mass, inv_mass, inv_inertia, radius, amat, bmat, yeff_wall, geff_wall,
        np.zeros((nd, 3)), np.zeros((nd, 3)),
    )  # fmt: skip

    friction = flags["friction"]
    # the law's parts (contact.NORMAL, TANGENTIAL, ROLLING): what the scene's effects select
    law = dict(
        normal="hertz", tangential=p.tangential if friction else "off", rolling="cdt" if flags["rolling"] else "off"
    )
    history = TANGENTIAL[law["tangential"]].history
    tangential = TANGENTIAL[law["tangential"]].acts
    rolling = ROLLING[law["rolling"]].acts
    maxc = _max_contacts_per_row(radius)
    cap = max(1, n * maxc)  # pairs of the Verlet list
    nh = cap if history else 1  # no history part: no history is ever touched
    grid, cellsz = _grid(p.box_size, 2.0 * r_max + skin)
    ncell = int(np.prod(grid))
    nb = K.Neighbours(
        pi=np.zeros(cap, dtype=np.int64),
        pj=np.zeros(cap, dtype=np.int64),
        active=np.zeros(cap, dtype=np.int8),
        shear=np.zeros((nh, 3)),
        load=np.zeros((cap if p.threads > 1 else 1, K.NLOAD)),  # one thread adds into the spheres
        const=np.zeros((cap, K.NCONST)),
        adj_start=np.zeros(n + 1, dtype=np.int64),
        adj_mid=np.zeros(n, dtype=np.int64),
        adj=np.zeros(2 * cap, dtype=np.int64),
        adj_fill=np.zeros(n, dtype=np.int64),
        x_ref=np.zeros((n, 3)),
        old_pi=np.zeros(cap, dtype=np.int64),
        old_pj=np.zeros(cap, dtype=np.int64),
        old_shear=np.zeros((nh, 3)),
        meta=np.zeros(2, dtype=np.int64),
        grid=grid,
        cellsz=cellsz,
        cell_head=np.zeros(ncell + 1, dtype=np.int64),
        cell_fill=np.zeros(ncell, dtype=np.int64),
        cell_items=np.zeros(n, dtype=np.int64),
        pcell=np.zeros(n, dtype=np.int64),
    )
    walls = K.Walls(shear=np.zeros((n if history else 1, 6, 3)), active=np.zeros((n, 6), dtype=np.int8))
    nblk = min(K.NBLK, max(1, n // 32))  # blocks of >= 32 spheres

    def contacts(m):
        """Columns for m contacts; those of a law part that is off have one row."""
        mt, mr = (m if tangential else 1), (m if rolling else 1)
        return K.Contacts(
            count=np.zeros(nblk, dtype=np.int64),
            i=np.zeros(m, dtype=np.int64),
            j=np.zeros(m, dtype=np.int64),
            en=np.zeros((3, m)),
            fnd=np.zeros(m),
            cri=np.zeros(mt),
            crj=np.zeros(mt),
            fd=np.zeros((3, mt)),
            fs=np.zeros((3, mt)),
            rt=np.zeros((3, mr)),
        )

    pc, wc = contacts(cap), contacts(6 * n)  # a block's rows start at its first pair / 6 x its first sphere
    tallies = K.Tallies(
        acc=np.zeros(K.NACC),
        st=np.zeros(K.NST),
        plast=np.zeros(K.NPOW),
        pnow=np.zeros(K.NPOW),
        blk=np.zeros((nblk, K.NBS)),
        order=K.block_order(nblk),
    )
    acc, st = tallies.acc, tallies.st
    box = np.zeros(K.NBOX)

    threads = p.threads
    kern = K.make_stepper(
        flags["gravity"],
        law["tangential"],
        law["rolling"],
        flags["damper"],
        p.box_motion,
        parallel=threads > 1,
        drive=flags["drive"],
        normal=law["normal"],
        damping=p.global_damping,
    )
    if threads > 1:
        numba.set_num_threads(threads)

    # the global damping acts from the release: the settling stage (the box held) runs without
    # it, so a seed's settled bed is the same with and without it
    prm_held = prm._replace(damping=0.0)

    def do_setup(hold):
        kern.setup(hold, bodies, nb, walls, pc, wc, prm_held if hold else prm, box, tallies)

    def do_steps(k, hold):
        kern.run_steps(k, hold, bodies, nb, walls, pc, wc, prm_held if hold else prm, box, tallies)
        if st[K.S_OVERFLOW]:
            raise InstabilityError(
                f"at t={box[K.B_STEP] * dt:.6g} s: more than {cap} neighbour pairs ({maxc} a sphere); "
                f"only huge overlaps do that (dt={dt} too large?)"
            )

    def check_finite(stage):
        if not (
            np.isfinite(pos).all() and np.isfinite(vel).all() and np.isfinite(omega).all() and np.isfinite(box).all()
        ):
            bad = int(np.argmax(~(np.isfinite(pos).all(1) & np.isfinite(vel).all(1))))
            raise InstabilityError(
                f"NaN/inf in the state at t={box[K.B_STEP] * dt:.6g} s ({stage}), first bad "
                f"particle {bad}; the time step dt={dt} is probably too large"
            )

    Lx, Ly, Lz = p.box_size

    def outside_box():
        X = box[K.B_X]
        return (
            (pos[:, 0] <= X - Lx / 2)
            | (pos[:, 0] >= X + Lx / 2)
            | (pos[:, 1] <= -Ly / 2)
            | (pos[:, 1] >= Ly / 2)
            | (pos[:, 2] <= 0.0)
            | (pos[:, 2] >= Lz)
        )

    def check_escape(stage):
        out = outside_box()
        if out.any():
            i = int(np.argmax(out))
            raise InstabilityError(
                f"escape at t={box[K.B_STEP] * dt:.6g} s ({stage}): {int(out.sum())} particle(s) "
                f"outside the box, e.g. particle {i} at {pos[i].tolist()} with box X={box[K.B_X]:.6g}"
            )

    # ---------------------------------------------------------------- compile / load
    t_c0 = time.perf_counter()
    box[K.B_X] = p.box_x0
    do_setup(p.settle_time is not None)
    if st[K.S_MAXOV] > MAX_INITIAL_OVERLAP:
        # a start with large overlaps releases their elastic energy as a blast; it is
        # always a set-up mistake (e.g. positions made for a box at another X)
        raise ValueError(
            f"pos: the initial positions overlap by up to {st[K.S_MAXOV]:.3g} of a radius "
            f"(particle-particle or particle-wall, box at X=box_x0={p.box_x0}); at most "
            f"{MAX_INITIAL_OVERLAP} is allowed"
        )
    do_steps(0, True)  # triggers compilation (or the disk-cache load) of run_steps
    compile_seconds = time.perf_counter() - t_c0

    n_settle = round(p.settle_time / dt) if p.settle_time is not None else 0
    n_run = round(p.duration / dt)
    n_out = max(1, round(p.output_interval / dt))
    total = n_settle + n_run
    chunk = max(1, total // 100)
    done = 0

    last_reported = -total

    def report():
        # about every 1 % of all steps (settling included), and at the end
        nonlocal last_reported
        if progress is not None and (done - last_reported >= chunk or done == total):
            last_reported = done
            progress(min(1.0, done / total))

    def advance(n_steps, hold, stage):
        """The one stepping loop (settling and run): n_steps in chunks of about 1 % of
        all steps, the state checked and progress reported between chunks."""
        nonlocal done
        k = 0
        while k < n_steps:
            m = min(chunk, n_steps - k)
            do_steps(m, hold)
            k += m
            done += m
            check_finite(stage)
            check_escape(stage)
            report()

    # ---------------------------------------------------------------- settling stage
    settle_max_ov = 0.0
    t_s0 = time.perf_counter()
    if n_settle:
        advance(n_settle, True, "settling")
        settle_max_ov = float(st[K.S_MAXOV])

    # ---------------------------------------------------------------- release
    box[K.B_STEP] = 0.0
    if free:
        box[K.B_X] = p.box_x0
        box[K.B_V] = p.box_v0
    elif harmonic:
        box[K.B_X] = 0.0
        box[K.B_V] = prm.amplitude * prm.omega_h
    else:
        box[K.B_X] = p.box_x0
        box[K.B_V] = 0.0
    box[K.B_VH] = box[K.B_V]
    acc[:] = 0.0
    st[K.S_MAXOV] = 0.0
    st[K.S_MAXFN] = 0.0
    do_setup(False)  # forces at t = 0 with the release velocities (as a LIGGGHTS run)
    et0_pp, et0_pw = float(st[K.S_ET_PP]), float(st[K.S_ET_PW])

    g = p.gravity or 0.0
    M = p.box_mass or 0.0
    kbox = p.box_stiffness or 0.0
    rows: dict[str, list] = {}
    parts = {"pos": [], "vel": [], "omega": []} if p.record_particles else None
    run_max_ov = 0.0
    run_max_fn = 0.0
    e0 = None

    def record():
        nonlocal run_max_ov, run_max_fn, e0
        check_finite("output")
        check_escape("output")
        col = {}
        col["t"] = box[K.B_STEP] * dt
        col["box_x"] = box[K.B_X]
        col["box_v"] = box[K.B_V]
        col["f_particles"] = box[K.B_REACT]  # x force of the particles on the walls (last force pass)
        if free:
            col["e_box_kin"] = 0.5 * M * box[K.B_V] ** 2
            col["e_spring"] = 0.5 * kbox * box[K.B_X] ** 2
        col["e_part_kin"] = 0.5 * float(np.sum(mass * np.einsum("ij,ij->i", vel, vel)))
        col["e_part_rot"] = 0.5 * float(np.sum(inertia * np.einsum("ij,ij->i", omega, omega)))
        if flags["gravity"]:
            col["e_part_pot"] = float(np.sum(mass * g * pos[:, 2]))
        et_pp, et_pw = float(st[K.S_ET_PP]), float(st[K.S_ET_PW])
        col["e_contact"] = float(st[K.S_EN]) + et_pp + et_pw
        if flags["damper"]:
            col["e_diss_damper"] = acc[K.A_DAMPER]
        col["e_diss_normal"] = acc[K.C_NDAMP_PP] + acc[K.C_NDAMP_PW]
        pp = acc[K.C_NDAMP_PP]
        pw = acc[K.C_NDAMP_PW]
        if friction and not TANGENTIAL[law["tangential"]].spring:
            # no spring: the Coulomb branch's work is the friction; a viscous branch (eq. 4)
            # is the dashpot's; nothing is stored, nothing is history
            if law["tangential"] == "viscous_coulomb":
                col["e_diss_tangential"] = acc[K.C_TDAMP_PP] + acc[K.C_TDAMP_PW]
            col["e_diss_friction"] = acc[K.C_TSPR_PP] + acc[K.C_TSPR_PW]
            pp += acc[K.C_TDAMP_PP] + acc[K.C_TSPR_PP]
            pw += acc[K.C_TDAMP_PW] + acc[K.C_TSPR_PW]
        elif friction:
            col["e_diss_tangential"] = acc[K.C_TDAMP_PP] + acc[K.C_TDAMP_PW]
            col["e_diss_friction"] = acc[K.A_SLIP_PP] + acc[K.A_SLIP_PW]
            # work the tangential springs took from the bodies, less what they store now and
            # what Coulomb slip removed: the non-conservative rest of the history model
            spr_pp = acc[K.C_TSPR_PP] - (et_pp - et0_pp)
            spr_pw = acc[K.C_TSPR_PW] - (et_pw - et0_pw)
            col["e_diss_history"] = (spr_pp - acc[K.A_SLIP_PP]) + (spr_pw - acc[K.A_SLIP_PW])
            pp += acc[K.C_TDAMP_PP] + spr_pp
            pw += acc[K.C_TDAMP_PW] + spr_pw
        if flags["rolling"]:
            col["e_diss_rolling"] = acc[K.C_ROLL_PP] + acc[K.C_ROLL_PW]
            pp += acc[K.C_ROLL_PP]
            pw += acc[K.C_ROLL_PW]
        col["e_diss_pp"] = pp
        col["e_diss_pw"] = pw
        col["e_diss_total"] = pp + pw + (acc[K.A_DAMPER] if flags["damper"] else 0.0)
        if damped:
            col["e_diss_global_damping"] = acc[K.A_GDAMP]
            col["e_diss_total"] += acc[K.A_GDAMP]
        if harmonic or flags["drive"]:
            col["e_input"] = acc[K.A_INPUT]
        col["max_overlap_ratio"] = float(st[K.S_MAXOV])
        run_max_ov = max(run_max_ov, float(st[K.S_MAXOV]))
        run_max_fn = max(run_max_fn, float(st[K.S_MAXFN]))
        st[K.S_MAXOV] = 0.0
        for key, v in col.items():
            rows.setdefault(key, []).append(float(v))
        if parts is not None:
            parts["pos"].append(pos.copy())
            parts["vel"].append(vel.copy())
            parts["omega"].append(omega.copy())
        # energy-growth guard: the energy outside the contacts (kinetic, rotational,
        # gravitational, box, spring) may never exceed E(0) + work input (+1 %,
        # ENERGY_GROWTH_TOLERANCE).  Not the
        # stored energy: a row sampled inside a contact holds velocity Verlet's O(dt^2)
        # energy error there, bounded by what the contact stores.
        e_mech = sum(
            col[k] for k in ("e_box_kin", "e_spring", "e_part_kin", "e_part_rot", "e_part_pot", "e_contact") if k in col
        )
        e_outside = e_mech - col["e_contact"]
        w_in = col.get("e_input", 0.0)
        if e0 is None:
            e0 = e_mech
        elif e_outside > e0 + w_in + ENERGY_GROWTH_TOLERANCE * max(abs(e0), abs(w_in)):
            raise InstabilityError(
                f"energy growth at t={col['t']:.6g} s: the energy outside the contacts, {e_outside:.6g} J, "
                f"exceeds E(0) + work input = {e0 + w_in:.6g} J by more than {ENERGY_GROWTH_TOLERANCE:.0%}; "
                f"dt={dt} is too large"
            )

    record()
    out_steps = list(range(n_out, n_run + 1, n_out))
    if not out_steps or out_steps[-1] != n_run:
        out_steps.append(n_run)
    t_r0 = time.perf_counter()
    c_r0 = time.process_time()
    k = 0
    for target in out_steps:
        advance(target - k, False, "run")
        k = target
        record()
    t_end = time.perf_counter()
    c_end = time.process_time()

    columns = {key: np.asarray(v) for key, v in rows.items()}
    stepping = t_end - t_s0
    info = {
        "steps": n_run,
        "settle_steps": n_settle,
        "wall_seconds": t_end - t_start,
        "compile_seconds": compile_seconds,
        "us_per_step": 1e6 * stepping / max(1, n_run + n_settle),
        "max_overlap_ratio": run_max_ov,
        "settle_max_overlap_ratio": settle_max_ov,
        "max_normal_force": run_max_fn,
        "n_particles": n,
        "escaped": 0,  # an escape raises InstabilityError, so a returned run has none
        "flags": flags,
        "dt": dt,
        "n_outputs": len(columns["t"]),
        "history_capacity": maxc if friction else 0,
        "neighbour_builds": int(nb.meta[1]),  # Verlet-list builds, settling included
        "threads": threads,
        "threading_layer": numba.threading_layer() if threads > 1 else None,  # see THREADING_LAYER_PRIORITY
        "run_seconds": t_end - t_r0,  # wall clock of the released run
        "run_cpu_seconds": c_end - c_r0,  # its CPU time (robust to a busy machine)
        "contacts_pp": int(st[K.S_NCONT_PP]),  # open contacts at the last step
        "contacts_pw": int(st[K.S_NCONT_PW]),
    }
    particles = {k: np.asarray(v) for k, v in parts.items()} if parts is not None else None
    return Result(columns=columns, info=info, particles=particles)
