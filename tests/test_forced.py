"""The force column and the forced-response metrics (issue 15).

Closed forms: a sinusoidal force of known mass and dashpot is fitted back exactly; and on
every engine, one sphere resting on the floor of a box shaken horizontally rolls without
slipping, so its force on the box is -(2/7) m X'' (effective mass 2m/7, nothing
dissipated), as long as the friction it needs, (2/7) m |X''|, stays below mu m g, i.e.
|X''| < 3.5 mu g; above, it slips and the force is capped at mu m g.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SCENES

from damper_analysis import GRAVITY
from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene
from damper_analysis.results.forced import Drive, forced_response, loss_factor
from damper_analysis.runner import case_metrics

# --- the fit on synthetic signals --------------------------------------------------------------


def _sinusoid(m: float, c: float, drive: Drive, cycles: float = 4.2, rows_per_cycle: int = 100):
    w, A = drive.omega, drive.amplitude
    t = np.arange(0.0, cycles / drive.frequency, 1.0 / (drive.frequency * rows_per_cycle))
    v = A * w * np.cos(w * t)
    a = -A * w**2 * np.sin(w * t)
    return t, v, -m * a - c * v


def test_fit_recovers_mass_and_dashpot_and_the_work_per_cycle():
    drive = Drive(frequency=25.0, amplitude=1e-3, fill_mass=0.02)
    m, c = 0.013, 0.4
    t, v, f = _sinusoid(m, c, drive)
    r = forced_response(t, v, f, drive)
    assert r.cycles == 3  # 4.2 periods, the first skipped
    # X'' by central differences at 100 rows per cycle: m biased by (omega h)^2 / 6 = 6.6e-4
    assert r.effective_mass == pytest.approx(m, rel=1e-3)
    assert r.effective_damping == pytest.approx(c, rel=1e-3)
    # W = pi c A^2 omega for a sinusoid; eta = c / (m_fill omega)
    assert r.energy_per_cycle == pytest.approx(math.pi * c * drive.amplitude**2 * drive.omega, rel=1e-3)
    assert r.loss_factor == pytest.approx(c / (drive.fill_mass * drive.omega), rel=1e-3)
    assert r.loss_factor == pytest.approx(loss_factor(r.energy_per_cycle, drive))
    assert r.fit_residual < 1e-3


def test_a_pure_mass_dissipates_nothing_and_a_short_trace_has_no_fit():
    drive = Drive(frequency=10.0, amplitude=2e-3, fill_mass=0.05)
    t, v, f = _sinusoid(0.05, 0.0, drive, cycles=3.05)
    r = forced_response(t, v, f, drive)
    assert r.cycles == 2 and r.effective_mass_ratio == pytest.approx(1.0, rel=1e-3)
    # the reactive work m v dv over whole cycles cancels: 1e-6 of 2 pi U
    assert abs(r.loss_factor) < 1e-6
    t, v, f = _sinusoid(0.05, 0.0, drive, cycles=1.5)
    assert forced_response(t, v, f, drive) is None  # no whole cycle after the first


# --- one sphere on a shaken floor, every engine -------------------------------------------------

ENGINES = [
    "reference",
    pytest.param("liggghts", marks=[pytest.mark.engine, pytest.mark.requires_engine("liggghts")]),
    pytest.param("yade", marks=[pytest.mark.engine, pytest.mark.requires_engine("yade")]),
]


def rolling_run(engine: str, ratio: float, tmp_path) -> tuple[dict, float, float]:
    """The forced metrics of the sphere at a peak box acceleration of `ratio` x 3.5 mu g,
    with the sphere's mass and mu m g."""
    base = load_scene(SCENES / "rolling_sphere.yaml")
    mu, f = base.contact.friction.particle_wall, base.container.excitation.frequency
    amplitude = ratio * 3.5 * mu * GRAVITY / (2 * math.pi * f) ** 2
    sc = load_scene(SCENES / "rolling_sphere.yaml", {"container": {"excitation": {"amplitude": amplitude}}})
    trace = get_engine(engine).run(sc, tmp_path / f"{engine}-{ratio}")
    assert trace.meta["columns_doc"].get("f_particles") or engine == "reference"
    m = sc.particles.total_mass
    return case_metrics(sc, trace)["forced"], m, mu * m * GRAVITY


@pytest.mark.parametrize("engine", ENGINES)
def test_a_sphere_rolls_below_and_slips_above_3_5_mu_g(engine, tmp_path):
    below, m, cap = rolling_run(engine, 0.98, tmp_path)
    above, _, _ = rolling_run(engine, 1.02, tmp_path)
    # rolling: F_p = -(2/7) m X''. Measured m_eff / (2m/7) = 1.0007 on all three engines
    # (the central-difference bias (omega h)^2 / 6 of X''); the brief's 2 %
    assert below["effective_mass"] == pytest.approx(2 * m / 7, rel=0.02)
    assert below["peak_force"] == pytest.approx(0.98 * cap, rel=0.02)
    # nothing dissipated: measured eta 2e-8 (reference), 2e-5 (LIGGGHTS), 6e-5 (YADE: the
    # tangential dashpot); a slip over the cycles would be the 3e-4 measured above
    assert abs(below["loss_factor"]) < 1e-4
    # slipping: the force is capped at mu m g (measured to 1e-5; rolling would give 1.02),
    # and it dissipates (measured eta 2.7e-4 to 3.3e-4)
    assert above["peak_force"] == pytest.approx(cap, rel=0.005)
    assert above["loss_factor"] > 2 * max(below["loss_factor"], 1e-4)


def test_the_steady_fit_recovers_amplitude_and_lag_past_a_skipped_transient():
    from damper_analysis.results.forced import amplitude_reduction, steady_response

    f, amp, lag = 9.0, 3e-3, 1.06
    w = 2 * math.pi * f
    t = np.arange(0.0, 7.2 / f, 1.0 / (f * 50))
    # the steady response plus a start transient decaying at zeta omega_n = 12.6 /s
    x = amp * np.sin(w * t - lag) + 2e-3 * np.exp(-12.6 * t) * np.cos(63.0 * t)
    r = steady_response(t, x, f, skip=4)
    assert r.cycles == 3
    # what is left of the transient after 4 periods, 2e-3 exp(-5.6) = 7e-6, is 2e-3 of amp
    assert r.amplitude == pytest.approx(amp, rel=3e-3) and r.phase == pytest.approx(lag, rel=3e-3)
    wrong = steady_response(t, x, f, skip=0)  # fitting the transient too: off by more than 1 %
    assert abs(wrong.amplitude / amp - 1) > 0.01 or abs(wrong.phase / lag - 1) > 0.01
    assert amplitude_reduction(1.0e-3, 4.0e-3) == pytest.approx(0.75)


# --- the force-driven box, its fill absent, every engine ----------------------------------------

# The start transient decays as exp(-zeta omega_n t) (zeta = 0.2 in driven_box.yaml); the fit
# skips the first 4 periods (0.44 s, 5.6 e-folds: what is left of the transient is below 0.4 %
# of its initial size, itself of the order of the steady amplitude) and takes the last 3.
DRIVEN_SKIP = 4


@pytest.mark.parametrize("engine", ENGINES)
def test_a_force_driven_empty_box_reaches_the_closed_form_steady_response(engine, tmp_path):
    from damper_analysis.model.derived import steady_amplitude, steady_phase
    from damper_analysis.results.forced import steady_response

    sc = load_scene(SCENES / "driven_box.yaml")
    c, (force, f) = sc.container, sc.drive
    w = 2 * math.pi * f
    trace = get_engine(engine).run(sc, tmp_path / engine)
    tab = trace.table
    r = steady_response(tab["t"].to_numpy(), tab["box_x"].to_numpy(), f, DRIVEN_SKIP)
    assert r is not None and r.cycles == 3
    # measured: amplitude +4.5e-4 (reference, LIGGGHTS), +7.4e-4 (YADE); lag +1.5e-4, +6.5e-4
    assert r.amplitude == pytest.approx(steady_amplitude(force, c.stiffness, c.mass, c.damper, w), rel=0.01)
    assert r.phase == pytest.approx(steady_phase(c.stiffness, c.mass, c.damper, w), rel=0.01)
    metrics = case_metrics(sc, trace)
    # the input work closes the balance: measured 1e-8 (reference), 9e-6 (LIGGGHTS), 3e-5 (YADE)
    # of E(0) + W; asked ~10x each (an input work off by one step's share, 1/1500 a cycle,
    # or a lost damper term shows at 1e-3 and above)
    assert metrics["work_input"] > 0.02  # about 0.028 J, most of it taken by the damper
    assert metrics["balance_residual_max"] < {"reference": 1e-7, "liggghts": 1e-4, "yade": 3e-4}[engine]
    # without its input column the same trace would miss the whole work: the residual is the work
    assert trace.has("e_input")


def test_a_force_drive_names_its_missing_or_misplaced_fields():
    from damper_analysis.model.scene import SceneError

    with pytest.raises(
        SceneError, match=r"excitation.*'force' needs amplitude \(N\) and frequency \(Hz\); missing: frequency"
    ):
        load_scene(SCENES / "driven_box.yaml", {"container": {"excitation": {"frequency": None}}})
    # a prescribed motion has no spring: the box's mass given with it is refused, naming the kinds
    with pytest.raises(SceneError, match=r"container.mass is only used with excitation kind 'free_decay' or 'force'"):
        load_scene(
            SCENES / "driven_box.yaml",
            {"container": {"damper": None, "excitation": {"kind": "harmonic"}}, "effects": {"damper": False}},
        )
    with pytest.raises(SceneError, match=r"container.stiffness is required for excitation kind 'force'"):
        load_scene(SCENES / "driven_box.yaml", {"container": {"stiffness": None}})
    with pytest.raises(SceneError, match=r"amplitude"):
        load_scene(SCENES / "driven_box.yaml", {"container": {"excitation": {"amplitude": -0.5}}})


# --- a locked fill dissipates nothing, every engine ----------------------------------------------

# The fill locked: the rolling sphere's box shortened along x to the sphere's diameter (plus
# 1e-9 of it, as the scene must fit the sphere: an 8 pm play, far below the 1 nm Hertz
# overlap of m X'' on a steel wall), so both x walls hold it and it can neither roll (its
# wall contacts would slide) nor slide. Below its rolling threshold (Gamma = 0.1) it moves
# with the box: F_p = -m X'', nothing dissipated per cycle.
CLAMPED = {"inner_size": [0.008 * (1 + 1e-9), 0.012, 0.012]}


@pytest.mark.parametrize("engine", ENGINES)
def test_a_locked_fill_dissipates_nothing_per_cycle_within_the_balance_residual(engine, tmp_path):
    base = load_scene(SCENES / "rolling_sphere.yaml")
    f = base.container.excitation.frequency
    w = 2 * math.pi * f
    amplitude = 0.1 * GRAVITY / w**2
    sc = load_scene(SCENES / "rolling_sphere.yaml", {"container": {**CLAMPED, "excitation": {"amplitude": amplitude}}})
    trace = get_engine(engine).run(sc, tmp_path / engine)
    metrics = case_metrics(sc, trace)
    m = sc.particles.total_mass
    two_pi_u = 2 * math.pi * 0.5 * m * (amplitude * w) ** 2  # 1.0e-7 J
    # locked: m_eff = m (measured 1.0008 m on the three engines: the fit's (omega h)^2 / 6)
    assert metrics["forced"]["effective_mass"] == pytest.approx(m, rel=0.01)
    # the energy dissipated per cycle (tallies; LIGGGHTS: the balance's closing term) over the
    # whole cycles after the first (the release jolt dissipates 1.6e-8 J in it): measured
    # 9.0e-13 J (reference, LIGGGHTS), 8.3e-13 J (YADE). Bound: the engine's own largest
    # balance residual over the run (measured 6.6e-12 J reference, 1.1e-10 J YADE; LIGGGHTS
    # has none of its own, its dissipation closes the balance) and at least 1e-4 of 2 pi U,
    # 1e-11 J, what the force column's work integral resolves (its W per cycle, measured
    # 1.4e-4 and 2.7e-4 of 2 pi U, is asserted below). A sphere with a 1 um play rattles
    # between the walls and dissipates more than 1e-9 J per cycle.
    residual = float(np.max(np.abs(trace.balance_residual())))
    bound = max(residual, 1e-4 * two_pi_u)
    assert abs(metrics["energy_per_cycle"]) < bound, (metrics["energy_per_cycle"], bound)
    assert abs(metrics["forced"]["loss_factor"]) < 1e-3
