"""The calibration's inference (results/inference.py) on a model whose truth is known: the
two-regime envelope of a free decay in closed form with a seeded packing noise, through the
screening, the design, the emulators, a refinement round, the MCMC and the predictions a DEM
calibration goes through."""

from __future__ import annotations

import math

import numpy as np
import pytest

from damper_analysis.results import inference as inf
from damper_analysis.results.statistics import draws_interval, proportion_interval
from damper_analysis.studies.trials import ClosedFormSimulator

THRESHOLDS = (0.5, 0.2, 0.05)
SPACE = inf.Space(
    (inf.Unknown("lambda", 0.5, 5.0), inf.Unknown("r", 0.001, 0.02), inf.Unknown("nuisance", 0.0, 1.0, nominal=0.5))
)
SD_LOG = 0.05  # a packing's relative spread of a decay time (the DEM's is 3-10 %)
TRUTH = (2.0, 0.008, 0.3)
MCMC = {"walkers": 16, "steps": 2000, "burn": 500, "thin": 5}


def closed_form(points: np.ndarray, seeds: list[int]) -> np.ndarray:
    """log of the times to q A0 of the two-regime envelope with one packing's noise
    (studies/trials.py ClosedFormSimulator), (points, seeds, thresholds)."""
    return ClosedFormSimulator(THRESHOLDS, [u.name for u in SPACE.unknowns], sd_log=SD_LOG).evaluate(points, seeds)


TARGETS = [f"crossing@{q:g}" for q in THRESHOLDS]
RUN = ["decay"] * len(THRESHOLDS)  # the three targets are read from one run: they covary
SEEDS = [1, 2]


def emulators(space: inf.Space, unit: np.ndarray, values: np.ndarray, cov: np.ndarray) -> list[inf.Emulator]:
    n = np.sum(np.isfinite(values), axis=1)
    return [
        inf.Emulator(t, range(space.dim), unit, values[:, :, j].mean(axis=1), cov[j, j] / n[:, j], seed=j)
        for j, t in enumerate(TARGETS)
    ]


@pytest.fixture(scope="module")
def calibrated():
    """Screening over the three unknowns, a 10-point Latin hypercube over the kept ones, one
    refinement round of 4 points, then the posterior given one "rig" run at TRUTH (a seed no
    design point used)."""
    morris = inf.morris_design(SPACE, 4, 4, seed=0)
    y = closed_form(SPACE.from_unit(morris), SEEDS)
    cov = inf.seed_covariance(y, RUN)
    screening = inf.morris_screening(SPACE, morris, y.mean(axis=1), TARGETS, np.sqrt(np.diag(cov)), len(SEEDS), 3.0)
    sub = SPACE.subspace(screening.kept)
    held = {u.name: u.held for u in SPACE.unknowns if u.name not in screening.kept}

    def full(unit: np.ndarray) -> np.ndarray:
        x = sub.from_unit(unit)
        return np.column_stack([x, np.full(len(x), held["nuisance"])]) if held else x

    unit = inf.latin_design(sub.dim, 10, seed=0)
    values = closed_form(full(unit), SEEDS)
    rig = closed_form(np.array([TRUTH]), [10_000])[0, 0]
    for round_ in range(2):
        cov = inf.seed_covariance(values, RUN)
        emus = emulators(sub, unit, values, cov)
        observed = inf.Observed(TARGETS, rig, cov, np.zeros(len(TARGETS)))
        post = inf.sample_posterior(sub, emus, observed, seed=round_, **MCMC)
        if round_ == 0:
            new = inf.refinement_points(post, emus, observed, 4, unit)
            unit = np.vstack([unit, new])
            values = np.concatenate([values, closed_form(full(new), SEEDS)])
    return {"screening": screening, "space": sub, "emus": emus, "observed": observed, "posterior": post, "new": new}


@pytest.mark.slow
def test_closed_form_recovery(calibrated):
    """The nuisance unknown (it changes no target) is screened out; the chain converges
    (emcee: steps > 50 tau); the 90 % credible intervals of lambda and r cover the truth and
    the data narrow each to under half its bounds (measured: lambda [1.58, 2.88] of [0.5,
    5], r [0.0057, 0.0090] of [0.001, 0.02]; the nuisance's mu* 0.9-1.9 x its noise floor,
    kept at 3); every target's leave-one-out prediction lies
    in its 90 % predictive interval. One truth, one noise draw: all of three intervals cover with
    probability ~0.73 in general; this draw is fixed (deterministic), and the coverage
    over repeated data is test_coverage_over_repeated_rigs's."""
    c = calibrated
    assert c["screening"].kept == ["lambda", "r"] and c["screening"].dropped == ["nuisance"]
    post = c["posterior"]
    assert post.converged, (post.acceptance, post.autocorr)
    for i, u in enumerate(c["space"].unknowns):
        iv = draws_interval(post.draws[:, i], 0.9, "credible interval")
        assert iv.low <= TRUTH[i] <= iv.high, (u.name, iv)
        assert (iv.high - iv.low) / (u.high - u.low) < 0.5, (u.name, iv)
    assert len(c["new"]) == 4
    fit = inf.Fit(c["space"], c["emus"], c["observed"], post)
    rows = inf.loo_scores(fit, seed=3, level=0.9, **MCMC)
    assert all(r["inside"] for r in rows), rows


@pytest.mark.slow
def test_coverage_over_repeated_rigs():
    """The 90 % credible intervals are calibrated where the emulators are accurate (30
    design points x 4 seeds over lambda and r: the emulators' sd at the truth 0.013 in log
    time, below the seed spread 0.055): 40 rigs at TRUTH (40 packing seeds), 80 intervals;
    the coverage's 95 % Clopper-Pearson CI must contain 0.9. Measured: 68 of 80 (0.85; 120
    rigs at 2000 steps: 103 of 120, 0.86). A likelihood with the rig's seed spread averaged
    away (S / 4, as if the rig were a 4-seed mean) covers 51 of 80 and fails it; intervals
    too wide to mean anything (80 of 80: CI low 0.955) fail it too. 64 walkers x 600 steps
    (tau ~30 steps): a 10 % coverage error would need ~4x the rigs to see."""
    sub = SPACE.subspace(["lambda", "r"])
    seeds = [1, 2, 3, 4]
    unit = inf.latin_design(2, 30, seed=1)
    x = sub.from_unit(unit)
    values = closed_form(np.column_stack([x, np.zeros(len(x))]), seeds)
    cov = inf.seed_covariance(values, RUN)
    emus = emulators(sub, unit, values, cov)
    inside = 0
    for k in range(40):
        rig = closed_form(np.array([TRUTH]), [20_000 + k])[0, 0]
        obs = inf.Observed(TARGETS, rig, cov, np.zeros(len(TARGETS)))
        post = inf.sample_posterior(sub, emus, obs, seed=100 + k, walkers=64, steps=600, burn=200, thin=5)
        for i in range(2):
            iv = draws_interval(post.draws[:, i], 0.9, "credible interval")
            inside += int(iv.low <= TRUTH[i] <= iv.high)
    cover = proportion_interval(inside, 80, 0.95)
    assert cover.low <= 0.9 <= cover.high, (inside, cover)


def test_screening_noise_floor():
    """Morris on y = 3 x0 + noise (x1 does nothing): mu* of x0 is the change over its whole
    range (3, to within the noise), x1's mu* is at its noise floor (ratio ~1, kept below 3)."""
    space = inf.Space((inf.Unknown("a", 0, 1), inf.Unknown("b", 0, 1)))
    u = inf.morris_design(space, 20, 4, seed=1)
    rng = np.random.default_rng(0)
    sd, seeds = 0.1, 2
    y = (3 * u[:, 0] + rng.normal(0, sd / math.sqrt(seeds), len(u)))[:, None]
    s = inf.morris_screening(space, u, y, ["y"], np.array([sd]), seeds, threshold=3.0)
    assert s.kept == ["a"] and s.dropped == ["b"]
    assert abs(s.mu_star[0, 0] - 3) < 0.3  # noise floor 0.11 on each effect, 20 trajectories
    assert 0.3 < s.felt_ratio[1, 0] < 2.0


def test_fast_predict_is_the_gp():
    """The emulator's own predictive equations give sklearn's numbers."""
    rng = np.random.default_rng(3)
    u = rng.random((15, 2))
    y = np.sin(3 * u[:, 0]) + u[:, 1] ** 2
    emu = inf.Emulator("t", [0, 1], u, y, np.full(15, 1e-4))
    x = rng.random((40, 2))
    m, v = emu.predict(x)
    zm, zs = emu.gp.predict(x, return_std=True)
    np.testing.assert_allclose(m, emu.y_mean + emu.y_sd * zm, rtol=0, atol=1e-9)
    np.testing.assert_allclose(v, (emu.y_sd * zs) ** 2, rtol=1e-6, atol=1e-12)


def test_likelihood_is_the_normal_density():
    """With one target, the likelihood is N(y; m, v_GP + s^2 + v_obs) at each point."""
    rng = np.random.default_rng(4)
    u = rng.random((12, 1))
    emu = inf.Emulator("t", [0], u, 2 * u[:, 0], np.full(12, 1e-3))
    obs = inf.Observed(["t"], np.array([0.7]), np.array([[0.01]]), np.array([0.0004]))
    x = np.array([[0.2], [0.5]])
    m, v = emu.predict(x)
    expected = -0.5 * ((0.7 - m) ** 2 / (v + 0.0104) + np.log(2 * math.pi * (v + 0.0104)))
    np.testing.assert_allclose(inf.log_likelihood(x, [emu], obs), expected, rtol=1e-12)


def test_main_effects_of_a_linear_target():
    """A target y = 2 u0 that ignores u1: its main effect over u0's bounds is 2 (the
    emulator of 12 points interpolates a plane to ~1 %: 5 % allowed), over u1's none."""
    space = inf.Space((inf.Unknown("a", 0.0, 1.0), inf.Unknown("b", 0.0, 1.0)))
    u = inf.latin_design(2, 12, seed=1)
    emu = inf.Emulator("t", [0, 1], u, 2 * u[:, 0], np.full(12, 1e-4))
    rows = {r["unknown"]: r["main_effect"] for r in inf.main_effects(space, [emu], np.random.default_rng(0))}
    assert rows["a"] == pytest.approx(2.0, rel=0.05) and rows["b"] < 0.1


def test_seed_covariance():
    """Pooled within points: two points of 2 and 3 seeds, the sum of squares over (1 + 2)
    df; two targets of one run covary, of two runs are zero."""
    a = np.array([[1.0, 3.0, np.nan], [0.0, 1.0, 2.0]])
    v = np.stack([a, 2 * a, a], axis=2)
    cov = inf.seed_covariance(v, ["x", "x", "y"])
    assert cov[0, 0] == pytest.approx(4.0 / 3) and cov[0, 1] == pytest.approx(8.0 / 3)
    assert cov[1, 1] == pytest.approx(16.0 / 3) and cov[0, 2] == 0.0 and cov[2, 2] == pytest.approx(4.0 / 3)


def test_intervals_labelled():
    iv = draws_interval(np.arange(1001.0), 0.9, "credible interval")
    assert (iv.low, iv.estimate, iv.high) == pytest.approx((50.0, 500.0, 950.0))
    assert iv.label() == "90 % credible interval, n = 1001"
    with pytest.raises(ValueError, match="kind"):
        draws_interval([1.0, 2.0], 0.9, "t-CI")
    p = proportion_interval(36, 40, 0.95)
    assert p.label() == "95 % Clopper-Pearson CI, n = 40"
    assert p.low == pytest.approx(0.7634, abs=1e-3) and p.high == pytest.approx(0.9721, abs=1e-3)
