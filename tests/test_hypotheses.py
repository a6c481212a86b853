"""The hypothesis study (issue 11): the set file, the scores and verdicts on runs whose
answer is known, the `hypotheses` target's plan on the default config (every set x case x
seed), and the tiny version end to end on the real engines."""

from __future__ import annotations

import dataclasses
import itertools
import math
import shutil

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import ROOT as REPO
from conftest import TINY, in_ci
from test_workflow import planned_jobs

from damper_analysis.studies import hypotheses as H
from damper_analysis.studies.thresholds import threshold_orders

CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
STUDY = REPO / CONFIG["hypotheses"]["study"]


@pytest.fixture(scope="module")
def hs():
    return H.load_hypotheses(STUDY, CONFIG["overrides"])


def test_the_set_file_states_every_hypothesis_and_its_checks_before_the_runs(hs):
    assert len(hs.seeds) >= 6  # issue 11: at least 6 packing seeds shared across a study
    for name, s in hs.sets.items():
        assert s.hypothesis and s.supports and s.refutes, name
        assert s.tests, f"{name} has no machine checks"
        for t in s.tests:
            assert t.study in s.studies, (name, t)
    wanted = {
        "today",
        "cn05",
        "cn07",
        "cn09",
        "literature",
        "size_box",
        "rolling_low",
        "rolling_high",
        "knee",
        "ceramic_sweep",
    }
    assert wanted <= set(hs.sets)
    assert hs.set("knee").measure == "knee"
    # the damping constant is anchored on two steel 4 mm spheres: 0.5 < 0.7 < 0.9 need less c_n
    assert hs.set("cn05").damping_constant > hs.set("cn07").damping_constant > hs.set("cn09").damping_constant
    # no side of the size box divides by any diameter of the size study
    size = hs.set("size_box").studies["size"]
    for c in size.cases.values():
        d = c.overrides["particles"]["diameter"]
        for side in c.overrides["container"]["inner_size"]:
            assert abs(side / d - round(side / d)) > 0.05, (side, d)


def test_a_case_the_scene_model_refuses_is_left_out_with_its_message(hs):
    """Resin at the steel-anchored c_n (0.5, 0.7) cannot rebound: out of those sets, kept at 0.9."""
    for name in ("cn05", "cn07"):
        s = hs.set(name)
        assert "resin" not in s.studies["material"].cases
        assert "no-rebound" in s.refused[("material", "resin")]
    assert "resin" in hs.set("cn09").studies["material"].cases


def test_shared_runs_are_run_once(hs):
    """The sweep reads today's steel runs and calibration, and runs only its own cases."""
    sweep = hs.set("ceramic_sweep")
    owned = {c for _, c, _, _ in hs.run_keys("ceramic_sweep")}
    assert "steel" not in owned and len(owned) == 9
    assert {(c, o) for _, c, _, _, o in hs.reads("ceramic_sweep") if c == "steel"} == {("steel", "today")}
    assert sweep.calibration_owner() == "today"
    assert ("ceramic_sweep", "material") not in hs.calibrations()


def test_confirming_a_set_that_reads_another_s_runs_runs_those_on_the_confirming_engine():
    """A set that reads today's runs at the knee (`share_all: today`): confirming it runs
    today's cases on LIGGGHTS (the reading set owns none), and it reads those LIGGGHTS runs."""
    confirmed = H.load_hypotheses(STUDY, CONFIG["overrides"], only=["knee", "today"])
    knee = confirmed.set("knee")
    reader = dataclasses.replace(knee, shared={(st, c): "today" for st, s in knee.studies.items() for c in s.cases})
    confirmed = dataclasses.replace(
        confirmed, sets={**confirmed.sets, "knee": reader}, confirm={"engine": "liggghts", "set": "knee"}
    )
    assert confirmed.run_keys("knee") == []
    today = {(st, c) for st, c, e, _ in confirmed.run_keys("today") if e == "liggghts"}
    assert today == {(st, c) for st, s in confirmed.set("knee").studies.items() for c in s.cases}
    reads = [r for r in confirmed.reads("knee") if r[2] == "liggghts"]
    assert len(reads) == len(today) * len(confirmed.seeds) and {r[4] for r in reads} == {"today"}
    # not confirmed: today's runs stay on the study's engine
    plain = dataclasses.replace(confirmed, confirm={})
    assert {e for *_, e, _ in plain.run_keys("today")} == {"reference"}


def synthetic_runs(means: dict, spread: float, seeds: int = 6, seed: int = 1) -> pd.DataFrame:
    """Runs of one study whose case means are `means` with a relative seed noise `spread`."""
    rng = np.random.default_rng(seed)
    rows = []
    for case, m in means.items():
        for s in range(1, seeds + 1):
            t = m * (1 + spread * rng.standard_normal())
            rows.append(
                {
                    "set": "x",
                    "study": "size",
                    "case": case,
                    "engine": "reference",
                    "seed": s,
                    "crossing_time": t,
                    "fit_decay_time": t,
                    "knee_time": 0.3 * t,
                }
            )
    return pd.DataFrame(rows)


def test_scores_of_runs_whose_order_is_known(hs):
    study = hs.set("today").studies["size"]  # paper: d4 1.3 < d5 1.5 < d8 1.6, fit d5
    # the paper's times exactly, hardly any noise: tau 1, the order in every resample, no shape error
    exact = H.score(synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 1e-4), study, "fit", 500)
    assert exact["kendall_tau"] == 1 and exact["p_order"] == 1.0
    assert exact["rms_log"] == pytest.approx(0.0, abs=1e-3)
    # the reversed order, resolved: tau -1, never the paper's order
    reverse = H.score(synthetic_runs({"d4": 1.6, "d5": 1.5, "d8": 1.3}, 1e-3), study, "fit", 500)
    assert reverse["kendall_tau"] == -1 and reverse["p_order"] == 0.0
    # rms_log: log(1.6/1.5) - log(1.3/1.5) and its mirror, both 0.2076
    assert reverse["rms_log"] == pytest.approx(math.log(1.6 / 1.3), rel=1e-2)
    # a 2 % gap in 10 % seed noise over 6 seeds: the resamples split
    noisy = H.score(synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.53}, 0.10), study, "fit", 2000)
    assert 0.1 < noisy["p_order"] < 0.9
    # a case with a seed that did not decay gives no order (sorted last it gave tau +1 here)
    runs = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.2}, 1e-3)
    runs.loc[(runs["case"] == "d8") & (runs["seed"] == 2), "fit_decay_time"] = math.nan
    censored = H.score(runs, study, "fit", 200)
    assert censored["order"] is None and math.isnan(censored["kendall_tau"]) and censored["not_decayed"] == "d8"


def test_a_case_or_seed_without_any_value_is_censored_not_dropped(hs):
    """A case whose knee was identified in no seed stays in the table as not decayed (a
    pivot dropped it: the knee rows gave tau NaN from two cases with all_finite True), and
    a seed without any value keeps its column."""
    study = hs.set("today").studies["size"]
    runs = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 1e-3)
    runs.loc[runs["case"] == "d5", "knee_time"] = math.nan
    knee = H.score(runs, study, "knee", 200)
    assert knee["n_cases"] == 3 and knee["not_decayed"] == "d5" and not knee["all_finite"]
    assert knee["order"] is None and math.isnan(knee["kendall_tau"]) and math.isnan(knee["p_order"])
    # the other measures of the same runs are untouched: every value finite, tau read
    fit = H.score(runs, study, "fit", 200)
    assert fit["all_finite"] and fit["kendall_tau"] == 1 and fit["n_cases"] == 3
    runs.loc[runs["seed"] == 4, "fit_decay_time"] = math.nan
    by_seed = H.score(runs, study, "fit", 200)
    assert by_seed["n_seeds"] == 6 and not by_seed["all_finite"] and by_seed["not_decayed"] == "d4 d5 d8"
    # the paired comparison with that case says why it has no values
    c = H.compare(runs, "knee_time", "d4", "d5")
    assert math.isnan(c.p) and c.interval.startswith("0 seeds with both values")


def verdict_of(s, runs, i, calibration=None, measure="fit"):
    return H.set_verdicts(s, runs, calibration or {}, measure)[i][1]


def test_verdicts_follow_the_stated_criteria(hs):
    s = hs.set("size_box")  # tests: size order, d5 faster than d8
    clear = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 0.005)
    assert verdict_of(s, clear, 0) == "supported"
    assert verdict_of(s, clear, 1) == "supported"
    wrong = synthetic_runs({"d4": 1.3, "d5": 1.6, "d8": 1.2}, 0.005)
    assert verdict_of(s, wrong, 0) == "refuted"
    assert verdict_of(s, wrong, 1) == "refuted"
    unclear = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.51}, 0.2)
    assert verdict_of(s, unclear, 1) == "not resolved"
    # the evidence is a 95 % paired t-interval with its n and the family-corrected p
    evidence = H.set_verdicts(s, clear, {}, "fit")[1][2]
    assert "95 % paired t-CI" in evidence and "n = 6" in evidence and "Holm p" in evidence


def test_a_difference_of_2_standard_errors_is_not_resolved_by_the_t_test_at_n_6(hs):
    """With 6 seeds t(0.975, 5) = 2.57: a paired difference of 2.2 standard errors was
    resolved by the old 2-SE rule and is not by the t-test (before the Holm correction)."""
    s = hs.set("size_box")
    runs = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 0.005)
    d5 = runs["case"] == "d5"
    noise = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])  # sd 1.095 x 0.01, mean 0
    base = runs.loc[runs["case"] == "d8", "fit_decay_time"].to_numpy()
    runs.loc[d5, "fit_decay_time"] = base - 0.01 * (2.2 * 1.095 / math.sqrt(6)) + 0.01 * noise
    c = H.compare(runs, "fit_decay_time", "d5", "d8")
    assert 0.05 < c.p < 0.1  # |t| = 2.2
    assert verdict_of(s, runs, 1) == "not resolved"


def test_a_study_whose_calibration_did_not_converge_is_not_scored(hs):
    s = hs.set("size_box")
    clear = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 0.005)
    missed = {"size": {"value": 0.0, "achieved_decay_time": 0.9, "target_decay_time": 1.5, "converged": False,
                       "within_seed_noise": False, "bracketed": False, "note": "NOT converged"}}  # fmt: skip
    assert verdict_of(s, clear, 0, missed) == "not scored"
    assert H.overall([v for _, v, _ in H.set_verdicts(s, clear, missed, "fit")]) == "not resolved"
    near = {"size": {**missed["size"], "within_seed_noise": True}}
    assert verdict_of(s, clear, 0, near) == "supported"


def test_verdicts_are_read_on_the_set_s_measure_and_on_the_headline_side_by_side(hs):
    runs = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 0.005)
    runs["set"] = "size_box"
    v = H.verdicts(hs, runs, {})
    assert set(v["measure"]) == {"fit", "crossing"}
    assert set(v.loc[v["test"] == "overall", "measure"]) == {"fit", "crossing"}


def test_threshold_orders_read_the_columns_of_each_threshold():
    info = {
        "size": {
            "cases": {"d4": {"paper_simulated": 1.3}, "d5": {"paper_simulated": 1.5}, "d8": {"paper_simulated": 1.6}}
        }
    }
    runs = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 0.001)
    runs["crossing_time_q20"] = runs["crossing_time"] * runs["case"].map({"d4": 0.5, "d5": 0.4, "d8": 0.3})
    runs["crossing_time_q05"] = runs["crossing_time"]
    t = threshold_orders(runs, info, [0.2, 0.05]).set_index(["measure", "threshold"])
    assert t.loc[("crossing_time", 0.05), "kendall_tau"] == 1 and t.loc[("crossing_time", 0.05), "resolved"]
    assert t.loc[("crossing_time", 0.2), "kendall_tau"] == -1


def test_no_order_is_read_at_a_threshold_a_case_did_not_reach():
    info = {"size": {"cases": {c: {"paper_simulated": p} for c, p in (("d4", 1.3), ("d5", 1.5), ("d8", 1.6))}}}
    runs = synthetic_runs({"d4": 1.3, "d5": 1.5, "d8": 1.6}, 0.001)
    runs["crossing_time_q01"] = runs["crossing_time"].where(runs["case"] != "d8")  # d8 never reaches 1 %
    runs["fit_decay_time_q01"] = runs["crossing_time"]
    runs["fit_decay_extrapolated_q01"] = runs["case"] != "d4"
    t = threshold_orders(runs, info, [0.01]).set_index("measure")
    crossing = t.loc["crossing_time"]
    assert pd.isna(crossing["order"]) and pd.isna(crossing["kendall_tau"]) and pd.isna(crossing["matches_paper"])
    assert crossing["not_decayed"] == "d8" and not crossing["resolved"]
    assert t.loc["fit_decay_time", "extrapolated"] == pytest.approx(2 / 3)


def test_hypotheses_target_plans_every_set_case_and_seed(default_plan, hs):
    plan = default_plan["targets"]
    planned = {(j["hset"], j["study"], j["case"], j["engine"], j["seed"]) for j in planned_jobs(plan, "hyp_run_case")}
    expected = {(n, st, c, e, str(seed)) for n in hs.sets for st, c, e, seed in hs.run_keys(n)}
    assert planned == expected
    # every set's every case runs on every seed of the study
    for n, s in hs.sets.items():
        for st, study in s.studies.items():
            for c in study.cases:
                owner = s.owner(st, c)
                assert {(owner, st, c, "reference", str(seed)) for seed in hs.seeds} <= planned, (n, st, c)
    cal = {(j["hset"], j["study"]) for j in planned_jobs(plan, "hyp_calibrate")}
    assert cal == set(hs.calibrations())


@pytest.mark.slow
@pytest.mark.engine
def test_tiny_hypothesis_study_end_to_end(tiny_pipeline):
    root = tiny_pipeline / "results" / "hypotheses"
    cfg = yaml.safe_load(TINY.read_text())
    hs = H.load_hypotheses(REPO / cfg["hypotheses"]["study"], cfg["overrides"])
    scores = pd.read_csv(root / "scores.csv")
    # every set x study x measure on every engine the set names that this machine runs (in
    # CI every one: a missing engine fails there, tests/conftest.py)
    runnable = {e for e in ("reference", "liggghts", "yade") if e == "reference" or in_ci() or shutil.which(e)}
    expected = {
        (n, st, e, m)
        for n in hs.sets
        for st in hs.set(n).studies
        for e in hs.engines_of(n)
        if e in runnable
        for m in H.MEASURES
    }
    assert set(zip(scores["set"], scores["study"], scores["engine"], scores["measure"])) == expected
    # Kendall's tau recomputed by hand from runs.csv: the order of the seed means against
    # the paper's, (concordant - discordant) pairs over all pairs, on the rows whose every
    # case has a value on every seed and a paper value of its own (no convention for ties)
    all_runs = pd.read_csv(root / "runs.csv")
    checked = 0
    for _, r in scores.iterrows():
        g = all_runs[
            (all_runs["set"] == r["set"]) & (all_runs["study"] == r["study"]) & (all_runs["engine"] == r["engine"])
        ]
        means = g.groupby("case")[H.MEASURES[r["measure"]]].mean()
        if g[H.MEASURES[r["measure"]]].isna().any() or len(means) < 2:
            continue
        paper = {c: hs.set(r["set"]).studies[r["study"]].cases[c].paper_simulated for c in means.index}
        if len(set(paper.values())) < len(paper):
            continue  # a tie in the paper (sweep points of one case): its order is a convention
        pairs = list(itertools.combinations(means.index, 2))
        s = sum(np.sign(means[a] - means[b]) * np.sign(paper[a] - paper[b]) for a, b in pairs)
        assert r["kendall_tau"] == pytest.approx(s / len(pairs), abs=1e-12), r.to_dict()
        checked += 1
    assert checked >= len(scores) // 2, f"only {checked} of {len(scores)} score rows had every value"
    verdicts = pd.read_csv(root / "verdicts.csv")
    assert set(verdicts.loc[verdicts["test"] == "overall", "set"]) == set(hs.sets)
    assert verdicts["verdict"].isin(["supported", "refuted", "not resolved", "not run", "not scored"]).all()
    head = yaml.safe_load((root / "headline.yaml").read_text())
    assert head["headline"] in ("crossing", "fit") and head["cpu_seconds"]["total"] > 0
    runs = pd.read_csv(root / "runs.csv")
    # the sweep read today's steel runs: the same numbers
    steel = runs[(runs["case"] == "steel") & (runs["engine"] == "reference")]
    a = steel[steel["set"] == "today"].set_index("seed")["crossing_time"]
    b = steel[steel["set"] == "resin_sweep"].set_index("seed")["crossing_time"]
    pd.testing.assert_series_equal(a, b, check_names=False)
    assert (root / "table.html").read_text().count("<tr>") > len(hs.sets)


def test_a_selection_of_sets_keeps_the_sets_they_read_from():
    full = H.load_hypotheses(STUDY, CONFIG["overrides"])
    readers = {n: s for n, s in full.sets.items() if s.shared or s.calibration_from}
    assert readers, "no set reads another's runs: the selection's closure is untested"
    name, reader = next(iter(readers.items()))
    owners = set(reader.shared.values()) | ({reader.calibration_from} - {None})
    picked = H.load_hypotheses(STUDY, CONFIG["overrides"], only=[name])
    assert set(picked.sets) == {name} | owners
    assert picked.baseline in picked.sets
    with pytest.raises(H.StudyError, match="'nonesuch' not in"):
        H.load_hypotheses(STUDY, CONFIG["overrides"], only=["nonesuch"])
