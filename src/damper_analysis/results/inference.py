"""Learning several unknowns at once from targets, with uncertainty: the method, no runs
(the runs and the rounds are the calibration study's; this module sees numbers only).

A DEM run costs seconds to minutes and is one sample of a chaotic system, so the posterior
is not sampled on the simulator itself but on a Gaussian-process emulator of each target
over the box of the unknowns (Sacks et al. 1989; Kennedy & O'Hagan 2001; Higdon et al.
2004, "Combining field data and computer simulations for calibration and prediction"):

1. screening (Morris 1991, with mu* as in Campolongo et al. 2007; SALib, Herman & Usher
   2017): r (k + 1) points; an unknown whose mean absolute elementary effect mu* (the
   change of a target over the unknown's whole range, in the target's transformed scale)
   stays below `threshold` x what packing noise alone gives an unknown that changes nothing
   (`Screening`), for every target, is dropped: it is held at its nominal value and the
   emulators work in fewer dimensions;
2. a space-filling design (a Latin hypercube optimised for centred discrepancy; scipy's
   qmc, McKay et al. 1979), each point run on several packing seeds;
3. per target an emulator of the seed mean (`Emulator`: a GP with a Matern 5/2 kernel and
   one length scale per unknown, scikit-learn; Rasmussen & Williams 2006, ch. 2 and 4),
   on the unknowns that target depends on; the seed mean's own noise, s^2 / n_seeds, is
   the GP's known nugget, s^2 the seed variance pooled within the design points: measured,
   not fitted or guessed;
4. the likelihood of an observed value y (one realisation: a rig's trace, one DEM run of
   the paper) given theta is N(y; m(theta), v_GP(theta) + s^2 + v_obs): the emulator's
   mean and its own variance, one seed's spread and the target's reading error
   (`log_likelihood`), the seeds' noise kept in the likelihood, not averaged away;
5. the posterior sampled by the affine-invariant ensemble sampler (emcee; Goodman & Weare
   2010, Foreman-Mackey et al. 2013) on the emulators, in the unit cube of the unknowns;
6. sequential refinement: new runs where the posterior lies and the emulators are least
   sure (`refinement_points`), then refit: the emulators are made accurate where it matters
   (the "refocusing" of history matching, Vernon et al. 2010), at a few runs a round;
7. the posterior predictive of any target (fitted or not): a draw of theta, then a draw of
   one run around the emulator's mean (`predictive`), and leave-one-target-out predictions
   scored (`loo_scores`).

Why not the alternatives (issue 28): ABC-SMC (pyabc) needs thousands of simulator runs;
iterative Bayesian filtering (GrainLearning, ~80 runs for 3 unknowns) needs numpy < 2;
CMA-ES (ACCES, 320 runs for 4 unknowns) gives a point, not a posterior. The emulator's cost
is the design's runs; MCMC on it costs seconds.

Units: the unknowns in their scene units; a target's values in its transformed scale (log
of a time or an amplitude, as `Target.transform` says).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy import stats
from scipy.special import logsumexp

# --- the unknowns ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Unknown:
    """One unknown: its name (a scene key, or `key[group]` when it takes one value per study
    or material), its bounds and its prior (uniform on the bounds, or a normal truncated to
    them), and the value it is held at when screening drops it."""

    name: str
    low: float
    high: float
    prior: str = "uniform"
    mean: float | None = None
    sd: float | None = None
    nominal: float | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ValueError(f"unknown {self.name}: bounds [{self.low}, {self.high}] must be finite with low < high")
        if self.prior not in ("uniform", "normal"):
            raise ValueError(f"unknown {self.name}: prior {self.prior!r}; allowed: uniform, normal")
        if self.prior == "normal" and (self.mean is None or self.sd is None or not self.sd > 0):
            raise ValueError(f"unknown {self.name}: a normal prior needs mean and sd > 0")

    @property
    def held(self) -> float:
        """The value it is held at when dropped: `nominal`, else the prior's centre."""
        if self.nominal is not None:
            return float(self.nominal)
        return float(self.mean) if self.prior == "normal" and self.mean is not None else 0.5 * (self.low + self.high)


@dataclass(frozen=True)
class Space:
    """The box of the unknowns; the samplers work in its unit cube."""

    unknowns: tuple[Unknown, ...]

    @property
    def names(self) -> list[str]:
        return [u.name for u in self.unknowns]

    @property
    def dim(self) -> int:
        return len(self.unknowns)

    @property
    def low(self) -> np.ndarray:
        return np.array([u.low for u in self.unknowns])

    @property
    def high(self) -> np.ndarray:
        return np.array([u.high for u in self.unknowns])

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        return (np.asarray(x, dtype=float) - self.low) / (self.high - self.low)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        return self.low + np.asarray(u, dtype=float) * (self.high - self.low)

    def log_prior_unit(self, u: np.ndarray) -> np.ndarray:
        """log prior density (up to a constant) of points in the unit cube, shape (n,):
        -inf outside the box, the truncated normals' log density inside."""
        u = np.atleast_2d(u)
        out = np.where(np.all((u >= 0) & (u <= 1), axis=1), 0.0, -np.inf)
        x = self.from_unit(u)
        for i, k in enumerate(self.unknowns):
            if k.prior == "normal":
                assert k.mean is not None and k.sd is not None
                out = out - 0.5 * ((x[:, i] - k.mean) / k.sd) ** 2
        return out

    def prior_draws(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """n draws of the prior in the unit cube (rejection from the box for a normal)."""
        u = rng.random((n, self.dim))
        for i, k in enumerate(self.unknowns):
            if k.prior == "normal":
                assert k.mean is not None and k.sd is not None
                a, b = (k.low - k.mean) / k.sd, (k.high - k.mean) / k.sd
                x = stats.truncnorm.rvs(a, b, loc=k.mean, scale=k.sd, size=n, random_state=rng)
                u[:, i] = (x - k.low) / (k.high - k.low)
        return u

    def subspace(self, names: Sequence[str]) -> Space:
        return Space(tuple(u for u in self.unknowns if u.name in set(names)))


# --- designs --------------------------------------------------------------------------------


def latin_design(dim: int, n: int, seed: int) -> np.ndarray:
    """n points of a Latin hypercube in the unit cube, optimised for centred discrepancy
    (McKay, Beckman & Conover 1979; scipy.stats.qmc)."""
    from scipy.stats import qmc

    return qmc.LatinHypercube(d=dim, optimization="random-cd", rng=np.random.default_rng(seed)).random(n)


def morris_design(space: Space, trajectories: int, levels: int, seed: int) -> np.ndarray:
    """Morris's one-at-a-time trajectories (SALib): trajectories x (k + 1) points in the
    unit cube, each trajectory moving every unknown once by a step of levels/(2(levels-1))."""
    from SALib.sample import morris

    problem = {"num_vars": space.dim, "names": space.names, "bounds": [[0.0, 1.0]] * space.dim}
    return np.asarray(morris.sample(problem, trajectories, num_levels=levels, seed=seed), dtype=float)


@dataclass(frozen=True)
class Screening:
    """Morris's indices of every unknown on every target (rows unknowns, columns targets):
    mu_star (the mean |elementary effect|, the change over the unknown's whole range, in the
    target's scale), sigma (their spread: nonlinearity or interaction) and `felt_ratio`,
    mu_star over the noise floor of mu_star: what an unknown that changes nothing would show
    from the seed noise alone. Each elementary effect is (e2 - e1) / Delta of two seed means
    (n seeds each, spread s), so for a null unknown E|EE| = 2 s / (sqrt(pi n) Delta), Delta
    = levels / (2 (levels - 1)). An unknown is kept when some target's ratio reaches
    `threshold`."""

    names: list[str]
    targets: list[str]
    mu_star: np.ndarray
    mu_star_conf: np.ndarray
    sigma: np.ndarray
    felt_ratio: np.ndarray
    threshold: float

    @property
    def kept(self) -> list[str]:
        return [n for n, r in zip(self.names, self.felt_ratio) if np.nanmax(r) >= self.threshold]

    @property
    def dropped(self) -> list[str]:
        return [n for n in self.names if n not in self.kept]

    def rows(self) -> list[dict]:
        out = []
        for i, n in enumerate(self.names):
            for j, t in enumerate(self.targets):
                out.append(
                    {
                        "unknown": n,
                        "target": t,
                        "mu_star": float(self.mu_star[i, j]),
                        "mu_star_conf95": float(self.mu_star_conf[i, j]),
                        "sigma": float(self.sigma[i, j]),
                        "mu_star_over_noise_floor": float(self.felt_ratio[i, j]),
                        "kept": n in self.kept,
                    }
                )
        return out


def morris_screening(
    space: Space,
    unit_points: np.ndarray,
    y: np.ndarray,
    targets: list[str],
    seed_sd: np.ndarray,
    seeds: int,
    threshold: float,
) -> Screening:
    """Morris's indices (SALib.analyze.morris) of the points of `morris_design` and their
    values `y` (points x targets, the mean over `seeds` seeds at each point), and the
    screening decision against each target's noise floor (see Screening)."""
    from SALib.analyze import morris

    problem = {"num_vars": space.dim, "names": space.names, "bounds": [[0.0, 1.0]] * space.dim}
    k, m = space.dim, y.shape[1]
    mu_star, conf, sigma = np.zeros((k, m)), np.zeros((k, m)), np.zeros((k, m))
    levels = _levels_of(unit_points)
    for j in range(m):
        res = morris.analyze(problem, unit_points, y[:, j], num_levels=levels, seed=j)
        mu_star[:, j], conf[:, j], sigma[:, j] = res["mu_star"], res["mu_star_conf"], res["sigma"]
    delta = levels / (2 * (levels - 1))
    floor = 2 * np.asarray(seed_sd, dtype=float) / (math.sqrt(math.pi * seeds) * delta)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = mu_star / floor[None, :]
    return Screening(space.names, list(targets), mu_star, conf, sigma, ratio, float(threshold))


def _levels_of(unit_points: np.ndarray) -> int:
    """The number of grid levels of a Morris design (its distinct values per axis)."""
    return max(len(np.unique(np.round(unit_points[:, i], 9))) for i in range(unit_points.shape[1]))


# --- the emulators --------------------------------------------------------------------------


def seed_covariance(values: np.ndarray, runs: Sequence[str]) -> np.ndarray:
    """The seed covariance of the targets pooled within the design points: values is
    (points, seeds, targets), NaN where a run is missing; `runs[j]` names the run target j
    is read from. Targets read from one run share its packing and covary (the pooled
    within-point cross-products over sum(n_i - 1)); targets of two different runs are
    independent by construction (their entry is zero). NaN where no point has two seeds."""
    v = np.asarray(values, dtype=float)
    m = v.shape[2]
    cov = np.zeros((m, m))
    for i in range(m):
        for j in range(i, m):
            if runs[i] != runs[j]:
                continue
            a, b = v[:, :, i], v[:, :, j]
            ok = np.isfinite(a) & np.isfinite(b)
            n = ok.sum(axis=1)
            ss, df = 0.0, 0
            for r in np.flatnonzero(n >= 2):
                x, y = a[r][ok[r]], b[r][ok[r]]
                ss += float(np.sum((x - x.mean()) * (y - y.mean())))
                df += int(n[r]) - 1
            cov[i, j] = cov[j, i] = ss / df if df else math.nan
    return cov


class Emulator:
    """A Gaussian-process emulator of one target's seed mean over the unit cube of the
    unknowns it depends on (`dims`, indices into the space). Kernel: a constant times a
    Matern 5/2 with one length scale per unknown (ARD), hyperparameters by maximum marginal
    likelihood with restarts; the seed mean's noise (`noise_var` per point, s^2 / n) is the
    fixed nugget, so the GP does not absorb the seed noise into its fit."""

    def __init__(
        self, name: str, dims: Sequence[int], u: np.ndarray, y: np.ndarray, noise_var: np.ndarray, seed: int = 0
    ):
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.gaussian_process import GaussianProcessRegressor
        from sklearn.gaussian_process.kernels import ConstantKernel, Matern

        self.name = name
        self.dims = list(dims)
        x = np.asarray(u, dtype=float)[:, self.dims]
        y = np.asarray(y, dtype=float)
        if x.shape[0] < 3:
            raise ValueError(f"an emulator needs at least 3 design points (got {x.shape[0]})")
        self.y_mean = float(np.mean(y))
        self.y_sd = float(np.std(y)) or 1.0
        z = (y - self.y_mean) / self.y_sd
        kernel = ConstantKernel(1.0, (1e-3, 1e3)) * Matern(
            length_scale=np.full(len(self.dims), 0.5), length_scale_bounds=(0.03, 30.0), nu=2.5
        )
        alpha = np.asarray(noise_var, dtype=float) / self.y_sd**2 + 1e-10
        self.gp = GaussianProcessRegressor(
            kernel=kernel, alpha=alpha, normalize_y=False, n_restarts_optimizer=4, random_state=seed
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)  # a length scale at its bound: a flat direction
            self.gp.fit(x, z)
        # The fitted GP's predictive equations (Rasmussen & Williams 2006, alg. 2.1) held as
        # arrays: the MCMC calls predict ~1e4 times, and sklearn's per-call checks cost more
        # than the algebra (tests/test_inference.py: the same numbers as gp.predict).
        from scipy.linalg import solve_triangular

        self._scale = float(self.gp.kernel_.k1.constant_value)
        self._length = np.atleast_1d(self.gp.kernel_.k2.length_scale).astype(float)
        self._x = self.gp.X_train_ / self._length
        self._alpha = np.asarray(self.gp.alpha_, dtype=float).ravel()
        self._l_inv = solve_triangular(self.gp.L_, np.eye(len(self._x)), lower=True)

    def predict(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The emulator's mean and variance of the seed mean at points of the unit cube."""
        x = np.atleast_2d(u)[:, self.dims] / self._length
        d = np.sqrt(np.maximum(np.sum((x[:, None, :] - self._x[None, :, :]) ** 2, axis=2), 0.0))
        k = self._scale * (1 + math.sqrt(5) * d + 5.0 / 3.0 * d**2) * np.exp(-math.sqrt(5) * d)  # Matern 5/2
        m = k @ self._alpha
        v = self._l_inv @ k.T
        var = np.maximum(self._scale - np.sum(v**2, axis=0), 0.0)
        return self.y_mean + self.y_sd * m, self.y_sd**2 * var

    @property
    def length_scales(self) -> list[float]:
        return [float(v) for v in np.atleast_1d(self.gp.kernel_.k2.length_scale)]


# --- the likelihood and the posterior -------------------------------------------------------


@dataclass(frozen=True)
class Observed:
    """What the targets observed (in their transformed scale) and the variances that go
    with one observation: `seed_cov` (one run's packing spread, measured, and the
    covariance of two targets read from the same run; targets x targets) and `obs_var`
    (the reading error of each observed number itself, e.g. Table 2's rounding)."""

    names: list[str]
    y: np.ndarray
    seed_cov: np.ndarray
    obs_var: np.ndarray

    @property
    def seed_var(self) -> np.ndarray:
        return np.diag(self.seed_cov)

    def subset(self, keep: Sequence[int]) -> Observed:
        k = list(keep)
        return Observed([self.names[i] for i in k], self.y[k], self.seed_cov[np.ix_(k, k)], self.obs_var[k])


def log_likelihood(u: np.ndarray, emulators: Sequence[Emulator], observed: Observed) -> np.ndarray:
    """log N(y; m(theta), diag v_GP(theta) + S + diag v_obs) at points u (n, dim) of the unit
    cube: the emulators' means and variances, the seed covariance S of one run of each case
    and the targets' reading errors."""
    u = np.atleast_2d(u)
    n, m = u.shape[0], len(emulators)
    mean, var = np.zeros((n, m)), np.zeros((n, m))
    for j, emu in enumerate(emulators):
        mean[:, j], var[:, j] = emu.predict(u)
    cov = np.broadcast_to(observed.seed_cov + np.diag(observed.obs_var), (n, m, m)).copy()
    cov[:, np.arange(m), np.arange(m)] += var
    chol = np.linalg.cholesky(cov)
    r = (observed.y[None, :] - mean)[..., None]
    z = np.linalg.solve(chol, r)[..., 0]
    logdet = 2 * np.sum(np.log(np.diagonal(chol, axis1=1, axis2=2)), axis=1)
    return -0.5 * (np.sum(z**2, axis=1) + logdet + m * math.log(2 * math.pi))


@dataclass
class Posterior:
    """A posterior sample of the unknowns (real units, draws x unknowns) and how the chain
    went: emcee's mean acceptance fraction, the integrated autocorrelation time per unknown
    (steps) and the steps run (emcee's docs ask for steps >> 50 tau)."""

    names: list[str]
    draws: np.ndarray
    unit: np.ndarray
    acceptance: float
    autocorr: list[float]
    steps: int
    walkers: int
    burn: int

    @property
    def converged(self) -> bool:
        tau = max(self.autocorr) if self.autocorr else math.inf
        return bool(math.isfinite(tau) and self.steps >= 50 * tau and 0.1 <= self.acceptance <= 0.9)


def sample_posterior(
    space: Space,
    emulators: Sequence[Emulator],
    observed: Observed,
    *,
    walkers: int,
    steps: int,
    burn: int,
    thin: int,
    seed: int,
) -> Posterior:
    """emcee's ensemble sampler on the emulators' likelihood times the prior, in the unit
    cube; walkers start from prior draws (the box is small, the burn-in forgets them)."""
    import emcee

    rng = np.random.default_rng(seed)
    walkers = max(walkers, 2 * space.dim + 2)

    def log_prob(u: np.ndarray) -> np.ndarray:
        lp = space.log_prior_unit(u)
        ok = np.isfinite(lp)
        if np.any(ok):
            lp[ok] += log_likelihood(u[ok], emulators, observed)
        return lp

    sampler = emcee.EnsembleSampler(walkers, space.dim, log_prob, vectorize=True)
    sampler.random_state = np.random.RandomState(seed).get_state()
    start = space.prior_draws(walkers, rng)
    sampler.run_mcmc(start, steps, progress=False)
    unit = sampler.get_chain(discard=burn, thin=thin, flat=True)
    # tol=0: the estimate even for a short chain (emcee would raise); NaN where a walker
    # never moved, and then `converged` is False
    with np.errstate(invalid="ignore", divide="ignore"):
        tau = [float(t) for t in sampler.get_autocorr_time(discard=burn, tol=0)]
    return Posterior(
        space.names,
        space.from_unit(unit),
        unit,
        float(np.mean(sampler.acceptance_fraction)),
        tau,
        steps,
        walkers,
        burn,
    )


def refinement_points(
    posterior: Posterior, emulators: Sequence[Emulator], observed: Observed, n: int, existing: np.ndarray
) -> np.ndarray:
    """n new design points (unit cube) among the posterior draws: greedily the draw where the
    emulators are least sure against the rest of the likelihood's variance (the sum over
    targets of v_GP / (s^2 + v_obs)), each at least 5 % of the cube's diagonal from every
    design point and every point chosen before it (no two runs where one would do)."""
    cand = np.unique(np.round(posterior.unit, 6), axis=0)
    score = np.zeros(len(cand))
    for j, emu in enumerate(emulators):
        _, v = emu.predict(cand)
        score += v / (observed.seed_var[j] + observed.obs_var[j])
    chosen: list[np.ndarray] = []
    taken = np.atleast_2d(existing)
    min_dist = 0.05 * math.sqrt(cand.shape[1])
    for i in np.argsort(-score):
        pts = np.vstack([taken, *chosen]) if chosen else taken
        if np.min(np.linalg.norm(pts - cand[i], axis=1)) >= min_dist:
            chosen.append(cand[i])
            if len(chosen) == n:
                break
    return np.array(chosen).reshape(-1, cand.shape[1])


def main_effects(space: Space, emulators: Sequence[Emulator], rng: np.random.Generator, n: int = 256) -> list[dict]:
    """What the targets feel of each unknown, read off the emulators (no runs): per target
    and unknown it depends on, the range over the unknown's bounds of the emulator's mean
    averaged over the other unknowns' prior (the main effect E[y | x_i], Saltelli et al.
    2008, "Global sensitivity analysis: the primer", ch. 1), in the target's scale, on a
    grid of 9 values from `n` prior draws."""
    base = space.prior_draws(n, rng)
    rows = []
    for emu in emulators:
        for d in emu.dims:
            curve = []
            for g in np.linspace(0.0, 1.0, 9):
                u = base.copy()
                u[:, d] = g
                curve.append(float(np.mean(emu.predict(u)[0])))
            rows.append({"target": emu.name, "unknown": space.names[d], "main_effect": max(curve) - min(curve)})
    return rows


def mean_draws(posterior: Posterior, emulators: Sequence[Emulator], rng: np.random.Generator) -> np.ndarray:
    """Draws (posterior draws x targets) of every target's seed mean at the posterior's
    draws: m(theta) + N(0, v_GP(theta)), jointly across targets (one theta a row), so an
    order between targets (a study's trend) can be read per draw."""
    out = np.empty((posterior.unit.shape[0], len(emulators)))
    for j, emu in enumerate(emulators):
        m, v = emu.predict(posterior.unit)
        out[:, j] = m + rng.standard_normal(m.shape) * np.sqrt(v)
    return out


# --- predictions ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Predictive:
    """The posterior predictive of one target: draws of one run's (one observation's) value,
    in the target's scale, and the log predictive density of an observed value."""

    name: str
    draws: np.ndarray
    log_density: float


def predictive(
    posterior: Posterior,
    emulator: Emulator,
    seed_var: float,
    obs_var: float,
    observed: float | None,
    rng: np.random.Generator,
) -> Predictive:
    """Draws of y = m(theta) + e, theta from the posterior, e ~ N(0, v_GP(theta) + s^2 +
    v_obs): what one more run (or one more reading) of this target would give; and the log
    of the mixture density at `observed` (mean over the draws of N(observed; m, v))."""
    m, v = emulator.predict(posterior.unit)
    var = v + seed_var + obs_var
    draws = m + rng.standard_normal(m.shape) * np.sqrt(var)
    lpd = math.nan
    if observed is not None and math.isfinite(observed):
        lp = -0.5 * ((observed - m) ** 2 / var + np.log(2 * math.pi * var))
        lpd = float(logsumexp(lp) - math.log(lp.size))
    return Predictive(emulator.name, draws, lpd)


@dataclass
class Fit:
    """Everything of one calibration's inference: the space (the kept unknowns), the targets'
    emulators and observations, and the posterior."""

    space: Space
    emulators: list[Emulator]
    observed: Observed
    posterior: Posterior
    held: dict[str, float] = field(default_factory=dict)


def loo_scores(fit: Fit, *, walkers: int, steps: int, burn: int, thin: int, seed: int, level: float) -> list[dict]:
    """Leave-one-target-out: for each target j, the posterior from the other targets only
    (the same emulators: the design's runs held every target), then j's posterior predictive
    against its observed value: inside the central `level` interval?, the standardised
    residual z = (y - mean) / sd of the predictive draws, and the log predictive density."""
    rows = []
    rng = np.random.default_rng(seed)
    obs = fit.observed
    for j, name in enumerate(obs.names):
        rest = [i for i in range(len(obs.names)) if i != j]
        post = sample_posterior(
            fit.space,
            [fit.emulators[i] for i in rest],
            obs.subset(rest),
            walkers=walkers,
            steps=steps,
            burn=burn,
            thin=thin,
            seed=seed + 1 + j,
        )
        pred = predictive(post, fit.emulators[j], obs.seed_var[j], obs.obs_var[j], float(obs.y[j]), rng)
        lo, hi = np.quantile(pred.draws, [(1 - level) / 2, (1 + level) / 2])
        sd = float(np.std(pred.draws, ddof=1))
        rows.append(
            {
                "target": name,
                "observed": float(obs.y[j]),
                "predicted_median": float(np.median(pred.draws)),
                "low": float(lo),
                "high": float(hi),
                "inside": bool(lo <= obs.y[j] <= hi),
                "n_draws": int(pred.draws.size),
                "z": float((obs.y[j] - np.mean(pred.draws)) / sd) if sd > 0 else math.nan,
                "log_predictive_density": pred.log_density,
                "posterior_converged": post.converged,
            }
        )
    return rows
