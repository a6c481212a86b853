"""Energy bookkeeping, determinism, effect composition and input validation of the
reference solver."""

import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

from reference_solver import InstabilityError, simulate
from reference_solver import kernels as K
from reference_solver.scenes import STEEL, baseline_free_decay, lattice_positions, steel_spheres

STORED = ("e_box_kin", "e_spring", "e_part_kin", "e_part_rot", "e_part_pot", "e_contact")
MECHANISMS = (
    "e_diss_damper",
    "e_diss_normal",
    "e_diss_tangential",
    "e_diss_friction",
    "e_diss_history",
    "e_diss_rolling",
)


def e_mech(c):
    return sum(c[k] for k in STORED if k in c)


def balance_residual(c):
    """E_mech(t) + dissipated(t) - input(t) - E_mech(0): zero up to the integrator error."""
    em = e_mech(c)
    return em + c["e_diss_total"] - c.get("e_input", 0.0) - em[0]


steel_problem = steel_spheres  # n steel 4 mm spheres in a fixed box, e = 0.5, no other effect


# ----------------------------------------------------------------------- conservative
def test_conservative_free_box_keeps_its_energy():
    """40 spheres (e = 1, no friction, no damper, no gravity) with random velocities in the
    free box on its spring: velocity Verlet keeps E bounded at O(dt^2).  Measured drift
    1.2e-6 of E(0) over 1e5 steps; required < 1e-5."""
    rng = np.random.default_rng(1)
    n, box = 40, (0.04, 0.02, 0.02)
    M = 0.1
    p = steel_problem(
        n,
        box,
        pos=lattice_positions(n, 2e-3, box, seed=3, x_center=5e-3),
        vel=rng.normal(0.0, 0.3, (n, 3)),
        omega=rng.normal(0.0, 50.0, (n, 3)),
        restitution_pp=1.0,
        restitution_pw=1.0,
        box_motion="free",
        box_mass=M,
        box_stiffness=M * (2 * math.pi * 10) ** 2,
        box_x0=5e-3,
        dt=2e-7,
        duration=0.02,
        output_interval=1e-3,
    )
    res = simulate(p)
    c = res.columns
    assert res.info["steps"] == 100_000
    em = e_mech(c)
    assert np.max(np.abs(em - em[0])) < 1e-5 * em[0]
    assert np.all(c["e_diss_total"] == 0.0)  # e = 1: the dashpots are exactly zero
    # the particles did collide with each other and exchange energy with the box
    assert np.max(c["max_overlap_ratio"]) > 1e-4
    assert np.ptp(c["e_part_kin"]) > 1e-3 * em[0]
    for absent in ("e_diss_damper", "e_diss_tangential", "e_diss_friction", "e_diss_rolling", "e_part_pot", "e_input"):
        assert absent not in c


# ----------------------------------------------------------------------- the damped baseline
@pytest.fixture(scope="module")
def damped_runs():
    """The paper's baseline: 70 steel 4 mm spheres in a 40x20x20 mm box, M = 0.1 kg,
    f = 10 Hz, X0 = 5 mm, e = 0.5, mu = 0.3, gravity, C = 0.5 N s/m, 6 ms settling
    followed by 30 ms of free decay; run twice."""
    p = baseline_free_decay(70, dt=2e-7, settle_time=0.006, duration=0.03, output_interval=1e-3, record_particles=True)
    return p, simulate(p), simulate(p)


def test_damped_run_balance_closes(damped_runs):
    """Measured residual 1.3e-5 of E(0) at dt = 2e-7 (it scales as dt^2: 2.3e-6 at 1e-7,
    3.7e-5 at 4e-7); required < 1e-4 at every output."""
    _p, res, _ = damped_runs
    c = res.columns
    em = e_mech(c)
    assert np.max(np.abs(balance_residual(c))) < 1e-4 * em[0]
    assert res.info["escaped"] == 0
    assert res.info["settle_steps"] == 30_000 and res.info["steps"] == 150_000


def test_damped_run_stays_in_box_and_decays(damped_runs):
    p, res, _ = damped_runs
    c = res.columns
    assert c["t"][0] == 0.0 and c["t"][-1] == pytest.approx(0.03)
    assert len(c["t"]) == 31
    e_box = c["e_box_kin"] + c["e_spring"]
    assert e_box[0] == pytest.approx(0.5 * p.box_stiffness * p.box_x0**2, rel=1e-12)
    # The damper alone would leave exp(-2 zeta w t) = 0.861 of the box's energy after 30 ms;
    # the fill takes another 0.18 of it (measured 0.682 left): asked at least half of that.
    zeta = p.box_damper / (2 * math.sqrt(p.box_stiffness * p.box_mass))
    damper_alone = math.exp(-2 * zeta * math.sqrt(p.box_stiffness / p.box_mass) * 0.03)
    assert damper_alone == pytest.approx(0.861, abs=1e-3)
    assert e_box[-1] < (damper_alone - 0.09) * e_box[0]
    # all dissipation tallies only grow (the history residual may be negative: it is the
    # LIGGGHTS history model's stiffness-change artefact, a few % of the friction loss)
    for k in ("e_diss_damper", "e_diss_normal", "e_diss_tangential", "e_diss_friction"):
        assert np.all(np.diff(c[k]) >= -1e-15), k
        assert c[k][-1] > 0.0, k
    assert abs(c["e_diss_history"][-1]) < 0.2 * c["e_diss_friction"][-1]
    assert np.max(c["max_overlap_ratio"]) < 0.01  # steel at ~0.1 m/s: tiny overlaps
    # every particle inside the moving box at every output (x in X -+ Lx/2, y -+ Ly/2, z 0..Lz)
    Lx, Ly, Lz = p.box_size
    pos = res.particles["pos"]
    rel_x = pos[:, :, 0] - c["box_x"][:, None]
    assert np.all(np.abs(rel_x) < Lx / 2 - 0.99 * 2e-3)
    assert np.all(np.abs(pos[:, :, 1]) < Ly / 2 - 0.99 * 2e-3)
    assert np.all((pos[:, :, 2] > 0.99 * 2e-3) & (pos[:, :, 2] < Lz - 0.99 * 2e-3))
    # gravity: after settling the spheres rest on the floor (two layers at most)
    assert np.all(pos[-1, :, 2] < 2.2 * 2 * 2e-3)


def test_damper_tally_is_the_integral_of_c_v_squared(damped_runs):
    """The box damper's dissipation, tallied every step, against C int V^2 dt from the
    trace's own box velocity (trapezoid over the 1 ms rows; (w h)^2 / 12 ~ 3e-4 for the
    10 Hz box): measured 6.8e-4; asked 5e-3."""
    p, res, _ = damped_runs
    c = res.columns
    from_velocity = p.box_damper * np.trapezoid(c["box_v"] ** 2, c["t"])
    assert c["e_diss_damper"][-1] > 0.05 * e_mech(c)[0]
    assert c["e_diss_damper"][-1] == pytest.approx(from_velocity, rel=5e-3)


R_STEEL = 2e-3
M_STEEL = STEEL["density"] * 4 / 3 * math.pi * R_STEEL**3
I_STEEL = 0.4 * M_STEEL * R_STEEL**2


@pytest.mark.parametrize("vt", [0.1, 1.0], ids=["sticking", "sliding"])
def test_each_tally_is_the_energy_its_force_took_in_one_impact(vt):
    """One oblique impact on the floor (e = 0.7, mu = 0.3, vn = 0.5 m/s), the tallies
    against the kinematics before and after, which they do not use: the normal force acts
    along z only, so the normal dissipation is the loss of 1/2 m vz^2; the tangential
    force (spring, dashpot, slip) takes the loss of tangential and spin energy, which the
    tangential damping + slip + history tallies must add up to; all of it particle-wall.
    vt = 0.1 m/s sticks mostly (slip 6 % of the tangential loss), 1 m/s slides (98 %).
    Measured: normal -1.5e-5 (Verlet on the elastic part), tangential 1e-14; asked 2e-4."""
    p = steel_problem(
        1,
        (0.02, 0.02, 0.02),
        pos=np.array([[0.0, 0.0, R_STEEL + 1e-7]]),
        vel=np.array([[vt, 0.0, -0.5]]),
        omega=np.zeros((1, 3)),
        restitution_pp=0.7,
        restitution_pw=0.7,
        friction_pp=0.3,
        friction_pw=0.3,
        dt=5e-8,
        duration=8e-5,
        output_interval=8e-5,
        record_particles=True,
    )
    res = simulate(p)
    c = res.columns
    v, w = res.particles["vel"][-1, 0], res.particles["omega"][-1, 0]
    assert v[2] > 0 and c["e_contact"][-1] == 0.0  # rebounded, contact over
    normal = 0.5 * M_STEEL * (0.5**2 - v[2] ** 2)
    tangential = 0.5 * M_STEEL * (vt**2 - v[0] ** 2 - v[1] ** 2) - 0.5 * I_STEEL * float(w @ w)
    assert c["e_diss_normal"][-1] == pytest.approx(normal, rel=2e-4)
    tallied = c["e_diss_tangential"][-1] + c["e_diss_friction"][-1] + c["e_diss_history"][-1]
    assert tallied == pytest.approx(tangential, rel=2e-4)
    assert c["e_diss_friction"][-1] > (0.9 if vt == 1.0 else 0.02) * tangential
    assert c["e_diss_pw"][-1] == pytest.approx(normal + tangential, rel=2e-4) and c["e_diss_pp"][-1] == 0.0


def test_a_pair_collision_is_tallied_particle_particle():
    """Two spheres colliding head-on in free space (e = 0.6, 0.5 m/s closing): all of the
    loss, 1/2 m* (1 - e^2) v^2 from the velocities after, is particle-particle; nothing
    touched a wall. Measured -1.8e-5 (Verlet); asked 2e-4."""
    p = steel_problem(
        2,
        (0.02, 0.02, 0.02),
        pos=np.array([[-R_STEEL - 1e-7, 0, 5e-3], [R_STEEL + 1e-7, 0, 5e-3]]),
        vel=np.array([[0.25, 0.0, 0.0], [-0.25, 0.0, 0.0]]),
        omega=np.zeros((2, 3)),
        restitution_pp=0.6,
        restitution_pw=0.6,
        dt=5e-8,
        duration=8e-5,
        output_interval=8e-5,
        record_particles=True,
    )
    res = simulate(p)
    c = res.columns
    vel = res.particles["vel"][-1]
    loss = 0.5 * (M_STEEL / 2) * (0.5**2 - (vel[1, 0] - vel[0, 0]) ** 2)
    assert vel[1, 0] - vel[0, 0] == pytest.approx(0.6 * 0.5, rel=5e-3)  # they did collide
    assert c["e_diss_pp"][-1] == pytest.approx(loss, rel=2e-4)
    assert c["e_diss_normal"][-1] == pytest.approx(loss, rel=2e-4)
    assert c["e_diss_pw"][-1] == 0.0


def test_rerun_is_bit_identical(damped_runs):
    _, a, b = damped_runs
    assert a.columns.keys() == b.columns.keys()
    for k in a.columns:
        np.testing.assert_array_equal(a.columns[k], b.columns[k], err_msg=k)


@pytest.mark.slow
def test_two_threads_give_the_bits_of_one():
    """The threaded kernels sum every contact quantity in the same fixed blocks as the
    serial ones, and each sphere gathers its pairs' forces in partner order, the order in
    which the serial pair pass adds them into the sphere, so a run on two threads is
    bit-identical to the run on one (not just close): 70 spheres settling onto the floor
    and released, friction on (the history carried over the list rebuild at the release)."""
    import numba

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one core")
    kw = dict(dt=2e-7, settle_time=2e-4, duration=4e-4, output_interval=1e-4, record_particles=True, lattice_gap=1e-6)
    one = simulate(baseline_free_decay(70, threads=1, **kw))
    two = simulate(baseline_free_decay(70, threads=2, **kw))
    assert two.info["threads"] == 2 and one.info["neighbour_builds"] >= 2
    # OpenMP, not TBB: a TBB region costs ~150 us here (reference_solver.solver); libgomp
    # comes with the engines' packages
    assert two.info["threading_layer"] == "omp"
    assert one.info["contacts_pp"] > 0
    for k in one.columns:
        np.testing.assert_array_equal(one.columns[k], two.columns[k], err_msg=k)
    for k in one.particles:
        np.testing.assert_array_equal(one.particles[k], two.particles[k], err_msg=k)


def test_openmp_stays_first_when_numba_reloads_its_config():
    """numba re-reads its config from the environment when a NUMBA_* variable changes (a
    test or a caller setting NUMBA_CACHE_DIR); the OpenMP-first priority must survive that,
    or the threaded kernels start on TBB (~150 us a region here). Once seen in the suite:
    a threaded run after tests/test_hostile_results.py's cache-folder test got TBB."""
    code = (
        "import os, numpy as np, numba, reference_solver\n"
        "os.environ['NUMBA_CACHE_DIR'] = os.environ['NUMBA_CACHE_DIR'] + '-changed'\n"
        "f = numba.njit(parallel=True)(lambda a: a.sum())\n"
        "f(np.ones(10)); print(numba.threading_layer())\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(Path(tempfile.mkdtemp()) / "cache")}
    env.pop("NUMBA_THREADING_LAYER_PRIORITY", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split()[-1] == "omp"


def test_each_thread_s_share_of_blocks_is_spread_over_the_bed():
    """numba gives each of T threads a run of nblk / T consecutive loop indices; in
    block_order each run must take exactly one block of every T consecutive blocks, so
    that no thread gets the dense bottom of a bed alone (block order itself fails this)."""
    for nblk in (1, 2, 3, 21, 64):
        assert sorted(K.block_order(nblk).tolist()) == list(range(nblk))
    order = K.block_order(64).tolist()
    for t in (2, 4, 8):
        share = 64 // t
        for s in range(t):
            assert sorted(b // t for b in order[s * share : (s + 1) * share]) == list(range(share))


@pytest.mark.parametrize("threads", [0, 1.5, True, 10**6])
def test_thread_count_outside_the_machine_is_refused(threads):
    with pytest.raises(ValueError, match=r"threads=.*: must be an integer in \[1, "):
        baseline_free_decay(70, threads=threads)


# ----------------------------------------------------------------------- harmonic + rolling
def test_harmonic_drive_with_rolling_balances_work_input():
    """Box driven at X = A sin(2 pi f t) with every particle effect on: the work the walls
    do on the particles equals the change of their energy plus what was dissipated.
    Measured residual ~1e-4 of the input at dt = 2e-7 (2.7e-5 at 1e-7); required < 1e-3."""
    n, box = 70, (0.04, 0.02, 0.02)
    p = steel_problem(
        n,
        box,
        restitution_pw=0.6,
        friction_pp=0.3,
        friction_pw=0.4,
        rolling_pp=0.02,
        rolling_pw=0.05,
        gravity=9.81,
        box_motion="harmonic",
        harmonic_amplitude=2e-3,
        harmonic_frequency=20.0,
        settle_time=0.01,
        dt=2e-7,
        duration=0.03,
        output_interval=2e-3,
    )
    res = simulate(p)
    c = res.columns
    assert c["box_x"][0] == 0.0
    assert c["box_v"][0] == pytest.approx(2 * math.pi * 20.0 * 2e-3)
    assert c["e_input"][-1] > 1e-4  # the drive did real work (1.4e-3 J measured)
    assert np.max(np.abs(balance_residual(c))) < 1e-3 * c["e_input"][-1]
    assert c["e_diss_rolling"][-1] > 0.0
    assert "e_box_kin" not in c and "e_spring" not in c and "e_diss_damper" not in c


# ----------------------------------------------------------------------- effects off
def test_absent_effects_have_no_columns_and_no_compiled_code():
    """An effect that is off runs no kernel: its columns are absent, no history storage is
    allocated, and the compiled contact kernel has no tangential/rolling code at all (the
    flags are compile-time constants, the branches are pruned before LLVM)."""
    n, box = 4, (0.02, 0.02, 0.02)
    off = simulate(steel_problem(n, box, duration=1e-5, output_interval=1e-5))
    assert off.info["history_capacity"] == 0
    assert off.info["flags"] == {
        "gravity": False,
        "friction": False,
        "rolling": False,
        "damper": False,
        "drive": False,
        "box_motion": "fixed",
        "settling": False,
        "global_damping": "off",
    }
    assert set(off.columns) == {
        "t",
        "box_x",
        "box_v",
        "e_part_kin",
        "e_part_rot",
        "e_contact",
        "e_diss_normal",
        "e_diss_pp",
        "e_diss_pw",
        "e_diss_total",
        "f_particles",  # the walls' reactions: no effect, every run has them
        "max_overlap_ratio",
    }
    # LLVM IR of the contact composer (the one law of sphere-sphere and sphere-wall
    # contacts) with the effects off and on (compiled here without the disk cache, whose
    # code cannot be inspected)
    ir = {}
    for fr in (False, True):
        kern = K.make_stepper(False, "mindlin" if fr else "off", "cdt" if fr else "off", False, "fixed", cache=False)
        en, z = (1.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        kern.contact(en, 1e-6, z, z, z, 1e11, 4e10, 1e-3, 1e-4, -0.2, 0.3, 0.0, 1e-3, 0.0, z, 1e-7)
        ir[fr] = "".join(kern.contact.inspect_llvm().values())
    for name in ("tangential_history", "mindlin_tangential_coefficients", "rolling_cdt"):
        assert name in ir[True]
        assert name not in ir[False]
    assert len(ir[False]) < len(ir[True])


def test_unknown_law_part_is_refused_before_compiling():
    for kind, name in (("tangential", "paper"), ("rolling", "epsd"), ("normal", "hooke")):
        parts = dict(tangential="mindlin", rolling="off", normal="hertz") | {kind: name}
        with pytest.raises(ValueError, match=rf"{kind}='{name}': must be one of \["):
            K.make_stepper(False, parts["tangential"], parts["rolling"], False, "fixed", normal=parts["normal"])


def test_friction_kernel_after_frictionless_kernel_in_one_process():
    """Regression: kernels of two flag sets loaded in one process must not share code."""
    n, box = 1, (0.02, 0.02, 0.02)
    kw = dict(
        pos=np.array([[0.0, 0.0, 2e-3 + 1e-7]]),
        vel=np.array([[1.0, 0.0, -0.3]]),
        duration=3e-5,
        output_interval=3e-5,
        record_particles=True,
        dt=5e-8,
    )
    v0 = simulate(steel_problem(n, box, **kw)).particles["vel"][-1, 0, 0]
    # (rolling on with a zero coefficient: shares the kernel the contact tests compile)
    v1 = simulate(
        steel_problem(n, box, friction_pp=0.3, friction_pw=0.3, rolling_pp=0.0, rolling_pw=0.0, **kw)
    ).particles["vel"][-1, 0, 0]
    assert v0 == 1.0
    assert v1 < 0.9


# ----------------------------------------------------------------------- instability
@pytest.mark.parametrize("v,what", [(30.0, "energy growth"), (100.0, "escape"), (None, "NaN")])
def test_too_large_step_raises_instability(v, what):
    """dt = 10 us against a ~16 us (or, at these speeds, much shorter) contact: each guard
    stops the run with a message saying when and what, rather than return garbage.
    A sphere shot at a wall at 30 m/s gains energy, at 100 m/s it jumps through the wall;
    40 spheres at ~1 m/s blow up to NaN."""
    if v is None:
        rng = np.random.default_rng(0)
        p = steel_problem(
            40,
            (0.04, 0.02, 0.02),
            vel=rng.normal(0, 1.0, (40, 3)),
            restitution_pp=1.0,
            restitution_pw=1.0,
            dt=1e-5,
            duration=0.05,
            output_interval=1e-3,
        )
    else:
        p = steel_problem(
            1,
            (0.02, 0.02, 0.02),
            pos=np.array([[0.0, 0.0, 0.01]]),
            vel=np.array([[v, 0.0, 0.0]]),
            dt=1e-5,
            duration=1e-3,
            output_interval=1e-4,
        )
    with pytest.raises(InstabilityError, match=rf"{what}.* t=|{what} at t=") as err:
        simulate(p)
    assert "dt=1e-05" in str(err.value) or what == "escape"


def test_progress_callback():
    seen = []
    simulate(steel_problem(4, (0.02, 0.02, 0.02), duration=2e-5, output_interval=1e-5), progress=seen.append)
    assert 50 <= len(seen) <= 101
    assert seen == sorted(seen) and seen[-1] == 1.0


# ----------------------------------------------------------------------- validation
BAD_INPUTS = [
    ("radius", dict(radius=np.full(4, -1e-3))),
    ("pos", dict(pos=np.zeros((3, 3)))),
    ("poisson", dict(poisson=np.full(4, 0.5))),
    ("restitution_pp", dict(restitution_pp=0.0)),
    ("restitution_pw", dict(restitution_pw=1.2)),
    ("friction_pw", dict(friction_pp=0.3)),
    ("rolling_pp", dict(rolling_pw=0.1)),
    ("gravity", dict(gravity=-9.81)),
    ("box_motion", dict(box_motion="spring")),
    ("box_mass", dict(box_motion="free", box_stiffness=100.0)),
    ("box_damper", dict(box_damper=0.5)),
    ("box_x0", dict(box_motion="harmonic", harmonic_amplitude=1e-3, harmonic_frequency=10.0, box_x0=1e-3)),
    ("harmonic_frequency", dict(box_motion="harmonic", harmonic_amplitude=1e-3)),
    ("box_v0", dict(box_v0=0.1)),
    ("dt", dict(dt=0.0)),
    ("output_interval", dict(output_interval=1.0)),
    ("settle_time", dict(settle_time=-1.0)),
    ("pos", dict(pos=np.full((4, 3), 0.5))),
    ("box_size", dict(box_size=(0.003, 0.02, 0.02))),
    ("vel", dict(vel=np.full((4, 3), np.nan))),
]


@pytest.mark.parametrize("field,kw", BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_bad_problem_names_the_field(field, kw):
    with pytest.raises(ValueError, match=field):
        steel_problem(4, (0.02, 0.02, 0.02), **kw)


@pytest.mark.parametrize(
    "pos",
    [
        [[0.0, 0.0, 0.01], [0.0035, 0.0, 0.01]],  # pair overlapping by 0.5 mm = 0.25 r
        [[0.0, 0.0, 0.01], [0.0085, 0.0, 0.01]],  # second sphere 0.5 mm into the x+ wall
    ],
)
def test_large_initial_overlap_is_refused(pos):
    with pytest.raises(ValueError, match="pos: the initial positions overlap"):
        simulate(steel_problem(2, (0.02, 0.02, 0.02), pos=np.array(pos)))
