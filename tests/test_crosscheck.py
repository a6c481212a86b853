"""Engine agreement as equivalence (studies/crosscheck.py), on runs drawn from known
distributions: the verdict says what the data show, more seeds settle it, and censored or
missing values are named instead of averaged.

Each test builds a runs table (one row per run) whose engine side is the reference's seed
values times (1 + a per-seed difference) of a chosen mean and spread, so the true relative
difference is known; the rule is the pipeline's (90 % paired t-CI inside the margin: agrees;
95 % beyond it: differs)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from damper_analysis.studies.crosscheck import case_verdicts, engine_agreement

MARGINS = {"e_diss_3periods": 0.015, "decay_time": 0.05}


def _runs(n, energy_diff=(0.0, 0.002), decay_diff=(0.0, 0.01), seed=0, engine="liggghts", decayed=None):
    """Runs of one case on the reference and `engine`, seeds 1..n: reference values with a
    seed spread of 1 % (energy) and 8 % (decay time), the engine's = reference x (1 + d),
    d ~ N(mean, sd) per measure."""
    rng = np.random.default_rng(seed)
    rows = []
    for s in range(1, n + 1):
        e_ref = 0.005 * (1 + 0.01 * rng.normal())
        t_ref = 1.0 * (1 + 0.08 * rng.normal())
        e_eng = e_ref * (1 + energy_diff[0] + energy_diff[1] * rng.normal())
        t_eng = t_ref * (1 + decay_diff[0] + decay_diff[1] * rng.normal())
        for name, e, t in (("reference", e_ref, t_ref), (engine, e_eng, t_eng)):
            ok = decayed is None or decayed(name, s)
            rows.append(
                {
                    "study": "s",
                    "case": "c",
                    "engine": name,
                    "seed": s,
                    "e_diss_3periods": e,
                    "decay_time": t if ok else math.nan,
                    "decayed": ok,
                }
            )
    return pd.DataFrame(rows)


def _judged(runs, **kw):
    return engine_agreement(runs, "reference", MARGINS, **kw).set_index("measure")


def test_the_interval_is_the_paired_t_interval_relative_to_the_reference():
    """By hand: the per-seed differences over the reference's mean, mean +- t_{0.95, n-1} s / sqrt(n)."""
    runs = _runs(8)
    a = _judged(runs)
    p = runs.pivot(index="seed", columns="engine", values="e_diss_3periods")
    d = (p["liggghts"] - p["reference"]) / p["reference"].mean()
    half = stats.t.ppf(0.95, 7) * d.std(ddof=1) / math.sqrt(8)
    r = a.loc["e_diss_3periods"]
    assert (r["ci90_low"], r["ci90_high"]) == pytest.approx((d.mean() - half, d.mean() + half), abs=1e-12)
    assert r["interval_kind"] == "paired t-CI" and r["n"] == "8" and r["margin"] == 0.015
    assert r["interval"].startswith(f"{100 * d.mean():+.2f}%, 90 % paired t-CI [")
    assert r["interval"].endswith("], n = 8")


def test_a_small_true_difference_agrees_a_large_one_differs():
    """Energy: true difference 0 (spread 0.2 %) agrees on 8 seeds; +5 % (spread 0.2 %) differs,
    its 95 % interval far beyond the 1.5 % margin. Both measures judged, the case verdict
    follows (differs if any measure differs)."""
    same = _judged(_runs(8))
    assert same.loc["e_diss_3periods", "verdict"] == "agrees"
    off = _judged(_runs(8, energy_diff=(0.05, 0.002)))
    assert off.loc["e_diss_3periods", "verdict"] == "differs"
    assert off.loc["e_diss_3periods", "ci95_low"] > 0.015
    v = case_verdicts(engine_agreement(_runs(8, energy_diff=(0.05, 0.002)), "reference", MARGINS)).iloc[0]
    assert v["e_diss_3periods_verdict"] == "differs" and v["verdict"] == "differs"


def test_an_inconclusive_case_is_settled_by_the_seeds_it_asks_for():
    """Decay time, per-seed differences -8, +2, +10 % (mean +1.3 %, spread 9.0 %): on 3 seeds
    the 90 % interval (t_{0.95, 2} = 2.92) is +1.3 +- 15 %, far wider than the 5 % margin:
    inconclusive, with seeds_to_settle from the measured spread. A 6 % spread planned for 80 %
    power (the module's n, from the true spread): over 200 fresh samples at least 70 % agree
    (80 % power less 4 MC SD of 2.8 %), none differ."""
    runs = _runs(3)
    ref = runs[runs["engine"] == "reference"]["decay_time"].to_numpy()
    runs.loc[runs["engine"] == "liggghts", "decay_time"] = ref * (1 + np.array([-0.08, 0.02, 0.10]))
    small = _judged(runs)
    assert small.loc["decay_time", "ci90_high"] - small.loc["decay_time", "ci90_low"] > 2 * 0.05
    assert small.loc["decay_time", "verdict"] == "inconclusive"
    assert small.loc["decay_time", "seeds_to_settle"] > 3
    assert "settled by ~" in small.loc["decay_time", "note"]
    from damper_analysis.results.statistics import seeds_for_equivalence

    n = seeds_for_equivalence(0.06, 0.05)
    verdicts = [
        _judged(_runs(n, decay_diff=(0.0, 0.06), seed=100 + k)).loc["decay_time", "verdict"] for k in range(200)
    ]
    assert verdicts.count("agrees") / 200 >= 0.8 - 4 * 0.028
    assert "differs" not in verdicts


def test_more_seeds_make_a_true_agreement_easier_to_show():
    """The old rule (|diff| <= 2 SE) grew stricter with seeds; equivalence grows easier. Energy
    differences -0.5, +0.5, +1.5 % on 3 seeds (90 % CI +0.5 +- 1.7 %, beyond the 1.5 %
    margin): inconclusive; 40 seeds of the same design (true difference 0.5 %, spread 0.8 %:
    90 % CI about +-0.21 %): agrees."""
    runs = _runs(3)
    ref = runs[runs["engine"] == "reference"]["e_diss_3periods"].to_numpy()
    runs.loc[runs["engine"] == "liggghts", "e_diss_3periods"] = ref + ref.mean() * np.array([-0.005, 0.005, 0.015])
    assert _judged(runs).loc["e_diss_3periods", "verdict"] == "inconclusive"
    assert _judged(_runs(40, energy_diff=(0.005, 0.008), seed=7)).loc["e_diss_3periods", "verdict"] == "agrees"


def test_a_censored_seed_makes_the_decay_time_inconclusive_and_says_so():
    """A run that did not decay has no decay time: never averaged, named in the note; the
    energy in 3 periods of the same runs is still judged."""
    runs = _runs(6, decayed=lambda engine, s: not (engine == "liggghts" and s == 2))
    a = _judged(runs)
    assert a.loc["decay_time", "verdict"] == "inconclusive"
    assert "censored: 1 of 6 seeds on the engine, 0 of 6 on the reference" in a.loc["decay_time", "note"]
    assert math.isnan(a.loc["decay_time", "ci90_low"])
    assert a.loc["e_diss_3periods", "verdict"] == "agrees"
    assert case_verdicts(engine_agreement(runs, "reference", MARGINS)).iloc[0]["verdict"] == "inconclusive"


def test_a_measure_missing_on_both_sides_is_not_judged_on_one_side_inconclusive():
    runs = _runs(6).assign(e_diss_3periods=math.nan)
    a = _judged(runs)
    assert a.loc["e_diss_3periods", "verdict"] == "not judged"
    # the case is judged on what it has: the decay time alone
    v = case_verdicts(engine_agreement(runs, "reference", MARGINS)).iloc[0]
    assert v["verdict"] == a.loc["decay_time", "verdict"]
    one = _runs(6)
    one.loc[one["engine"] == "liggghts", "e_diss_3periods"] = math.nan
    b = _judged(one)
    assert (
        b.loc["e_diss_3periods", "verdict"] == "inconclusive"
        and "no value on the engine" in b.loc["e_diss_3periods", "note"]
    )


def test_unpaired_seeds_fall_back_to_welch():
    """An engine that ran other seeds than the reference (no pairs): Welch's interval, n = n_E + n_R."""
    runs = _runs(6)
    runs.loc[runs["engine"] == "liggghts", "seed"] += 100
    a = _judged(runs)
    assert a.loc["e_diss_3periods", "interval_kind"] == "Welch t-CI" and a.loc["e_diss_3periods", "n"] == "6 + 6"
    assert math.isnan(a.loc["e_diss_3periods", "pairing_gain"])


def test_pairing_is_checked_to_help():
    """The engine's energy follows the reference's seed by seed (spread of the difference
    0.2 % against the seeds' 1 %): pairing narrows the interval several-fold (gain =
    Welch's half-width / the paired one, about sqrt(2 x 1^2 / 0.2^2) / ~1.1 for the df)."""
    a = _judged(_runs(12))
    assert a.loc["e_diss_3periods", "pairing_gain"] > 3


def test_a_known_cause_is_shown_where_the_case_does_not_agree_only():
    known = {"liggghts": {"s/c": "why it differs"}}
    off = _judged(_runs(8, energy_diff=(0.05, 0.002)), known=known)
    assert off.loc["e_diss_3periods", "known_cause"] == "why it differs"
    same = _judged(_runs(8), known=known)
    assert same.loc["e_diss_3periods", "known_cause"] == ""


def test_a_margin_on_a_measure_the_runs_lack_is_an_error():
    with pytest.raises(ValueError, match="knee_time"):
        engine_agreement(_runs(3), "reference", {"knee_time": 0.05})
    with pytest.raises(ValueError, match="no reference result for s/c"):
        engine_agreement(_runs(3).query("engine != 'reference'"), "reference", MARGINS)
