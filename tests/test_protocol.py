"""The study protocol (studies/protocol.py): a study's file validated through the strict
loader, naming the field; every study plans its runs as `Run`s (keys, base scene,
overrides) and names the module of its figures."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest

from damper_analysis.studies import forced, hypotheses, stability
from damper_analysis.studies.protocol import Run, StudyProtocol, load_spec
from damper_analysis.studies.tables import StudyError, case_scene

ROOT = Path(__file__).resolve().parents[1]
ENGINES = ["reference", "liggghts", "yade"]


def studies() -> list[StudyProtocol]:
    return [
        stability.load_study(ROOT / "config" / "studies" / "stability.yaml"),
        forced.load_study(ROOT / ".test" / "config" / "studies" / "forced.yaml"),
        hypotheses.load_hypotheses(ROOT / ".test" / "config" / "studies" / "hypotheses.yaml"),
    ]


@pytest.mark.parametrize("text,fragments", [
    ("base_scene: a.yaml\ndefaults: {max_overlap_ratio: 0.05, balance_tolerance: 1.0e-3, ci: {}}\ncases: {}\nextra: 1\n",
     ["extra: Extra inputs are not permitted"]),
    ("base_scene: a.yaml\ndefaults: {max_overlap_ratio: -1, balance_tolerance: 1.0e-3, ci: {}}\ncases: {}\n",
     ["defaults.max_overlap_ratio", "greater than 0", "got -1"]),
    ("base_scene: a.yaml\nbase_scene: b.yaml\n", ["given twice"]),
    ("base_scene: a.yaml\ndefaults: {max_overlap_ratio: 0.05, balance_tolerance: 1.0e-3, gain_tolerance: 1.0e-3, ci: {}}\n"
     "cases: {a: {why: x, per_engine: {lammps: {}}}}\n", ["per_engine: 'lammps' is not an engine"]),
])  # fmt: skip
def test_a_study_file_is_refused_naming_the_field(tmp_path, text, fragments):
    path = tmp_path / "stability.yaml"
    path.write_text(text)
    with pytest.raises(StudyError) as err:
        load_spec(path, stability.StabilitySpec, "stability study")
    assert all(f in str(err.value) for f in fragments), str(err.value)


def test_every_study_plans_runs_whose_scenes_resolve():
    for study in studies():
        runs = study.planned_runs(ENGINES)
        assert runs and all(isinstance(r, Run) and r.engine in ENGINES for r in runs)
        assert len({tuple(sorted(r.keys.items())) for r in runs}) == len(runs)  # one folder each
        first = runs[0]
        assert case_scene(first.base, first.overrides).name  # the planned scene is a valid one


def test_planned_runs_are_the_studys_own_plan():
    stab, forc, hyp = studies()
    assert [(r.keys["case"], r.engine) for r in stab.planned_runs(ENGINES)] == [
        (c.name, e) for c in stab.cases for e in ENGINES if e in c.engines
    ]
    assert [(r.keys["case"], r.engine, r.keys["seed"]) for r in forc.planned_runs(ENGINES)] == [
        *forc.runs(ENGINES),
        *forc.resonance_runs(ENGINES),
    ]
    assert len(hyp.planned_runs(ENGINES)) == sum(len(hyp.run_keys(s)) for s in hyp.sets)
    assert len(hyp.planned_runs(["liggghts"])) < len(hyp.planned_runs(ENGINES))  # only the confirmations


def test_each_study_names_the_module_of_its_figures():
    for study in studies():
        if study.figures:
            module = importlib.import_module(study.figures)
            assert any(name.endswith("_plot") for name in dir(module)), study.figures


def test_a_hypothesis_set_with_an_unknown_key_is_refused_naming_it(tmp_path):
    import yaml

    src = ROOT / ".test" / "config" / "studies" / "hypotheses.yaml"
    raw = yaml.safe_load(src.read_text())
    raw["paper"] = str(src.parent / raw["paper"])
    name = next(iter(raw["sets"]))
    raw["sets"][name]["titel"] = "a typo"
    path = tmp_path / "hypotheses.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises(StudyError, match=rf"sets\.{name}\.titel: Extra inputs are not permitted"):
        hypotheses.load_hypotheses(path)
