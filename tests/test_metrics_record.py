"""The metrics record (results/metrics.py `Metrics`): every key a run's metrics.json holds
is declared once with its unit, whatever the box does; the readers take their names from
it; a key nobody declared is refused before it is written."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from damper_analysis.results.metrics import DECAY_MEASURES, QUANTITIES, as_metrics, compute_metrics, names
from damper_analysis.results.trace import Trace
from damper_analysis.studies import aggregate, hypotheses

SI = {"", "1", "s", "m", "J", "1/s", "m/s"}


def box_trace(**columns) -> Trace:
    """A decaying box, 2 s at 1e-4 s (the damped oscillator of tests/test_metrics.py)."""
    t = np.arange(0.0, 2.0, 1e-4)
    x = 0.005 * np.exp(-3.0 * t) * np.cos(2 * math.pi * 10 * t)
    v = np.gradient(x, t)
    diss = 0.5 * 400 * (0.005**2 - x**2).clip(0)
    table = pd.DataFrame({"t": t, "box_x": x, "box_v": v, "e_spring": 0.5 * 400 * x**2, "e_diss_total": diss})
    for k, val in columns.items():
        table[k] = val(t)
    meta = {
        "engine": "synthetic",
        "engine_version": "0",
        "scene": "s",
        "scene_hash": "h",
        "dt": 1e-4,
        "steps": len(t),
        "wall_seconds": 1.0,
        "warnings": [],
    }
    return Trace(table, meta)


@pytest.mark.parametrize(
    "kind,extra",
    [
        ("free decay", {}),
        ("harmonic", {"forcing": {"frequency": 10.0, "amplitude": 0.001}, "fill_mass": 0.05}),
        ("force-driven", {"driving": {"force": 0.5, "frequency": 10.0}}),
    ],
)
def test_every_key_of_a_run_is_declared_with_an_si_unit(kind, extra):
    columns = {"e_input": lambda t: 0.0 * t, "f_particles": lambda t: 0.0 * t} if "forcing" in extra else {}
    m = compute_metrics(box_trace(**columns), 0.05, references={"tail_rate_damper": 1.0}, **extra)
    assert set(m) <= set(QUANTITIES), set(m) - set(QUANTITIES)
    assert set(names("about", "run")) <= set(m)  # every run has these
    assert ("crossing_time" in m) == (kind == "free decay")  # a driven box has no decay envelope
    assert {q.unit for q in QUANTITIES.values()} <= SI


def test_an_undeclared_metric_is_refused():
    with pytest.raises(KeyError, match=r"\['decay_speed'\] are not declared"):
        as_metrics({"decay_time": 1.0, "decay_speed": 2.0})


def test_the_readers_take_their_names_from_the_record():
    """The runs table has a column for every scalar of the run, decay and reference groups
    (and no retyped list beside them); the hypothesis study's measures are the record's."""
    m = compute_metrics(box_trace(), 0.05)
    row = aggregate.run_row(m, study="s", case="c", engine="e", seed=1)
    assert set(names("run", "decay", "reference", "flags")) <= set(row)
    assert math.isfinite(m["decay_time"]) and row["decay_time"] == m["decay_time"]
    assert math.isnan(row["knee_reference_amplitude"])  # not given: NaN, never a zero
    assert hypotheses.MEASURES is DECAY_MEASURES and set(DECAY_MEASURES.values()) <= set(names("decay"))
