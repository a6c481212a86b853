"""The study helpers on hand-built inputs whose answers are worked out by hand: dissipation
fractions, censored seed means and Table 2 (studies.aggregate), trend and order
(studies.crosscheck), and the calibration record (studies.calibration) on a damper whose
decay time is known in closed form. No engine runs here."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from conftest import SCENES

from damper_analysis.studies import calibration
from damper_analysis.studies.aggregate import cost, dissipation_fractions, run_row, seed_stats, table2
from damper_analysis.studies.crosscheck import trend

NAN = math.nan


# --- aggregate: fractions, censored seed means, Table 2 ---------------------------------------


def test_fractions_group_the_mechanisms_as_the_paper_does():
    # 5 J in all: damper 1, normal 2 (collision), tangential 0.5 + friction 1.5 (friction),
    # contact 4 of which 3 particle-particle and 1 particle-wall
    m = {
        "e_diss_total": 5.0,
        "dissipation": {"damper": 1.0, "normal": 2.0, "tangential": 0.5, "friction": 1.5, "pp": 3.0, "pw": 1.0},
    }
    f = dissipation_fractions(m)
    assert f == {
        "frac_collision": pytest.approx(0.4),
        "frac_friction": pytest.approx(0.4),
        "frac_damper": pytest.approx(0.2),
        "frac_contact": pytest.approx(0.8),
        "frac_pp": pytest.approx(0.75),
        "frac_pw": pytest.approx(0.25),
    }


def test_fractions_an_engine_does_not_report_are_nan_not_zero():
    # LIGGGHTS: only the damper and the total (contact dissipation closed from the balance)
    f = dissipation_fractions({"e_diss_total": 4.0, "dissipation": {"damper": 1.0}})
    assert f["frac_damper"] == 0.25 and f["frac_contact"] == 0.75
    for k in ("frac_collision", "frac_friction", "frac_pp", "frac_pw"):
        assert math.isnan(f[k]), k
    # a frictionless run has no friction mechanism at all: NaN, while collision is known
    f = dissipation_fractions({"e_diss_total": 2.0, "dissipation": {"normal": 2.0}})
    assert f["frac_collision"] == 1.0 and math.isnan(f["frac_friction"]) and f["frac_damper"] == 0.0
    # nothing dissipated: no fraction is defined
    assert all(math.isnan(v) for v in dissipation_fractions({"e_diss_total": 0.0}).values())


def test_run_row_flattens_metrics_and_marks_a_censored_run():
    m = {"decay_time": NAN, "e_diss_total": 2.0, "dissipation": {"damper": 0.5, "normal": 1.5}, "steps": 100}
    row = run_row(m, study="s", case="c", engine="e", seed=3)
    assert (row["study"], row["case"], row["engine"], row["seed"]) == ("s", "c", "e", 3)
    assert row["decayed"] is False
    assert row["diss_damper"] == 0.5 and row["diss_normal"] == 1.5 and math.isnan(row["diss_friction"])
    assert row["frac_collision"] == 0.75
    assert math.isnan(row["balance_residual_max"])  # absent metric -> NaN, never 0


def test_cost_per_step_counts_the_settling_steps():
    # 1000 run steps + 500 settling steps in 3 ms of wall-clock: 2 us per step
    assert cost({"steps": 1000, "wall_seconds": 0.003}, {"settle_steps": 500}) == {
        "total_steps": 1500,
        "us_per_step": pytest.approx(2.0),
    }
    # the engine's own figure wins (it excludes start-up), also from solver_info
    assert cost({"steps": 1000, "wall_seconds": 9.0}, {"solver_info": {"us_per_step": 1.5}})["us_per_step"] == 1.5


def _runs(times: dict) -> pd.DataFrame:
    rows = []
    for (case, engine), values in times.items():
        for seed, t in enumerate(values, start=1):
            rows.append(
                {
                    "study": "s",
                    "case": case,
                    "engine": engine,
                    "seed": seed,
                    "decay_time": t,
                    "balance_residual_max": 1e-6 * seed,
                    "frac_damper": 0.1 * seed,
                }
            )
    return pd.DataFrame(rows)


def test_seed_means_are_over_the_decayed_seeds_and_say_how_many():
    stats = seed_stats(
        _runs({("c", "ref"): [1.0, 1.2, NAN], ("d", "ref"): [NAN, NAN, NAN], ("e", "ref"): [0.7, NAN, NAN]})
    ).set_index("case")
    c = stats.loc["c"]
    assert (c["n_seeds"], c["n_decayed"]) == (3, 2)
    assert c["decay_time_mean"] == pytest.approx(1.1)
    assert c["decay_time_std"] == pytest.approx(math.sqrt(0.02))  # sample std of 1.0, 1.2
    assert (c["decay_time_min"], c["decay_time_max"]) == (1.0, 1.2)
    assert c["balance_residual_max"] == pytest.approx(3e-6)  # the worst seed, not the mean
    assert c["frac_damper"] == pytest.approx(0.2)  # mean over all three seeds
    d = stats.loc["d"]
    assert d["n_decayed"] == 0 and math.isnan(d["decay_time_mean"]) and math.isnan(d["decay_time_std"])
    e = stats.loc["e"]
    assert e["decay_time_mean"] == 0.7 and math.isnan(e["decay_time_std"])  # one seed: no spread


def _info():
    cases = {
        "n6": {"label": "6", "role": "predicted", "paper_simulated": 0.9, "paper_measured": 1.0},
        "n12": {"label": "12", "role": "fitted", "paper_simulated": 0.7, "paper_measured": 0.8},
    }
    return {"number": {"cases": cases}}


def test_table2_sets_each_engine_beside_the_paper():
    summary = pd.DataFrame(
        [
            {
                "study": "number",
                "case": "n6",
                "engine": "reference",
                "decay_time_mean": 0.95,
                "decay_time_std": 0.05,
                "n_decayed": 3,
                "n_seeds": 3,
                "verdict": "agrees",
                "trend_matches_paper": True,
            },
            {
                "study": "number",
                "case": "n12",
                "engine": "reference",
                "decay_time_mean": 0.71,
                "decay_time_std": 0.02,
                "n_decayed": 3,
                "n_seeds": 3,
                "verdict": "agrees",
                "trend_matches_paper": True,
            },
            {
                "study": "number",
                "case": "n6",
                "engine": "liggghts",
                "decay_time_mean": 1.3,
                "decay_time_std": 0.1,
                "n_decayed": 2,
                "n_seeds": 3,
                "verdict": "inconclusive",
                "trend_matches_paper": False,
            },
            {
                "study": "number",
                "case": "n12",
                "engine": "liggghts",
                "decay_time_mean": 0.72,
                "decay_time_std": NAN,
                "n_decayed": 1,
                "n_seeds": 3,
                "verdict": "agrees",
                "trend_matches_paper": False,
            },
        ]
    )
    t2 = table2(summary, _info(), ["reference", "liggghts"], "reference").set_index("case")
    assert list(t2.index) == ["6", "12"]  # the study table's labels, in its order
    assert t2.loc["6", "paper_simulated"] == 0.9 and t2.loc["12", "role"] == "fitted"
    assert t2.loc["6", "reference_mean"] == 0.95 and t2.loc["6", "liggghts_mean"] == 1.3
    assert t2.loc["6", "liggghts_decayed"] == "2/3" and t2.loc["12", "liggghts_decayed"] == "1/3"
    assert t2.loc["6", "liggghts_verdict"] == "inconclusive" and t2.loc["12", "liggghts_verdict"] == "agrees"
    assert "reference_verdict" not in t2.columns  # the reference is the yardstick
    assert t2.loc["6", "reference_trend_matches"] and not t2.loc["6", "liggghts_trend_matches"]


# --- crosscheck: trend and whether the order is resolved ---------------------------------------


def _cases(means: dict, std: float, n: int = 4, decayed: dict | None = None) -> pd.DataFrame:
    decayed = decayed or {}
    return pd.DataFrame(
        [
            {
                "study": "number",
                "case": c,
                "engine": "reference",
                "decay_time_mean": m,
                "decay_time_std": std,
                "n_decayed": decayed.get(c, n),
                "n_seeds": n,
            }
            for c, m in means.items()
        ]
    )


def test_trend_matches_when_the_order_is_the_papers():
    # paper: n12 (0.7) < n6 (0.9); engine: 0.6 < 0.8 with s = 0.05 over 4 seeds: the
    # difference 0.2 is 5.7 standard errors (SE = sqrt(2 x 0.05^2 / 4) = 0.035): resolved
    t = trend(_cases({"n6": 0.8, "n12": 0.6}, std=0.05), _info()).iloc[0]
    assert t["order"] == "n12 < n6" and t["paper_order"] == "n12 < n6"
    assert t["trend_matches_paper"] and t["kendall_tau"] == 1.0 and t["resolved"]


def test_an_order_within_the_t_tests_reach_is_not_resolved():
    # the same means with s = 0.13 over 4 seeds: SE = 0.092, t = 2.18 on Welch's 6 degrees of
    # freedom, p = 0.072 > 0.05 (t_0.975,6 = 2.447): not resolved (the old 2-SE rule said yes)
    t = trend(_cases({"n6": 0.8, "n12": 0.6}, std=0.13), _info()).iloc[0]
    assert t["trend_matches_paper"] and not t["resolved"]
    # s = 0.10: SE = 0.071, t = 2.83, p = 0.030: resolved
    assert trend(_cases({"n6": 0.8, "n12": 0.6}, std=0.10), _info()).iloc[0]["resolved"]


def test_an_order_of_three_is_resolved_only_when_holm_keeps_both_neighbours():
    # neighbours at p = 0.030 each (t = 2.83, 6 df): Holm's adjusted p = 2 x 0.030 = 0.060 for
    # the smaller: the 3-case order is not resolved, though each pair alone would be
    info = _info()
    info["number"]["cases"]["n9"] = {**info["number"]["cases"]["n6"], "paper_simulated": 0.8}
    info["number"]["cases"]["n6"]["paper_simulated"] = 1.0
    t = trend(_cases({"n6": 1.0, "n9": 0.8, "n12": 0.6}, std=0.10), info).iloc[0]
    assert t["order"] == "n12 < n9 < n6" and t["trend_matches_paper"] and not t["resolved"]
    assert trend(_cases({"n6": 1.0, "n9": 0.8, "n12": 0.6}, std=0.06), info).iloc[0]["resolved"]


def test_the_reverse_order_does_not_match():
    t = trend(_cases({"n6": 0.5, "n12": 0.6}, std=0.01), _info()).iloc[0]
    assert t["order"] == "n6 < n12" and not t["trend_matches_paper"] and t["kendall_tau"] == -1.0


def test_a_case_not_decayed_on_every_seed_sorts_last_and_leaves_the_order_unresolved():
    # n12 has the smaller mean over the seeds that decayed, but one seed never decayed:
    # its true mean is larger, so it sorts after n6, and the order cannot be resolved
    t = trend(_cases({"n6": 0.8, "n12": 0.6}, std=0.01, decayed={"n12": 3}), _info()).iloc[0]
    assert t["order"] == "n6 < n12" and not t["trend_matches_paper"] and not t["resolved"]


def test_a_study_without_paper_values_has_no_trend():
    info = _info()
    info["number"]["cases"]["n6"]["paper_simulated"] = None
    assert trend(_cases({"n6": 0.8, "n12": 0.6}, std=0.01), info).empty


# --- calibration helpers -------------------------------------------------------------------------

M_BOX = 0.1
NOISE = {1: +0.03, 2: -0.01, 3: -0.02}  # per-seed relative scatter of the decay time


def viscous_decay_time(c: float, seed: int) -> float:
    """Decay time of a viscously damped box to 5 %: ln(20) 2 M / C, with a seed's scatter;
    a box without damper never decays."""
    return math.inf if c <= 0 else math.log(20) * 2 * M_BOX / c * (1 + NOISE[seed])


@pytest.fixture
def closed_form_engine(monkeypatch):
    """calibration.evaluate_case answered by the closed form instead of an engine run."""
    calls = []

    def evaluate(base, overrides, parameter, value, seeds, engine, workdir, threshold, tag, measure=None):
        # the closed form's decay is one exponential: every decay measure reads the same time
        calls.append(value)
        times = [viscous_decay_time(value, s) for s in seeds]
        mean = sum(times) / len(times) if all(math.isfinite(t) for t in times) else math.inf
        return calibration.Evaluation(float(value), times, mean)

    monkeypatch.setattr(calibration, "evaluate_case", evaluate)
    return calls


def _calibrate(tmp_path, **kw):
    args = dict(
        case="n12",
        parameter="container.damper",
        bracket=(0.0, 2.0),
        seeds=[1, 2, 3],
        target=0.7,
        tolerance=0.01,
        max_evaluations=12,
        engine="reference",
        workdir=tmp_path,
        log=lambda *_: None,
    )
    args.update(kw)
    return calibration.calibrate(SCENES / "baseline.yaml", {}, **args)


def test_calibration_lands_on_the_closed_form_damper(tmp_path, closed_form_engine):
    rec = _calibrate(tmp_path)
    # mean over seeds 1-3 of (1 + noise) = 1: the fit is C = 2 M ln 20 / T*
    exact = 2 * M_BOX * math.log(20) / 0.7
    assert rec["converged"] and rec["bracketed"]
    assert abs(rec["relative_error"]) <= 0.01
    assert rec["value"] == pytest.approx(exact, rel=0.01)
    assert rec["achieved_decay_time"] == pytest.approx(0.7, rel=0.01)
    # standard error of the seed mean, by hand: the spread of (0.03, -0.01, -0.02) x T
    dev = np.array([NOISE[s] for s in (1, 2, 3)]) * 0.7 * exact / rec["value"]
    assert rec["achieved_standard_error"] == pytest.approx(dev.std(ddof=1) / math.sqrt(3), rel=0.02)
    assert rec["within_seed_noise"] and rec["note"].startswith("fitted")
    assert len(rec["evaluations"]) == len(closed_form_engine) <= 12
    assert closed_form_engine[:2] == [0.0, 2.0]  # the bracket's ends first


def test_a_budget_too_small_is_reported_not_converged(tmp_path, closed_form_engine):
    rec = _calibrate(tmp_path, max_evaluations=3, tolerance=1e-4)
    assert not rec["converged"] and rec["bracketed"]
    assert rec["note"].startswith("NOT converged")
    # whether the miss is within 2 standard errors decides the note's qualifier
    miss = abs(rec["achieved_decay_time"] - 0.7)
    assert rec["within_seed_noise"] == (miss <= 2 * rec["achieved_standard_error"])
    assert ("less than 2 standard errors" in rec["note"]) == rec["within_seed_noise"]


def test_a_target_outside_the_bracket_says_so(tmp_path, closed_form_engine):
    # C in [1, 2] gives 0.30-0.60 s: 0.7 s is not reachable
    rec = _calibrate(tmp_path, bracket=(1.0, 2.0))
    assert not rec["bracketed"] and not rec["converged"]
    assert rec["value"] == 1.0  # the better end
    assert len(closed_form_engine) == 2


def test_capped_duration_cuts_only_a_longer_run():
    base = SCENES / "baseline.yaml"  # duration 1.5 s
    assert calibration.capped_duration(base, {"particles.count": 10}, 0.5) == {
        "particles": {"count": 10},
        "numerics": {"duration": 0.5},
    }
    assert calibration.capped_duration(base, {"particles.count": 10}, 2.0) == {"particles.count": 10}


def test_standard_error_of_the_seed_mean():
    assert calibration.standard_error([1.0, 2.0, 3.0]) == pytest.approx(1 / math.sqrt(3))
    assert calibration.standard_error([1.0, 3.0, math.inf]) == pytest.approx(1.0)  # the finite ones
    assert math.isnan(calibration.standard_error([1.0, math.nan]))


def test_calibration_record_round_trips_through_yaml(tmp_path):
    rec = {"value": np.float64(0.25), "achieved_decay_time": math.inf, "seeds": (1, 2), "nested": {"x": np.int64(3)}}
    path = tmp_path / "cal.yaml"
    calibration.write_calibration(path, rec)
    back = calibration.read_calibration_record(path)
    assert back == {"value": 0.25, "achieved_decay_time": math.inf, "seeds": [1, 2], "nested": {"x": 3}}
