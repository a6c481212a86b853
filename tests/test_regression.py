"""The regressions of the accuracy study (results/regression.py) recover known errors from
synthetic runs with noise, and their intervals cover as often as they say."""

from __future__ import annotations

import math

import numpy as np
import pytest

from damper_analysis.results.regression import pooled_fit, power_law

# The accuracy study's design: stiff steps (0.1 the converged one, 0.33 the paper's dt),
# and two softened scales at two steps each.
STIFF = [0.1, 0.2, 0.3, 0.33, 0.5, 0.7, 0.9]
SOFT = [(0.1, 0.2), (0.1, 0.5), (0.01, 0.2), (0.01, 0.5)]
SETTINGS = [(f, 1.0) for f in STIFF] + [(f, s) for s, f in SOFT]
# Coverage over SIMS simulations of a 95 % interval: its binomial standard deviation is
# sqrt(0.95 x 0.05 / SIMS) = 0.0097; 3 of them is the tolerance.
SIMS = 500
COVERAGE_TOL = 3 * math.sqrt(0.95 * 0.05 / SIMS)


def synthetic(rng, a, p, b, seeds=8, seed_sd=0.04, noise_sd=0.03, m=0.7):
    """Runs of a measure m (1 + a f^p + b_s + seed level + noise): y, f, s, seed."""
    level = rng.normal(0.0, seed_sd, seeds)
    rows = [
        (m * (1 + a * f**p + b.get(s, 0.0) + level[i] + rng.normal(0.0, noise_sd)), f, s, i)
        for i in range(seeds)
        for f, s in SETTINGS
    ]
    y, f, s, seed = (np.array(c) for c in zip(*rows))
    return y, f, s, seed


def test_power_law_exact_on_a_noiseless_line():
    x = np.array([0.05, 0.1, 0.2, 0.4, 0.8])
    fit = power_law(x, 3e-4 * x**1.3)
    assert fit.p.estimate == pytest.approx(1.3, rel=1e-12)
    assert fit.a.estimate == pytest.approx(3e-4, rel=1e-12)
    assert fit.p.label() == "95 % regression t-CI, n = 5"


def test_power_law_interval_covers_its_level():
    rng = np.random.default_rng(1)
    x = np.array([0.025, 0.05, 0.1, 0.2, 0.4, 0.8])
    hits_p = hits_a = 0
    for _ in range(SIMS):
        fit = power_law(x, 2e-3 * x**1.1 * np.exp(rng.normal(0.0, 0.3, x.size)))
        hits_p += fit.p.low <= 1.1 <= fit.p.high
        hits_a += fit.a.low <= 2e-3 <= fit.a.high
    assert abs(hits_p / SIMS - 0.95) < COVERAGE_TOL
    assert abs(hits_a / SIMS - 0.95) < COVERAGE_TOL


def test_pooled_fit_recovers_a_and_the_softening_levels_and_covers():
    # p given (as from the deterministic comparison): the model is linear, its t-intervals
    # exact under the simulated normal noise.
    rng = np.random.default_rng(2)
    a, p, b = 0.06, 1.2, {0.1: 0.015, 0.01: -0.03}
    truth_default = b[0.1] + a * (0.2**p - 0.1**p)  # E x 0.1 at 0.2 against (0.1, stiff)
    hits = {"a": 0, "b": 0, "default": 0}
    est = []
    for _ in range(SIMS):
        fit = pooled_fit(*synthetic(rng, a, p, b), converged=0.1, order=p)
        # the unit is the converged setting's mean, so the estimated a is a / (1 + a f0^p + ...)
        # on average; the interval is of the model's a in that unit: compare it scaled
        unit = fit.m0 / 0.7
        hits["a"] += fit.a.low * unit <= a <= fit.a.high * unit
        hits["b"] += fit.b[0.1].low * unit <= b[0.1] <= fit.b[0.1].high * unit
        e = fit.error(0.2, 0.1)
        hits["default"] += e.low * unit <= truth_default <= e.high * unit
        est.append(fit.a.estimate * unit)
    assert np.mean(est) == pytest.approx(a, rel=0.05)  # unbiased to its simulation noise (~1 %)
    for name, h in hits.items():
        assert abs(h / SIMS - 0.95) < COVERAGE_TOL + 0.01, name  # + the unit's own spread (m0)


def test_pooled_fit_recovers_the_order_when_fitted():
    # p fitted too: the linearised interval, asymptotically right when the step's error
    # stands well above the noise.
    rng = np.random.default_rng(3)
    a, p, b = 0.3, 1.5, {0.1: 0.02, 0.01: -0.05}
    hits_p = hits_a = 0
    ps = []
    for _ in range(SIMS):
        fit = pooled_fit(*synthetic(rng, a, p, b, noise_sd=0.02), converged=0.1, order=None)
        assert fit.order_interval is not None
        unit = fit.m0 / 0.7
        hits_p += fit.order_interval.low <= p <= fit.order_interval.high
        hits_a += fit.a.low * unit <= a <= fit.a.high * unit
        ps.append(fit.order)
    assert np.median(ps) == pytest.approx(p, abs=0.05)
    assert abs(hits_p / SIMS - 0.95) < COVERAGE_TOL + 0.01
    assert abs(hits_a / SIMS - 0.95) < COVERAGE_TOL + 0.01


def test_pooled_error_is_zero_at_the_converged_setting_and_pooled_narrower_than_one_setting():
    rng = np.random.default_rng(4)
    y, f, s, seed = synthetic(rng, 0.05, 1.0, {0.1: 0.01, 0.01: -0.02})
    fit = pooled_fit(y, f, s, seed, converged=0.1, order=1.0)
    conv = fit.error(0.1, 1.0)
    assert conv.estimate == 0.0 and conv.half_width == 0.0
    # one setting's 8 runs against the converged ones (paired by seed) vs the model's
    # interval at that setting, which uses all 88 runs
    from damper_analysis.results.statistics import paired_interval

    at = (f == 0.2) & (s == 1.0)
    ref = (f == 0.1) & (s == 1.0)
    alone = paired_interval(y[at] / fit.m0, y[ref] / fit.m0)
    assert fit.error(0.2).half_width < alone.half_width / 3


def test_lack_of_fit_rejects_a_shape_the_model_cannot_follow():
    # a bump at one step (not a power of the step): the F-test must reject it
    rng = np.random.default_rng(5)
    y, f, s, seed = synthetic(rng, 0.05, 1.0, {0.1: 0.0, 0.01: 0.0}, noise_sd=0.01)
    y = y * np.where((f == 0.5) & (s == 1.0), 1.08, 1.0)
    assert pooled_fit(y, f, s, seed, converged=0.1, order=1.0).lack_of_fit_p < 1e-3
    # and under the model itself it rejects at about its level
    rejected = sum(
        pooled_fit(*synthetic(rng, 0.05, 1.0, {0.1: 0.01}), converged=0.1, order=1.0).lack_of_fit_p < 0.05
        for _ in range(200)
    )
    assert rejected / 200 < 0.05 + 3 * math.sqrt(0.05 * 0.95 / 200)


def test_pooled_fit_refuses_runs_without_the_converged_setting():
    y, f, s, seed = synthetic(np.random.default_rng(6), 0.05, 1.0, {})
    keep = f != 0.1
    with pytest.raises(ValueError, match="no run at the converged setting"):
        pooled_fit(y[keep], f[keep], s[keep], seed[keep], converged=0.1, order=1.0)


def test_power_law_against_a_finer_run_recovers_the_order():
    # errors measured against the run at x0 = 0.0125 carry its own error: a (x^p - x0^p)
    x = np.array([0.025, 0.05, 0.1, 0.2, 0.4, 0.8])
    exact = power_law(x, 5e-9 * (x**1.2 - 0.0125**1.2), x0=0.0125)
    assert exact.p.estimate == pytest.approx(1.2, abs=1e-6)
    assert exact.a.estimate == pytest.approx(5e-9, rel=1e-5)
    naive = power_law(x, 5e-9 * (x**1.2 - 0.0125**1.2))  # the line ignores x0: too steep
    assert naive.p.estimate > 1.25
    rng = np.random.default_rng(7)
    hits = 0
    for _ in range(SIMS):
        fit = power_law(x, 5e-9 * (x**1.2 - 0.0125**1.2) * np.exp(rng.normal(0.0, 0.2, x.size)), x0=0.0125)
        hits += fit.p.low <= 1.2 <= fit.p.high
    assert abs(hits / SIMS - 0.95) < COVERAGE_TOL + 0.01  # a profile interval: near its level
