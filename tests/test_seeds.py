"""Seeds chosen by the question (studies/seeds.py): each case's count follows from the
interval it needs and its pilot's spread, and the pipeline runs exactly those seeds."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import ROOT as REPO
from conftest import snakemake
from test_workflow import planned_jobs

from damper_analysis.results import statistics as st
from damper_analysis.studies.seeds import SeedPlan, plan_table, planned_seeds


def _pilot(spreads: dict[str, float], n: int = 4) -> pd.DataFrame:
    """Runs of cases on two engines whose per-seed relative difference has exactly the given
    sample spread (the engine = the reference x (1 + d), d of zero mean and spread s)."""
    rows = []
    base = np.array([-1.5, -0.5, 0.5, 1.5][:n])
    base = base / base.std(ddof=1)
    for case, s in spreads.items():
        for seed, z in enumerate(base, start=1):
            rows.append({"study": "s", "case": case, "engine": "reference", "seed": seed, "m": 1.0})
            rows.append({"study": "s", "case": case, "engine": "liggghts", "seed": seed, "m": 1.0 + s * z})
    return pd.DataFrame(rows)


PLAN = {"pilot": "x", "measures": {"m": 0.05}, "engines": ["reference", "liggghts"], "first": 101, "min": 4, "max": 40}


def test_an_equivalence_plan_asks_the_tost_for_its_seeds():
    """Spread 6 % against a 5 % margin: the TOST's 80 % power n (statistics module), 14;
    spread 1 %: fewer than the minimum, so the minimum; 12 %: more than the budget (40),
    capped and flagged; 20 %: beyond reach (more than 2 x the budget): it does not set the
    count, which falls to the minimum."""
    plan = SeedPlan.from_config(PLAN)
    cases = [("s", "a"), ("s", "b"), ("s", "c"), ("s", "d")]
    t = plan_table(plan, _pilot({"a": 0.06, "b": 0.01, "c": 0.12, "d": 0.20}), cases).set_index("case")
    assert t.loc["a", "pilot_spread"] == pytest.approx(0.06)
    assert t.loc["a", "needed"] == st.seeds_for_equivalence(0.06, 0.05) == t.loc["a", "planned"]
    assert t.loc["b", "planned"] == 4 and not t.loc["b", "capped"]
    assert 40 < t.loc["c", "needed"] <= 80 and t.loc["c", "planned"] == 40 and t.loc["c", "capped"]
    assert t.loc["d", "needed"] > 80 and not t.loc["d", "in_reach"] and t.loc["d", "planned"] == 4
    seeds = planned_seeds(plan, _pilot({"a": 0.06, "b": 0.01}), [("s", "a"), ("s", "b")])
    assert seeds[("s", "b")] == [101, 102, 103, 104]  # disjoint from the pilot's seeds 1-4


def test_a_half_width_plan_asks_the_t_interval_for_its_seeds():
    """One engine's relative spread 10 %, a +-5 % 95 % interval wanted: 18 seeds
    (t_0.975,17 x 0.10 / sqrt(18) = 0.0497; 17 seeds give 0.0514)."""
    pilot = _pilot({"a": 0.0})
    pilot.loc[pilot["engine"] == "reference", "m"] = 1.0 + 0.10 * np.array([-1.5, -0.5, 0.5, 1.5]) / np.std(
        [-1.5, -0.5, 0.5, 1.5], ddof=1
    )
    plan = SeedPlan.from_config({**PLAN, "question": "half_width", "engines": ["reference"], "max": 100})
    t = plan_table(plan, pilot, [("s", "a")]).iloc[0]
    assert t["needed"] == 18 == t["planned"]


def test_a_bad_plan_is_refused_with_the_field_named():
    with pytest.raises(ValueError, match=r"seeds\.question"):
        SeedPlan.from_config({**PLAN, "question": "enough"})
    with pytest.raises(ValueError, match=r"seeds\.engines"):
        SeedPlan.from_config({**PLAN, "engines": ["reference"]})
    with pytest.raises(ValueError, match=r"seeds\.min 8 and seeds\.max 4"):
        SeedPlan.from_config({**PLAN, "min": 8, "max": 4})


@pytest.mark.slow
def test_the_pipeline_runs_each_case_on_its_planned_seeds(tmp_path):
    """The agreement ensemble's overlay (config/ensembles/agreement.yaml) planned: every
    case on the reference and LIGGGHTS on exactly the seeds of its plan, from 101 on."""
    overlay = yaml.safe_load((REPO / "config" / "ensembles" / "agreement.yaml").read_text())
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())

    def merged(base: dict, over: dict) -> dict:  # as Snakemake merges two --configfile files
        out = dict(base)
        for k, v in over.items():
            out[k] = merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
        return out

    path = tmp_path / "agreement_config.yaml"
    path.write_text(yaml.safe_dump(merged(config, overlay), sort_keys=False))
    out = snakemake(tmp_path, "-n", configfile=path)
    assert out.returncode == 0, out.stderr[-3000:]
    spec = overlay["seeds"]
    plan = SeedPlan.from_config({**spec, "pilot": str(REPO / spec["pilot"])})
    pilot = pd.read_csv(plan.pilot)
    cases = list(dict.fromkeys(zip(pilot["study"], pilot["case"])))
    expected = {
        (s, c, e, str(seed))
        for (s, c), seeds in planned_seeds(plan, pilot, cases).items()
        for e in plan.engines
        for seed in seeds
    }
    planned = {(j["study"], j["case"], j["engine"], j["seed"]) for j in planned_jobs(out.stdout, "run_case")}
    assert planned == expected
    assert min(int(k[3]) for k in planned) == 101
    assert len(planned_jobs(out.stdout, "seed_plan")) == 1
