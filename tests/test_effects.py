"""The effect registries (engines/effects.py; engines/liggghts/effects.py,
engines/yade/effects.py): composition refuses a key two effects give, so a registry's
order cannot change what an engine is given; every column an effect declares is a
standard trace column; LIGGGHTS' output rows are the registry's."""

from __future__ import annotations

from pathlib import Path

import pytest

from damper_analysis.engines import effects as registry
from damper_analysis.engines import get_engine
from damper_analysis.engines.liggghts import deck
from damper_analysis.engines.liggghts import effects as liggghts_effects
from damper_analysis.engines.yade import effects as yade_effects
from damper_analysis.engines.yade import script as yade_script
from damper_analysis.model.scene import load_scene
from damper_analysis.results.trace import COLUMNS

SCENES = Path(__file__).resolve().parents[1] / "config" / "scenes"
# one scene per box motion, with and without friction, gravity, damper, drive, settling
CASES = {
    "baseline": {},
    "driven_box": {},
    "single_drop": {},
    "conservative": {},
    "harmonic": {
        "container.excitation": {
            "kind": "harmonic",
            "amplitude": 0.002,
            "frequency": 20.0,
            "initial_displacement": None,
        },
        "container.mass": None,
        "container.stiffness": None,
        "container.damper": None,
        "effects.damper": False,
    },
}


def plan(name: str, engine: str, **options):
    base = "baseline" if name == "harmonic" else name
    return get_engine(engine).plan(load_scene(SCENES / f"{base}.yaml", CASES[name]), **options)


def test_compose_merges_nested_keys_and_refuses_a_key_given_twice():
    out = registry.compose([("box_free", {"box": {"mass": 2.0}}), ("damper", {"box": {"damper": 5.0}})])
    assert out == {"box": {"mass": 2.0, "damper": 5.0}}
    with pytest.raises(registry.RegistryError, match=r"box\.mass is given by both 'box_free' and 'other'"):
        registry.compose([("box_free", {"box": {"mass": 2.0}}), ("other", {"box": {"mass": 3.0}})])
    with pytest.raises(registry.RegistryError, match=r"box is given by both 'common' and 'fixed'"):
        registry.compose([("common", {"box": 1}), ("fixed", {"box": {"motion": "fixed"}})])
    part = {"box": {"mass": 2.0}}
    registry.compose([("a", part), ("b", {"box": {"v0": 0.0}})])
    assert part == {"box": {"mass": 2.0}}  # an effect's own mapping is never edited


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("engine,module", [("liggghts", liggghts_effects), ("yade", yade_effects)])
def test_a_registry_in_any_order_gives_the_same_context_and_notes(name, engine, module):
    """The drive once worked only because it followed the free box and dict.update kept the
    last box; now the reversed registry composes to the very same keys and notes."""
    p = plan(name, engine, max_overlap=True, dump=True)
    forward, backward = module.EFFECTS, tuple(reversed(module.EFFECTS))
    assert registry.context(backward, p) == registry.context(forward, p)
    assert registry.mappings(backward, p) == registry.mappings(forward, p)
    assert registry.columns_doc(backward, p) == registry.columns_doc(forward, p)


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("engine,module", [("liggghts", liggghts_effects), ("yade", yade_effects)])
def test_every_declared_column_is_a_standard_one_with_its_doc(name, engine, module):
    p = plan(name, engine, max_overlap=True)
    doc = registry.columns_doc(module.EFFECTS, p)
    assert doc and set(doc) <= set(COLUMNS)
    assert all(isinstance(v, str) and v for v in doc.values())


def test_liggghts_rows_are_the_registrys():
    """The rows file's header is deck.row_names: the common variables, each active effect's
    columns read by name, its powers and their running means (output.j2 derives nothing)."""
    p = plan("driven_box", "liggghts")
    names = deck.row_names(p)
    assert names[: len(deck.ROW_VARIABLES)] == list(deck.ROW_VARIABLES)
    assert {"box_x", "e_box_kin", "e_spring"} <= set(names) and "e_part_pot" not in names  # no gravity
    powers = liggghts_effects.powers(p)
    assert powers == ["p_box", "p_damper", "p_input"]
    assert names[-len(powers) - 1 :] == ["a_step_now", *("a_" + q for q in powers)]
    ctx = deck.context(p)
    assert ctx["box"]["drive"]["force"] == p.scene.drive[0]  # beside the free box's keys
    assert ctx["box"]["mass"] == p.scene.container.mass


def test_yade_script_context_is_composed_once_of_its_effects():
    """The script's context holds the common keys and exactly the active effects' keys:
    an effect that is off leaves none (the template would fail on it, StrictUndefined)."""
    on = yade_script.context(plan("driven_box", "yade"))
    off = yade_script.context(plan("conservative", "yade"))
    assert "drive" in on["box"] and "drive" not in off["box"]
    assert ("friction" in off) == off["effects"]["friction"]
    assert ("gravity" in off) == off["effects"]["gravity"]
