"""The analysis layer against values computed here independently of it: closed forms on
synthetic traces and hand-made tables (no engine). Every headline number passes through
these functions (metrics, envelope, crosscheck, aggregate, calibration, hypotheses), so
each test is built to fail on the slip a person would make in them: a window of 2
periods for 3, a linear for a logarithmic interpolation, a quadratic loss for the robust
one, an absolute tolerance for a relative one, `all` for `any`, a swapped pair, a missing
normalisation (tests/mutation/run_mutations.py makes these slips and checks that they fail)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT

from damper_analysis.results.envelope import crossing_time, fit_envelope
from damper_analysis.results.metrics import compute_metrics
from damper_analysis.results.trace import Trace
from damper_analysis.studies import hypotheses as H
from damper_analysis.studies.aggregate import seed_stats
from damper_analysis.studies.calibration import Evaluation, bracketing_search, standard_error

# --- the energy dissipated in the first 3 periods -----------------------------------------------

M, F0, ZETA, X0 = 0.1, 10.0, 0.05, 0.005
W = 2 * math.pi * F0
WD = W * math.sqrt(1 - ZETA**2)


def damped_box(duration: float = 0.6, dt: float = 1e-4) -> tuple[Trace, callable]:
    """x = X0 e^(-zeta w t) (cos wd t + zeta w / wd sin wd t): the free decay of a damped
    box released at rest from X0, its stored energy E(t) = m v^2 / 2 + k x^2 / 2 and its
    dissipation E(0) - E(t), all in closed form (every zero crossing of x is a period /
    2 apart: the period is 2 pi / wd exactly)."""
    t = np.arange(0.0, duration + dt / 2, dt)
    k = M * W**2
    env = X0 * np.exp(-ZETA * W * t)
    x = env * (np.cos(WD * t) + ZETA * W / WD * np.sin(WD * t))
    v = -env * (W**2 / WD) * np.sin(WD * t)
    stored = 0.5 * M * v**2 + 0.5 * k * x**2
    lost = stored[0] - stored
    table = pd.DataFrame(
        {"t": t, "box_x": x, "box_v": v, "e_box_kin": 0.5 * M * v**2, "e_spring": 0.5 * k * x**2,
         "e_diss_damper": lost, "e_diss_total": lost}
    )  # fmt: skip

    def energy(when: float) -> float:
        e = X0 * math.exp(-ZETA * W * when)
        xx = e * (math.cos(WD * when) + ZETA * W / WD * math.sin(WD * when))
        vv = -e * (W**2 / WD) * math.sin(WD * when)
        return 0.5 * M * vv**2 + 0.5 * k * xx**2

    return Trace(table, {"engine": "synthetic", "dt": dt}), energy


def test_the_energy_in_3_periods_is_the_closed_form():
    trace, energy = damped_box()
    m = compute_metrics(trace, 0.05)
    period = 2 * math.pi / WD
    # zero crossings interpolated linearly on a 1e-4 s grid (w dt = 6e-3): measured 3.5e-9
    assert m["period"] == pytest.approx(period, rel=3e-8)
    e0 = energy(0.0)
    expected = e0 - energy(3 * period)  # 1 - exp(-6 pi zeta / sqrt(1 - zeta^2)) = 85 % of E0
    assert expected == pytest.approx(e0 * (1 - math.exp(-2 * ZETA * W * 3 * period)), rel=1e-12)
    # read by linear interpolation between rows of a smooth tally: measured 2.8e-10; asked
    # 3e-9 (2 periods for 3 give 72 % of E0, 3 half periods 61 %)
    assert m["e_diss_3periods"] == pytest.approx(expected, rel=3e-9)
    # a run shorter than 3 periods has no such energy (NaN, not the last row's)
    short, _ = damped_box(duration=2.5 * period)
    assert math.isnan(compute_metrics(short, 0.05)["e_diss_3periods"])


# --- the threshold crossing -----------------------------------------------------------------------

OMEGA = 2 * math.pi * 9.0


def scaled_carrier(envelope, duration: float, dt: float = 1e-5) -> tuple[np.ndarray, np.ndarray]:
    """cos(omega t) with each half cycle scaled so that its peak lies on `envelope`
    exactly: the half-cycle peaks are envelope(n pi / omega), read exactly (a scaled cosine
    is what the crest fit fits)."""
    t = np.arange(0.0, duration, dt)
    half = np.round(OMEGA * t / math.pi)
    return t, envelope(half * math.pi / OMEGA) * np.cos(OMEGA * t)


def test_the_crossing_is_interpolated_in_log_amplitude_between_two_peaks():
    """An exponential envelope that halves every half cycle: the peaks straddle the
    threshold, and the crossing interpolated linearly in log amplitude between them is
    the exact t* = ln(1/q) / lambda; a linear interpolation in amplitude would be up to
    3.5-4.3 ms late here (measured, at each q below)."""
    lam = math.log(2) * OMEGA / math.pi
    t, x = scaled_carrier(lambda s: X0 * np.exp(-lam * s), 0.5)
    for q in (0.3, 0.05, 0.02):
        # measured within 3.1e-7 s (the crests' times, fitted between zero crossings
        # interpolated on a 1e-5 s grid); asked 3e-6 s, a half period being 56 ms
        assert crossing_time(t, x, q) == pytest.approx(math.log(1 / q) / lam, abs=3e-6)


def test_the_crossing_is_for_good_not_the_first_dip():
    """A peak that falls below the threshold and one after it that rises above again: the
    envelope has not decayed until the last peak above, so the crossing is after it."""
    peaks = [1.0, 0.6, 0.3, 0.15, 0.045, 0.06, 0.03, 0.02, 0.01]

    def env(s):
        n = np.round(s * OMEGA / math.pi).astype(int)
        return X0 * np.array(peaks + [0.01] * 20)[n]

    t, x = scaled_carrier(env, 1.0)
    half = math.pi / OMEGA
    # between peak 5 (0.06) and peak 6 (0.03), log-linear: ln(0.06/0.05) / ln(0.06/0.03) of a half period
    assert crossing_time(t, x, 0.05) == pytest.approx(half * (5 + math.log(1.2) / math.log(2)), abs=3e-6)


# --- the envelope fit's robust loss ------------------------------------------------------------------


def test_the_envelope_fit_is_not_pulled_by_kicked_up_peaks():
    """A viscous decay lambda = 1.2 /s over 3 s (54 peaks, one regime) whose every 6th
    peak from the 4th is kicked 30 % up (an impact on the box): the soft-L1 loss (scale
    5 % in log amplitude) weighs each kick as a ~linear, not a quadratic, residual, so the
    rate is still recovered. Measured: the rate 0.12 % off with the robust loss, 36 % off
    with least squares (which moves the knee to 2.8 s to follow the kicks); asked 1 %."""
    lam = 1.2

    def env(s):
        n = np.round(s * OMEGA / math.pi).astype(int)
        return X0 * np.exp(-lam * s) * np.where((n >= 4) & ((n - 4) % 6 == 0), 1.3, 1.0)

    t, x = scaled_carrier(env, 3.0, dt=1e-4)
    fit = fit_envelope(t, x)
    assert fit.converged and fit.n_peaks == 54
    assert fit.tail_rate == pytest.approx(lam, rel=0.01)


# --- aggregation over seeds -----------------------------------------------------------------------


def test_seed_statistics_of_a_hand_made_table():
    """Three seeds, one of which did not decay: the decay time's mean and sample standard
    deviation (n - 1) over the two that did, the energy's over all three."""
    runs = pd.DataFrame(
        {
            "study": "s", "case": "c", "engine": "reference", "seed": [1, 2, 3],
            "decay_time": [1.0, 1.4, math.nan], "e_diss_3periods": [0.10, 0.13, 0.16],
            "balance_residual_max": [1e-6, 3e-6, 2e-6],
        }
    )  # fmt: skip
    row = seed_stats(runs).iloc[0]
    assert (row["n_seeds"], row["n_decayed"]) == (3, 2)
    assert row["decay_time_mean"] == pytest.approx(1.2, rel=1e-12)
    assert row["decay_time_std"] == pytest.approx(math.sqrt(0.08), rel=1e-12)  # (0.2^2 + 0.2^2) / (2 - 1)
    assert row["e_diss_3periods_mean"] == pytest.approx(0.13, rel=1e-12)
    assert row["e_diss_3periods_std"] == pytest.approx(0.03, rel=1e-12)
    assert row["balance_residual_max"] == 3e-6  # the worst seed, not the mean
    assert standard_error([1.0, 1.4, math.nan]) == pytest.approx(math.sqrt(0.08 / 2), rel=1e-12)


# --- calibration: converged is a relative tolerance --------------------------------------------------


def test_calibration_converges_within_a_relative_tolerance_of_the_target():
    """T(C) = 2 M ln 20 / C (a viscous box's decay time): the search stops within
    tolerance x T* of the target, whatever the scale of T*. A target of 7 s and one of
    0.007 s (the same problem in other units) converge alike; an absolute tolerance of 0.01
    would take the small one for converged at the bracket's end (0.6 ms for 7 ms)."""

    for scale in (1.0, 1e-3):
        target = 7.0 * scale

        def f(c, s=scale):
            t = math.inf if c == 0 else s * math.log(20) * 0.2 / c
            return Evaluation(c, [t], t)

        res = bracketing_search(f, 0.0, 1.0, target, tolerance=0.01, max_evaluations=30)
        assert res.converged and abs(res.achieved - target) <= 0.01 * target
        assert res.value == pytest.approx(0.2 * math.log(20) / 7.0, rel=0.011)
        # a budget of 2 evaluations (the bracket's ends) cannot converge: T(1) = 0.6 s
        short = bracketing_search(f, 0.0, 1.0, target, tolerance=0.01, max_evaluations=2)
        assert short.bracketed and not short.converged


# --- hypotheses: scores, verdicts, the headline choice -----------------------------------------------


@pytest.fixture(scope="module")
def tiny_sets():
    """The tiny hypothesis study (.test/config/studies/hypotheses.yaml): sets today
    (number, material), cn09 and resin_sweep (an any_faster test over two resin points)."""
    return H.load_hypotheses(ROOT / ".test" / "config" / "studies" / "hypotheses.yaml")


def runs_of(means: dict[str, float], spread: float = 0.0, seeds: int = 4, study: str = "material") -> pd.DataFrame:
    """One row per case x seed, T = mean (1 + spread * u), u one of -1.5, -0.5, 0.5, 1.5
    (mean 0) in an order of its own for each case: a known mean, and paired differences
    with a known, non-zero spread."""
    rows = []
    for k, (case, m) in enumerate(means.items()):
        for s in range(1, seeds + 1):
            u = (s + k) % seeds - (seeds - 1) / 2
            t = m * (1 + spread * u)
            rows.append({"study": study, "case": case, "engine": "reference", "seed": s,
                         "crossing_time": t, "fit_decay_time": t, "knee_time": 0.3 * t})  # fmt: skip
    return pd.DataFrame(rows)


def verdict_of(s, runs: pd.DataFrame, test) -> str:
    """The verdict of one test of set `s` on `runs` (one engine), at the set's measure."""
    return next(v for t, v, _ in H.set_verdicts(s, runs, {}, s.measure) if t == test)


def test_rms_log_with_asymmetric_means(tiny_sets):
    """The shape error: RMS over the non-fitted cases of log(T/T_fit) - log(P/P_fit). On
    the tiny number study (paper n6 0.030, n12 0.0233, fit n12): our n6 three times the
    paper's ratio gives |log 3|; the paper's ratio itself gives 0, whatever the time scale."""
    study = tiny_sets.set("today").studies["number"]
    paper = {c: study.cases[c].paper_simulated for c in ("n6", "n12")}
    exact = H.score(runs_of({"n12": 5.0, "n6": 5.0 * paper["n6"] / paper["n12"]}, study="number"), study, "fit", 10)
    assert exact["rms_log"] == pytest.approx(0.0, abs=1e-12)
    off = H.score(runs_of({"n12": 5.0, "n6": 15.0 * paper["n6"] / paper["n12"]}, study="number"), study, "fit", 10)
    assert off["rms_log"] == pytest.approx(math.log(3), rel=1e-12)
    # a third the ratio: the same |log 3| (the sign is squared away)
    low = H.score(runs_of({"n12": 5.0, "n6": 5.0 / 3 * paper["n6"] / paper["n12"]}, study="number"), study, "fit", 10)
    assert low["rms_log"] == pytest.approx(math.log(3), rel=1e-12)


def test_any_faster_needs_one_resolved_point_and_refutes_only_when_all_are_slower(tiny_sets):
    s = tiny_sets.set("resin_sweep")
    (test,) = s.tests
    points = sorted(c for c in s.studies["material"].cases if c.startswith("resin_"))
    assert len(points) == 2
    a, b = points
    # paired differences resolved by far (0.5 % spread, Holm over the two): one point
    # faster, the other slower
    one = runs_of({"steel": 1.0, a: 0.8, b: 1.3}, spread=0.005)
    assert verdict_of(s, one, test) == "supported"
    both_slower = runs_of({"steel": 1.0, a: 1.2, b: 1.3}, spread=0.005)
    assert verdict_of(s, both_slower, test) == "refuted"
    # one slower, one within the noise (the same mean): neither supported nor refuted
    unclear = runs_of({"steel": 1.0, a: 1.3, b: 1.0}, spread=0.005)
    assert verdict_of(s, unclear, test) == "not resolved"


def test_the_overall_verdict_is_refuted_by_any_test_and_supported_only_by_all(tiny_sets):
    """Set today: the number order (paper n12 < n6) and the material order (paper steel <
    resin). Both orders as the paper's: supported; one not resolved: not resolved; one
    reversed: refuted, whatever the other says."""

    def verdict(number: dict, material: dict) -> str:
        runs = pd.concat([runs_of(number, 0.005, study="number"), runs_of(material, 0.005)])
        runs["set"] = "today"
        v = H.verdicts(tiny_sets, runs, {})
        return v[(v["set"] == "today") & (v["test"] == "overall") & v["own_measure"]]["verdict"].item()

    paper_material = tiny_sets.set("today").studies["material"].paper_order()
    fast, slow = paper_material
    assert verdict({"n12": 1.0, "n6": 1.5}, {fast: 1.0, slow: 1.5}) == "supported"
    assert verdict({"n12": 1.0, "n6": 1.0}, {fast: 1.0, slow: 1.5}) == "not resolved"
    assert verdict({"n12": 1.5, "n6": 1.0}, {fast: 1.0, slow: 1.5}) == "refuted"
    assert verdict({"n12": 1.0, "n6": 1.0}, {fast: 1.5, slow: 1.0}) == "refuted"


def test_the_headline_is_the_fit_only_where_its_spread_is_at_most_half_the_crossings_in_every_study():
    def cases(fit_spreads: dict[str, list[float]]) -> pd.DataFrame:
        rows = []
        for study, fits in fit_spreads.items():
            for i, f in enumerate(fits):
                rows.append({"set": "today", "study": study, "case": f"c{i}", "crossing_spread": 0.2,
                             "fit_spread": f, "knee_spread": 0.3})  # fmt: skip
        rows.append(
            {"set": "other", "study": "a", "case": "c0", "crossing_spread": 0.2, "fit_spread": 1.0, "knee_spread": 0.3}
        )  # fmt: skip  (another set: not read)
        return pd.DataFrame(rows)

    # medians 0.1 and 0.08 against 0.2: at most half in both studies
    both = H.headline_choice(cases({"a": [0.05, 0.1, 0.3], "b": [0.08, 0.08, 0.5]}), "today")
    assert both["headline"] == "fit"
    assert both["spreads"]["a"]["ratio_fit_to_crossing"] == pytest.approx(0.5, rel=1e-12)
    # one study at 0.11: the crossing, though the other study alone would choose the fit
    assert H.headline_choice(cases({"a": [0.05, 0.1, 0.3], "b": [0.11, 0.11, 0.11]}), "today")["headline"] == "crossing"
    # no study of the baseline set: the crossing (never the fit by default)
    assert H.headline_choice(cases({"a": [0.01]}), "nonesuch")["headline"] == "crossing"
