"""The statistics module (damper_analysis.results.statistics) against published values.

Each check reproduces a published worked example or a textbook table to the digits it is
printed with, or, where a quantity is an error rate, the rate itself by simulation (a
method independent of the formula under test). Tolerances: a published value is matched to
half a unit of its last printed digit; a simulated rate within about 4 Monte-Carlo standard
deviations (sqrt(p (1 - p) / reps), written beside each)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from damper_analysis.results import statistics as st

# Student (1908), "The probable error of a mean", Biometrika 6: 1-25, the sleep data of
# Cushny & Peebles (1905): extra hours of sleep of 10 patients under two drugs (R's
# datasets::sleep, group 1 and group 2 of the same patients).
SLEEP_1 = [0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0]
SLEEP_2 = [1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4]

# Benjamini & Hochberg (1995), J. R. Stat. Soc. B 57: 289-300, sec. 4's example: the 15
# p-values of the Neuhaus et al. (1992) trial.
BH_1995 = [0.0001, 0.0004, 0.0019, 0.0095, 0.0201, 0.0278, 0.0298, 0.0344, 0.0459, 0.3240]
BH_1995 += [0.4262, 0.5719, 0.6528, 0.7590, 1.000]


def test_t_quantiles_match_the_table():
    """Student-t two-sided points as printed in any t table (e.g. NIST/SEMATECH
    e-Handbook of Statistical Methods, 1.3.6.7.2), to the 3 decimals printed."""
    for level, df, table in [(0.95, 5, 2.571), (0.95, 9, 2.262), (0.90, 5, 2.015), (0.95, 16, 2.120), (0.99, 9, 3.250)]:
        assert st.t_quantile(level, df) == pytest.approx(table, abs=5e-4)


def test_paired_interval_reproduces_students_sleep_data():
    """The paired t-test of the sleep data, as printed by R's `t.test(extra ~ group, data =
    sleep, paired = TRUE)` (its documented example): mean difference -1.58, t = -4.0621,
    df = 9, p = 0.002833, 95 % CI [-2.4598858, -0.7001142]."""
    iv = st.paired_interval(SLEEP_1, SLEEP_2)
    assert iv.estimate == pytest.approx(-1.58, abs=1e-12)
    assert iv.df == 9 and iv.n == 10 and iv.kind == "paired t-CI"
    assert iv.estimate / iv.se == pytest.approx(-4.0621, abs=5e-5)
    assert st.p_value(iv) == pytest.approx(0.002833, abs=5e-7)
    assert (iv.low, iv.high) == pytest.approx((-2.4598858, -0.7001142), abs=5e-8)
    # the one-sample interval of the differences is the same interval
    one = st.t_interval(np.subtract(SLEEP_1, SLEEP_2))
    assert (one.low, one.high) == pytest.approx((iv.low, iv.high), abs=1e-12)


def test_welch_interval_reproduces_the_sleep_data_unpaired():
    """Welch's test of the same data unpaired, as R prints it (`t.test(extra ~ group, data =
    sleep)`): t = -1.8608, df = 17.776, p = 0.07939, 95 % CI [-3.3654832, 0.2054832]."""
    iv = st.welch_interval(SLEEP_1, SLEEP_2)
    assert iv.estimate / iv.se == pytest.approx(-1.8608, abs=5e-5)
    assert iv.df == pytest.approx(17.776, abs=5e-4)
    assert st.p_value(iv) == pytest.approx(0.07939, abs=5e-6)
    assert (iv.low, iv.high) == pytest.approx((-3.3654832, 0.2054832), abs=5e-8)
    assert iv.n == (10, 10) and iv.kind == "Welch t-CI"


def test_pairing_helps_on_the_sleep_data_and_not_on_independent_samples():
    """The sleep data are the classic case for pairing: the same patient on both drugs
    (correlation 0.795), so the paired interval is ~2x narrower than Welch's (half-widths
    0.880 and 1.785 from the two R outputs above). On independent draws pairing only costs
    degrees of freedom: over 2,000 pairs of independent samples of 6, the paired interval is
    narrower in fewer than half the draws (its half-width has 5 df instead of ~10)."""
    p = st.pairing(SLEEP_1, SLEEP_2)
    assert p.correlation == pytest.approx(0.7952, abs=5e-5)
    assert p.gain == pytest.approx(1.7854832 / 0.8798858, rel=1e-6)
    assert p.helps
    rng = np.random.default_rng(1)
    helps = [st.pairing(rng.normal(size=6), rng.normal(size=6)).helps for _ in range(2000)]
    assert np.mean(helps) < 0.5


def test_tost_reproduces_the_pingouin_example():
    """pingouin's documented paired TOST (pingouin.tost, example 2): a = [4, 7, 8, 6, 3, 2],
    b = [6, 8, 7, 10, 11, 9], bound 0.5, paired: dof 5, p = 0.954854."""
    a, b = [4, 7, 8, 6, 3, 2], [6, 8, 7, 10, 11, 9]
    iv = st.paired_interval(a, b, level=0.90)
    t = st.tost(iv, 0.5)
    assert iv.df == 5
    assert t.p == pytest.approx(0.954854, abs=5e-7)
    assert not t.equivalent()


def test_tost_is_the_90_percent_interval_inside_the_margin():
    """Schuirmann (1987), Biopharm. 15: 657-680: the TOST at level alpha rejects exactly
    when the 1 - 2 alpha interval lies inside the margin. On the sleep differences (90 %
    CI [-2.293, -0.867]: -1.58 +- 1.833 x 0.38896, t_{0.95, 9} = 1.833 from the table), a
    margin of 2.30 is shown equivalent, 2.28 is not."""
    iv90 = st.paired_interval(SLEEP_1, SLEEP_2, level=0.90)
    assert (iv90.low, iv90.high) == pytest.approx((-1.58 - 1.833 * 0.38896, -1.58 + 1.833 * 0.38896), abs=2e-3)
    for margin in (2.30, 2.28, 1.0, 3.0):
        assert st.tost(iv90, margin).equivalent(0.05) == iv90.inside(margin)
    assert st.tost(iv90, 2.30).equivalent() and not st.tost(iv90, 2.28).equivalent()


def test_tost_keeps_its_error_rate_at_the_margin():
    """The size of the TOST: when the true difference lies on the margin, equivalence is
    (falsely) shown at most alpha of the time, and close to alpha when the far bound is
    many standard errors away (n = 10, sd 1, margin 1: 6.3 SE). 4,000 simulated samples: the
    rate within 0.015 of 0.05 (4.4 Monte-Carlo SD of 0.0034)."""
    rng = np.random.default_rng(2)
    hits = [st.tost(st.t_interval(rng.normal(1.0, 1.0, 10), 0.90), 1.0).equivalent() for _ in range(4000)]
    assert abs(np.mean(hits) - 0.05) < 0.015


def test_equivalence_verdicts():
    """The three-way rule: 90 % CI inside the margin -> equivalent; 95 % CI excluding 0 and
    beyond the margin -> different; a 95 % CI that excludes 0 but reaches into the margin
    shows neither (inconclusive), nor does a wide one."""

    def iv(lo, hi, level):
        return st.Interval((lo + hi) / 2, lo, hi, level, "paired t-CI", 6, 1.0, 5)

    assert st.equivalence(iv(-0.5, 0.5, 0.9), iv(-0.7, 0.7, 0.95), 1.0) == "equivalent"
    assert st.equivalence(iv(1.5, 2.5, 0.9), iv(1.2, 2.8, 0.95), 1.0) == "different"
    assert st.equivalence(iv(0.5, 1.5, 0.9), iv(0.2, 1.8, 0.95), 1.0) == "inconclusive"
    assert st.equivalence(iv(-2.0, 2.0, 0.9), iv(-2.5, 2.5, 0.95), 1.0) == "inconclusive"


def test_holm_and_benjamini_hochberg_on_the_published_example():
    """Benjamini & Hochberg (1995), sec. 4: on the 15 p-values, the FDR procedure at q = 0.05
    rejects the 4 smallest (p_(4) = 0.0095 <= 4/15 x 0.05 = 0.0133), a family-wise one only 3
    (Holm by hand: 0.0019 <= 0.05/13, 0.0095 > 0.05/12). The adjusted p of the 4th is
    min_k>=4 p_(k) 15/k = 0.0095 x 15/4 = 0.035625 (BH) and max_j<=4 (16 - j) p_(j) =
    12 x 0.0095 = 0.114 (Holm)."""
    holm, bh = st.holm(BH_1995), st.benjamini_hochberg(BH_1995)
    assert int(np.sum(bh <= 0.05)) == 4
    assert int(np.sum(holm <= 0.05)) == 3
    assert bh[3] == pytest.approx(0.035625, abs=1e-12)
    assert holm[3] == pytest.approx(0.114, abs=1e-12)
    # the order of the input is kept and a test not made (NaN) is not counted
    shuffled = [BH_1995[3], math.nan, *BH_1995[:3], *BH_1995[4:]]
    assert st.holm(shuffled)[0] == pytest.approx(0.114, abs=1e-12)
    assert math.isnan(st.benjamini_hochberg(shuffled)[1])


def test_holm_keeps_the_family_wise_rate_and_bh_the_false_discovery_rate():
    """Simulated families of 10 independent tests at level 0.05: all nulls true -> Holm
    rejects any in at most 5 % of families; 5 true effects -> BH's share of false among its
    rejections is at most 5 % on average (B & H 1995, theorem 1: m0/m q = 2.5 %). 4,000
    families: tolerance 0.015 (4.4 MC SD of 0.0034)."""
    rng = np.random.default_rng(3)
    from scipy import stats

    any_false, fdp = [], []
    for _ in range(4000):
        z = rng.normal(size=10)
        any_false.append(bool(np.any(st.holm(2 * stats.norm.sf(np.abs(z))) <= 0.05)))
        z[:5] += 4.0
        rejected = st.benjamini_hochberg(2 * stats.norm.sf(np.abs(z))) <= 0.05
        fdp.append(rejected[5:].sum() / max(rejected.sum(), 1))
    assert np.mean(any_false) < 0.05 + 0.015
    assert np.mean(fdp) < 0.025 + 0.015


def test_bootstrap_standard_error_of_the_mean_is_the_plug_in_one():
    """Efron & Tibshirani (1993), An Introduction to the Bootstrap, ch. 2 (Table 2.1, the
    mouse data's treatment group: mean 86.86, standard error 25.24) and ch. 5: the ideal
    bootstrap standard error of a mean is the plug-in one, sqrt((n-1)/n) x 25.24 = 23.36.
    20,000 resamples: within 3 % (the Monte-Carlo error of the resampled SE is ~0.5-1 % on
    so skewed a sample)."""
    x = np.array([94, 197, 16, 38, 99, 141, 23], dtype=float)
    assert st.mean(x) == pytest.approx(86.86, abs=5e-3)
    assert st.standard_error(x) == pytest.approx(25.24, abs=5e-3)
    iv = st.bootstrap_interval(x[:, None], lambda r: float(r.mean()), resamples=20000)
    assert iv.se == pytest.approx(25.24 * math.sqrt(6 / 7), rel=0.03)
    assert iv.low < iv.estimate < iv.high and iv.kind == "bootstrap CI" and iv.n == 7
    # resampling keeps the rows (seeds) together: a paired difference's bootstrap interval
    # is as narrow as pairing makes it, narrower than the two sides' own intervals
    rows = np.column_stack([SLEEP_1, SLEEP_2])
    paired = st.bootstrap_interval(rows, lambda r: float((r[:, 0] - r[:, 1]).mean()), resamples=5000)
    assert paired.high < 0  # the drugs differ, as the paired t-test says (p = 0.0028)


def test_seeds_for_a_half_width_from_the_t_table():
    """The smallest n with t_{0.975, n-1} s / sqrt(n) <= h, for s = 1, h = 0.5: n = 18
    (t_{0.975, 17} = 2.110: 0.497; n = 17, t_{0.975, 16} = 2.120: 0.514; table values as
    above), where the normal approximation (1.96 / 0.5)^2 = 15.4 says 16."""
    assert st.seeds_for_half_width(1.0, 0.5) == 18
    assert st.seeds_for_half_width(2.0, 1.0) == 18
    assert st.seeds_for_half_width(1.0, 10.0) == 2  # never fewer than an interval needs
    assert st.seeds_for_half_width(0.0, 0.1) == 2


def test_seeds_for_equivalence_give_the_power_asked_for():
    """The TOST's n for sd 0.1, margin 0.05, true difference 0, alpha 0.05, 80 % power: the
    normal formula of Chow, Shao & Wang (2008), Sample Size Calculations in Clinical
    Research, sec. 3.1, n = (z_0.95 + z_0.90)^2 sd^2 / margin^2 = 34.3, rounds up to 35; the
    exact t-based n is a little larger. At the n returned, 4,000 simulated samples show
    equivalence at least 80 % of the time (-0.027: 4.2 MC SD of 0.0063), and one seed fewer
    falls short of the exact power."""
    n = st.seeds_for_equivalence(0.1, 0.05)
    assert 35 <= n <= 38
    assert st.tost_power(n, 0.1, 0.05) >= 0.8 > st.tost_power(n - 1, 0.1, 0.05)
    rng = np.random.default_rng(4)
    hits = [st.tost(st.t_interval(rng.normal(0.0, 0.1, n), 0.90), 0.05).equivalent() for _ in range(4000)]
    assert np.mean(hits) > 0.8 - 0.027
    assert abs(np.mean(hits) - st.tost_power(n, 0.1, 0.05)) < 0.027
    # a true difference on the margin cannot be shown equivalent on any n
    assert st.seeds_for_equivalence(0.1, 0.05, true_difference=0.05, n_max=1000) == 1001


def test_seeds_to_settle_a_difference_beyond_the_margin():
    """A measured difference of 0.05 at spread 0.05 beyond a margin of 0.03: the n whose
    95 % interval lies beyond the margin with 80 % probability, about ((1.96 + 0.84) x 0.05
    / 0.02)^2 = 49 by the normal approximation; the noncentral t says a few more."""
    n = st.seeds_to_settle(0.05, 0.05, 0.03)
    assert 49 <= n <= 53
    assert st.difference_power(n, 0.05, 0.03, 0.05) >= 0.8 > st.difference_power(n - 1, 0.05, 0.03, 0.05)
    assert st.seeds_to_settle(0.0, 0.05, 0.03) == st.seeds_for_equivalence(0.05, 0.03)


def test_steins_two_stage_plan_keeps_its_coverage_and_width():
    """Stein (1945), Ann. Math. Stat. 16: 243-258: with N from the first stage's spread, the
    interval mean(all N) +- t_{n1-1} s1 / sqrt(N) covers at its level whatever the true
    spread, and is never wider than asked. 4,000 simulated plans (first stage 5, true sd 1
    and 3, h = 0.5): coverage >= 0.95 - 0.015 (4.4 MC SD of 0.0034), every half-width <= h."""
    rng = np.random.default_rng(5)
    for sd in (1.0, 3.0):
        covered, widths = [], []
        for _ in range(4000):
            first = rng.normal(0.0, sd, 5)
            total = st.stein_seeds(float(np.std(first, ddof=1)), 5, 0.5)
            iv = st.stein_interval(first, rng.normal(0.0, sd, total - 5))
            covered.append(iv.low <= 0.0 <= iv.high)
            widths.append(iv.half_width)
        assert np.mean(covered) >= 0.95 - 0.015
        assert max(widths) <= 0.5 + 1e-12


def test_interval_format_says_what_it_is():
    """The one formatter: estimate, level, kind, bounds and n, in the order a reader reads."""
    iv = st.Interval(0.57, 0.37, 0.77, 0.95, "paired t-CI", 6, 0.078, 5)
    text = iv.format(2, unit="s")
    assert text == "+0.57 s, 95 % paired t-CI [+0.37, +0.77], n = 6"
    assert st.LABEL.search(text) and iv.label() == "95 % paired t-CI, n = 6"
    rel = st.Interval(-0.0005, -0.0035, 0.0024, 0.90, "Welch t-CI", (20, 20), 0.001, 37.5)
    assert rel.format(2, unit="%", scale=100) == "-0.05%, 90 % Welch t-CI [-0.35, +0.24], n = 20 + 20"
    with pytest.raises(ValueError, match="kind"):
        st.Interval(0, 0, 0, 0.95, "2 SE", 6)


def test_non_finite_values_are_refused_with_their_count():
    """A censored run (no decay: NaN) is never averaged silently."""
    with pytest.raises(ValueError, match=r"1 of 3 values are not finite"):
        st.t_interval([1.0, math.nan, 2.0])
    with pytest.raises(ValueError, match="at least 2"):
        st.t_interval([1.0])
    with pytest.raises(ValueError, match="one of each per seed"):
        st.paired_interval([1.0, 2.0], [1.0, 2.0, 3.0])
