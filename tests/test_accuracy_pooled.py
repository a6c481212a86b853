"""The ensemble half of the accuracy study (studies/accuracy_pooled.py): verdicts from the
pooled intervals, the cheapest setting per target, the one setting for every engine."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from damper_analysis.studies.accuracy_pooled import common_setting, recommend, study_tables

# (study, case): step fraction, stiffness scale, CPU s per run
SETTINGS = {
    ("timestep", "f010"): (0.1, 1.0, 20.0),
    ("timestep", "f020"): (0.2, 1.0, 10.0),
    ("timestep", "f050"): (0.5, 1.0, 4.0),
    ("timestep", "f090"): (0.9, 1.0, 2.2),
    ("softening", "E0p1_f020"): (0.2, 0.1, 4.5),
    ("softening", "E0p1_f050"): (0.5, 0.1, 1.8),
}


def runs(a=0.05, b=0.01, seeds=10, noise=0.01, engines=("reference", "liggghts"), rng=None):
    """Runs whose true error is a (f - 0.1) + b at scale 0.1 (order 1), with noise."""
    rng = rng or np.random.default_rng(0)
    rows = []
    for engine in engines:
        level = rng.normal(0.0, 0.03, seeds)
        for (study, case), (f, s, cpu) in SETTINGS.items():
            for i in range(seeds):
                err = a * f + (b if s != 1.0 else 0.0)
                value = 0.7 * (1 + err + level[i] + rng.normal(0.0, noise))
                rows.append(
                    {
                        "engine": engine,
                        "study": study,
                        "case": case,
                        "seed": i,
                        "fraction": f,
                        "stiffness_scale": s,
                        "seconds": cpu,
                        "decay_time": value,
                        "e_diss_3periods": value,
                    }
                )
    return pd.DataFrame(rows)


def test_the_cheapest_setting_that_holds_each_target():
    settings, recs, fits = study_tables(runs(), ("timestep", "f010"), {"reference": 1.0}, [0.01, 0.02, 0.05])
    ref = recs[(recs["engine"] == "reference") & (recs["measure"] == "decay_time")].set_index("target")
    # true errors: f020 +0.5 %, f050 +2 %, f090 +4 %, E0p1_f020 +1.5 %, E0p1_f050 +3 %
    # (the noise's 90 % half-width at a setting ~0.3 %): 5 % is held by the cheapest (f090?
    # its bound ~4.3 %: yes), 2 % by f020 (f050 sits at 2 %), 1 % by f020 too
    assert ref.loc[0.05, "setting"] in ("timestep/f090", "softening/E0p1_f050")
    assert ref.loc[0.05, "resolved"]
    assert ref.loc[0.01, "setting"] == "timestep/f020" and ref.loc[0.01, "resolved"]
    assert ref.loc[0.01, "price"] == pytest.approx(ref.loc[0.01, "seconds"] / ref.loc[0.02, "seconds"])
    row = settings[(settings["engine"] == "reference") & (settings["measure"] == "decay_time")].set_index("case")
    # 3 standard errors of the pooled estimate there (0.0019 over 40 replications; unbiased:
    # their mean 0.0205)
    assert row.loc["f050", "error"] == pytest.approx(0.02, abs=0.006)
    assert row.loc["f010", "error"] == 0.0 and row.loc["f010", "verdict_0.01"] == "holds"
    assert "95 % regression t-CI" in row.loc["f050", "interval"] and "n = 60" in row.loc["f050", "interval"]
    assert fits["reference/decay_time"]["lack_of_fit_p"] > 0.001  # the model is the truth here


def test_a_target_no_setting_resolves_is_marked_not_resolved():
    # noise of 10 %: nothing cheaper than the converged setting is shown within 1 %
    table, _, _ = study_tables(runs(noise=0.10, seeds=3), ("timestep", "f010"), {"reference": 1.0}, [0.01])
    t = table[(table["engine"] == "reference") & (table["measure"] == "decay_time")]
    rec = recommend(t, [0.01])[0]
    if rec["setting"] is not None and rec["setting"] != "timestep/f010":
        assert rec["resolved"] is False and rec["seeds_to_resolve"] != 0
    assert set(t.loc[~t["converged"], "verdict_0.01"]) <= {"unresolved", "exceeds"}


def test_one_setting_for_every_engine():
    settings, recs, _ = study_tables(runs(), ("timestep", "f010"), {}, [0.01, 0.05])
    common = common_setting(recs, settings, [0.01, 0.05])
    assert common["0.01"]["setting"] == "timestep/f020"
    assert common["0.01"]["seconds_all_engines"] == pytest.approx(2 * 10.0)


def test_an_order_the_runs_cannot_identify_falls_back_to_first_order():
    # the error is all at the coarsest step (a power far above any bound): the fitted order
    # runs to its bound, where the model would call every finer step exact
    r = runs(a=0.0, b=0.0, noise=0.0005)
    coarse = r["fraction"] == 0.9
    r.loc[coarse, ["decay_time", "e_diss_3periods"]] *= 1.05
    _, _, fits = study_tables(r, ("timestep", "f010"), {}, [0.01])
    assert fits["reference/decay_time"]["order"] == 1.0
    assert fits["reference/decay_time"]["order_from"].startswith("assumed first order")


def test_a_target_only_the_yardstick_holds_names_the_cheapest_within_and_its_seeds():
    # true errors f020 +1.5 %, E0p1_f020 +0.5 % (a = 0.15, b = -1 %) on 3 seeds of 2 % noise:
    # f020 is not shown within 1 %, E0p1_f020 lies within it but is not shown to
    r = runs(a=0.15, b=-0.01, noise=0.02, seeds=3)
    settings, recs, _ = study_tables(r, ("timestep", "f010"), {"reference": 1.0}, [0.01])
    rec = recs[(recs["engine"] == "reference") & (recs["measure"] == "decay_time")].iloc[0]
    assert rec["converged"] and rec["setting"] == "timestep/f010"
    w = rec["cheapest_within"]
    assert w["setting"] == "softening/E0p1_f020"
    row = settings[(settings["engine"] == "reference") & (settings["measure"] == "decay_time")]
    row = row.set_index("case").loc["E0p1_f020"]
    assert abs(row["error"]) < 0.01 and row["verdict_0.01"] == "unresolved"
    assert w["seeds_to_resolve"] > 3  # more than were run
