"""results/divergence.py: the row-by-row difference of two runs is exactly zero for
identical runs, refuses rows that do not coincide, and, on an oscillator integrated by
schemes of known order, shrinks with the step at that order (recovered by
results/regression.py's power law against the finest run)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from damper_analysis.results.divergence import DivergenceError, difference
from damper_analysis.results.regression import power_law
from damper_analysis.results.trace import Trace

# A damped box on its spring: m x'' = -k x - c x', released from rest at A0.
M, K, C, A0 = 2.0, 800.0, 4.0, 0.005  # kg, N/m, N s/m, m (period 0.31 s, damping ratio 0.05)
ROW = 1e-3  # s between rows
ROWS = 100  # 0.1 s: a third of a period
SUBSTEPS = [4, 8, 16, 32, 64]  # steps per row of the compared runs
FINEST = 512  # steps per row of the run they are compared with


def _trace(t, x, v, e):
    table = pd.DataFrame({"t": t, "box_x": x, "box_v": v, "e_box_kin": 0.5 * M * v**2, "e_spring": 0.5 * K * x**2})
    table["e_diss_total"] = e
    return Trace(table, {"dt": float(t[1] - t[0])})


def _oscillator(substeps: int, scheme: str) -> Trace:
    """The box integrated with `substeps` steps per row by the symplectic Euler (order 1)
    or velocity Verlet (order 2) scheme; the damper's work summed by the same step."""
    dt = ROW / substeps
    x, v, e = A0, 0.0, 0.0
    rows = [(0.0, x, v, e)]
    for i in range(ROWS):
        for _ in range(substeps):
            if scheme == "euler":
                v += dt * (-K * x - C * v) / M
                x += dt * v
                e += dt * C * v * v
            else:  # velocity Verlet with the damping force at the half step's velocity
                a = (-K * x - C * v) / M
                vh = v + 0.5 * dt * a
                x += dt * vh
                v = (vh + 0.5 * dt * (-K * x) / M) / (1 + 0.5 * dt * C / M)
                e += dt * C * vh * vh
        rows.append(((i + 1) * ROW, x, v, e))
    t, xs, vs, es = (np.array(c) for c in zip(*rows))
    return _trace(t, xs, vs, es)


def test_identical_runs_differ_by_exactly_zero():
    a = _oscillator(8, "euler")
    d = difference(a, a)
    assert np.all(d.box == 0.0) and np.all(d.energy == 0.0)
    assert np.isnan(d.parting_time(1e-12))


def test_a_known_drift_gives_its_running_maximum_and_parting_time():
    t = np.linspace(0.0, 0.1, 101)
    x = A0 * np.cos(20 * t)
    a = _trace(t, x, np.gradient(x, t), 1e-4 * t)
    b = _trace(t, x + 1e-6 * t, np.gradient(x, t), 1e-4 * t)
    d = difference(b, a)
    assert d.box == pytest.approx(1e-6 * t / A0, rel=1e-9, abs=1e-15)  # |dx| grows: its own maximum
    # |dx| / A0 = 2e-4 t exceeds 1.05e-5 first at the row after t = 0.0525 s
    assert d.parting_time(1.05e-5) == pytest.approx(0.053, rel=1e-9)
    assert d.box_at(0.0505) == pytest.approx(2e-4 * 0.05, rel=1e-9)  # the row at or before


def test_rows_at_other_times_or_counts_are_refused():
    a = _oscillator(8, "euler")
    shifted = Trace(a.table.assign(t=a.table["t"] + 1e-7), a.meta)
    with pytest.raises(DivergenceError, match="the same times"):
        difference(shifted, a)
    with pytest.raises(DivergenceError, match="rows"):
        difference(Trace(a.table.iloc[:-1], a.meta), a)


@pytest.mark.parametrize(("scheme", "order"), [("euler", 1.0), ("verlet", 2.0)])
def test_the_difference_shrinks_at_the_schemes_order(scheme, order):
    finest = _oscillator(FINEST, scheme)
    steps = np.array([ROW / k for k in SUBSTEPS])
    box = np.array([difference(_oscillator(k, scheme), finest).box[-1] for k in SUBSTEPS])
    energy = np.array([difference(_oscillator(k, scheme), finest).energy[-1] for k in SUBSTEPS])
    assert np.all(np.diff(box) < 0) and np.all(np.diff(energy) < 0)  # ordered by the step
    for err in (box, energy):
        fit = power_law(steps, err, x0=ROW / FINEST)
        # the global error is C1 dt^p (1 + O(dt)): over 4..64 steps per row the higher-order
        # term moves the fitted order by at most 8e-4 (measured: Euler's energy); 0.01 is
        # 10x that. (No interval check: without noise the interval is the higher-order
        # term's scatter, +-3e-4, and need not hold the leading order.)
        assert fit.p.estimate == pytest.approx(order, abs=0.01)
