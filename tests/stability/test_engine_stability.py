"""Hard cases of config/studies/stability.yaml on LIGGGHTS and YADE (marked `engine`), the
shortened `ci` variant with each engine's own `per_engine` entry; and an overridden unstable
step that must fail the run on both engines instead of producing numbers.

Every run asks the adapter for the max_overlap_ratio column (run option max_overlap: the
largest overlap, looked for at least 10 times per Hertz contact) and is judged by
damper_analysis.stability.violations: no NaN, nothing escaped, overlap below the case's
fraction of the radius, stored energy never above E0 + work input, balance residual.

What the residual means differs by engine (see each sidecar's columns_doc):
- LIGGGHTS reports no dissipation: the adapter closes the contact dissipation from the
  balance itself, so the residual is zero or the box's own coupling balance and proves
  nothing about the contacts. It is not checked (violations(balance=False)); the energy
  excess over E0 + work input still is.
- YADE tallies every mechanism itself (Law2 normDampDissip, shearDampDissip,
  frictionDissipation; the damper and input work in the script), so its residual is a real
  check, bounded by its second-order tallies: per_engine.yade.balance_tolerance; an
  energy gain has its own bound (gain_tolerance) on every engine.

Budget about 120 s on 2 cores. dense_fill is left out on YADE: 400 spheres in sustained
contact cost it ~60 s even in the ci variant (LIGGGHTS: ~10 s); the pipeline's stability
target runs it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from damper_analysis.engines import EngineError
from damper_analysis.engines.base import energy_growth
from damper_analysis.model.derived import stable_derived
from damper_analysis.model.scene import deep_merge, load_scene
from damper_analysis.results.trace import SIDECAR, TABLE, Trace
from damper_analysis.runner import run_scene
from damper_analysis.studies.stability import balance_checked, load_cases, relative_residual, violations
from reference_solver.solver import ENERGY_GROWTH_TOLERANCE

CASES = load_cases()
ENGINES = ("liggghts", "yade")
LEFT_OUT = {("dense_fill", "yade")}
RUNS = [(c, e) for e in ENGINES for c in CASES if e in c.engines and (c.name, e) not in LEFT_OUT]


def installed(engine: str):
    """Skipped when the engine is missing; a failure in CI (tests/conftest.py)."""
    return pytest.mark.requires_engine(engine)


@pytest.mark.engine
@pytest.mark.parametrize("case,engine", [pytest.param(c, e, marks=installed(e), id=f"{e}-{c.name}") for c, e in RUNS])
def test_hard_case_is_stable(case, engine, tmp_path):
    scene = case.scene(ci=True, engine=engine)
    trace, _ = run_scene(scene, engine, tmp_path, max_overlap=True)
    # every check has its input: an absent column would pass silently
    assert trace.has("max_overlap_ratio") and trace.meta["escaped"] == 0
    assert trace.has("e_input") == (scene.box_motion == "harmonic")
    assert np.all(trace.table["max_overlap_ratio"] >= 0) and trace.table["max_overlap_ratio"].max() > 0
    assert violations(trace, case.for_engine(engine), balance=balance_checked(engine)) == []


@pytest.mark.engine
@pytest.mark.parametrize("engine", [pytest.param(e, marks=installed(e)) for e in ENGINES])
def test_overridden_unstable_step_fails_the_run_instead_of_producing_numbers(engine, tmp_path):
    # Ten times the stability limit, with the explicit override, the first hard case: the
    # run must detect the blow-up (energy growth, escape or NaN) and fail naming it, keep
    # its log, and leave no trace (a stale one from an earlier run is removed).
    (tmp_path / TABLE).write_text("t\n0\n")
    (tmp_path / SIDECAR).write_text("{}")
    base = load_scene(CASES[0].scene_path, CASES[0].overrides)
    dt = 10 * stable_derived(base).critical_step
    scene = load_scene(
        CASES[0].scene_path,
        {
            **CASES[0].overrides,
            "numerics": {
                "timestep_fraction": None,
                "timestep": dt,
                "allow_unstable_timestep": True,
                "duration": 0.05,
                "settling_time": 0.05,
            },
        },
    )
    with pytest.raises(EngineError, match=r"energy growth|escape|NaN") as err:
        run_scene(scene, engine, tmp_path, max_overlap=True)
    assert err.value.log is not None and err.value.log.is_file()
    assert not (tmp_path / TABLE).exists() and not (tmp_path / SIDECAR).exists()


def _trace(e_kin: np.ndarray, e_input: np.ndarray | None = None) -> Trace:
    table = pd.DataFrame({"t": np.arange(len(e_kin)) * 1e-3, "e_part_kin": e_kin})
    if e_input is not None:
        table["e_input"] = e_input
    return Trace(table, {"dt": 1e-6})


def test_energy_growth_is_read_from_the_trace():
    # What the LIGGGHTS and YADE adapters check after a run that finished: stored energy
    # above E0 + work input by more than the tolerance is a blow-up, at the first row over.
    flat = np.full(5, 1.0)
    assert energy_growth(_trace(flat)) is None
    grown = flat + np.array([0, 0, 0.5, 2, 3]) * ENERGY_GROWTH_TOLERANCE
    message = energy_growth(_trace(grown))
    assert message is not None and message.startswith("energy growth at t = 0.003 s")
    # the same growth paid for by work input is no blow-up
    assert energy_growth(_trace(grown, e_input=grown - 1.0)) is None


def _stable_trace(**columns) -> Trace:
    n = 5
    table = pd.DataFrame({"t": np.arange(n) * 1e-3, "e_part_kin": np.full(n, 1.0), "e_diss_total": np.zeros(n)})
    for k, v in columns.items():
        table[k] = v
    return Trace(table, {"dt": 1e-6, "escaped": 0})


def test_a_missing_or_unreadable_overlap_fails_the_checks_loudly():
    # NaN > limit is False: without its own check an absent or NaN column would pass
    case = CASES[0]
    assert violations(_stable_trace(max_overlap_ratio=np.full(5, 0.01)), case) == []
    missing = violations(_stable_trace(), case)
    assert len(missing) == 1 and "no max_overlap_ratio column" in missing[0]
    nan = violations(_stable_trace(max_overlap_ratio=[0.01, np.nan, np.nan, np.nan, np.nan]), case)
    assert any("non-finite" in v for v in nan) and any("max_overlap_ratio" in v for v in nan)
    over = violations(_stable_trace(max_overlap_ratio=np.full(5, 2 * case.max_overlap_ratio)), case)
    assert len(over) == 1 and "exceeds" in over[0]


def test_an_energy_gain_fails_within_a_loose_balance_bound():
    # YADE's bound at 0.9 of the step limit is 1e-2 of E0 + work: a run that gains 0.2 % of
    # its energy stays inside it, and must still fail, on the gain's own bound (1e-3)
    (case,) = [c.for_engine("yade") for c in CASES if c.name == "step_near_limit"]
    assert case.gain_tolerance < 2e-3 < case.balance_tolerance
    gained = _stable_trace(max_overlap_ratio=np.full(5, 0.01), e_part_kin=[1.0, 1.0, 1.0, 1.002, 1.002])
    assert relative_residual(gained) == pytest.approx(2e-3, rel=1e-3)
    bad = violations(gained, case)
    assert len(bad) == 1 and "stored energy exceeds E0 + work input by 0.002" in bad[0], bad
    lost = _stable_trace(max_overlap_ratio=np.full(5, 0.01), e_part_kin=[1.0, 1.0, 1.0, 0.998, 0.998])
    assert violations(lost, case) == []  # the same error the other way is the balance's, within 1e-2


@pytest.mark.engine
@installed("yade")
def test_yade_balance_residual_is_second_order_in_the_step(tmp_path):
    """YADE's tallies are second order (templates/yade/midstep.py.j2 adds the half-step term
    that Law2, counting with the velocity half a step before the kick, leaves out): with the
    mid-step pass on every step, halving the step of step_near_limit (0.9 -> 0.45 of the
    limit) divides the residual by 4 (measured 1.92e-3 -> 4.59e-4, 4.17; 4.35 again for
    0.45 -> 0.225). A first-order tally (the old 2.11) or a mechanism left out (no shrinking)
    fails. Asked 3.2-5.2. The default pass every 10 steps samples the same term (its
    residual, 0.9-1.1e-3 here, is within stability.yaml's per_engine.yade tolerances)."""
    (case,) = [c for c in CASES if c.name == "step_near_limit"]
    residual = {}
    for fraction in (0.9, 0.45):
        over = deep_merge(case.overrides, deep_merge(case.ci_overrides, case.per_engine["yade"].get("ci", {})))
        scene = load_scene(case.scene_path, deep_merge(over, {"numerics": {"timestep_fraction": fraction}}))
        trace, _ = run_scene(scene, "yade", tmp_path / f"f{fraction}", midstep_every=1, midstep_release_every=1)
        residual[fraction] = relative_residual(trace)
    assert residual[0.9] > 1e-4  # the step's error is measurable above round-off
    assert 3.2 < residual[0.9] / residual[0.45] < 5.2, residual
