"""The global (dynamic-relaxation) damping of the particles' motion relative to the box
(`effects.global_damping`; reference_solver/damping.py; docs/laws.md, "Global damping"):
closed forms on the reference solver, its energy tally, the OFF variant's absence from the
compiled code, and the refusals of the engines that cannot express it.

The runs use two kernels (each compiled once, ~10-25 s CPU): the viscous form with the
effects of config/scenes/one_particle_box.yaml (free box, no gravity, no friction, no box
damper), the local form with the baseline's (gravity, friction, box damper)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from damper_analysis.engines import get_engine, unsupported
from damper_analysis.model.scene import load_scene
from reference_solver import Problem, simulate
from reference_solver import kernels as K
from reference_solver.scenes import STEEL, baseline_free_decay

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "config" / "scenes" / "baseline.yaml"
G = 9.81
HARMONIC = {  # the baseline's box shaken at 2 mm, 20 Hz instead of released
    "container.mass": None,
    "container.stiffness": None,
    "container.damper": None,
    "container.excitation": {"kind": "harmonic", "amplitude": 0.002, "frequency": 20.0, "initial_displacement": None},
    "effects.damper": False,
}
R = 2e-3
MASS = 4.0 / 3.0 * math.pi * R**3 * STEEL["density"]
STORED = ("e_box_kin", "e_spring", "e_part_kin", "e_part_rot", "e_part_pot", "e_contact")


def residual(c):
    """E_mech(t) + dissipated(t) - E_mech(0)."""
    em = sum(c[k] for k in STORED if k in c)
    return em + c["e_diss_total"] - em[0]


def free_sphere(kind, coefficient, vel, box_v0=0.0, duration=0.05, dt=2e-6):
    """One steel 4 mm sphere in free flight (gravity on) in the middle of a 100 mm free box
    of 1 kg on a negligible spring (1e-12 N/m: only the damping's reaction moves it), no
    contact during the run; viscous: no other effect (one_particle_box's kernel); local:
    the baseline's effects (gravity, friction, box damper C = 0)."""
    base = kind != "viscous"
    return Problem(
        radius=[R],
        density=[STEEL["density"]],
        youngs=[STEEL["youngs"]],
        poisson=[STEEL["poisson"]],
        pos=[[0.0, 0.0, 0.05]],
        vel=[vel],
        omega=[[0.0, 0.0, 0.0]],
        wall_youngs=STEEL["youngs"],
        wall_poisson=STEEL["poisson"],
        restitution_pp=0.5,
        restitution_pw=0.5,
        friction_pp=0.3 if base else None,
        friction_pw=0.3 if base else None,
        gravity=G if base else None,
        box_size=(0.1, 0.1, 0.1),
        box_motion="free",
        box_mass=1.0,
        box_stiffness=1e-12,
        box_damper=0.0 if base else None,
        box_v0=box_v0,
        global_damping=kind,
        global_damping_coefficient=coefficient,
        dt=dt,
        duration=duration,
        output_interval=1e-3,
        record_particles=True,
    )


# ----------------------------------------------------------------------- viscous
def test_viscous_damping_decays_a_free_sphere_as_exp_minus_alpha_t():
    """F = -alpha m (v - v_box), box at rest: the velocity relative to the box decays as
    u0 exp(-alpha (1 + m/M) t), the box taking the reaction (momentum m v + M V is kept:
    the sphere ends at the common velocity, not at rest).
    Velocity Verlet with the force of the half-step velocity gives (1 - alpha dt) per step:
    relative error ~ alpha^2 dt t / 2 = 2e-5 at alpha = 20/s, t = 0.05 s, dt = 2e-6 s
    (measured 2.0e-5; the box's 7e-6 of m v0 / (m + M)); required < 1e-4. The tally is
    the kinetic energy the damping took: the balance closes to 6e-10 of the initial
    kinetic energy (O(dt))."""
    alpha, v0, M = 20.0, 0.2, 1.0
    r = simulate(free_sphere("viscous", alpha, [v0, 0.0, 0.0]))
    c, t = r.columns, r.columns["t"]
    share = MASS / (MASS + M)
    v_cm, u = share * v0, v0 * np.exp(-alpha * (1.0 + MASS / M) * t)
    vx = r.particles["vel"][:, 0, 0]
    assert np.max(np.abs(vx / (v_cm + (1.0 - share) * u) - 1.0)) < 1e-4
    assert np.max(np.abs(c["box_v"] - (v_cm - share * u))) < 1e-4 * share * v0
    assert np.max(np.abs(M * c["box_v"] + MASS * vx - MASS * v0)) < 1e-12 * MASS * v0  # the reaction
    assert np.all(np.diff(c["e_diss_global_damping"]) > 0.0)
    assert np.max(np.abs(residual(c))) < 1e-8 * (0.5 * MASS * v0**2)


def test_viscous_damping_leaves_a_sphere_moving_with_the_box_alone():
    """The damping acts on the velocity relative to the box: a sphere in free flight at
    the box's velocity keeps it (an absolute damping would take it to 0.2 exp(-1) m/s),
    and the box, which carries the reaction, keeps its own: exact (measured 0.0); its
    motion across (y) is damped as exp(-alpha t)."""
    alpha, v0 = 20.0, 0.2
    r = simulate(free_sphere("viscous", alpha, [v0, 0.1, 0.0], box_v0=v0))
    vx = r.particles["vel"][:, 0, 0]
    assert np.max(np.abs(vx - v0)) < 1e-12
    assert np.max(np.abs(r.columns["box_v"] - v0)) < 1e-12
    vy = r.particles["vel"][-1, 0, 1]
    assert vy == pytest.approx(0.1 * math.exp(-alpha * 0.05), rel=1e-4)  # (1 - alpha dt)^n: 2e-5


# ----------------------------------------------------------------------- local
def test_local_damping_of_a_sphere_in_free_flight_gives_its_closed_form_deceleration():
    """Cundall's F_z = -alpha_l |F_z| sign(v_z) with |F_z| = m g: thrown up at v0 the
    sphere decelerates at g (1 + alpha_l) and falls at g (1 - alpha_l). The force is
    constant within each phase, so velocity Verlet is exact there; the step in which v_z
    changes sign errs by at most 2 alpha_l g dt = 1.2e-5 m/s (measured 3.2e-6); required
    < 1e-4 m/s. The tally is alpha_l m g times the path (up and down; 3.5e-5 off, the
    path read at the rows misses the apex by < g dt_row^2), the balance closes (4e-12)."""
    alpha, v0 = 0.3, 0.5
    r = simulate(free_sphere("local", alpha, [0.0, 0.0, v0], duration=0.08))
    c, t = r.columns, r.columns["t"]
    t_apex = v0 / (G * (1.0 + alpha))
    up = t < t_apex
    expect = np.where(up, v0 - G * (1.0 + alpha) * t, -G * (1.0 - alpha) * (t - t_apex))
    vz = r.particles["vel"][:, 0, 2]
    assert np.max(np.abs(vz - expect)) < 1e-4
    assert np.all(r.particles["vel"][:, 0, :2] == 0.0)  # no force in x, y: no damping there
    z = r.particles["pos"][:, 0, 2]
    path = (z.max() - z[0]) + (z.max() - z[-1])
    assert c["e_diss_global_damping"][-1] == pytest.approx(alpha * MASS * G * path, rel=1e-3)
    assert np.max(np.abs(residual(c))) < 1e-9 * alpha * MASS * G * path


# ----------------------------------------------------------------------- a bed
@pytest.fixture(scope="module")
def undamped_bed():
    return simulate(baseline_free_decay(8, settle_time=0.002, duration=0.01)).columns


def test_energy_balance_closes_with_global_damping_on_a_damper_bed(undamped_bed):
    """8 steel spheres settling and then in free decay with the box (the baseline), local
    damping alpha_l = 0.3 (its kernel's; the viscous form's tally is checked against the
    closed forms above and below): the balance closes as without it (the baseline's 1e-4
    of E(0) at dt = 2e-7; measured 8.5e-7; viscous at 20/s, once: 1.0e-6), it only
    dissipates (1.1 % of E(0) in 10 ms), and the total is the sum of every tally. The
    settling stage runs without it: the released bed is the undamped run's, bit for bit."""
    p = baseline_free_decay(8, settle_time=0.002, duration=0.01, global_damping="local", global_damping_coefficient=0.3)
    c = simulate(p).columns
    for k in STORED:
        assert c[k][0] == undamped_bed[k][0]
    em0 = sum(c[k][0] for k in STORED if k in c)
    assert np.max(np.abs(residual(c))) < 1e-4 * em0
    assert np.all(np.diff(c["e_diss_global_damping"]) >= 0.0)
    assert c["e_diss_global_damping"][-1] > 1e-3 * em0
    total = c["e_diss_pp"] + c["e_diss_pw"] + c["e_diss_damper"] + c["e_diss_global_damping"]
    assert np.allclose(c["e_diss_total"], total, rtol=0, atol=1e-15)


# ----------------------------------------------------------------------- off: no code, no column
def test_damping_off_has_no_column_and_no_compiled_code():
    """The OFF variant is folded away at compile time: the damping composer of a kernel
    built without it holds neither form's code (LLVM IR), one with it holds its own form;
    a run without it has no e_diss_global_damping column (see also
    test_reference_energy.py's run of every effect off)."""
    ir = {}
    for kind in ("off", "viscous", "local"):
        kern = K.make_stepper(False, "off", "off", False, "free", cache=False, damping=kind)
        z = (0.0, 0.0, 0.0)
        kern.damping((0.0, 0.0, -1.0), z, (0.1, 0.0, 0.0), z, 1e-3, 1e-9, 0.3)
        ir[kind] = "".join(kern.damping.inspect_llvm().values())
    assert "viscous_damping" in ir["viscous"] and "local_damping" not in ir["viscous"]
    assert "local_damping" in ir["local"] and "viscous_damping" not in ir["local"]
    assert "viscous_damping" not in ir["off"] and "local_damping" not in ir["off"]
    assert len(ir["off"]) < min(len(ir["viscous"]), len(ir["local"]))
    with pytest.raises(ValueError, match=r"damping='drag': must be one of \["):
        K.make_stepper(False, "off", "off", False, "free", damping="drag")


# ----------------------------------------------------------------------- refusals
@pytest.mark.parametrize(
    "kind, coefficient, message",
    [
        ("drag", 1.0, r"global_damping='drag': must be one of"),
        ("off", 1.0, r"global_damping_coefficient=1.0: not allowed with global_damping='off'"),
        ("viscous", None, r"global_damping_coefficient=None: must be a number"),
        ("viscous", -2.0, r"global_damping_coefficient=-2.0: must be a finite number > 0"),
        ("local", 1.0, r"global_damping_coefficient=1.0: must be in \(0, 1\)"),
    ],
)
def test_bad_damping_problem_names_the_field(kind, coefficient, message):
    with pytest.raises(ValueError, match=message):
        free_sphere(kind, coefficient, [0.0, 0.0, 0.0])


@pytest.mark.parametrize(
    "damping, message",
    [
        ({"kind": "off", "coefficient": 2.0}, "effects.global_damping.coefficient is 2.0 but kind is 'off'"),
        ({"kind": "viscous"}, "effects.global_damping kind 'viscous' needs a coefficient"),
        ({"kind": "viscous", "coefficient": 0.0}, "alpha of 'viscous' must be > 0 \\(1/s\\)"),
        ({"kind": "local", "coefficient": 1.5}, "alpha_l of 'local' must be in \\(0, 1\\)"),
        ({"kind": "cundall", "coefficient": 0.5}, "effects.global_damping.kind"),
    ],
)
def test_bad_damping_scene_names_the_field_and_what_is_allowed(damping, message):
    with pytest.raises(ValueError, match=message):
        load_scene(BASELINE, {"effects.global_damping": damping})


def test_engines_without_the_damping_refuse_it_with_the_reason_and_off_costs_nothing():
    """What LIGGGHTS and YADE cannot express is refused before any engine starts, saying
    why and which engine can; off, the scene and its hash are as before the option existed."""
    plain = load_scene(BASELINE)
    assert "global_damping" not in plain.effects.active()
    assert load_scene(BASELINE, {"effects.global_damping": {"kind": "off"}}).digest() == plain.digest()
    viscous = load_scene(BASELINE, {"effects.global_damping": {"kind": "viscous", "coefficient": 20.0}})
    local = load_scene(BASELINE, {"effects.global_damping": {"kind": "local", "coefficient": 0.3}})
    assert "global_damping" in viscous.effects.active() and viscous.digest() != plain.digest()
    for scene in (plain, viscous, local):
        assert get_engine("reference").unsupported(scene) is None
    assert get_engine("liggghts").unsupported(viscous) is None  # fix addforce (global_damping.j2)
    refused = [
        ("liggghts", local, "does not take effects.global_damping.kind 'local': LIGGGHTS 3.8 has no local (Cundall)"),
        ("yade", viscous, "does not take effects.global_damping.kind 'viscous': YADE's NewtonIntegrator.damping"),
        ("yade", local, "does not take effects.global_damping.kind 'local'"),
    ]
    for engine, scene, reason in refused:
        why = unsupported(engine, scene)
        assert why is not None and reason in why
        assert "or run it on the reference solver" in why
    harmonic = load_scene(
        BASELINE,
        {
            "effects.global_damping": {"kind": "viscous", "coefficient": 20.0},
            **HARMONIC,
        },
    )
    why = unsupported("liggghts", harmonic)
    assert why is not None and "prescribed (harmonic) box" in why
    assert get_engine("liggghts").unsupported(plain) is None and get_engine("yade").unsupported(plain) is None


# ----------------------------------------------------------------------- every engine with the form
def two_body_viscous(t, M, k, m, alpha, x0):
    """The free box on its spring (X) and one sphere at rest at the release, coupled only
    by the viscous damping alpha m (v - V) (the sphere touches no wall): the exact solution
    of the linear ODE by the matrix exponential. Returns X, V, v and the energy the
    damping took, E(0) - E(t)."""
    from scipy.linalg import expm

    a = alpha * m
    A = np.array([[0.0, 1.0, 0.0], [-k / M, -a / M, a / M], [0.0, alpha, -alpha]])  # d/dt (X, V, v)
    X, V, v = np.array([expm(A * ti) @ np.array([x0, 0.0, 0.0]) for ti in t]).T
    e = 0.5 * M * V**2 + 0.5 * k * X**2 + 0.5 * m * v**2
    return X, V, v, e[0] - e


@pytest.mark.parametrize(
    "engine",
    ["reference", pytest.param("liggghts", marks=[pytest.mark.engine, pytest.mark.requires_engine("liggghts")])],
)
def test_every_engine_with_viscous_damping_gives_the_two_body_closed_form(engine, tmp_path):
    """One 8 mm sphere at rest in the free box released from 5 mm (config/scenes/
    one_particle_box.yaml: no gravity, no friction), viscous damping alpha = 20/s: until
    the sphere first reaches a wall (4 mm of relative travel, ~20 ms; the run is 15 ms) box
    and sphere are a linear two-body system, whose exact solution each engine that has
    the form must follow: the box within 1e-6 of the release amplitude (measured 4.5e-8 on
    both), the sphere's kinetic energy and the damping's tally within 1e-6 of E(0)
    (measured 2.0e-8 and 3.8e-8 reference, 3.1e-8 LIGGGHTS; the O(dt^2) of the step)."""
    scene = load_scene(
        ROOT / "config" / "scenes" / "one_particle_box.yaml",
        {"effects.global_damping": {"kind": "viscous", "coefficient": 20.0}, "numerics.duration": 0.015},
    )
    t = get_engine(engine).run(scene, tmp_path).table
    c, g = scene.container, scene.particles.groups[0]
    m = g.material.density * math.pi / 6 * g.diameter**3
    x0 = c.excitation.initial_displacement
    X, _V, v, lost = two_body_viscous(t.t.to_numpy(), c.mass, c.stiffness, m, 20.0, x0)
    e0 = 0.5 * c.stiffness * x0**2
    assert np.all(t.e_contact.to_numpy() == 0.0)  # no wall reached
    assert np.max(np.abs(t.box_x.to_numpy() - X)) < 1e-6 * x0
    assert np.max(np.abs(t.e_part_kin.to_numpy() - 0.5 * m * v**2)) < 1e-6 * e0
    assert np.max(np.abs(t.e_diss_global_damping.to_numpy() - lost)) < 1e-6 * e0
    assert np.max(np.abs(t.e_diss_total.to_numpy() - lost)) < 1e-6 * e0
    assert lost[-1] > 1e-3 * e0  # the damping did take energy
