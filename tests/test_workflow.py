"""The Snakemake pipeline: lint, the plan of the default config, the tiny end-to-end run
on every landed engine (summary contents, not only files), a failing case, and reruns.

Every run happens in a temporary working directory (`snakemake --directory`), so the
repository's results/ are never touched. Engines are real (no mocks)."""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import ROOT, SNAKEMAKE, TINY, drawn_png, in_ci, snakemake

from damper_analysis.studies.tables import study_table

REPO = ROOT
BASELINE = REPO / "config" / "scenes" / "baseline.yaml"


def planned_jobs(output: str, rule: str) -> list[dict]:
    """Wildcards of every job of `rule` in a dry-run listing."""
    jobs = []
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", output):
        if re.match(rf"(?:local)?rule {rule}:", block.strip()):
            m = re.search(r"wildcards: ([^\n]+)", block)
            jobs.append(dict(kv.split("=", 1) for kv in m.group(1).split(", ")) if m else {})
    return jobs


def test_lint_reports_nothing():
    out = subprocess.run([SNAKEMAKE, "--lint"], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Congratulations, your workflow is in a good condition!" in out.stdout + out.stderr


def test_dry_run_plans_every_case_of_the_default_config(default_plan):
    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    table = study_table(REPO / cfg["studies"][0])
    limit = cfg.get("engine_seeds") or {}
    seeds = {e: cfg["seeds"][: limit.get(e, len(cfg["seeds"]))] for e in cfg["engines"]}
    expected = {
        (s, c, e, str(seed))
        for s, st in table.studies.items()
        for c in st.cases
        for e in cfg["engines"]
        for seed in seeds[e]
    }
    planned = {(j["study"], j["case"], j["engine"], j["seed"]) for j in planned_jobs(default_plan["all"], "run_case")}
    paper = {k for k in planned if k[0] in table.studies}
    assert paper == expected
    # The accuracy study is its own target, not part of rule all (issue 13: it was 2/3 of
    # the default run's CPU); the target plans every setting x engine x seed.
    acc = cfg["accuracy"]
    assert acc["enabled"] is False and planned == paper
    acc_table = study_table(REPO / acc["study"])
    acc_seeds = {e: acc["seeds"][: (acc.get("engine_seeds") or {}).get(e, len(acc["seeds"]))] for e in acc["engines"]}
    only = acc.get("engine_cases") or {}
    assert {
        (j["study"], j["case"], j["engine"], j["seed"]) for j in planned_jobs(default_plan["targets"], "run_case")
    } == {
        (s, c, e, str(seed))
        for s, st in acc_table.studies.items()
        for c in st.cases
        for e in acc["engines"]
        if e not in only or f"{s}/{c}" in only[e]
        for seed in acc_seeds[e]
    }
    # YADE at the default, the converged setting and two between at least
    yade = only.get("yade") or [f"{s}/{c}" for s, st in acc_table.studies.items() for c in st.cases]
    assert {acc["default_case"], acc["converged"]} <= set(yade) and len(yade) >= 4
    # the deterministic comparison: every setting of an engine from one bed per seed, and
    # YADE's mid-step sampling variants at the default setting
    det = {
        (j["dstudy"], j["dcase"], j["engine"], j["variant"])
        for j in planned_jobs(default_plan["targets"], "run_accuracy_bed")
    }
    default = tuple(acc["default_case"].split("/"))
    assert {(*default, "yade", v) for v in acc["deterministic"]["variants"]["yade"]} <= det
    assert ("finer", "f0p0125", "reference", "default") in det
    fractions = {c.overrides["numerics"].get("timestep_fraction") for c in acc_table.studies["timestep"].cases.values()}
    assert len(fractions - {None}) >= 6 and max(fractions - {None}) >= 0.9
    assert {c.overrides.get("stiffness_scale") for c in acc_table.studies["softening"].cases.values()} == {0.1, 0.01}
    assert len(expected) == 10 * sum(len(v) for v in seeds.values())  # the paper's 10 cases of Table 2
    assert len(cfg["seeds"]) >= 3 and set(cfg["engines"]) == {"reference", "liggghts", "yade"}
    # every engine on every seed by default (issue 12): YADE too, on at least 3 seeds
    for engine in cfg["engines"]:
        assert {k[3] for k in paper if k[2] == engine} == {str(x) for x in cfg["seeds"]}, engine
    assert len({k[3] for k in paper if k[2] == "yade"}) >= 3
    assert {j["study"] for j in planned_jobs(default_plan["all"], "calibrate")} == set(table.studies)
    # the single drops, and each oblique impact on each target with and without friction
    # (issue 12), on every engine
    obl = cfg["verification"]["oblique"]
    assert set(obl["targets"]) == {"wall", "sphere"}
    oblique = 2 * len(obl["angles"]) * len(obl["targets"])
    assert len(planned_jobs(default_plan["all"], "run_verification")) == (
        len(cfg["verification"]["restitution"]) + oblique
    ) * len(cfg["engines"])
    assert len(planned_jobs(default_plan["all"], "oblique_table")) == 1


def expected_engines(cfg: dict) -> set[str]:
    """The engines the tiny run must produce: every configured one (in CI), or every
    configured one whose executable is installed (a workstation without YADE)."""
    if in_ci() or not cfg.get("skip_unavailable_engines"):
        return set(cfg["engines"])
    return {e for e in cfg["engines"] if e == "reference" or shutil.which(e) is not None}


@pytest.fixture
def tiny(tiny_pipeline):
    """The tiny config run end to end (tests/conftest.py: once for the session), and its report."""
    return tiny_pipeline


def ran_config(work: Path) -> dict:
    """The config the tiny run ran (not the summary it produced)."""
    return yaml.safe_load((work / "tiny_config.yaml").read_text())


@pytest.mark.slow
@pytest.mark.engine
def test_tiny_pipeline_summary(tiny):
    cfg = ran_config(tiny)
    table = study_table(REPO / cfg["studies"][0])
    summary = pd.read_csv(tiny / "results" / "summary.csv")
    engines = set(summary["engine"])
    assert engines == expected_engines(cfg), f"configured {cfg['engines']}, produced {sorted(engines)}"
    # Every study x case x engine present, every seed run and decayed inside the run.
    expected = {(s, c, e) for s, st in table.studies.items() for c in st.cases for e in engines}
    assert set(zip(summary["study"], summary["case"], summary["engine"])) == expected
    assert (summary["n_seeds"] == len(cfg["seeds"])).all()
    assert (summary["n_decayed"] == summary["n_seeds"]).all()
    duration = 0.05
    assert ((summary["decay_time_mean"] > 0) & (summary["decay_time_mean"] < duration)).all()
    for col in ["decay_time_std", "frac_damper", "us_per_step"]:
        assert summary[col].map(math.isfinite).all(), col
    assert set(summary["role"]) == {"fitted", "predicted"}
    runs = pd.read_csv(tiny / "results" / "summary" / "runs.csv")
    # The trend is the order of the cases by their seed-mean decay time against the order
    # of the paper's values, recomputed here by hand from runs.csv for every study x engine
    # (on this box every study's order matches the paper's, measured: a rule that answered
    # no here would fail).
    means = runs.groupby(["study", "engine", "case"])["decay_time"].mean()
    for (study, engine), rows in summary.groupby(["study", "engine"]):
        paper = table.studies[study].cases
        mine = means.loc[(study, engine)]
        expected_match = sorted(mine.index, key=mine.get) == sorted(mine.index, key=lambda c: paper[c].paper_simulated)
        assert (rows["trend_matches_paper"] == expected_match).all(), (study, engine, mine.to_dict())
    # The agreement table is the crosscheck rule applied to the runs, recomputed here by
    # hand from runs.csv: the 90 % paired t-CI of engine - reference over the seeds, relative
    # to the reference's mean, inside the configured margin.
    from scipy import stats

    by_run = runs.set_index(["study", "case", "engine", "seed"]).sort_index()
    agreement = pd.read_csv(tiny / "results" / "summary" / "agreement.csv")
    margins = {m: v["relative"] for m, v in cfg["crosscheck"]["margins"].items()}
    others = engines - {"reference"}
    assert len(agreement) == len(expected) // len(engines) * len(others) * len(margins)
    for _, row in agreement.iterrows():
        e = by_run.loc[(row["study"], row["case"], row["engine"]), row["measure"]]
        r = by_run.loc[(row["study"], row["case"], "reference"), row["measure"]]
        d = (e - r).to_numpy() / r.mean()
        half = stats.t.ppf(0.95, len(d) - 1) * d.std(ddof=1) / math.sqrt(len(d))
        assert row["interval_kind"] == "paired t-CI" and int(row["n"]) == len(cfg["seeds"])
        assert (row["ci90_low"], row["ci90_high"]) == pytest.approx((d.mean() - half, d.mean() + half), abs=1e-12)
        assert row["margin"] == margins[row["measure"]]
        # This tiny box is damper-dominated (the fill takes < 1 % of the dissipation): the
        # engines' runs differ by <= 0.2 % (measured), so every engine is shown equivalent
        # even on 2 seeds. (Agreement where the fill matters: tests/test_agreement.py.)
        assert row["verdict"] == "agrees", row.to_string()
    assert (summary.loc[summary["engine"] != "reference", "verdict"] == "agrees").all()
    # The energy balance of every run, per engine, at ~10x its measured residual: the
    # reference's tallies are exact to O(dt^2) (measured <= 3.2e-7); LIGGGHTS' residual is
    # its box balance (<= 9.9e-5); YADE's its second-order tallies (<= 5.1e-4, with the
    # mid-step term; the first-order ones alone gave 2.0e-3).
    tolerance = {"reference": 3e-6, "liggghts": 1e-3, "yade": 5e-3}
    for engine, worst in summary.groupby("engine")["balance_residual_max"].max().items():
        assert worst < tolerance[engine], (engine, worst)


@pytest.mark.slow
@pytest.mark.engine
def test_tiny_pipeline_calibration_is_reproduced_by_the_fitted_case(tiny):
    """The fitted case's reference run at a calibration seed is the very scene the
    calibration evaluated last-best, so its decay time is the calibration's (the reference
    solver is deterministic): the fit really reached the study's cases."""
    cal = pd.read_csv(tiny / "results" / "summary" / "calibration.csv")
    runs = pd.read_csv(tiny / "results" / "summary" / "runs.csv")
    cfg = ran_config(tiny)
    seed = cfg["calibration"]["seeds"][0]
    for _, c in cal.iterrows():
        assert c["bracketed"], c["study"]
        r = runs[
            (runs["study"] == c["study"])
            & (runs["case"] == c["case"])
            & (runs["engine"] == "reference")
            & (runs["seed"] == seed)
        ]
        assert r["decay_time"].iloc[0] == pytest.approx(c["achieved_decay_time"], rel=1e-9)
        assert r["parameter_value"].iloc[0] == pytest.approx(c["value"], rel=1e-12)
        # The fit converged within its budget (with one calibration seed there is no seed
        # noise to fall back on): the fitted case matches the paper's value to the tolerance.
        assert c["converged"] or c["within_seed_noise"], c.to_string()
        assert abs(c["relative_error"]) <= cfg["calibration"]["tolerance"]


@pytest.mark.slow
@pytest.mark.engine
def test_tiny_pipeline_verification_and_report(tiny):
    ver = pd.read_csv(tiny / "results" / "verification.csv")
    # Scene restitution is the achieved one: every adapter maps it to its engine's input.
    # Measured within 1e-3 of the target on every engine (the contact resolved by ~25
    # steps); asked 0.01.
    assert set(ver["engine"]) == expected_engines(ran_config(tiny))
    assert (abs(ver["achieved"] - ver["target"]) < 0.01).all(), ver.to_string()
    assert (ver["bounces"] == 1).all()
    t2 = pd.read_csv(tiny / "results" / "summary" / "table2.csv")
    assert len(t2) == 4 and t2["reference_mean"].map(math.isfinite).all()
    html = (tiny / "report.html").read_text(errors="replace")
    assert len(html) > 100_000 and "table2" in html and "summary.csv" in html


@pytest.mark.slow
@pytest.mark.engine
def test_tiny_pipeline_accuracy_table_and_recommendation(tiny):
    cfg = ran_config(tiny)["accuracy"]
    acc = study_table(REPO / cfg["study"])
    table = pd.read_csv(tiny / "results" / "accuracy" / "table.csv")
    assert set(zip(table["study"], table["case"])) == {(s, c) for s, st in acc.studies.items() for c in st.cases}
    conv = table[table["converged"]]
    assert len(conv) == len(cfg["engines"])
    # Each setting's error is the paired mean difference to the converged setting, seed by
    # seed, over the converged mean: recomputed here by hand from the per-run metrics.
    runs = pd.read_csv(tiny / "results" / "metrics" / "timestep.csv")
    conv_study, conv_case = cfg["converged"].split("/")
    for engine in cfg["engines"]:
        base = runs[(runs["study"] == conv_study) & (runs["case"] == conv_case) & (runs["engine"] == engine)]
        base = base.set_index("seed")
        for case in ("f050", "paper_dt"):
            other = runs[(runs["case"] == case) & (runs["engine"] == engine)].set_index("seed")
            for metric in ("decay_time", "e_diss_3periods"):
                d = other[metric] - base[metric]
                row = table[(table["case"] == case) & (table["engine"] == engine)].iloc[0]
                assert row[f"{metric}_error"] == pytest.approx(d.mean() / base[metric].mean(), rel=1e-9, abs=1e-15)
                se = d.std(ddof=1) / math.sqrt(len(d)) / base[metric].mean()
                assert row[f"{metric}_error_se"] == pytest.approx(se, rel=1e-9, abs=1e-15)

    # A coarser step costs fewer steps: steps scale as 1/fraction (settling included).
    steps = table.set_index("case")["steps"]
    assert steps["f010"] / steps["f050"] == pytest.approx(5.0, rel=0.01)
    for col in [
        "decay_time_error",
        "decay_time_error_se",
        "e_diss_3periods_error",
        "seconds",
        "decay_time_noise_floor",
    ]:
        assert table[col].map(math.isfinite).all(), col
    # The pooled errors: zero at the converged setting, a labelled interval everywhere, and a
    # setting recommended as holding a target only if its 90 % bound lies inside it.
    pooled = pd.read_csv(tiny / "results" / "accuracy" / "settings.csv")
    assert (pooled.loc[pooled["converged"], "error"] == 0).all()
    assert pooled["interval"].str.contains(r"95 % regression t-CI \[.*\], n = \d+").all()
    rec = yaml.safe_load((tiny / "results" / "accuracy" / "recommended.yaml").read_text())
    for engine in cfg["engines"]:
        for measure, picks in rec["recommended"][engine].items():
            assert [p["target"] for p in picks] == sorted(cfg["targets"], reverse=True)
            for p in picks:
                if p["setting"] and p["resolved"]:
                    assert p["bound"] <= p["target"], (measure, p)
    assert rec["runs"]["reference"]["cpu_hours"] > 0
    # the deterministic comparison gave the pooled model its order
    det = pd.read_csv(tiny / "results" / "accuracy" / "deterministic.csv")
    assert det["finest"].sum() == 1 and (det.loc[det["finest"], "fraction"] < 0.03).all()
    assert math.isfinite(rec["orders"]["reference"])
    for name in ("accuracy.png", "accuracy_rates.png", "accuracy_deterministic.png"):
        assert drawn_png(tiny / "results" / "plots" / name)


def _mini(work: Path, cases: dict, engines=("reference",)) -> Path:
    """A reference-only config of one tiny study in `work`; returns the config path."""
    tiny_overrides = {
        "container.mass": 0.02,
        "container.stiffness": 8000.0,
        "container.damper": 3.0,
        "container.excitation.initial_displacement": 0.001,
        "numerics.duration": 0.02,
        "numerics.settling_time": 0.01,
        "numerics.output_interval": 0.0002,
        "particles.count": 4,
    }
    study = {
        "base": str(BASELINE),
        "studies": {"mini": {"overrides": tiny_overrides, "cases": {k: {"overrides": v} for k, v in cases.items()}}},
    }
    (work / "config" / "studies").mkdir(parents=True, exist_ok=True)
    (work / "config" / "studies" / "mini.yaml").write_text(yaml.safe_dump(study))
    cfg = yaml.safe_load(TINY.read_text())
    cfg.update(studies=["config/studies/mini.yaml"], engines=list(engines), seeds=[1], skip_unavailable_engines=False)
    cfg["calibration"] = {"enabled": False}
    cfg["verification"] = {"enabled": False}
    cfg["accuracy"] = {"enabled": False}
    path = work / "config" / "config.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def _targets(cases) -> list[str]:
    return [f"results/runs/mini/{c}/reference/seed1/trace.csv" for c in cases]


def test_failing_case_names_its_log_and_leaves_no_result(tmp_path):
    # An unstable step the scene explicitly allows: it passes validation and blows up in
    # the engine at run time (the reference solver detects the blow-up: NaN/inf, an escape
    # or energy growth, whichever comes first, and raises).
    # 5e-5 s: 18x the contacts' stability limit (2.8e-6 s), yet 200 steps a period of the box (a step that
    # cannot resolve the box is refused at planning, tests/test_hostile_files.py)
    boom = {"numerics.allow_unstable_timestep": True, "numerics.timestep": 5e-5, "numerics.timestep_fraction": None}
    cfg = _mini(tmp_path, {"ok": {}, "boom": boom})
    out = snakemake(tmp_path, *_targets(["ok", "boom"]), configfile=cfg)
    text = out.stdout + out.stderr
    assert out.returncode != 0
    log = "results/runs/mini/boom/reference/seed1/run.log"
    assert log in text
    run = tmp_path / "results" / "runs" / "mini" / "boom" / "reference" / "seed1"
    assert re.search(r"NaN/inf|escape|energy", (run / "run.log").read_text())
    assert (run / "reference.log").is_file()  # the engine's own log is kept beside it
    for name in ("trace.csv", "trace.json", "metrics.json"):
        assert not (run / name).exists(), name
    # keep-going: the good case finished.
    assert (tmp_path / _targets(["ok"])[0]).is_file()
    # A rerun does not take the failed case for done: it plans it again, and only it.
    again = snakemake(tmp_path, "-n", *_targets(["ok", "boom"]), configfile=cfg)
    assert again.returncode == 0, again.stderr[-2000:]
    assert [j["case"] for j in planned_jobs(again.stdout, "run_case")] == ["boom"]


def test_changing_one_case_reruns_only_that_case(tmp_path):
    cfg = _mini(tmp_path, {"a": {"particles.count": 4}, "b": {"particles.count": 5}})
    first = snakemake(tmp_path, *_targets(["a", "b"]), configfile=cfg)
    assert first.returncode == 0, (first.stdout + first.stderr)[-3000:]
    same = snakemake(tmp_path, "-n", *_targets(["a", "b"]), configfile=cfg)
    assert planned_jobs(same.stdout, "run_case") == [], same.stdout[-2000:]
    # Edit case b only.
    study_file = tmp_path / "config" / "studies" / "mini.yaml"
    study = yaml.safe_load(study_file.read_text())
    study["studies"]["mini"]["cases"]["b"]["overrides"]["particles.count"] = 6
    study_file.write_text(yaml.safe_dump(study))
    edited = snakemake(tmp_path, "-n", *_targets(["a", "b"]), configfile=cfg)
    assert edited.returncode == 0, edited.stderr[-2000:]
    assert [j["case"] for j in planned_jobs(edited.stdout, "run_case")] == ["b"]
    assert [j["case"] for j in planned_jobs(edited.stdout, "resolve_scene")] == ["b"]
    rerun = snakemake(tmp_path, *_targets(["a", "b"]), configfile=cfg)
    assert rerun.returncode == 0, (rerun.stdout + rerun.stderr)[-3000:]
    # A new mtime of the study file without a change of any case reruns nothing.
    study_file.write_text(study_file.read_text() + "# a comment\n")
    touched = snakemake(tmp_path, "-n", *_targets(["a", "b"]), configfile=cfg)
    assert planned_jobs(touched.stdout, "run_case") == [], touched.stdout[-2000:]


# --- the pipeline's own small functions (no engine involved) --------------------------------


def test_override_layers_keep_removals_and_later_layers_win():
    from damper_analysis.model.scene import load_scene
    from damper_analysis.studies.tables import compose

    layers = compose(
        {"numerics.timestep_fraction": 0.2},
        {"numerics.timestep_fraction": None, "numerics.timestep": 1e-7},
        {"particles.seed": 4},
    )
    assert layers == {"numerics": {"timestep_fraction": None, "timestep": 1e-7}, "particles": {"seed": 4}}
    scene = load_scene(BASELINE, layers)  # the base's timestep_fraction is removed, not doubled
    assert scene.numerics.timestep == 1e-7 and scene.numerics.timestep_fraction is None


def test_trend_and_kendall_tau():
    from damper_analysis.studies.crosscheck import kendall_tau

    assert kendall_tau(["a", "b", "c"], ["a", "b", "c"]) == 1.0
    assert kendall_tau(["a", "b", "c"], ["c", "b", "a"]) == -1.0
    assert kendall_tau(["a", "c", "b"], ["a", "b", "c"]) == pytest.approx(1 / 3)


def test_bracketing_search_finds_the_damper_of_a_viscous_decay():
    """T(C) = ln(1/0.05) 2M/C is the decay time of a viscously damped box (envelope
    exp(-C t / 2M)); the search must land on C = 2M ln 20 / T* within the tolerance, and
    treat a run that never decays (C = 0) as slower than any target."""
    from damper_analysis.studies.calibration import Evaluation, bracketing_search

    M, target = 0.1, 0.7

    def f(c):
        t = math.inf if c == 0 else math.log(20) * 2 * M / c
        return Evaluation(c, [t], t)

    res = bracketing_search(f, 0.0, 1.0, target, tolerance=0.01, max_evaluations=12)
    assert res.bracketed and res.converged
    assert res.value == pytest.approx(2 * M * math.log(20) / target, rel=0.01)
    miss = bracketing_search(f, 0.9, 1.0, target, tolerance=0.01, max_evaluations=12)
    assert not miss.bracketed and not miss.converged and miss.value == 0.9
