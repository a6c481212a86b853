"""The deterministic comparison of the accuracy study (studies/accuracy_deterministic.py):
one released bed, the same rows, an exactly zero difference between identical settings and
a difference that shrinks with the step (real short reference runs; results/divergence.py's
own closed-form tests are tests/test_divergence.py)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import SCENES

from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene
from damper_analysis.results.divergence import difference
from damper_analysis.results.regression import ORDER_BOUNDS, power_law
from damper_analysis.results.trace import Trace
from damper_analysis.studies.accuracy_deterministic import (
    Setting,
    bed_positions,
    bed_scene,
    comparison,
    deterministic_study,
    exact_step,
    separated,
)
from damper_analysis.studies.tables import StudyError

ROW = 1e-4  # s between rows: the steps are made to divide it
DURATION = 1e-3  # s: inside the step horizon (the errors stay ordered by the step ~2 ms)


def test_exact_step_divides_the_row_interval():
    dt = exact_step(2.9953e-7, ROW)
    assert dt <= 2.9953e-7 and ROW / dt == pytest.approx(round(ROW / dt), abs=1e-9)


def test_separated_moves_overlapping_spheres_apart_by_little():
    r = 0.002
    low, high = np.array([-0.01, -0.01, r]), np.array([0.01, 0.01, 0.02])
    pos = np.array([[0.0, 0.0, r], [2 * r - 2e-8, 0.0, r], [0.0, 2 * r - 1e-8, r]])
    out, moved = separated(pos, r, low, high)
    dist = np.linalg.norm(out[:, None] - out[None], axis=2) + np.eye(3)
    assert dist.min() >= 2 * r and moved < 1e-7


@pytest.fixture(scope="module")
def bed_runs(tmp_path_factory):
    """The baseline's bed of seed 1 settled once, then run from it on the reference at
    four steps (one of them twice) for DURATION s."""
    base = load_scene(SCENES / "baseline.yaml", {"container": {"damper": 0.59}})
    pos, moved = bed_positions(base)
    runs = {}
    for name, f in [("f0.05", 0.05), ("f0.1", 0.1), ("again", 0.1), ("f0.2", 0.2), ("f0.4", 0.4), ("f0.8", 0.8)]:
        setting = load_scene(
            SCENES / "baseline.yaml", {"container": {"damper": 0.59}, "numerics": {"timestep_fraction": f}}
        )
        scene = bed_scene(setting, pos, DURATION, ROW)
        runs[Setting(name, f, 1.0)] = get_engine("reference").run(scene, tmp_path_factory.mktemp(name))
    return runs, moved


def test_the_released_bed_is_the_settled_one(bed_runs):
    _, moved = bed_runs
    assert moved < 1e-6  # m: the separation moved no sphere by more than 1/4000 of its radius


def test_identical_settings_compare_exactly_zero(bed_runs):
    runs, _ = bed_runs
    by_name = {s.name: tr for s, tr in runs.items()}
    d = difference(by_name["again"], by_name["f0.1"])
    assert np.all(d.box == 0.0) and np.all(d.energy == 0.0)  # deterministic to the bit


def test_difference_shrinks_with_the_step(bed_runs):
    runs, _ = bed_runs
    plain = {s: tr for s, tr in runs.items() if s.name != "again"}
    table, summary = comparison(plain, parting=1e-3, times=[DURATION])
    err = table.set_index("setting")[f"box_error@{DURATION:g}"]
    # against the finest (0.05) after 1 ms: a factor 4 in the step at least doubles it
    # (measured x3.0 from 0.1 to 0.4; the error's order ~1 with a scatter from where each
    # contact's start falls in a step: 0.4 was below 0.2 for the first 0.7 ms)
    assert 0 < err["f0.1"] < err["f0.4"] / 2
    assert err["f0.1"] < err["f0.2"] < err["f0.4"] < err["f0.8"]  # ordered by the step at 1 ms
    assert err["f0.8"] < 1e-6  # of the release amplitude: resolved far below 1e-4
    # The errors (measured 2.5, 4.6, 7.4, 15e-8) rise as f^0.8 on a log-log line, resolved
    # above 0; against the finest run's own error, a (f^p - 0.05^p), the order is not
    # resolved on 4 steps (p 0.34, 95 % regression t-CI [0.05, 1.01], n = 4), so no step
    # horizon is claimed here: the comparison reports what it can resolve.
    line = power_law(np.array([0.1, 0.2, 0.4, 0.8]), err[["f0.1", "f0.2", "f0.4", "f0.8"]].to_numpy())
    assert 0.5 < line.p.low and line.p.high < 1.5
    assert summary["orders"][f"{DURATION:g}"]["box"]["p_low"] >= ORDER_BOUNDS[0]


def _synthetic(fraction: float, order: float, t: np.ndarray) -> Trace:
    """A run whose box leaves the exact motion by 1e-3 f^order t (m) and whose dissipated
    energy by 1e-4 f^order t (J): a step error of a known order that grows in time."""
    x = 0.005 * np.cos(20 * t) + 1e-3 * fraction**order * t
    v = np.gradient(x, t)
    e = 0.01 * t + 1e-4 * fraction**order * t
    table = pd.DataFrame({"t": t, "box_x": x, "box_v": v, "e_box_kin": v**2, "e_spring": 200 * x**2, "e_diss_total": e})
    return Trace(table, {"dt": fraction * 1e-6})


@pytest.mark.parametrize("order", [1.0, 2.0])
def test_comparison_recovers_a_known_order_and_horizon(order):
    t = np.linspace(0.0, 0.01, 101)
    runs = {Setting(f"f{f:g}", f, 1.0): _synthetic(f, order, t) for f in (0.0125, 0.05, 0.1, 0.2, 0.4)}
    table, summary = comparison(runs, parting=1.0, times=[0.001, 0.01])
    assert summary["finest"] == "f0.0125"
    for when in ("0.001", "0.01"):
        for what in ("box", "energy"):
            # the errors are exactly a (f^p - f0^p) t: the profile fit is exact to its tolerance
            assert summary["orders"][when][what]["p"] == pytest.approx(order, abs=1e-6)
    assert summary["horizon"] == pytest.approx(0.01)  # ordered by the step to the end
    err = table.set_index("setting")["box_error@0.01"]
    assert err["f0.0125"] == 0.0
    assert err["f0.4"] == pytest.approx(1e-3 * (0.4**order - 0.0125**order) * 0.01 / 0.005, rel=1e-9)
    assert table["parting_time"].isna().all()  # never 1 x A0 apart


BLOCK = {
    "seeds": [1, 2],
    "engine_seeds": {"yade": 1},
    "duration": 0.01,
    "output_interval": 1e-4,
    "parting": 1e-3,
    "times": [0.001],
    "finer": {"reference": [0.025, 0.05], "yade": [0.05]},
    "variants": {"yade": {"mid1": {"midstep_release_every": 1}}},
}


def test_the_plan_runs_every_setting_and_the_variants_at_the_default():
    cases = {
        "reference": [("timestep", "f010"), ("softening", "E0p1_f020")],
        "yade": [("timestep", "f010"), ("softening", "E0p1_f020")],
    }
    study = deterministic_study(
        BLOCK, SCENES / "baseline.yaml", cases, ("timestep", "f010"), ("softening", "E0p1_f020")
    )
    keys = [tuple(r.keys[k] for k in study.KEYS) for r in study.planned_runs(["reference", "yade"])]
    assert len(keys) == len(set(keys))
    ref = {k for k in keys if k[2] == "reference"}
    assert ref == {
        (a, b, "reference", "default", s)
        for a, b in [*cases["reference"], ("finer", "f0p025"), ("finer", "f0p05")]
        for s in (1, 2)
    }
    yade = {k for k in keys if k[2] == "yade"}
    assert ("softening", "E0p1_f020", "yade", "mid1", 1) in yade and all(k[4] == 1 for k in yade)
    assert len(yade) == 3 + 1  # three settings on one seed, and the variant at the default
    assert study.source("finer", "f0p05") == ("timestep", "f010", {"numerics.timestep_fraction": 0.05})


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"duration": 0.01005}, "whole number of output intervals"),
        ({"times": [0.02]}, "past the duration"),
        ({"parting": 1.5}, "parting"),
        ({"finer": {"lammps": [0.05]}}, "not engines"),
        ({"variants": {"yade": {"default": {}}}}, "the engine's own options"),
        ({"seeds": []}, "seeds"),
    ],
)
def test_a_bad_deterministic_block_is_refused_naming_the_field(change, field):
    with pytest.raises(StudyError, match=field):
        deterministic_study(
            {**BLOCK, **change}, SCENES / "baseline.yaml", {"reference": []}, ("timestep", "f010"), None
        )


def test_the_step_horizon_ends_where_the_error_stops_telling_the_step():
    # errors of order 1 in the step up to 5 ms, then the same for every step (chaos has
    # mixed the runs): the horizon is the last time before
    t = np.linspace(0.0, 0.01, 101)
    rng = np.random.default_rng(8)
    runs = {}
    for f in (0.0125, 0.05, 0.1, 0.2, 0.4):
        tr = _synthetic(f, 1.0, t)
        exact = 0.005 * np.cos(20 * t)
        # past 5 ms a difference 10x the ordered one, of a size drawn per run
        mixed = np.where(t > 0.005, exact + 1e-2 * rng.uniform(0.5, 1.5) * t, tr.table["box_x"].to_numpy())
        runs[Setting(f"f{f:g}", f, 1.0)] = Trace(tr.table.assign(box_x=mixed), tr.meta)
    _, summary = comparison(runs, parting=1.0, times=[0.001])
    assert 0.004 <= summary["horizon"] < 0.006
