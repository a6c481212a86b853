"""The calibration study (studies/joint_calibration.py): its file refused before any run
when wrong, its plan within budget, its rounds restartable; on the closed-form model
(studies/trials.py ClosedFormSimulator) the rounds, emulators and MCMC a DEM calibration
goes through, in seconds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from damper_analysis.results import inference as inf
from damper_analysis.studies.calibration_spec import SpecError, spec_from_dict
from damper_analysis.studies.joint_calibration import Column, Problem, calibrate_jointly, problem_from_spec
from damper_analysis.studies.trials import ClosedFormSimulator

ROOT = Path(__file__).resolve().parents[1]
THRESHOLDS = [0.5, 0.2, 0.05]
NAMES = ["lambda", "r", "nuisance"]
SPACE = inf.Space((inf.Unknown("lambda", 0.5, 5.0), inf.Unknown("r", 0.001, 0.02), inf.Unknown("nuisance", 0.0, 1.0)))


def closed_form_problem(truth: list[float], *, refine: int, seed: int = 0) -> Problem:
    sim = ClosedFormSimulator(THRESHOLDS, NAMES, sd_log=0.05, base_seed=seed)
    observed = sim.evaluate(np.array([truth]), [10_000])[0, 0]  # one "rig" run, a seed never designed
    column = Column("measured", observed, np.zeros(len(THRESHOLDS)), np.ones(len(THRESHOLDS), bool))
    mcmc = {"walkers": 16, "steps": 600, "burn": 200, "thin": 5, "seed": seed}
    return Problem(SPACE, sim, [column], [1, 2], None, 8, seed, refine, 3, mcmc, 0.9, loo=False)


@pytest.mark.slow
def test_restart_repeats_no_round(tmp_path):
    """An interrupted calibration resumes with the points it had chosen (points.csv): a rerun
    in the same folder with another MCMC seed (which would choose other refinement points)
    evaluates the very same points, round by round, and writes its tables."""
    p = closed_form_problem([1.5, 0.01, 0.5], refine=1)
    calibrate_jointly(p, tmp_path, log=lambda m: None)
    first = (tmp_path / "points.csv").read_text()
    assert first.count("refine1") == 3 and first.count("design") == 8
    p2 = closed_form_problem([1.5, 0.01, 0.5], refine=1)
    p2.mcmc = {**p2.mcmc, "seed": 7}
    calibrate_jointly(p2, tmp_path, log=lambda m: None)
    assert (tmp_path / "points.csv").read_text() == first
    for f in (
        "points.csv",
        "posterior_measured.csv",
        "summary_measured.csv",
        "predictive_measured.csv",
        "sensitivity.csv",
        "calibration.html",
    ):
        assert (tmp_path / f).is_file()


BASE = {
    "name": "x",
    "parameters": [{"key": "container.damper", "bounds": [0.0, 1.0]}],
    "targets": {"table": {"file": "../studies/paper.yaml", "columns": ["simulated"], "reading_error": 0.029}},
    "method": {"seeds": [1, 2], "design": {"points": 6}, "budget_runs": 100},
}


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"parameters": [{"key": "container.damper", "bounds": [1.0, 0.0]}]}, r"parameters\.0: .*low < high"),
        ({"parameters": [{"key": "container.damper", "bounds": [0, 1], "prior": "normal"}]}, "needs mean and sd"),
        ({"parameters": [{"key": "container.damper", "bounds": [0, 1], "nominal": 2}]}, "nominal 2.* lies outside"),
        ({"parameters": [{"key": "container damper", "bounds": [0, 1]}]}, "dotted scene key"),
        ({"parameters": [{"key": "container.damper", "bounds": [0, 1, 2]}]}, r"parameters\.0\.bounds"),
        ({"method": {"seeds": [1], "design": {"points": 6}, "budget_runs": 9}}, r"method\.seeds"),
        ({"method": {"seeds": [1, 1], "design": {"points": 6}, "budget_runs": 9}}, "given twice"),
        ({"targets": {}}, "give a `table`, `traces` or both"),
        ({"colour": "red"}, "colour: Extra inputs are not permitted"),
        ({"name": "../x"}, "name: .*path separator"),
        ({"models": {"a b": {}}}, "models.a b.*outside the allowed set"),
    ],
)
def test_spec_refuses(change, message):
    """A bad calibration file is refused naming the field (before any run)."""
    with pytest.raises(SpecError, match=message):
        spec_from_dict({**BASE, **change})


def test_spec_budget_and_groups(tmp_path):
    """C per study expands to one unknown per study of the targets; a plan beyond the budget
    is refused with its count, before any run."""
    here = ROOT / "config" / "calibration" / "table2.yaml"
    data = {
        **BASE,
        "parameters": [{"key": "container.damper", "bounds": [0.0, 1.0], "per": "study"}],
        "targets": {
            "table": {
                "file": "../studies/paper.yaml",
                "columns": ["simulated"],
                "reading_error": 0.029,
                "cases": ["number/n30", "size/d8"],
            }
        },
    }
    p = problem_from_spec(spec_from_dict(data), here, "default", tmp_path)
    assert p.space.names == ["container.damper[number]", "container.damper[size]"]
    assert p.simulator.depends().tolist() == [[True, False], [False, True]]
    small = {**data, "method": {**data["method"], "budget_runs": 10}}
    with pytest.raises(SpecError, match="budget_runs: the plan needs up to 24 runs"):
        problem_from_spec(spec_from_dict(small), here, "default", tmp_path)


@pytest.mark.parametrize("name", ["table2.yaml", "synthetic_rig.yaml"])
def test_packaged_files_load(name):
    """The committed calibration files pass their own validation."""
    from damper_analysis.studies.calibration_spec import load_calibration

    assert load_calibration(ROOT / "config" / "calibration" / name).method.seeds


SYNTHETIC = ROOT / "config" / "calibration" / "synthetic_rig.yaml"


def test_planned_runs_are_the_calibrations_own(tmp_path):
    """The pipeline's first-round runs are the folders and scenes the calibration reads: a
    planned run's scene resolved to a file (as jcal_resolve_scene writes it) and read back
    has the digest DemSimulator looks for in that folder's trace.json, so a finished
    pipeline run is read, not run again; a case shares its run between points that differ
    only in unknowns it does not see."""
    from damper_analysis.model.scene import load_scene
    from damper_analysis.studies.joint_calibration import first_round, load_study
    from damper_analysis.studies.tables import write_resolved_scene

    study = load_study(SYNTHETIC)
    runs = study.planned_runs(["reference", "liggghts"])
    problem = study.problem("default", tmp_path, log=lambda m: None)
    sim = problem.simulator
    _, points = first_round(problem)
    assert len(runs) == len({(r.keys["case"], r.keys["point"], r.keys["seed"]) for r in runs})
    assert {r.keys["seed"] for r in runs} == {1, 2} and {r.engine for r in runs} == {"reference"}
    assert study.planned_runs(["liggghts"]) == []
    row = dict(zip(problem.space.names, map(float, points[0])))
    case = sim.cases[0]
    run = next(r for r in runs if r.keys["case"] == case.name and r.keys["point"] == sim.tag(case, row))
    path = write_resolved_scene(run.base, run.overrides, tmp_path / "scene.yaml")
    assert load_scene(tmp_path / "scene.yaml").digest() == path.digest() == sim.scene(case, row, 1).digest()
    assert sim.folder(case, run.keys["point"], 1).relative_to(tmp_path).as_posix() == (
        f"default/runs/{case.name}/{run.keys['point']}/reference/seed1"
    )


@pytest.mark.slow
def test_pipeline_plans_the_first_round(tmp_path):
    """`snakemake -n joint_calibration` with the synthetic rig's file: every first-round run
    once by the rules derived from resolve_scene and run_case, then one calibration per
    model."""
    import yaml
    from conftest import snakemake

    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg["joint_calibration"] = {"file": str(SYNTHETIC)}
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(cfg))
    out = snakemake(tmp_path, "-n", "joint_calibration", configfile=path)
    assert out.returncode == 0, out.stderr[-3000:]
    from damper_analysis.studies.joint_calibration import load_study

    n = len(load_study(SYNTHETIC).planned_runs(["reference"]))
    text = out.stdout + out.stderr
    for rule, count in (("jcal_resolve_scene", n), ("jcal_run_case", n), ("jcal_calibrate", 1)):
        assert any(line.split()[:2] == [rule, str(count)] for line in text.splitlines()), (rule, text[-3000:])


@pytest.mark.slow
def test_cli_recovers_a_synthetic_rigs_damper(tmp_path):
    """`damper calibrate` on a rig trace made by the reference at C = 0.7 N s/m (packing
    seed 1001, 1 % sensor noise): 4 design points x 2 seeds of a 30-sphere box, the
    posterior's 90 % credible interval of C, labelled with its kind and n, holds 0.7 and is
    narrower than half the bounds [0.4, 1.2]; a second trace at another seed, only
    predicted, lies inside its 90 % predictive intervals. ~10 runs of ~1 CPU-s."""
    import json
    import subprocess
    import sys

    from damper_analysis.studies.tables import case_scene
    from damper_analysis.studies.trials import synthetic_trace

    scene = ROOT / "config" / "scenes" / "baseline.yaml"
    sets = {"stiffness_scale": 0.1, "numerics.timestep_fraction": 0.5, "numerics.duration": 1.0, "particles.count": 30}
    for name, seed in (("rig", 1001), ("other", 1002)):
        rig = case_scene(scene, {**sets, "container.damper": 0.7, "particles.seed": seed})
        synthetic_trace(rig, "reference", tmp_path / f"{name}_run", tmp_path / f"{name}.csv", 0.01, seed)
    damper = Path(sys.executable).with_name("damper")
    cmd = [str(damper), "calibrate", str(scene), "--measured", str(tmp_path / "rig.csv")]
    cmd += ["--predict", str(tmp_path / "other.csv"), "--param", "container.damper=0.4:1.2"]
    cmd += [arg for k, v in sets.items() for arg in ("--set", f"{k}={v}")]
    cmd += ["--feature", "crossing@0.5", "--feature", "crossing@0.2", "--points", "4", "--rounds", "0"]
    cmd += ["--steps", "1500", "-o", str(tmp_path / "out"), "--json"]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    report = json.loads(out.stdout)["columns"]["measured"]
    c = next(r for r in report["summary"] if r["unknown"] == "container.damper")
    assert c["interval"].startswith("90 % credible interval, n = "), c
    assert c["low"] <= 0.7 <= c["high"] and c["width_share"] < 0.5, c
    predicted = [r for r in report["predictive"] if r["role"] == "predicted"]
    assert len(predicted) == 2 and all(r["inside"] for r in predicted), predicted
    assert (tmp_path / "out" / "corner_measured.png").is_file()


class _Constant:
    """An emulator stand-in whose seed mean is one number, known exactly."""

    def __init__(self, name: str, value: float):
        self.name, self.dims, self.value = name, [0], value

    def predict(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = np.atleast_2d(u).shape[0]
        return np.full(n, self.value), np.zeros(n)


def test_trends_read_per_posterior_draw():
    """A study's trend is the observed order of its cases: seed means in that order give a
    share 1, in the reverse order 0; with one run's spread (sd 1 in log, 5x the cases'
    differences) three cases fall in any order nearly alike, 1/6 each (more for the right
    one: n = 4000 draws, sd of a share 0.006)."""
    from types import SimpleNamespace

    from damper_analysis.studies.joint_calibration import trend_rows

    cases = [SimpleNamespace(name=f"number/{c}", study="number") for c in ("n30", "n70", "n100")]
    problem = SimpleNamespace(simulator=SimpleNamespace(cases=cases), mcmc={"seed": 0})
    targets = [f"{c.name}:fit@0.05" for c in cases]
    y = np.log([0.9, 0.7, 0.5])
    col = Column("simulated", y, np.zeros(3), np.ones(3, bool))
    post = SimpleNamespace(unit=np.zeros((4000, 1)))
    same = [_Constant(t, v) for t, v in zip(targets, np.log([0.95, 0.65, 0.45]))]
    reverse = [_Constant(t, v) for t, v in zip(targets, np.log([0.45, 0.65, 0.95]))]
    rows = trend_rows(problem, targets, col, post, same, np.zeros((3, 3)))  # type: ignore[arg-type]
    assert rows[0]["observed_order"] == "n100 < n70 < n30"
    assert rows[0]["share_seed_mean"] == 1.0 and rows[-1]["study"] == "all" and rows[-1]["share_one_run"] == 1.0
    rows = trend_rows(problem, targets, col, post, reverse, np.zeros((3, 3)))  # type: ignore[arg-type]
    assert rows[0]["share_seed_mean"] == 0.0
    rows = trend_rows(problem, targets, col, post, same, np.eye(3))  # type: ignore[arg-type]
    assert rows[0]["share_seed_mean"] == 1.0 and 1 / 6 - 0.02 < rows[0]["share_one_run"] < 0.35
