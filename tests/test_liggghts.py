"""The LIGGGHTS adapter: rendered decks (no engine needed) and real runs of `liggghts`
(marked `engine`). Every engine test asserts a physical fact with its tolerance justified."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from conftest import SCENES

from damper_analysis.engines import EngineError, get_engine
from damper_analysis.engines.liggghts import LiggghtsEngine
from damper_analysis.engines.liggghts.deck import context
from damper_analysis.engines.liggghts.stl import box_faces
from damper_analysis.engines.render import RenderError, render_template
from damper_analysis.model.scene import load_scene
from damper_analysis.results.trace import SIDECAR, TABLE, read_trace
from damper_analysis.runner import case_metrics

needs_liggghts = pytest.mark.requires_engine("liggghts")  # a failure in CI when missing (conftest)

BASELINE_SHORT = {"numerics": {"duration": 0.1, "settling_time": 0.05}}


def scene(name: str, overrides: dict | None = None):
    return load_scene(SCENES / f"{name}.yaml", overrides)


def deck_context(sc, **options) -> dict:
    return context(LiggghtsEngine().plan(sc, **options))


def deck(name: str, overrides: dict | None = None) -> str:
    return render_template("liggghts", "deck.liggghts.j2", deck_context(scene(name, overrides)))


# --- the container mesh ----------------------------------------------------------------------


def test_box_mesh_is_closed_with_inward_normals():
    size = (0.04, 0.024, 0.024)
    tris = box_faces(size)
    assert len(tris) == 12
    verts = np.array([v for _, *vs in tris for v in vs])
    assert np.allclose(verts.min(axis=0), [-0.02, -0.012, 0.0])
    assert np.allclose(verts.max(axis=0), [0.02, 0.012, 0.024])
    centre = np.array([0.0, 0.0, 0.012])
    for n, a, b, c in tris:
        a, b, c = map(np.array, (a, b, c))
        winding = np.cross(b - a, c - a)
        assert np.allclose(winding / np.linalg.norm(winding), n)  # stated normal = winding
        assert np.dot(n, centre - (a + b + c) / 3) > 0  # and it points inwards
    # closed: every edge is shared by exactly two triangles
    edges: dict = {}
    for _, *vs in tris:
        for i in range(3):
            e = tuple(sorted((vs[i], vs[(i + 1) % 3])))
            edges[e] = edges.get(e, 0) + 1
    assert set(edges.values()) == {2}


# --- rendered decks: an effect that is off leaves no command -------------------------------


def test_baseline_deck_has_every_effect_it_asks_for():
    text = deck("baseline")
    assert "model hertz tangential history" in text
    assert "fix gravity particles gravity" in text
    assert "move/mesh mesh container linear/variable" in text
    assert "addforce v_box_force" in text
    assert "-0.06*vx[71]" in text  # the damper term -C V on the box
    assert "reset_timestep 0" in text  # settling, then time restarts at release
    assert "hard_particles yes" in text and "atom_modify map array" in text
    assert "check/timestep/gran" in text
    assert "rolling_friction" not in text  # baseline has no rolling resistance


def test_frictionless_deck_has_no_tangential_history():
    text = deck("conservative")
    assert "tangential history" not in text
    assert "tangential no_history" in text
    # no_history needs the property; mu = 0 makes its force zero (stated in the deck)
    assert "coefficientFriction peratomtypepair 3 " + "0.0 " * 9 in text
    assert "shear history" not in text and "pair/gran/local id delta" in text


def test_deck_without_gravity_has_no_gravity_fix():
    text = deck("one_particle_box")
    assert "fix gravity" not in text
    assert "e_part_pot" not in text


def test_deck_without_damper_has_no_damper_term():
    text = deck("conservative")
    assert not re.findall(r"damper(?!_analysis|_progress)", text.lower())
    assert "variable box_force equal -400.0*x[31]-c_wall_force" in text


def test_deck_without_settling_has_no_settling_run():
    text = deck("conservative")
    assert "reset_timestep" not in text
    runs = [ln for ln in text.splitlines() if ln.startswith("run ")]
    assert runs == ["run 0", "run 86310"]  # the release state, then the run


def test_rolling_resistance_only_when_on():
    on = deck(
        "baseline",
        {
            "contact": {"rolling_friction": {"particle_particle": 0.01, "particle_wall": 0.02}},
            "effects": {"rolling_resistance": True},
        },
    )
    assert on.count("rolling_friction cdt") == 2  # pair style and wall
    assert "coefficientRollingFriction peratomtypepair" in on


def test_harmonic_and_fixed_decks_have_no_ghost_box():
    harmonic = deck(
        "baseline",
        {
            "container": {
                "mass": None,
                "stiffness": None,
                "damper": None,
                "excitation": {"kind": "harmonic", "amplitude": 0.002, "frequency": 20.0, "initial_displacement": None},
            },
            "effects": {"damper": False},
        },
    )
    assert "linear/variable v_box_v_mid v_zero v_zero" in harmonic
    assert "cos(125.66370614359172*(step-0.5)*dt)" in harmonic
    assert "addforce" not in harmonic and "exclude type" not in harmonic
    fixed = deck("single_drop")
    assert "move/mesh" not in fixed and "addforce" not in fixed


def test_missing_template_variable_is_a_render_error():
    ctx = deck_context(scene("baseline"))
    del ctx["dt"]
    with pytest.raises(RenderError, match="dt"):
        render_template("liggghts", "deck.liggghts.j2", ctx)
    ctx = deck_context(scene("baseline"))
    del ctx["box"]["damper"]  # the damper is on but its C is missing
    with pytest.raises(RenderError):
        render_template("liggghts", "deck.liggghts.j2", ctx)


def test_render_writes_deck_mesh_and_data(tmp_path):
    path = LiggghtsEngine().render(scene("baseline"), tmp_path)
    assert path.name == "in.liggghts"
    data = (tmp_path / "particles.data").read_text()
    assert "71 atoms" in data and "3 atom types" in data  # 70 spheres + the ghost box
    assert (tmp_path / "container.stl").read_text().count("facet normal") == 12


# --- real runs ---------------------------------------------------------------------------------


@pytest.mark.engine
@needs_liggghts
def test_single_drop_rebounds_with_the_scene_restitution(tmp_path):
    """Free flight under constant gravity conserves kinetic + potential energy exactly in
    velocity Verlet, so e = sqrt((E_after - m g r) / (E_before - m g r)) from the trace's
    energies is the rebound speed ratio at the contact height z = r. Measured +0.21 % (the
    contact resolved by ~45 steps; -0.12 % at the scene's earlier, smaller step); asked
    1 %. The same e from the kinematics alone, which the kinetic-energy column does not
    enter: the height z(t) (the potential energy over m g) of the rebound flight is a
    parabola whose apex z_a gives e = sqrt((z_a - r) / h), h the drop height. (The loss
    LIGGGHTS closes from its balance, e_diss_total, is E_before - E_after by construction,
    so (1 - e^2) m g h would follow from the line above: its size is checked against the
    reference's tallies in test_one_particle_box_agrees_with_reference_solver.)"""
    sc = scene("single_drop")
    tr = LiggghtsEngine().run(sc, tmp_path)
    t = tr.table
    e_mech = (t.e_part_kin + t.e_part_pot + t.e_part_rot + t.e_contact).to_numpy()
    g = sc.particles.groups[0]
    r = g.diameter / 2
    m = g.material.density * math.pi / 6 * g.diameter**3
    h = g.positions[0][2] - r
    fall = math.sqrt(2 * h / 9.81)  # the first impact
    assert t.t.iloc[-1] > fall + 0.01  # the run covers the rebound flight
    before, after = e_mech[0], e_mech[-1]  # rebound flight lasts ~0.14 s > the run
    e = sc.contact.restitution.particle_wall
    achieved = math.sqrt((after - m * 9.81 * r) / (before - m * 9.81 * r))
    assert achieved == pytest.approx(e, rel=0.01)
    # the rebound flight: after the impact, out of contact; z from the potential energy
    # measured from the release height (datum-free)
    z = (t.e_part_pot - t.e_part_pot.iloc[0]).to_numpy() / (m * 9.81) + g.positions[0][2]
    flight = (t.t.to_numpy() > fall + 0.005) & (t.e_contact.to_numpy() == 0)
    c2, c1, c0 = np.polyfit(t.t.to_numpy()[flight], z[flight], 2)
    # a free flight: the fit is exact (g measured to 3e-12, the 17-digit text round trip)
    assert -2 * c2 == pytest.approx(9.81, rel=1e-9)
    apex = c0 - c1**2 / (4 * c2)
    kinematic = math.sqrt((apex - r) / h)
    # the velocities' kinetic energy and the positions tell one motion: measured equal to
    # 4e-13; asked 1e-9 (a kinetic energy off by a factor, or a step behind, shows at 1e-3)
    assert kinematic == pytest.approx(achieved, rel=1e-9)
    # LIGGGHTS' hertz law achieves its coefficientRestitution exactly (LIGGGHTS' beta
    # formula is exact for the delta^(1/4) dashpot): the mapping is the identity, measured
    # to 3.5e-8; asked 1e-6 (a mapping that were not the identity would show at 1e-3)
    mapping = tr.meta["mappings"]["restitution"]["particle_wall"]
    assert mapping["coefficientRestitution"] == pytest.approx(e, abs=1e-6)


@pytest.mark.engine
@needs_liggghts
def test_one_particle_box_agrees_with_reference_solver(tmp_path):
    """The same impact damper on LIGGGHTS and the reference DEM at the same dt: the box
    displacement agrees within 1 % of the initial amplitude over the first 5 periods (both
    integrate the same Hertz law with velocity Verlet; only the wall geometry differs, mesh
    against analytic planes; measured 2.9e-4). The dissipation LIGGGHTS closes from its
    balance follows the reference's tallies, cumulatively: over the first 3 periods (11 %
    of E0 dissipated by then) within 9.1e-5 of E0, measured; asked 1e-3 of E0. (Later one
    impact shifts by a step and the curves part by up to 1.7e-3 of E0.)"""
    sc = scene("one_particle_box")
    lig = LiggghtsEngine().run(sc, tmp_path / "liggghts")
    ref = get_engine("reference").run(sc, tmp_path / "reference")
    assert ref.meta["dt"] == lig.meta["dt"]
    c = sc.container
    period = 2 * math.pi * math.sqrt(c.mass / c.stiffness)
    t = lig.table.t.to_numpy()
    first = t <= 5 * period
    assert t[first][-1] > 4.9 * period
    x_ref = np.interp(t[first], ref.table.t.to_numpy(), ref.table.box_x.to_numpy())
    error = np.max(np.abs(lig.table.box_x.to_numpy()[first] - x_ref))
    assert error < 0.01 * c.excitation.initial_displacement
    e0 = lig.mechanical_energy()[0]
    three = t <= 3 * period
    d_ref = np.interp(t[three], ref.table.t.to_numpy(), ref.table.e_diss_total.to_numpy())
    d_lig = lig.table.e_diss_total.to_numpy()[three]
    assert d_ref[-1] > 0.05 * e0  # the sphere did hit the walls and the impacts took energy
    assert np.max(np.abs(d_lig - d_ref)) < 1e-3 * e0


@pytest.mark.engine
@needs_liggghts
def test_trace_ends_at_the_run_end_off_the_row_grid(tmp_path):
    """A run whose last step is off the row grid still ends with a row at its last step,
    as on the other engines: the deck used to print rows on the grid only, so its trace
    stopped up to a row early and its final tallies were an interval behind the
    reference's (the ladder's 0.02 s rung without settling: damper -10 %, total -18 %,
    box motion equal to 1e-12). Measured now: the damper tally at the end equal to the
    reference's to 2e-5 (the same box motion, integrated trapezoidally by both); asked 1e-3."""
    sc = scene("one_particle_box", {"effects": {"damper": True}, "container": {"damper": 0.06},
                                    "numerics": {"duration": 0.0203}})  # fmt: skip
    plan = LiggghtsEngine().plan(sc)
    assert plan.run_steps % plan.output_every != 0  # the case this test is about
    lig = LiggghtsEngine().run(sc, tmp_path / "liggghts")
    ref = get_engine("reference").run(sc, tmp_path / "reference")
    assert len(lig.table) == len(ref.table) == plan.run_steps // plan.output_every + 2
    assert lig.table.t.iloc[-1] == pytest.approx(plan.run_steps * plan.dt, rel=1e-12)
    assert lig.table.e_diss_damper.iloc[-1] > 0
    assert lig.table.e_diss_damper.iloc[-1] == pytest.approx(ref.table.e_diss_damper.iloc[-1], rel=1e-3)


@pytest.mark.engine
@needs_liggghts
def test_baseline_energy_balance_and_decay_metrics(tmp_path):
    """The baseline (70 spheres, friction, damper, settling), one period after release."""
    sc = scene("baseline", BASELINE_SHORT)
    tr = LiggghtsEngine().run(sc, tmp_path)
    m = case_metrics(sc, tr)  # the same code as for every engine
    e0 = tr.mechanical_energy()[0]
    # The residual of a LIGGGHTS trace is the box's own balance (E_box + E_spring + W_damper
    # - W_particles_on_box; the contacts' dissipation is closed from the balance): it checks
    # the coupling only. Measured 6.9e-8 of E0 (velocity Verlet); asked 1e-6.
    assert m["balance_residual_max"] < 1e-6
    # the mesh moved with the box (same half-step velocity), to round-off
    assert tr.meta["checks"]["mesh_follows_box_max_error"] < 1e-12
    # no particle lost or outside the container (the run would have failed otherwise)
    assert tr.meta["escaped"] == 0
    # The closed contact dissipation is cumulative: it never falls below its running
    # maximum (measured: it rises at every row, by >= 2.6e-5 of E0); asked < 1e-4 of E0,
    # where a lost wall-work term or a sign error in the contact energy shows at 1e-2.
    # Its size is checked against the reference's tallies in tests/test_agreement.py.
    contact = tr.table.e_diss_total.to_numpy() - tr.table.e_diss_damper.to_numpy()
    assert np.max(np.maximum.accumulate(contact) - contact) < 1e-4 * e0
    assert contact[-1] > 0.1 * e0  # the fill was thrown against the walls (measured 0.32)
    assert m["initial_amplitude"] == pytest.approx(0.005, rel=1e-9)
    zeta_damper = sc.container.damper / (2 * math.sqrt(sc.container.stiffness * sc.container.mass))
    assert len(m["damping_ratio"]) >= 1
    # the fill damps the first cycle 8.7x more than C alone (0.041 against 0.0047, measured)
    assert m["damping_ratio"][0] > 3 * zeta_damper
    # one period after the release the envelope is still above the 5 % threshold (the first
    # cycle takes ~23 %, measured): no decay time, NaN and not the run's end or 0
    assert m["threshold"] == 0.05 and math.isnan(m["decay_time"]) and math.isnan(m["crossing_time"])
    side = tr.meta["columns_doc"]
    assert "closed by the balance" in side["e_diss_total"] and "contact overlaps" in side["e_contact"]


@pytest.mark.engine
@needs_liggghts
def test_conservative_scene_dissipates_nothing(tmp_path):
    """e = 1, no friction, no damper: the law has no damping, so the dissipation closed from
    the balance (which includes every integration error) stays at the integrator's error:
    measured 2.6e-5 of E0; asked 3e-4."""
    tr = LiggghtsEngine().run(scene("conservative"), tmp_path)
    e0 = tr.mechanical_energy()[0]
    assert np.max(np.abs(tr.table.e_diss_total.to_numpy())) < 3e-4 * e0
    assert "e_diss_damper" not in tr.table


@pytest.mark.engine
@pytest.mark.requires_engine("liggghts", "mpirun")
def test_mpi_run_matches_serial(tmp_path):
    """Under MPI the box force is a global sum of this step's wall forces: 2 processes give
    the serial trajectory (to round-off; one sphere, so no chaotic amplification)."""
    sc = scene("one_particle_box", {"numerics": {"duration": 0.01}})
    serial = LiggghtsEngine().run(sc, tmp_path / "serial")
    mpi = LiggghtsEngine().run(sc, tmp_path / "mpi", mpi=2)
    assert mpi.meta["mpi"] == 2
    assert np.max(np.abs(mpi.table.box_x - serial.table.box_x)) < 1e-9 * 0.005


@pytest.mark.engine
@needs_liggghts
def test_failed_run_quotes_the_error_and_leaves_no_trace(tmp_path):
    (tmp_path / TABLE).write_text("stale")
    (tmp_path / SIDECAR).write_text("{}")
    bad = scene(
        "single_drop", {"numerics": {"timestep_fraction": None, "timestep": 2e-4, "allow_unstable_timestep": True}}
    )
    with pytest.raises(EngineError) as err:
        LiggghtsEngine().run(bad, tmp_path)
    assert "ERROR" in str(err.value) and str(tmp_path / "liggghts.log") in str(err.value)
    assert not (tmp_path / TABLE).exists() and not (tmp_path / SIDECAR).exists()
    with pytest.raises(FileNotFoundError):
        read_trace(tmp_path)


@pytest.mark.engine
@needs_liggghts
def test_harmonic_forcing_moves_the_mesh_as_prescribed(tmp_path):
    """A driven box: the mesh position LIGGGHTS reports follows X = A sin(2 pi f t) (to
    round-off), the box does positive work on the fill, and the dissipation closed from it
    is cumulative: it never falls below its running maximum (measured: it rises at every
    row, by >= 1.2e-3 of the work); asked < 1e-4 of the work put in."""
    sc = scene(
        "baseline",
        {
            "numerics": {"duration": 0.03, "settling_time": 0.02},
            "container": {
                "mass": None,
                "stiffness": None,
                "damper": None,
                "excitation": {"kind": "harmonic", "amplitude": 0.004, "frequency": 20.0, "initial_displacement": None},
            },
            "effects": {"damper": False},
        },
    )
    tr = LiggghtsEngine().run(sc, tmp_path)
    t = tr.table
    assert np.max(np.abs(t.box_x - 0.004 * np.sin(2 * np.pi * 20.0 * t.t))) < 1e-11
    work = t.e_input.to_numpy()
    assert work[-1] > 0
    diss = t.e_diss_total.to_numpy()
    assert np.max(np.maximum.accumulate(diss) - diss) < 1e-4 * work[-1]
    assert "e_box_kin" not in t and "e_spring" not in t


def test_drive_term_only_in_a_force_driven_deck():
    # the drive is one piece: a force-driven box gets F0 sin(omega step dt) in its force and
    # its power in the integrals; a free decay has neither (the effect off leaves no trace)
    text = deck("driven_box")
    omega = 2 * math.pi * 9.0
    assert f"+0.5*sin({omega}*step*dt)-c_wall_force" in text
    assert f"variable p_input equal 0.5*sin({omega}*step*dt)*vx[" in text and "v_p_input" in text
    free = deck("baseline")
    assert "sin(" not in free and "p_input" not in free
