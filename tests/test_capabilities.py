"""Engines declare what they can (engines/base.py `Capabilities`, `Engine.options`), and
the readers act on the declarations, not on engine names: the refusal of a scene an
engine cannot run, the command line's engine flags, the balance check of the stability
study, the oblique table's verdicts, the pipeline's engine names."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest
import yaml

from damper_analysis import cli
from damper_analysis.engines import ENGINES, get_engine, unsupported
from damper_analysis.engines.base import EVERY_EFFECT, Capabilities, LawPart
from damper_analysis.model.scene import Effects, load_scene
from damper_analysis.studies import stability
from damper_analysis.studies.pipeline import PipelineConfigError, check_engine_names

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "config" / "scenes" / "baseline.yaml"
ROLLING = {
    "effects.rolling_resistance": True,
    "contact.rolling_friction": {"particle_particle": 0.01, "particle_wall": 0.01},
}


def test_every_engine_declares_its_capabilities_over_the_scene_effects_and_law_parts():
    scene = load_scene(BASELINE)
    assert EVERY_EFFECT == set(Effects.model_fields)
    for name in ENGINES:
        caps = get_engine(name).capabilities
        assert isinstance(caps, Capabilities) and caps.label
        assert caps.effects <= EVERY_EFFECT
        assert set(caps.law) == set(scene.law_parts)


def test_a_scene_is_refused_from_the_declaration_naming_the_engines_that_can_run_it():
    scene = load_scene(BASELINE, ROLLING)
    why = unsupported("yade", scene)
    assert why is not None and "rolling resistance (effects.rolling_resistance)" in why
    assert "reference solver or LIGGGHTS" in why
    assert get_engine("reference").unsupported(scene) is None and get_engine("liggghts").unsupported(scene) is None
    # the same engine, declared without friction's tangential law, refuses a frictional scene
    yade = get_engine("yade")
    narrowed = dataclasses.replace(yade.capabilities, law={**yade.capabilities.law, "tangential": LawPart(("off",))})
    assert narrowed.refusal(load_scene(BASELINE)).startswith("does not take contact.tangential 'mindlin'")
    assert narrowed.refusal(load_scene(BASELINE, {"effects.friction": False, "contact.friction": None})) is None


def test_command_line_engine_flags_are_the_declared_options():
    """Every option an engine declares has its flag, saying which engines take it; render
    takes only the options that change the inputs (Option.stage)."""
    parser = cli.parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    run_flags = {f for a in sub["run"]._actions for f in a.option_strings}
    render_flags = {f for a in sub["render"]._actions for f in a.option_strings}
    for name in ENGINES:
        for option in get_engine(name).options:
            flag = "--" + option.name.replace("_", "-")
            if option.value_of is not None:  # dump_interval is --dump's value
                continue
            assert flag in run_flags, flag
            assert (flag in render_flags) == (option.stage == "input"), flag
    args = parser.parse_args(["run", str(BASELINE), "-e", "yade", "-o", "x", "--dump", "0.01", "--midstep-every", "5"])
    assert cli._engine_options(args) == {"dump": True, "dump_interval": 0.01, "midstep_every": 5}


def test_max_overlap_is_not_asked_of_an_engine_that_always_reports_it():
    parser = cli.parser()
    for name in ENGINES:
        args = parser.parse_args(["run", str(BASELINE), "-e", name, "-o", "x", "--max-overlap"])
        native = get_engine(name).capabilities.native_overlap
        assert cli._engine_options(args) == ({} if native else {"max_overlap": True})


def test_the_balance_is_checked_where_the_engine_tallies_dissipation():
    for name in ENGINES:
        assert stability.balance_checked(name) == get_engine(name).capabilities.tallies_dissipation
    assert not stability.balance_checked("liggghts")  # its contact dissipation is closed by the balance


def test_pipeline_refuses_an_engine_name_it_does_not_know():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    check_engine_names(config)
    for key, edit in (
        ("engines[1]", {"engines": ["reference", "lammps"]}),
        ("engine_options.lammps", {"engine_options": {"lammps": {}}}),
        ("crosscheck.reference", {"crosscheck": {**config["crosscheck"], "reference": "lammps"}}),
    ):
        with pytest.raises(PipelineConfigError, match=re.escape(key) + ": 'lammps' is not an engine"):
            check_engine_names({**config, **edit})
