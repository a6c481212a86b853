"""The pipeline's planning as Python (studies/plan.py): the seeds x engines matrix, the
verification cases, the check of every case before any job; and the one run rule every
study derives its own from (workflow/rules/run.smk)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from damper_analysis.studies import plan

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "config" / "scenes" / "baseline.yaml"


def test_matrix_runs_every_engine_on_its_first_seeds():
    m = plan.Matrix.of(["reference", "yade"], {"seeds": [3, 1, 2], "engine_seeds": {"yade": 1}})
    assert m.seeds_of("reference") == (3, 1, 2) and m.seeds_of("yade") == (3,)
    assert m.runs(["a", "b"]) == [
        ("a", "reference", 3), ("a", "reference", 1), ("a", "reference", 2), ("a", "yade", 3),
        ("b", "reference", 3), ("b", "reference", 1), ("b", "reference", 2), ("b", "yade", 3),
    ]  # fmt: skip


def test_verification_cases_are_named_for_what_they_vary():
    assert plan.restitution_cases([0.7, 0.5]) == {"e0.7": 0.7, "e0.5": 0.5}
    spec = {"targets": ["wall", "sphere"], "angles": [70], "friction": 0.3, "speed": 1.0, "pair_speed": 0.1}
    cases = plan.oblique_cases(spec)
    assert set(cases) == {"a70f0.3", "a70f0", "s70f0.3", "s70f0"}
    assert cases["s70f0.3"].speed == 0.1 and cases["a70f0.3"].speed == 1.0
    assert plan.oblique_cases(None) == {}


def test_check_cases_names_the_case_a_bad_value_is_in():
    good = plan.CaseCheck("study 'x', case 'ok'", BASELINE, {"particles.count": 10}, ("reference",))
    bad = plan.CaseCheck("study 'x', case 'typo'", BASELINE, {"particles.cuont": 10}, ("reference",))
    assert plan.check_cases([good, good], {}) == 2
    with pytest.raises(ValueError, match=r"(?s)study 'x', case 'typo': .*cuont: Extra inputs"):
        plan.check_cases([good, bad], {})
    # an engine option the engine does not take is refused too, naming the case
    with pytest.raises(ValueError, match=r"study 'x', case 'ok': .*yade takes no option mpi"):
        plan.check_cases([plan.CaseCheck("study 'x', case 'ok'", BASELINE, {}, ("yade",))], {"yade": {"mpi": 2}})


def test_every_engine_run_is_the_one_run_rule():
    """One rule runs engines, with one script; every study's run rule is derived from it
    (`use rule run_case as ... with:`), and so is every resolve rule from resolve_scene."""
    rules = {p.name: p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk")}
    scripts = [
        name for name, text in rules.items() for _ in re.finditer(r'script:\s*"\.\./scripts/run_case\.py"', text)
    ]
    assert scripts == ["run.smk"]
    derived = {m for text in rules.values() for m in re.findall(r"^use rule run_case as (\w+) with:", text, re.M)}
    assert derived == {
        "run_verification", "run_stability_case", "hyp_run_case", "forced_run_case", "run_accuracy_bed", "jcal_run_case"
    }  # fmt: skip
    resolved = {m for text in rules.values() for m in re.findall(r"^use rule resolve_scene as (\w+) with:", text, re.M)}
    assert resolved == {
        "resolve_verification", "resolve_stability_case", "hyp_resolve_scene", "resolve_forced_case", "jcal_resolve_scene"
    }  # fmt: skip
    assert not (ROOT / "workflow" / "scripts" / "stability_run.py").exists()
    assert not (ROOT / "workflow" / "scripts" / "forced_run.py").exists()


def test_matrix_under_a_seed_plan_gives_each_case_its_own_seeds():
    m = plan.Matrix(("reference", "yade"), (1, 2, 3), {"yade": 1}, {"b": (4, 5)})
    assert m.seeds_of("reference", "a") == (1, 2, 3) and m.seeds_of("reference", "b") == (4, 5)
    assert m.runs(["b"]) == [("b", "reference", 4), ("b", "reference", 5), ("b", "yade", 4)]


def test_matrix_runs_an_engine_on_its_engine_cases_only():
    # accuracy.engine_cases names study/case; a study's matrix keeps its own cases
    block = {"seeds": [1, 2], "engine_cases": {"yade": ["timestep/f010", "softening/E0p1_f020"]}}
    m = plan.Matrix.of(["reference", "yade"], block, "timestep")
    assert m.runs(["f010", "f050"]) == [
        ("f010", "reference", 1), ("f010", "reference", 2), ("f010", "yade", 1), ("f010", "yade", 2),
        ("f050", "reference", 1), ("f050", "reference", 2),
    ]  # fmt: skip
    assert plan.Matrix.of(["yade"], block, "softening").runs(["E0p1_f020", "E0p1_f050"]) == [
        ("E0p1_f020", "yade", 1),
        ("E0p1_f020", "yade", 2),
    ]
