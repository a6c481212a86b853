"""Statistics of an ensemble of packing seeds: the one home of every interval, test and seed
count the project reports.

A run of a shaken bed is one sample of a chaotic system, so every claim is about the
ensemble of packing seeds, and every number printed from it is an interval that says what
it is (`Interval.format`: "+0.57 s, 95 % paired t-CI [+0.37, +0.77], n = 6"). What is here:

- one sample: `mean`, `standard_error`, `t_interval` (Student 1908);
- two samples: `welch_interval` (unequal variances, Welch-Satterthwaite degrees of freedom;
  Welch 1947) and `paired_interval` (seed by seed, when the design pairs them), with
  `pairing` saying whether the pairing narrows the interval;
- `p_value` (two-sided t-test of a t-based interval against a value);
- equivalence within a margin: the two one-sided tests (`tost`; Schuirmann 1987), which
  reject at level alpha exactly when the 1 - 2 alpha interval lies inside the margin, and
  `equivalence`, the three-way verdict (equivalent / different / inconclusive);
- `bootstrap_interval`, resampling seeds (rows) with replacement, for a statistic without a
  closed form (Efron & Tibshirani 1993, ch. 13 percentile interval);
- `draws_interval`: the central interval of a sample of draws (a posterior's credible
  interval or a posterior predictive interval; Gelman et al. 2013, BDA3 sec. 2.3), n the
  number of draws;
- across a family of tests: `holm` (family-wise error; Holm 1979) and
  `benjamini_hochberg` (false-discovery rate; Benjamini & Hochberg 1995), adjusted p-values;
- seed counts from a measured spread: `seeds_for_half_width` (a t-interval no wider than
  asked), `tost_power` and `seeds_for_equivalence` (Owen 1965's exact power of the TOST),
  `seeds_to_settle` (the seeds an inconclusive comparison needs), and Stein's two-stage plan
  (`stein_seeds`, `stein_interval`; Stein 1945), whose interval keeps its coverage although
  the second stage's size follows from the first stage's spread.

Everything here is pure numpy/scipy on arrays of finite values (one value per seed): a
censored run (no decay) or a NaN is the caller's to handle, and a non-finite value is an
error here, so that it is never averaged silently. Standard deviations are the sample's
(ddof = 1).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

# What every printed interval carries (a results table or README without it is an error;
# tests/test_intervals_labelled.py): "<level> % <kind>", kind one of KINDS, then "n = ...".
KINDS = (
    "t-CI",
    "paired t-CI",
    "Welch t-CI",
    "bootstrap CI",
    "Stein t-CI",
    "regression t-CI",  # a linear model's t-interval (results/regression.py, the pooled errors)
    "credible interval",  # of a posterior sample (results/inference.py); n = its draws
    "predictive interval",  # of a posterior predictive sample; n = its draws
    "Clopper-Pearson CI",  # of a proportion (e.g. a coverage); n = the trials
)
LABEL = re.compile(r"(?P<level>\d+(?:\.\d+)?) % (?P<kind>" + "|".join(re.escape(k) for k in KINDS) + r")")


def values(x: Sequence[float] | np.ndarray, name: str = "values") -> np.ndarray:
    """`x` as a 1-D float array, refusing a non-finite value (a censored run, a missing
    metric) with its count: the caller decides what such a seed means."""
    a = np.asarray(x, dtype=float).ravel()
    bad = int(np.count_nonzero(~np.isfinite(a)))
    if bad:
        raise ValueError(
            f"{name}: {bad} of {a.size} values are not finite (NaN or inf, e.g. a run that did not "
            "decay); drop them or handle them before taking statistics"
        )
    return a


def _at_least(a: np.ndarray, n: int, name: str) -> None:
    if a.size < n:
        raise ValueError(f"{name}: {a.size} value(s), an interval needs at least {n}")


def mean(x: Sequence[float] | np.ndarray) -> float:
    """The sample mean."""
    a = values(x)
    _at_least(a, 1, "mean")
    return float(a.mean())


def standard_error(x: Sequence[float] | np.ndarray) -> float:
    """The standard error of the mean, s / sqrt(n) (s with ddof = 1)."""
    a = values(x)
    _at_least(a, 2, "standard_error")
    return float(a.std(ddof=1) / math.sqrt(a.size))


def t_quantile(level: float, df: float) -> float:
    """The two-sided critical value of Student's t: P(|T_df| <= q) = level."""
    if not 0 < level < 1:
        raise ValueError(f"level {level} must lie in (0, 1)")
    return float(stats.t.ppf(0.5 + level / 2, df))


@dataclass(frozen=True)
class Interval:
    """A confidence interval of an estimate, with what it is: its level, kind and n.

    `se` and `df` are the standard error and degrees of freedom of a t-based interval (NaN
    for a bootstrap one); `n` is the number of seeds (a pair (n_a, n_b) for Welch)."""

    estimate: float
    low: float
    high: float
    level: float
    kind: str
    n: int | tuple[int, int]
    se: float = math.nan
    df: float = math.nan

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"interval kind {self.kind!r} is not one of {KINDS}")

    @property
    def half_width(self) -> float:
        return (self.high - self.low) / 2

    def excludes(self, value: float = 0.0) -> bool:
        return bool(self.low > value or self.high < value)

    def inside(self, margin: float | tuple[float, float]) -> bool:
        """Whether the whole interval lies strictly inside (-margin, +margin) (or (lo, hi))."""
        lo, hi = _margin(margin)
        return bool(lo < self.low and self.high < hi)

    def outside(self, margin: float | tuple[float, float]) -> bool:
        """Whether the whole interval lies beyond the margin on one side."""
        lo, hi = _margin(margin)
        return bool(self.low > hi or self.high < lo)

    def n_text(self) -> str:
        return f"{self.n[0]} + {self.n[1]}" if isinstance(self.n, tuple) else str(self.n)

    def label(self) -> str:
        """What the interval is: '95 % paired t-CI, n = 6'."""
        return f"{_level_text(self.level)} % {self.kind}, n = {self.n_text()}"

    def format(self, digits: int = 2, unit: str = "", scale: float = 1.0) -> str:
        """'+0.57 s, 95 % paired t-CI [+0.37, +0.77], n = 6': the estimate, the interval and
        what it is. `scale` multiplies every number (100 for a fraction printed in %)."""
        u = f" {unit}" if unit and unit != "%" else unit

        def num(v: float) -> str:
            return f"{v * scale:+.{digits}f}"

        return (
            f"{num(self.estimate)}{u}, {_level_text(self.level)} % {self.kind} "
            f"[{num(self.low)}, {num(self.high)}], n = {self.n_text()}"
        )

    def scaled(self, factor: float) -> Interval:
        """The same interval of `factor` x the quantity (e.g. relative to a reference mean)."""
        lo, hi = sorted((self.low * factor, self.high * factor))
        return Interval(self.estimate * factor, lo, hi, self.level, self.kind, self.n, self.se * abs(factor), self.df)


def _level_text(level: float) -> str:
    return f"{100 * level:g}"


def _margin(margin: float | tuple[float, float]) -> tuple[float, float]:
    if isinstance(margin, tuple):
        lo, hi = float(margin[0]), float(margin[1])
    else:
        lo, hi = -abs(float(margin)), abs(float(margin))
    if not lo < hi:
        raise ValueError(f"margin {margin} must give low < high")
    return lo, hi


def _t_based(estimate: float, se: float, df: float, level: float, kind: str, n: int | tuple[int, int]) -> Interval:
    q = t_quantile(level, df) if se > 0 else 0.0
    return Interval(estimate, estimate - q * se, estimate + q * se, level, kind, n, se, df)


def t_interval(x: Sequence[float] | np.ndarray, level: float = 0.95) -> Interval:
    """Student's t confidence interval of the mean: mean +- t_{(1+level)/2, n-1} s / sqrt(n)."""
    a = values(x, "t_interval")
    _at_least(a, 2, "t_interval")
    return _t_based(float(a.mean()), standard_error(a), a.size - 1, level, "t-CI", int(a.size))


def paired_interval(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, level: float = 0.95) -> Interval:
    """The t-interval of mean(a - b) over pairs (a[i], b[i]) of one seed each."""
    x, y = values(a, "paired_interval a"), values(b, "paired_interval b")
    if x.size != y.size:
        raise ValueError(f"paired_interval: {x.size} and {y.size} values; a pairing needs one of each per seed")
    t = t_interval(x - y, level)
    return Interval(t.estimate, t.low, t.high, level, "paired t-CI", t.n, t.se, t.df)


def welch_df(sa: float, na: int, sb: float, nb: int) -> float:
    """Welch-Satterthwaite degrees of freedom of mean(a) - mean(b) (Welch 1947)."""
    va, vb = sa**2 / na, sb**2 / nb
    if va + vb == 0:
        return float(na + nb - 2)
    return float((va + vb) ** 2 / (va**2 / (na - 1) + vb**2 / (nb - 1)))


def welch_interval(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, level: float = 0.95) -> Interval:
    """Welch's t-interval of mean(a) - mean(b), two independent samples of unequal spread."""
    x, y = values(a, "welch_interval a"), values(b, "welch_interval b")
    _at_least(x, 2, "welch_interval a")
    _at_least(y, 2, "welch_interval b")
    sa, sb = float(x.std(ddof=1)), float(y.std(ddof=1))
    se = math.sqrt(sa**2 / x.size + sb**2 / y.size)
    df = welch_df(sa, x.size, sb, y.size)
    return _t_based(float(x.mean() - y.mean()), se, df, level, "Welch t-CI", (int(x.size), int(y.size)))


def welch_from_summary(
    mean_a: float, sd_a: float, n_a: int, mean_b: float, sd_b: float, n_b: int, level: float = 0.95
) -> Interval:
    """`welch_interval` from each sample's mean, standard deviation and size (a table of
    seed statistics, when the runs themselves are not at hand)."""
    if n_a < 2 or n_b < 2:
        raise ValueError(f"welch_from_summary: {n_a} and {n_b} seeds, an interval needs at least 2 on each side")
    if not all(math.isfinite(v) for v in (mean_a, sd_a, mean_b, sd_b)):
        raise ValueError("welch_from_summary: a mean or standard deviation is not finite")
    se = math.sqrt(sd_a**2 / n_a + sd_b**2 / n_b)
    return _t_based(mean_a - mean_b, se, welch_df(sd_a, n_a, sd_b, n_b), level, "Welch t-CI", (int(n_a), int(n_b)))


def p_value(iv: Interval, value: float = 0.0) -> float:
    """Two-sided p-value of the t-test that the interval's quantity equals `value`."""
    if not math.isfinite(iv.df):
        raise ValueError(f"p_value needs a t-based interval, not a {iv.kind}")
    if iv.se == 0:
        return 0.0 if iv.estimate != value else 1.0
    return float(2 * stats.t.sf(abs(iv.estimate - value) / iv.se, iv.df))


@dataclass(frozen=True)
class Pairing:
    """Whether pairing by seed narrows the interval of a difference: `gain` = Welch's
    half-width / the paired one at the same level (> 1: pairing helps, having paid its
    degrees of freedom), `correlation` between the two sides over the seeds."""

    correlation: float
    gain: float

    @property
    def helps(self) -> bool:
        return bool(self.gain > 1)


def pairing(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, level: float = 0.95) -> Pairing:
    """How much pairing `a` and `b` by seed narrows the interval of their difference."""
    x, y = values(a, "pairing a"), values(b, "pairing b")
    paired, welch = paired_interval(x, y, level), welch_interval(x, y, level)
    r = float(np.corrcoef(x, y)[0, 1]) if x.std() > 0 and y.std() > 0 else math.nan
    if paired.half_width == 0:
        return Pairing(r, math.inf if welch.half_width > 0 else 1.0)
    return Pairing(r, welch.half_width / paired.half_width)


# --- equivalence ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Tost:
    """The two one-sided tests of |difference| < margin: p = the larger one-sided p-value;
    equivalence is shown at level alpha when p < alpha (Schuirmann 1987)."""

    p: float
    p_lower: float  # H0: difference <= -margin
    p_upper: float  # H0: difference >= +margin

    def equivalent(self, alpha: float = 0.05) -> bool:
        return bool(self.p < alpha)


def tost(iv: Interval, margin: float | tuple[float, float]) -> Tost:
    """The two one-sided t-tests of a t-based interval's quantity against (-margin, +margin).

    Rejecting both at alpha is the same as the 1 - 2 alpha interval lying inside the margin
    (Schuirmann 1987; Berger & Hsu 1996): a 90 % interval for alpha = 5 %."""
    if not math.isfinite(iv.df):
        raise ValueError(f"tost needs a t-based interval, not a {iv.kind}")
    lo, hi = _margin(margin)
    if iv.se == 0:
        p_lo = 0.0 if iv.estimate > lo else 1.0
        p_hi = 0.0 if iv.estimate < hi else 1.0
    else:
        p_lo = float(stats.t.sf((iv.estimate - lo) / iv.se, iv.df))
        p_hi = float(stats.t.cdf((iv.estimate - hi) / iv.se, iv.df))
    return Tost(max(p_lo, p_hi), p_lo, p_hi)


VERDICTS = ("equivalent", "different", "inconclusive")


def equivalence(narrow: Interval, wide: Interval, margin: float | tuple[float, float]) -> str:
    """The three-way verdict on a difference and a margin stated before the runs:
    'equivalent' when `narrow` (the 1 - 2 alpha interval, 90 % for alpha = 5 %: the TOST)
    lies inside the margin; 'different' when `wide` (95 %) excludes 0 and lies wholly
    outside the margin; 'inconclusive' otherwise (neither is shown on these seeds)."""
    if narrow.inside(margin):
        return "equivalent"
    if wide.excludes(0.0) and wide.outside(margin):
        return "different"
    return "inconclusive"


# --- bootstrap -----------------------------------------------------------------------------


def seed_resamples(n: int, resamples: int, seed: int = 0) -> np.ndarray:
    """Indices of `resamples` bootstrap resamples of n seeds (rows), drawn with replacement:
    shape (resamples, n). One fixed generator seed, so a table is reproducible."""
    if n < 1 or resamples < 1:
        raise ValueError(f"seed_resamples needs n >= 1 and resamples >= 1 (got {n}, {resamples})")
    return np.random.default_rng(seed).integers(0, n, size=(resamples, n))


def bootstrap_interval(
    rows: np.ndarray,
    statistic: Callable[[np.ndarray], float],
    level: float = 0.95,
    resamples: int = 10000,
    seed: int = 0,
) -> Interval:
    """Percentile bootstrap interval of `statistic(rows)`, resampling the seeds (the first
    axis of `rows`, one row per seed; columns that share a seed stay together, so a paired
    design stays paired). Efron & Tibshirani (1993), ch. 13. On a few seeds the percentile
    interval covers less than its level (it knows only the values it saw): prefer a
    t-interval wherever the statistic is a mean or a difference of means."""
    data = np.asarray(rows, dtype=float)
    values(data, "bootstrap_interval rows")
    n = data.shape[0]
    _at_least(np.empty(n), 2, "bootstrap_interval")
    idx = seed_resamples(n, resamples, seed)
    reps = np.array([statistic(data[i]) for i in idx], dtype=float)
    lo, hi = np.quantile(reps, [(1 - level) / 2, (1 + level) / 2])
    return Interval(
        float(statistic(data)), float(lo), float(hi), level, "bootstrap CI", int(n), float(reps.std(ddof=1))
    )


# --- draws of a posterior ----------------------------------------------------------------


def draws_interval(
    draws: Sequence[float] | np.ndarray, level: float = 0.9, kind: str = "credible interval"
) -> Interval:
    """The central (equal-tailed) interval of a sample of draws: its (1 - level)/2 and
    (1 + level)/2 quantiles, the estimate the median (Gelman et al. 2013, BDA3 sec. 2.3).
    `kind` says what the draws are ("credible interval": of a posterior; "predictive
    interval": of a posterior predictive); n is the number of draws, not of seeds."""
    if kind not in ("credible interval", "predictive interval"):
        raise ValueError(f"draws_interval: kind {kind!r} is not 'credible interval' or 'predictive interval'")
    if not 0 < level < 1:
        raise ValueError(f"level {level} must lie in (0, 1)")
    a = values(draws, "draws_interval")
    _at_least(a, 2, "draws_interval")
    lo, mid, hi = np.quantile(a, [(1 - level) / 2, 0.5, (1 + level) / 2])
    return Interval(float(mid), float(lo), float(hi), level, kind, int(a.size))


def proportion_interval(successes: int, trials: int, level: float = 0.95) -> Interval:
    """The exact (Clopper-Pearson 1934) interval of a proportion, e.g. the coverage of a
    recovery study's intervals: k of n truths inside."""
    if not 0 <= successes <= trials or trials < 1:
        raise ValueError(f"proportion_interval: {successes} of {trials} trials")
    ci = stats.binomtest(successes, trials).proportion_ci(confidence_level=level, method="exact")
    return Interval(successes / trials, float(ci.low), float(ci.high), level, "Clopper-Pearson CI", trials)


# --- a family of tests ---------------------------------------------------------------------


def holm(p: Sequence[float] | np.ndarray) -> np.ndarray:
    """Holm's (1979) step-down adjusted p-values: reject H_i at family-wise level alpha when
    its adjusted p <= alpha. Order kept; NaN (a test not made) stays NaN, not counted."""
    a = np.asarray(p, dtype=float)
    out = np.full_like(a, np.nan)
    ok = np.flatnonzero(np.isfinite(a))
    m = ok.size
    if m == 0:
        return out
    order = ok[np.argsort(a[ok], kind="stable")]
    adj = np.maximum.accumulate((m - np.arange(m)) * a[order])
    out[order] = np.minimum(adj, 1.0)
    return out


def benjamini_hochberg(p: Sequence[float] | np.ndarray) -> np.ndarray:
    """Benjamini-Hochberg (1995) step-up adjusted p-values (q-values): rejecting those <= q
    keeps the false-discovery rate at q (independent or positively dependent tests). Order
    kept; NaN stays NaN, not counted."""
    a = np.asarray(p, dtype=float)
    out = np.full_like(a, np.nan)
    ok = np.flatnonzero(np.isfinite(a))
    m = ok.size
    if m == 0:
        return out
    order = ok[np.argsort(a[ok], kind="stable")]
    ranked = a[order] * m / np.arange(1, m + 1)
    adj = np.minimum.accumulate(ranked[::-1])[::-1]
    out[order] = np.minimum(adj, 1.0)
    return out


# --- how many seeds ------------------------------------------------------------------------


def seeds_for_half_width(
    sd: float, half_width: float, level: float = 0.95, n_min: int = 2, n_max: int = 100_000
) -> int:
    """The smallest n whose t-interval, at the spread `sd`, is no wider than +-half_width:
    t_{(1+level)/2, n-1} sd / sqrt(n) <= half_width. For a paired difference `sd` is the
    spread of the per-seed differences; for two independent samples of n each,
    sqrt(sd_a^2 + sd_b^2). `n_max` + 1 when even n_max is not enough."""
    if not (sd >= 0 and half_width > 0):
        raise ValueError(f"seeds_for_half_width needs sd >= 0 and half_width > 0 (got {sd}, {half_width})")
    n = max(n_min, 2)
    if sd == 0:
        return n
    # start from the normal approximation, then step to the t-based answer
    n = max(n, math.ceil((stats.norm.ppf(0.5 + level / 2) * sd / half_width) ** 2))
    while n <= n_max and t_quantile(level, n - 1) * sd / math.sqrt(n) > half_width:
        n += 1
    while n > max(n_min, 2) and t_quantile(level, n - 2) * sd / math.sqrt(n - 1) <= half_width:
        n -= 1
    return min(n, n_max + 1)


def tost_power(n: int, sd: float, margin: float, true_difference: float = 0.0, alpha: float = 0.05) -> float:
    """The probability that the TOST at level alpha shows |difference| < margin on n seeds
    (one sample of per-seed differences, spread sd), when the true difference is
    `true_difference`: Owen's (1965) integral over the sample spread,

        P = int_0^inf f(s) [Phi((m - d - t s/sqrt(n)) / (sd/sqrt(n))) - Phi((-m - d + t s/sqrt(n)) / (sd/sqrt(n)))]^+ ds,

    f the density of the sample standard deviation (sd sqrt(chi2_{n-1} / (n-1))), t the
    one-sided 1 - alpha point of Student's t with n - 1 degrees of freedom."""
    if n < 2:
        return 0.0
    if sd <= 0:
        return 1.0 if abs(true_difference) < margin else 0.0
    nu = n - 1
    t = float(stats.t.ppf(1 - alpha, nu))
    se = sd / math.sqrt(n)
    # Integrated over u = the chi-square CDF of nu s^2 / sd^2 (a bounded, smooth integrand),
    # by Gauss-Legendre on [0, u_max]: equivalence needs t s / sqrt(n) < margin, i.e. u < u_max.
    u_max = float(stats.chi2.cdf(nu * (margin * math.sqrt(n) / t / sd) ** 2, nu))
    x, w = _GAUSS
    u = 0.5 * u_max * (x + 1)
    s = sd * np.sqrt(stats.chi2.ppf(u, nu) / nu)
    hi = (margin - true_difference - t * s / math.sqrt(n)) / se
    lo = (-margin - true_difference + t * s / math.sqrt(n)) / se
    val = 0.5 * u_max * float(np.sum(w * np.clip(stats.norm.cdf(hi) - stats.norm.cdf(lo), 0.0, None)))
    return float(min(max(val, 0.0), 1.0))


# Gauss-Legendre nodes of tost_power: 400 points reproduce scipy's adaptive quad to < 1e-6
# (tests/test_statistics.py compares the power with simulation, an independent method).
_GAUSS = np.polynomial.legendre.leggauss(400)


def seeds_for_equivalence(
    sd: float,
    margin: float,
    true_difference: float = 0.0,
    alpha: float = 0.05,
    power: float = 0.8,
    n_max: int = 100_000,
) -> int:
    """The smallest n whose TOST (level alpha) shows equivalence within +-margin with
    probability `power` at spread sd and the given true difference (`tost_power`); n_max + 1
    when none up to n_max does (e.g. |true difference| >= margin)."""
    if abs(true_difference) >= margin:
        return n_max + 1
    if sd <= 0:
        return 2
    # start below the normal approximation (Chow, Shao & Wang 2008, sec. 3.1), then search
    z = stats.norm.ppf(1 - alpha) + stats.norm.ppf(power)
    guess = max(2, math.floor((z * sd / (margin - abs(true_difference))) ** 2) - 2)
    return _smallest_n(lambda n: tost_power(n, sd, margin, true_difference, alpha) >= power, guess, n_max)


def _smallest_n(enough: Callable[[int], bool], guess: int, n_max: int) -> int:
    """The smallest n >= 2 with enough(n), for a predicate that stays true once true (power
    grows with n): doubling from `guess`, then bisection; n_max + 1 when n_max is not enough."""
    lo, hi = 1, min(max(guess, 2), n_max)  # enough(lo) is false by convention (no interval on one seed)
    if enough(hi):
        while hi > 2 and enough(hi // 2):
            hi //= 2
        lo = max(hi // 2, 1)
    else:
        while not enough(hi):
            if hi >= n_max:
                return n_max + 1
            lo, hi = hi, min(2 * hi, n_max)
    while hi - lo > 1:  # enough(hi), not enough(lo)
        mid = (lo + hi) // 2
        if enough(mid):
            hi = mid
        else:
            lo = mid
    return hi


def difference_power(n: int, sd: float, margin: float, true_difference: float, alpha: float = 0.05) -> float:
    """The probability that the 1 - alpha t-interval of a difference (n seeds of spread sd)
    lies wholly beyond +-margin on the side of `true_difference` (the noncentral t)."""
    if n < 2 or abs(true_difference) <= margin:
        return 0.0
    if sd <= 0:
        return 1.0
    nc = (abs(true_difference) - margin) / (sd / math.sqrt(n))
    return float(stats.nct.sf(stats.t.ppf(1 - alpha / 2, n - 1), n - 1, nc))


def seeds_to_settle(
    estimate: float,
    sd: float,
    margin: float,
    alpha: float = 0.05,
    power: float = 0.8,
    n_max: int = 100_000,
) -> int:
    """The seeds (of per-seed differences of spread sd) that settle a comparison whose
    measured difference is `estimate`, taken as the true one: inside the margin, the TOST's
    n (`seeds_for_equivalence`); beyond it, the n whose 95 % interval lies beyond the margin
    with probability `power`. n_max + 1 when none does (a difference at the margin)."""
    if abs(estimate) < margin:
        return seeds_for_equivalence(sd, margin, estimate, alpha, power, n_max)
    if abs(estimate) == margin:
        return n_max + 1
    if sd <= 0:
        return 2
    z = stats.norm.ppf(1 - alpha / 2) + stats.norm.ppf(power)
    guess = max(2, math.floor((z * sd / (abs(estimate) - margin)) ** 2))
    return _smallest_n(lambda n: difference_power(n, sd, margin, estimate, alpha) >= power, guess, n_max)


def stein_seeds(pilot_sd: float, n_pilot: int, half_width: float, level: float = 0.95) -> int:
    """Stein's (1945) two-stage plan: after a first stage of n_pilot seeds of spread
    pilot_sd, the total N = max(n_pilot, ceil((t s / h)^2)), t = the two-sided `level` point
    of Student's t with n_pilot - 1 degrees of freedom. With the interval of `stein_interval`
    (the mean of all N seeds, +- t s / sqrt(N)) it covers with probability `level` whatever
    the true spread, and is never wider than +-half_width."""
    if n_pilot < 2:
        raise ValueError(f"Stein's plan needs a first stage of at least 2 seeds (got {n_pilot})")
    if pilot_sd < 0 or half_width <= 0:
        raise ValueError(f"stein_seeds needs pilot_sd >= 0 and half_width > 0 (got {pilot_sd}, {half_width})")
    q = t_quantile(level, n_pilot - 1)
    return max(n_pilot, math.ceil((q * pilot_sd / half_width) ** 2))


def stein_interval(
    first: Sequence[float] | np.ndarray, second: Sequence[float] | np.ndarray, level: float = 0.95
) -> Interval:
    """The interval of Stein's two-stage plan: the mean of both stages, +- t s1 / sqrt(N),
    s1 the first stage's spread and t its (n1 - 1) degrees of freedom's point (Stein 1945).
    `second` must be the stage `stein_seeds` asked for (N - n1 seeds)."""
    a, b = values(first, "stein_interval first"), values(second, "stein_interval second")
    _at_least(a, 2, "stein_interval first")
    allv = np.concatenate([a, b])
    s1 = float(a.std(ddof=1))
    se = s1 / math.sqrt(allv.size)
    iv = _t_based(float(allv.mean()), se, a.size - 1, level, "Stein t-CI", int(allv.size))
    return iv
