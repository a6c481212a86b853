"""No text from a scene can become an engine command.

Every free-text field (scene name, description, assumptions, material names, sources and
notes) is filled with hostile strings: a newline followed by a LIGGGHTS `shell` command or
top-level Python, a carriage return, a Unicode line separator, a trailing `&` (LIGGGHTS
joins the next line to it), quotes, `$` substitutions, NUL. The names are refused by the
scene model; the rest is accepted as text. Then, with the model bypassed so that the
hostile names reach the renderer anyway, every LIGGGHTS deck and data file and every YADE
script variant is rendered and compared, command by command, with the same scene under
plain names: no line outside a comment may change. A LIGGGHTS deck is read as LIGGGHTS
reads it (continuation lines joined, `#` comments cut outside quotes); a YADE script by
Python's own tokenizer (comments dropped).
"""

from __future__ import annotations

import io
import tokenize
from pathlib import Path

import pytest
from conftest import SCENES

from damper_analysis.engines.liggghts.adapter import DATA, DECK, LiggghtsEngine
from damper_analysis.engines.render import RenderError, comment_text, render_template
from damper_analysis.engines.yade.adapter import YadeEngine
from damper_analysis.engines.yade.script import SCRIPT
from damper_analysis.model.scene import SceneError, deep_merge, load_scene, scene_from_dict

pytestmark = pytest.mark.security  # every case here is an injection into an engine's input

HOSTILE = [
    "x\nshell touch PWNED",
    "x\r\nimport os; os.system('touch PWNED')",
    "x\u2028shell touch PWNED",
    "x\x85next line",
    "trailing continuation &",
    "quote \" and ' and \\ and ${v_x} $(touch PWNED) `id`",
    "nul\x00byte",
    "x\x0bvertical\x0cfeed",
]

VARIANTS = {
    "baseline": ("baseline", {}),
    "single_drop": ("single_drop", {}),
    "one_particle_box": ("one_particle_box", {}),
    "conservative": ("conservative", {}),
    "harmonic": (
        "baseline",
        {
            "container": {
                "excitation": {"kind": "harmonic", "amplitude": 0.001, "frequency": 20.0, "initial_displacement": None},
                "mass": None,
                "stiffness": None,
                "damper": None,
            },
            "effects": {"damper": False},
        },
    ),
    "rolling": (
        "baseline",
        {
            "effects": {"rolling_resistance": True},
            "contact": {"rolling_friction": {"particle_particle": 0.01, "particle_wall": 0.01}},
        },
    ),
    "two_materials": (
        "baseline",
        {
            "particles": {
                "material": None,
                "diameter": None,
                "count": None,
                "groups": [
                    {"material": "steel_45Mn2", "diameter": 0.004, "count": 20},
                    {"material": "lead", "diameter": 0.003, "count": 20},
                ],
            }
        },
    ),
}


def _renamed(material, name):
    return material.model_copy(update={"name": name})


def hostile_copy(scene, text: str):
    """The scene with `text` in every free-text field, the model's name check bypassed
    (model_copy does not validate): what the renderer must survive on its own."""
    groups = [
        g.model_copy(
            update={
                "material": _renamed(g.material, f"{text} group {i}").model_copy(update={"source": text, "note": text})
            }
        )
        for i, g in enumerate(scene.particles.groups)
    ]
    container = scene.container.model_copy(update={"wall_material": _renamed(scene.container.wall_material, text)})
    return scene.model_copy(
        update={
            "name": text,
            "description": text,
            "assumptions": {text: text},
            "container": container,
            "particles": scene.particles.model_copy(update={"groups": groups}),
        }
    )


def plain_copy(scene):
    return hostile_copy(scene, "plain")


def liggghts_commands(text: str) -> list[str]:
    """The commands LIGGGHTS runs from a deck: lines ending in `&` joined with the next,
    a `#` outside quotes ends the line (LAMMPS input.cpp), blank lines dropped."""
    out, pending = [], ""
    for line in text.split("\n"):
        line = pending + line
        if line.rstrip().endswith("&"):
            pending = line.rstrip()[:-1] + " "
            continue
        pending = ""
        quote, cut = None, len(line)
        for i, ch in enumerate(line):
            if quote:
                quote = None if ch == quote else quote
            elif ch in "\"'":
                quote = ch
            elif ch == "#":
                cut = i
                break
        command = line[:cut].strip()
        if command:
            out.append(command)
    assert not pending, "the deck ends in a continuation"
    return out


def python_code(text: str) -> list[tuple[int, str]]:
    """The tokens of a Python script without its comments (and blank lines)."""
    compile(text, "script.py", "exec")  # it is valid Python
    keep = []
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type not in (tokenize.COMMENT, tokenize.NL):
            keep.append((tok.type, tok.string))
    return keep


def rendered(engine: str, scene, folder: Path, **options) -> dict[str, str]:
    if engine == "liggghts":
        LiggghtsEngine().render(scene, folder, **options)
        return {DECK: (folder / DECK).read_text(), DATA: (folder / DATA).read_text()}
    YadeEngine().render(scene, folder, **options)
    return {SCRIPT: (folder / SCRIPT).read_text()}


CASES = [
    (variant, engine, options)
    for variant in VARIANTS
    for engine, options in (
        [("liggghts", {}), ("liggghts", {"max_overlap": True}), ("liggghts", {"dump": True})]
        + ([] if variant == "rolling" else [("yade", {}), ("yade", {"max_overlap": True})])
    )
]


@pytest.mark.parametrize(
    "variant,engine,options", CASES, ids=[f"{v}-{e}-{'+'.join(o) or 'plain'}" for v, e, o in CASES]
)
def test_hostile_text_changes_no_command(variant, engine, options, tmp_path):
    base, change = VARIANTS[variant]
    scene = load_scene(SCENES / f"{base}.yaml", change)
    plain = rendered(engine, plain_copy(scene), tmp_path / "plain", **options)
    for k, text in enumerate(HOSTILE):
        bad = rendered(engine, hostile_copy(scene, text), tmp_path / f"hostile{k}", **options)
        for name, body in bad.items():
            assert len(body.splitlines()) == len(plain[name].splitlines()), (name, text)
            if name == DECK:
                assert liggghts_commands(body) == liggghts_commands(plain[name]), (name, text)
                assert "PWNED" not in "\n".join(liggghts_commands(body))
            elif name == DATA:
                # line 1 is the title LIGGGHTS skips; every other line must be the same
                assert body.splitlines()[1:] == plain[name].splitlines()[1:], text
            else:
                assert python_code(body) == python_code(plain[name]), (name, text)


@pytest.mark.parametrize("field", ["name", "particles.material.name", "container.wall_material.name"])
@pytest.mark.parametrize("text", [*HOSTILE[:3], "", "-starts-with-dash", "x" * 65, "space in name"])
def test_names_outside_the_safe_set_are_refused(scene_data, field, text):
    data = scene_data("baseline")
    if field != "name":
        section, key, _ = field.split(".")
        data[section][key] = {"name": text, "E": 2e11, "nu": 0.3, "density": 7800.0}
    else:
        data["name"] = text
    with pytest.raises(SceneError, match=r"name: String should match pattern"):
        scene_from_dict(data)


def test_free_text_is_accepted_as_text(scene_data):
    data = deep_merge(scene_data("baseline"), {"description": HOSTILE[0], "assumptions": {"x": HOSTILE[1]}})
    assert scene_from_dict(data).description == HOSTILE[0]


def test_comment_filter_keeps_one_harmless_line():
    for text in HOSTILE:
        safe = comment_text(text)
        assert len(safe.splitlines()) <= 1 and not safe.rstrip().endswith("&")
        assert not any(ch in safe for ch in '"\\&\x00')


def test_a_value_that_could_end_its_line_is_refused_at_rendering(tmp_path):
    from damper_analysis.engines.liggghts.deck import context

    ctx = context(LiggghtsEngine().plan(load_scene(SCENES / "baseline.yaml")))
    for key, value in (("rows_file", "rows.txt\nshell touch PWNED"), ("dt", float("inf")), ("dt", float("nan"))):
        with pytest.raises(RenderError, match=r"control character|non-finite"):
            render_template("liggghts", "deck.liggghts.j2", {**ctx, key: value})
