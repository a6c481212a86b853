"""Regressions of errors on the numerical setting: a power law in the step, and the pooled
ensemble model that estimates every setting's error from all runs.

- `power_law`: y = a x^p fitted as a straight line in log-log (ordinary least squares on
  log y = log a + p log x; a deterministic error spans decades and is multiplicative), or
  y = a (x^p - x0^p) when each error is measured against a finer run at x0.
- `pooled_fit`: the runs of an ensemble measure over settings (step fraction f, stiffness
  scale s) and packing seeds i, each divided by the mean of the converged setting's runs
  (m0), in one linear model

      y_ij / m0 = alpha_i + a f_j^p + b_s(j) + e_ij,     b_1 = 0,

  alpha_i one level per seed (a run and the other settings' runs of its packing share it,
  as the paired errors of studies/accuracy.py do), a f^p the step's error (p the order of
  the deterministic comparison, or fitted), b_s a level per softened stiffness scale (its
  model error, whatever the step: the step is a fraction of the softened critical step,
  and Hertz's contact scales the same at every E), e_ij independent with one variance.
  The error of setting (f, s) against the converged setting (f0, 1) is then

      error(f, s) = a (f^p - f0^p) + b_s,

  estimated from every run, not from the seeds of that setting alone. With p given, the
  model is linear: the interval is Student's t with N - k degrees of freedom (N runs, k
  coefficients; e.g. Seber & Lee, Linear Regression Analysis, 2003, ch. 5). With p fitted
  too, the same t-interval from the linearised model (the Gauss-Newton covariance
  s^2 (J'J)^-1, J the Jacobian of the fitted values; Seber & Wild, Nonlinear Regression,
  1989, sec. 5.1). m0 is taken as known: its own spread moves an error e by e x its
  relative standard error, second order in e. The lack-of-fit F-test against one mean
  per setting (the same seed levels) says whether the model's shape fits the data at all;
  when it does not, the pooled intervals are not to be trusted (`PooledFit.lack_of_fit_p`).

Intervals are statistics.Interval of kind "regression t-CI" (what they are: from a
regression's t, labelled with n = the runs fitted). numpy/scipy only; SI units.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import optimize, stats

from damper_analysis.results.statistics import Interval, t_quantile, values

KIND = "regression t-CI"
# Orders a fitted p may take (a step error of order 0.05 ... 8 in the step).
ORDER_BOUNDS = (0.05, 8.0)


def _interval(estimate: float, se: float, df: int, level: float, n: int) -> Interval:
    q = t_quantile(level, df) if se > 0 else 0.0
    return Interval(estimate, estimate - q * se, estimate + q * se, level, KIND, n, se, float(df))


@dataclass(frozen=True)
class PowerLaw:
    """y = a x^p, fitted in log-log: the order p and the prefactor a with their intervals
    (a's is exp of the interval of log a)."""

    a: Interval
    p: Interval
    n: int
    residual_sd: float  # of log y, the scatter about the line

    def __call__(self, x: float | np.ndarray) -> float | np.ndarray:
        return self.a.estimate * np.asarray(x, dtype=float) ** self.p.estimate


def power_law(
    x: Sequence[float] | np.ndarray, y: Sequence[float] | np.ndarray, level: float = 0.95, *, x0: float = 0.0
) -> PowerLaw:
    """y = a (x^p - x0^p) fitted in log-log, with t-intervals of p and a (n - 2 degrees of
    freedom). x0 = 0: the straight line through (log x, log y) by ordinary least squares.
    x0 > 0 (errors measured against a finer run at x0, which has an error a x0^p of its
    own): log a profiled out (the mean residual) and p minimising the sum of squares S(p);
    p's interval is {p: S(p) <= S_min (1 + t^2 / (n - 2))}, which is the t-interval
    exactly when S is quadratic in p (x0 = 0), and a's is exp of log a's t-interval at p."""
    xv, yv = values(x, "power_law x"), values(y, "power_law y")
    if xv.size != yv.size:
        raise ValueError(f"power_law: {xv.size} x and {yv.size} y values")
    if xv.size < 3:
        raise ValueError(f"power_law: {xv.size} points; an interval of the order needs 3 or more")
    if np.any(xv <= x0) or np.any(yv <= 0) or x0 < 0:
        raise ValueError("power_law: every y must be > 0 and every x > x0 >= 0 (a log-log fit)")
    n, df = int(xv.size), int(xv.size) - 2
    ly = np.log(yv)
    if x0 == 0:
        X = np.column_stack([np.ones(n), np.log(xv)])
        coef, cov, _, rss = _ols(X, ly)
        se = np.sqrt(np.diag(cov))
        la = _interval(float(coef[0]), float(se[0]), df, level, n)
        p_iv = _interval(float(coef[1]), float(se[1]), df, level, n)
    else:

        def resid(p: float) -> np.ndarray:
            r = ly - np.log(xv**p - x0**p)
            return r - r.mean()

        def ss(p: float) -> float:
            r = resid(p)
            return float(r @ r)

        p_hat = float(optimize.minimize_scalar(ss, bounds=ORDER_BOUNDS, method="bounded", options={"xatol": 1e-10}).x)
        rss = ss(p_hat)
        limit = rss * (1 + t_quantile(level, df) ** 2 / df)
        lo, hi = (_crossing(ss, limit, p_hat, end) for end in ORDER_BOUNDS)
        p_iv = Interval(p_hat, lo, hi, level, KIND, n, math.nan, float(df))
        log_a = float(np.mean(ly - np.log(xv**p_hat - x0**p_hat)))
        la = _interval(log_a, math.sqrt(rss / df / n), df, level, n)
    a = Interval(math.exp(la.estimate), math.exp(la.low), math.exp(la.high), level, KIND, n, math.nan, float(df))
    return PowerLaw(a=a, p=p_iv, n=n, residual_sd=math.sqrt(rss / df) if df > 0 else math.nan)


def _crossing(ss: Callable[[float], float], limit: float, inside: float, outside: float) -> float:
    """Where ss rises through `limit` between `inside` (below it) and `outside` (the order's
    bound, returned when ss is still below the limit there: the interval reaches it)."""
    if ss(outside) <= limit:
        return outside
    return float(optimize.brentq(lambda p: ss(p) - limit, min(inside, outside), max(inside, outside), xtol=1e-10))


def _ols(X: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, int, float]:
    """(coefficients, their covariance s^2 (X'X)^-1, residual degrees of freedom, RSS)."""
    n, k = X.shape
    rank = int(np.linalg.matrix_rank(X))
    if rank < k:
        raise ValueError(
            f"the regression's design has rank {rank} < {k} coefficients (a setting or seed level is missing)"
        )
    if n <= k:
        raise ValueError(f"{n} runs for {k} coefficients: a regression needs more runs than coefficients")
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    rss = float(resid @ resid)
    df = n - k
    cov = rss / df * np.linalg.inv(X.T @ X)
    return coef, cov, df, rss


@dataclass(frozen=True)
class PooledFit:
    """The pooled model of one measure on one engine (see the module docstring)."""

    order: float  # p used
    order_interval: Interval | None  # p's interval when it was fitted, else None (given)
    a: Interval  # the step's error coefficient (relative to m0)
    b: dict[float, Interval]  # per softened scale: its error at any step
    f0: float  # the converged setting's step fraction (its scale is 1)
    m0: float  # the converged setting's mean (the unit of the errors)
    n: int  # runs fitted
    seeds: int
    df: int
    residual_sd: float  # relative to m0: the runs' scatter about the model
    lack_of_fit_p: float  # F-test against one mean per setting (NaN if nothing to test)
    _coef: np.ndarray
    _cov: np.ndarray
    _scales: tuple[float, ...]

    def error(self, f: float, s: float = 1.0, level: float = 0.95) -> Interval:
        """The interval of error(f, s) = a (f^p - f0^p) + b_s against the converged setting."""
        grad = self._gradient(f, s)
        est = float(grad[0] @ self._coef) if self.order_interval is None else self._value(f, s)
        se = math.sqrt(max(float(grad[1] @ self._cov @ grad[1]), 0.0))
        return _interval(est, se, self.df, level, self.n)

    def _value(self, f: float, s: float) -> float:
        p, a = self.order, float(self._coef[self.seeds])
        b = float(self._coef[self.seeds + 1 + self._scales.index(s)]) if s != 1.0 else 0.0
        return a * (f**p - self.f0**p) + b

    def _gradient(self, f: float, s: float) -> tuple[np.ndarray, np.ndarray]:
        """(the linear combination of the coefficients that is the error, its gradient in
        every fitted parameter: the coefficients, then p when p was fitted)."""
        if s != 1.0 and s not in self._scales:
            raise ValueError(f"stiffness scale {s} was not in the fitted runs (they had {[1.0, *self._scales]})")
        k = self.seeds + 1 + len(self._scales)
        c = np.zeros(k)
        p = self.order
        c[self.seeds] = f**p - self.f0**p
        if s != 1.0:
            c[self.seeds + 1 + self._scales.index(s)] = 1.0
        if self.order_interval is None:
            return c, c
        a = float(self._coef[self.seeds])
        dp = a * (_xlogx(f, p) - _xlogx(self.f0, p))
        return c, np.append(c, dp)


def _xlogx(f: float, p: float) -> float:
    return f**p * math.log(f)


def pooled_fit(
    y: Sequence[float] | np.ndarray,
    step: Sequence[float] | np.ndarray,
    scale: Sequence[float] | np.ndarray,
    seed: Sequence[int] | np.ndarray,
    *,
    converged: float,
    order: float | None = None,
) -> PooledFit:
    """The pooled model of runs y (one per run) at step fractions `step` and stiffness
    scales `scale` from packing seeds `seed`; `converged` is the step fraction of the
    converged setting (scale 1), whose runs' mean is the unit of the errors. `order`: the
    step's order p (from the deterministic comparison), or None to fit it too."""
    yv, fv, sv = values(y, "pooled_fit y"), values(step, "pooled_fit step"), values(scale, "pooled_fit scale")
    seeds = np.asarray(seed)
    if not (yv.size == fv.size == sv.size == seeds.size):
        raise ValueError(f"pooled_fit: {yv.size} values, {fv.size} steps, {sv.size} scales, {seeds.size} seeds")
    if np.any(fv <= 0) or np.any(sv <= 0):
        raise ValueError("pooled_fit: step fractions and stiffness scales must be > 0")
    conv = (fv == converged) & (sv == 1.0)
    if not conv.any():
        raise ValueError(f"pooled_fit: no run at the converged setting (step {converged}, scale 1)")
    m0 = float(yv[conv].mean())
    r = yv / m0
    levels = sorted(set(seeds.tolist()))
    scales = tuple(sorted({float(s) for s in sv} - {1.0}))
    S = (seeds[:, None] == np.array(levels)[None, :]).astype(float)
    B = (sv[:, None] == np.array(scales)[None, :]).astype(float) if scales else np.empty((yv.size, 0))

    def design(p: float) -> np.ndarray:
        return np.column_stack([S, fv**p, B])

    fitted_order = order is None
    if fitted_order:
        res = optimize.minimize_scalar(lambda p: _ols(design(p), r)[3], bounds=ORDER_BOUNDS, method="bounded")
        p = float(res.x)
    else:
        p = float(order)  # type: ignore[arg-type]  # not None in this branch
    X = design(p)
    coef, cov, df, rss = _ols(X, r)
    order_iv = None
    if fitted_order:
        # the linearised model: the Jacobian of the fitted values in (coefficients, p)
        J = np.column_stack([X, coef[len(levels)] * fv**p * np.log(fv)])
        df = yv.size - J.shape[1]
        if df < 1:
            raise ValueError(f"{yv.size} runs for {J.shape[1]} parameters: fitting the order needs more runs")
        s2 = rss / df
        try:
            cov = s2 * np.linalg.inv(J.T @ J)
        except np.linalg.LinAlgError:
            cov = np.full((J.shape[1], J.shape[1]), np.inf)
        coef_all = np.append(coef, p)
        order_iv = _interval(p, math.sqrt(max(cov[-1, -1], 0.0)), df, 0.95, int(yv.size))
    else:
        coef_all = coef
    n_seed = len(levels)
    a_se = math.sqrt(max(cov[n_seed, n_seed], 0.0))
    fit = PooledFit(
        order=p,
        order_interval=order_iv,
        a=_interval(float(coef[n_seed]), a_se, df, 0.95, int(yv.size)),
        b={
            s: _interval(
                float(coef[n_seed + 1 + i]),
                math.sqrt(max(cov[n_seed + 1 + i, n_seed + 1 + i], 0.0)),
                df,
                0.95,
                int(yv.size),
            )
            for i, s in enumerate(scales)
        },
        f0=float(converged),
        m0=m0,
        n=int(yv.size),
        seeds=n_seed,
        df=df,
        residual_sd=math.sqrt(rss / df),
        lack_of_fit_p=_lack_of_fit(r, fv, sv, S, rss, df),
        _coef=coef_all,
        _cov=cov,
        _scales=scales,
    )
    return fit


def _lack_of_fit(r: np.ndarray, f: np.ndarray, s: np.ndarray, S: np.ndarray, rss: float, df: int) -> float:
    """p-value of the F-test of the model against one mean per setting (seed levels kept):
    F = ((RSS - RSS_full) / (df - df_full)) / (RSS_full / df_full)."""
    settings = sorted(set(zip(f.tolist(), s.tolist())))
    G = np.array([[(fi, si) == k for k in settings[1:]] for fi, si in zip(f.tolist(), s.tolist())], dtype=float)
    X = np.column_stack([S, G]) if G.size else S
    if X.shape[0] <= X.shape[1] or np.linalg.matrix_rank(X) < X.shape[1]:
        return math.nan
    _, _, df_full, rss_full = _ols(X, r)
    extra = df - df_full
    if extra <= 0 or rss_full <= 0:
        return math.nan
    F = ((rss - rss_full) / extra) / (rss_full / df_full)
    return float(stats.f.sf(F, extra, df_full))
