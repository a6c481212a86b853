"""The YADE adapter: rendered scripts, and runs of the real `yade` (marked `engine`).

Each engine test asserts a physical fact against an independent yardstick: the requested
restitution (single drop), the reference solver (one sphere in the free box), the energy
balance (baseline fill, harmonic forcing). Runs are short: about a minute in all.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import SCENES

from damper_analysis.engines import get_engine
from damper_analysis.engines.base import EngineError
from damper_analysis.engines.yade.adapter import YadeEngine
from damper_analysis.engines.yade.contact import plane_contact_wall_material
from damper_analysis.engines.yade.reader import FINAL
from damper_analysis.engines.yade.script import SCRIPT
from damper_analysis.model.materials import library
from damper_analysis.model.scene import load_scene
from damper_analysis.results.trace import STORED, read_trace

needs_yade = pytest.mark.requires_engine("yade")  # a failure in CI when missing (conftest)


def scene(name: str, overrides: dict | None = None):
    return load_scene(SCENES / f"{name}.yaml", overrides)


def script(name: str, tmp_path: Path, overrides: dict | None = None) -> str:
    text = YadeEngine().render(scene(name, overrides), tmp_path / name).read_text()
    compile(text, SCRIPT, "exec")  # valid Python for YADE's interpreter
    return text


# -- rendering ----------------------------------------------------------------------------

# Code that exists only for an effect (regular expressions, per line): names the pieces
# define or the calls they make.
EFFECT_CODE = {
    "friction": ["frictAngle", "MU_PP", "betas", "shear_elastic_energy", "e_diss_friction", "stick_work"],
    "gravity": ["gravity=", "^G = ", "e_part_pot"],
    "damper": ["DAMPER", "^C = ", "damper_force", "e_diss_damper"],
    "settling": ["SETTLE_STEPS", "PROGRESS settling"],
    "spring": ["^K = ", "setPermF", "e_spring", "box_energy", "MID_THIN_BELOW"],
    "harmonic": ["HarmonicMotionEngine", "e_input"],
}


def has(text: str, code: str) -> bool:
    return re.search(code, text, re.M) is not None


def test_effects_that_are_off_leave_no_code(tmp_path):
    # single_drop: fixed box, gravity only; one_particle_box: free box, no gravity, no damper
    drop = script("single_drop", tmp_path)
    for effect in ("friction", "damper", "settling", "spring", "harmonic"):
        for code in EFFECT_CODE[effect]:
            assert not has(drop, code), f"single_drop has {code!r} of effect {effect} that is off"
    for code in EFFECT_CODE["gravity"]:
        assert has(drop, code)
    box = script("one_particle_box", tmp_path)
    for effect in ("friction", "gravity", "damper", "settling", "harmonic"):
        for code in EFFECT_CODE[effect]:
            assert not has(box, code), f"one_particle_box has {code!r} of effect {effect} that is off"
    # the positive control: baseline has them all on (but no forcing)
    base = script("baseline", tmp_path)
    for effect in ("friction", "gravity", "damper", "settling", "spring"):
        for code in EFFECT_CODE[effect]:
            assert has(base, code), f"baseline lacks {code!r} of effect {effect}"
    assert "HarmonicMotionEngine" not in base


def test_script_starts_from_the_shared_packing(tmp_path):
    from damper_analysis.model.packing import pack

    text = script("baseline", tmp_path)
    pk = pack(scene("baseline"))
    for i in (0, pk.n - 1):
        assert f"({pk.pos[i][0]}, {pk.pos[i][1]}, {pk.pos[i][2]}, {pk.radius[i]}, 0," in text


@pytest.mark.parametrize("particle", ["steel_45Mn2", "lead", "polyacrylic_resin"])
def test_wall_material_gives_the_plane_contact_stiffness(particle):
    # YADE: kno = 4/3 E* sqrt(r/2) with E* = 1/(c_p + c_wall'); must equal 4/3 E*_true sqrt(r)
    lib = library()
    p, w = lib[particle], lib["steel_45Mn2"]
    E, nu = plane_contact_wall_material(p, w)
    Gw = E / (2 * (1 + nu))
    E_yade = 1 / ((1 - p.nu**2) / p.E + (1 - nu**2) / E)
    G_yade = 1 / ((2 - p.nu) / p.G + (2 - nu) / Gw)
    E_true = 1 / ((1 - p.nu**2) / p.E + (1 - w.nu**2) / w.E)
    G_true = 1 / ((2 - p.nu) / p.G + (2 - w.nu) / w.G)
    assert E_yade * math.sqrt(0.5) == pytest.approx(E_true, rel=1e-12)
    assert G_yade * math.sqrt(0.5) == pytest.approx(G_true, rel=1e-12)
    assert 0 <= nu < 0.5


def test_rolling_resistance_is_refused(tmp_path):
    over = {
        "effects": {"rolling_resistance": True},
        "contact": {"rolling_friction": {"particle_particle": 0.01, "particle_wall": 0.01}},
    }
    with pytest.raises(EngineError, match="rolling resistance"):
        YadeEngine().render(scene("baseline", over), tmp_path)


# -- runs of the real yade ------------------------------------------------------------------


def rebound_restitution(table: pd.DataFrame, m: float, r: float, g: float) -> float:
    """Restitution of the single bounce from the flight energy E = KE + m g z before and
    after it (constant in flight): v^2 at the floor (z = r) is 2 (E/m - g r). The contact
    (11 us) falls between rows; the row where the normal dissipation jumps is skipped."""
    energy = (table.e_part_kin + table.e_part_pot).to_numpy()
    hit = int(np.argmax(table.e_diss_normal.to_numpy() > 0))
    assert 10 < hit < len(table) - 10, "no bounce inside the run"
    e_in, e_out = energy[: hit - 1].mean(), energy[hit + 1 :].mean()
    return math.sqrt((e_out - m * g * r) / (e_in - m * g * r))


@pytest.mark.engine
@needs_yade
@pytest.mark.parametrize("e", [0.5, 0.7])
def test_single_drop_rebounds_with_the_requested_restitution(tmp_path, e):
    # 0.5 is where YADE's clipping matters most: the law's own coefficient would give 0.55.
    # The contact is resolved by ~45 steps (timestep_fraction 0.05): the time-stepping
    # error of e is ~0.2 %, well inside the 1 % asked for.
    s = scene("single_drop", {"contact": {"restitution": {"particle_particle": e, "particle_wall": e}}})
    trace = get_engine("yade").run(s, tmp_path)
    g0 = s.particles.groups[0]
    m = g0.material.density * math.pi * g0.diameter**3 / 6
    achieved = rebound_restitution(trace.table, m, g0.diameter / 2, 9.81)
    assert achieved == pytest.approx(e, rel=0.01)
    # The mapping gives YADE a law coefficient below e: its clipped law achieves more than
    # its coefficient (0.5 -> 0.5503, test_reference_contact). At 0.5 the damping ratio is
    # YADE's own value for en = 0.5 (its Thornton et al. 2013 fit, 0.2330, see the adapter)
    mapping = trace.meta["mappings"]["restitution_normal"]["particle_wall"]
    assert mapping["law_coefficient_clipped"] < e - 0.02
    if e == 0.5:
        assert mapping["betan"] == pytest.approx(0.2330, abs=2e-4)


@pytest.mark.engine
@needs_yade
def test_one_particle_box_agrees_with_the_reference_solver(tmp_path):
    # Same packing, same law (mapped), same box: the box displacement over the first 5
    # periods must agree within 1 % of the initial amplitude (measured: 0.29 %), and the
    # normal dissipation over the whole run (0.19 of E0) with the reference's tally within
    # 2 %: measured -0.45 % with the second-order tallies (+1.5 % with Law2's first-order
    # ones, the velocity half a step before the kick).
    s = scene("one_particle_box")
    run = get_engine("yade").run(s, tmp_path / "yade")
    yade = run.table
    ref = get_engine("reference").run(s, tmp_path / "reference").table
    period = 2 * math.pi * math.sqrt(s.container.mass / s.container.stiffness)
    assert np.allclose(yade.t, ref.t, rtol=0, atol=1e-9)
    first = (ref.t <= 5 * period).to_numpy()
    assert first.sum() > 900
    x0 = s.container.excitation.initial_displacement
    assert np.max(np.abs(yade.box_x[first] - ref.box_x[first])) < 0.01 * x0
    # there were impacts, and they took what the reference's tallies say
    assert yade.e_diss_normal.iloc[-1] > 0.1 * 0.5 * s.container.stiffness * x0**2
    assert yade.e_diss_normal.iloc[-1] == pytest.approx(ref.e_diss_normal.iloc[-1], rel=0.02)
    # The balance closes as the reference's does (its residual: 1.4e-4 of E0, the
    # leapfrog's O(dt^2) error at the ~13 impacts): measured 2.7e-4 of E0, asked 1e-3. The
    # first-order tallies alone were +2.9e-3 (1.5 % of the dissipated 0.19 E0), and the box
    # force held at the interval's mean position a hidden damper K dt / 2 (-7e-4).
    e0 = run.mechanical_energy()[0]
    assert np.max(np.abs(run.balance_residual())) < 1e-3 * e0


@pytest.mark.engine
@needs_yade
def test_baseline_balances_energy_by_mechanism(tmp_path):
    # 20 ms of settling, 30 ms of free decay (the box passes its equilibrium: the fill is
    # thrown against the walls). ~10 s on one core.
    s = scene("baseline", {"numerics": {"settling_time": 0.02, "duration": 0.03}})
    trace = get_engine("yade").run(s, tmp_path)
    t = trace.table
    e0 = trace.mechanical_energy()[0]
    assert set(STORED) <= set(t.columns)
    # balance: stored + dissipated - E(0), every term measured or tallied on its own. The
    # tallies are second order (Law2's plus their mid-step terms, sampled every 10 steps):
    # measured 2.0e-4 of E(0) (the impacts' own O(dt^2) errors move it by ~1e-4
    # from run to run), asked 6e-4; Law2's first-order tallies alone gave 1.3e-3 here (each
    # mechanism against the reference's: tests/test_agreement.py).
    assert np.max(np.abs(trace.balance_residual())) < 6e-4 * e0
    mechanisms = ["e_diss_normal", "e_diss_tangential", "e_diss_friction", "e_diss_damper"]
    end = t.iloc[-1]
    for name in mechanisms:
        assert end[name] > 0, f"no {name}"
    # the dashpots and the damper only take energy (the slip tally, the work of the capped
    # force in sliding steps, may return some of what the spring stored)
    for name in ("e_diss_normal", "e_diss_tangential", "e_diss_damper"):
        assert np.all(np.diff(t[name]) >= -1e-9 * e0), f"{name} is not cumulative"
    assert "e_diss_history" in t.columns  # the incremental spring's rest, booked (either sign)
    # no particle outside the container (centres inside the inner region less a radius,
    # up to the contact overlaps, < 1 % of a radius)
    final = (tmp_path / FINAL).read_text().splitlines()
    box_x = float(final[0].split()[1])
    xyzr = np.array([[float(v) for v in line.split()] for line in final[1:]])
    assert len(xyzr) == s.particles.count
    lx, ly, lz = s.container.inner_size
    slack = 0.01 * xyzr[:, 3]
    assert np.all(np.abs(xyzr[:, 0] - box_x) <= lx / 2 - xyzr[:, 3] + slack)
    assert np.all(np.abs(xyzr[:, 1]) <= ly / 2 - xyzr[:, 3] + slack)
    assert np.all((xyzr[:, 2] >= xyzr[:, 3] - slack) & (xyzr[:, 2] <= lz - xyzr[:, 3] + slack))
    assert read_trace(tmp_path).meta["engine"] == "yade"


SWITCHED = dict(midstep_every=10, midstep_release_every=1, midstep_release_periods=0.15)


@pytest.fixture(scope="module")
def switched(tmp_path_factory):
    """The baseline bed, 30 ms from release: the mid-step term sampled every step in a
    release phase of 0.15 periods (~15 ms), every 10 steps after it (and the box's energy
    never falls below the default thinning threshold, 5 % of its release energy)."""
    s = scene("baseline", {"numerics": {"settling_time": 0.02, "duration": 0.03}})
    return s, get_engine("yade").run(s, tmp_path_factory.mktemp("switched"), **SWITCHED)


TALLIES = ["e_diss_normal", "e_diss_tangential", "e_diss_friction", "e_diss_history"]


@pytest.mark.engine
@needs_yade
def test_mid_step_term_sampled_densely_in_the_release_phase(switched, tmp_path):
    # The mid-step term is sampled every `midstep_release_every` steps in the first
    # `midstep_release_periods` box periods, every `midstep_every` after. Sampled every
    # step in the release phase and every 10 steps after it, the tallies equal those
    # sampled every step throughout, bit for bit, until the phase ends, and part from them
    # after it; the balance closes in both (the sparse samples' error on 15 ms of this
    # bed: ~1e-4 of E0, asked 6e-4 as the baseline test).
    s, switched = switched
    exact = get_engine("yade").run(s, tmp_path / "exact", midstep_every=1, midstep_release_every=1)
    period = 2 * math.pi * math.sqrt(s.container.mass / s.container.stiffness)
    sidecar = switched.meta["mappings"]["energy_tallies"]
    release_end = sidecar["release_steps"] * switched.meta["dt"]
    assert sidecar["every_steps"] == 10 and sidecar["release_every_steps"] == 1
    assert release_end == pytest.approx(0.15 * period, rel=0.01)  # the box's natural period
    a, b = exact.table, switched.table
    before = (a.t < release_end - 2e-3).to_numpy()
    after = (a.t > release_end + 5e-3).to_numpy()
    assert before.sum() > 5 and after.sum() > 5
    assert np.array_equal(a.loc[before, TALLIES].to_numpy(), b.loc[before, TALLIES].to_numpy())
    assert not np.array_equal(a.loc[after, TALLIES].to_numpy(), b.loc[after, TALLIES].to_numpy())
    for run in (exact, switched):
        assert np.max(np.abs(run.balance_residual())) < 6e-4 * run.mechanical_energy()[0]


@pytest.mark.engine
@needs_yade
def test_mid_step_samples_thin_out_once_the_box_energy_is_below_the_threshold(switched, tmp_path):
    # After the release phase the interval is midstep_every x thin_below E_release / E_box,
    # at most thin_max x midstep_every, once E_box < thin_below E_release. Below a threshold
    # of 4 from the start (the interval capped at 4 x 10 steps after the release phase) the
    # run samples as that schedule says, where the unthinned run (its threshold, 5 %, not
    # reached in 30 ms) samples every 10 steps; their tallies are the same bits until the
    # phase ends, and the thinned run still closes the balance as the baseline test asks.
    s, unthinned = switched
    thinned = get_engine("yade").run(s, tmp_path / "thinned", midstep_thin_below=4.0, midstep_thin_max=4, **SWITCHED)
    sidecar = thinned.meta["mappings"]["energy_tallies"]
    assert sidecar["thin_below"] == 4.0 and sidecar["thin_max"] == 4
    release, steps = sidecar["release_steps"], round(s.numerics.duration / thinned.meta["dt"]) + 1
    # every step in the release phase; its last sample sets the next interval
    assert unthinned.meta["midstep_samples"] == pytest.approx(release + (steps - release) / 10, abs=2)
    assert thinned.meta["midstep_samples"] == pytest.approx(release + (steps - release) / 40, abs=2)
    before = (unthinned.table.t < release * thinned.meta["dt"] - 2e-3).to_numpy()
    assert before.sum() > 5
    a, b = unthinned.table.loc[before, TALLIES].to_numpy(), thinned.table.loc[before, TALLIES].to_numpy()
    assert np.array_equal(a, b)
    assert np.max(np.abs(thinned.balance_residual())) < 6e-4 * thinned.mechanical_energy()[0]


@pytest.mark.engine
@needs_yade
def test_harmonic_forcing_input_work_balances(tmp_path):
    # One sphere in a box driven at 6 mm, 12 Hz (the sphere rattles between the x walls):
    # the input work from the fill's momentum must close the balance (measured 0.54 % of
    # it) and match the reference solver's directly tallied power (measured +0.60 %).
    over = {
        "container": {
            "mass": None,
            "stiffness": None,
            "excitation": {"kind": "harmonic", "amplitude": 0.006, "frequency": 12.0, "initial_displacement": None},
        },
        "particles": {"positions": [[0.0, 0.0, 0.006]]},
        "numerics": {"duration": 0.2},
    }
    s = scene("one_particle_box", over)
    yade = get_engine("yade").run(s, tmp_path / "yade")
    ref = get_engine("reference").run(s, tmp_path / "reference").table
    w = yade.table.e_input.iloc[-1]
    assert w > 1e-4
    assert np.max(np.abs(yade.balance_residual())) < 0.01 * w
    assert w == pytest.approx(ref.e_input.iloc[-1], rel=0.02)


@pytest.mark.engine
@needs_yade
def test_failed_run_quotes_yade_and_writes_no_trace(tmp_path):
    # A step 200x the stable one: the sphere goes through the floor; the script stops with
    # its error, the adapter quotes it with the log path, and a stale trace is removed.
    (tmp_path / "trace.csv").write_text("t\n0\n")
    (tmp_path / "trace.json").write_text("{}")
    s = scene(
        "single_drop", {"numerics": {"timestep": 5e-5, "timestep_fraction": None, "allow_unstable_timestep": True}}
    )
    with pytest.raises(EngineError, match="left the container") as err:
        get_engine("yade").run(s, tmp_path)
    assert err.value.log == tmp_path / "yade.log" and err.value.log.is_file()
    assert "log:" in str(err.value)
    assert not (tmp_path / "trace.csv").exists() and not (tmp_path / "trace.json").exists()


def test_drive_piece_only_in_a_force_driven_script(tmp_path):
    driven = script("driven_box", tmp_path)
    assert "f += drive_force(n)" in driven and "F0 = 0.5" in driven and "('e_input', drive_work" in driven
    free = script("baseline", tmp_path)
    assert "drive_force" not in free and "e_input" not in free
