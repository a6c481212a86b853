"""Hostile input files, round two: names that would become paths out of the results,
YAML files built to cost memory or time, and numbers the floats cannot carry.

- Names (model/names.py, one rule): a scene, material, study, case, grid point,
  hypothesis set or stability case named `../..`, `/etc`, `.hidden` or with a newline is
  refused naming the field, in every loader and at the pipeline's planning (the schemas).
- YAML (model/yamlio.py): every input file goes through the strict loader (a key twice, a
  syntax error: the file and the line); an alias bomb, deep nesting, a recursive alias, a
  5,000-digit integer and a never-ending file are refused before anything is built.
- Numbers (model/materials.py check_raw_number, model/derived.py): subnormal and huge
  magnitudes, a box displacement no float can resolve a sphere in, a run of 10^12 steps.
Each refusal is one line (exit code 2 from `damper`), no traceback, nothing written.
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import pytest
import yaml
from conftest import ROOT, SCENES

from damper_analysis import cli
from damper_analysis.model.materials import library
from damper_analysis.model.names import check_name
from damper_analysis.model.scene import load_scene
from damper_analysis.model.yamlio import MAX_BYTES, YamlError, check_limits, parse_yaml
from damper_analysis.studies import forced, stability
from damper_analysis.studies.hypotheses import load_hypotheses
from damper_analysis.studies.stability import load_cases
from damper_analysis.studies.tables import StudyError, read_calibration, study_table

BASELINE = SCENES / "baseline.yaml"
HYPOTHESES = ROOT / "config" / "studies" / "hypotheses.yaml"
STABILITY = ROOT / "config" / "studies" / "stability.yaml"
PAPER = ROOT / "config" / "studies" / "paper.yaml"


def refused(capsys, *argv, fragments=()) -> str:
    code = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert code == 2, (code, err)
    assert err.startswith("damper: ") and err.count("\n") == 1 and "Traceback" not in err and out == "", err
    for f in fragments:
        assert f in err, f"{f!r} not in {err!r}"
    return err


# -- names ----------------------------------------------------------------------------------

BAD_NAMES = ["../../../tmp/x", "..", ".hidden", "/etc/passwd", "a/b", "a\nb", "", "x" * 65, "a b", "a;rm -rf"]


@pytest.mark.security
@pytest.mark.parametrize("name", BAD_NAMES)
def test_the_name_rule_refuses_a_path(name):
    with pytest.raises(ValueError, match="a name becomes a file name") as err:
        check_name(name, "sets.x")
    assert "sets.x" in str(err.value)


@pytest.mark.parametrize("name", ["today", "cn05", "steel_45Mn2", "n70", "a.b", "e0.5", "x+y@z-1"])
def test_the_name_rule_takes_what_the_project_uses(name):
    assert check_name(name, "field") == name


@pytest.mark.security
@pytest.mark.parametrize("field", ["name", "particles.material.name"])
def test_a_scene_or_material_name_out_of_the_tree_is_refused(field, tmp_path, capsys):
    value = "{name: ../../x, E: 2.0e+11, nu: 0.3, density: 7800}" if "material" in field else "../../x"
    key = "particles.material" if "material" in field else "name"
    refused(capsys, "run", BASELINE, "-e", "reference", "-o", tmp_path / "run", "--set", f"{key}={value}",
            fragments=["name"])  # fmt: skip
    assert not (tmp_path / "run").exists()


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.security
def test_a_hypothesis_set_named_out_of_the_tree_is_refused(tmp_path):
    raw = yaml.safe_load(HYPOTHESES.read_text())
    raw["paper"] = str(PAPER)
    raw["sets"] = {"../../../tmp/x": raw["sets"]["today"]}
    path = _write(tmp_path, "h.yaml", yaml.safe_dump(raw))
    # the file, then the field (pydantic's location of a key) and why
    with pytest.raises(StudyError, match=r"h\.yaml:\n  sets\.\.\./\.\./\.\./tmp/x\.\[key\]: .* holds a path separator"):
        load_hypotheses(path)


@pytest.mark.security
@pytest.mark.parametrize("name", ["..", ".hidden", "a/b"])
def test_a_stability_case_named_out_of_the_tree_is_refused(name, tmp_path):
    raw = yaml.safe_load(STABILITY.read_text())
    raw["base_scene"] = str(BASELINE)
    raw["cases"] = {name: next(iter(raw["cases"].values()))}
    with pytest.raises(StudyError, match="a name becomes a file name"):
        load_cases(_write(tmp_path, "s.yaml", yaml.safe_dump(raw)))


@pytest.mark.security
@pytest.mark.parametrize(
    "text,fragment",
    [
        ("studies:\n  ../x: {cases: {a: {}}}\n", "studies.../x"),
        ("studies:\n  s: {cases: {'..': {}}}\n", "cases..."),
        ("studies:\n  s: {grid: {'../../x': [1, 2]}}\n", "grid point"),  # a case named from the key
    ],
)
def test_a_study_or_case_named_out_of_the_tree_is_refused(text, fragment, tmp_path):
    path = _write(tmp_path, "t.yaml", f"base: {BASELINE}\n{text}")
    with pytest.raises(StudyError, match="a name becomes a file name") as err:
        study_table(path)
    assert fragment in str(err.value)


# -- every study file through the strict loader -----------------------------------------------


@pytest.mark.parametrize("loader,source", [(load_hypotheses, HYPOTHESES), (load_cases, STABILITY)])
def test_a_key_twice_or_a_syntax_error_in_a_study_file_names_the_file_and_line(loader, source, tmp_path):
    text = source.read_text().replace("../scenes/", f"{SCENES}/").replace("paper: paper.yaml", f"paper: {PAPER}")
    twice = _write(tmp_path, "twice.yaml", text + "\nseeds: [1]\nbase_scene: x\n")
    with pytest.raises(StudyError, match=r"twice\.yaml.*given twice"):
        loader(twice)
    broken = _write(tmp_path, "broken.yaml", text.replace("cases:", "cases: [", 1).replace("sets:", "sets: [", 1))
    with pytest.raises(StudyError, match=r"broken\.yaml: invalid YAML at line \d+"):
        loader(broken)


def test_a_merged_key_may_be_given_again(tmp_path):
    # YAML's merge: an explicit key overrides the merged one (hypotheses.yaml's sets do it)
    data = parse_yaml("a: &a {x: 1, y: 2}\nb: {<<: *a, x: 3}\n", "t")
    assert data["b"] == {"x": 3, "y": 2}
    with pytest.raises(YamlError, match="given twice"):
        parse_yaml("b: {<<: {x: 1}, y: 1, y: 2}\n", "t")


# -- YAML built to cost memory or time ------------------------------------------------------


def billion_laughs(levels: int = 9) -> str:
    lines = ['l0: &l0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    lines += [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


@pytest.mark.security
def test_an_alias_bomb_is_refused_before_it_costs_memory(tmp_path, capsys):
    # 9 levels of 9 aliases: 390 bytes, 4.3e8 strings once expanded (the scene model, a
    # deep merge or the scene hash walk it expanded); refused from its 90-node graph
    path = _write(tmp_path, "bomb.yaml", billion_laughs())
    assert path.stat().st_size < 1024
    refused(capsys, "check", path, fragments=["bomb.yaml", "alias bomb", "by 490,329,036 nodes"])  # (the imports, once)
    tracemalloc.start()
    start = time.process_time()
    refused(capsys, "check", path, fragments=["bomb.yaml", "alias bomb"])
    seconds, (_, peak) = time.process_time() - start, tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 20e6 and seconds < 5, (peak, seconds)  # measured: ~1 MB, well under 0.1 s of CPU


# every file the package reads, each through the strict loader and its limits (the planning's
# config files: test_planning_refuses_names_out_of_the_tree_and_a_key_twice)
LOADERS = {
    "scene": load_scene,
    "material library": library,
    "case table": study_table,
    "hypothesis study": load_hypotheses,
    "stability study": stability.load_study,
    "forced study": forced.load_study,
    "calibration file": read_calibration,
}


@pytest.mark.security
@pytest.mark.parametrize("what", LOADERS)
def test_every_input_file_refuses_an_alias_bomb_naming_the_file(what, tmp_path):
    path = _write(tmp_path, "bomb.yaml", billion_laughs())
    with pytest.raises(ValueError, match=r"bomb\.yaml.*an alias bomb"):  # each loader's own error (ValueErrors)
        LOADERS[what](path)


@pytest.mark.security
@pytest.mark.parametrize(
    "text,fragment",
    [
        ("a: " + "[" * 5000 + "]" * 5000 + "\n", "nested deeper than 64 levels"),  # PyYAML's own recursion
        ("a: " + "[" * 66 + "]" * 66 + "\n", "nested deeper than 64 levels"),
        ("a: &a [*a]\n", "an alias of a node inside itself"),
        ("name: x\nparticles: {seed: " + "7" * 5000 + "}\n", "an integer of 5000 characters"),
    ],
)
def test_yaml_over_the_limits_is_refused(text, fragment, tmp_path, capsys):
    refused(capsys, "check", _write(tmp_path, "s.yaml", text), fragments=["s.yaml", fragment])


@pytest.mark.security
def test_a_5000_digit_integer_in_set_is_refused(capsys):
    refused(capsys, "check", BASELINE, "--set", f"particles.seed={'7' * 5000}", fragments=["--set particles.seed"])


@pytest.mark.security
def test_a_never_ending_scene_file_is_refused_after_a_bounded_read(capsys):
    start = time.monotonic()
    refused(capsys, "check", "/dev/zero", fragments=["/dev/zero", f"larger than {MAX_BYTES // 2**20} MiB"])
    assert time.monotonic() - start < 30  # reads 32 MiB, not forever


def test_the_limits_refuse_amplification_not_size():
    # A plain document of 200,001 nodes passes (a large explicit-positions scene); the same
    # count reached by sharing one node is refused. Built as node graphs: parsing 200,000
    # scalars would cost seconds, the check itself is linear in the distinct nodes.
    def scalar() -> yaml.ScalarNode:
        return yaml.ScalarNode("tag:yaml.org,2002:float", "0.001")

    check_limits(yaml.SequenceNode("tag:yaml.org,2002:seq", [scalar() for _ in range(200_000)]))
    shared = yaml.SequenceNode("tag:yaml.org,2002:seq", [scalar() for _ in range(1_000)])
    with pytest.raises(yaml.YAMLError, match="alias bomb"):
        check_limits(yaml.SequenceNode("tag:yaml.org,2002:seq", [shared] * 200))


# -- numbers the floats cannot carry ------------------------------------------------------------


@pytest.mark.parametrize(
    "key,value,fragment",
    [
        ("particles.diameter", "1.0e-310", "particles.groups.0.diameter: 1e-310 is outside"),  # subnormal
        ("container.mass", "5.0e-324", "container.mass: 5e-324 is outside"),
        ("container.excitation.initial_displacement", "1.0e300", "1e+300 is outside"),
        ("container.excitation.initial_velocity", "1.0e200", "1e+200 is outside"),  # no exponent sign: text in YAML
        ("particles.count", str(10**40), "1e+40 is outside"),
        ("container.excitation.initial_displacement", "1.0e+29", "more than 1000 times its size"),
        ("container.excitation.initial_velocity", "1.0e+29", "the run would take"),
    ],
)
def test_numbers_the_floats_cannot_carry_are_refused(key, value, fragment, capsys, tmp_path):
    for argv in (["check", BASELINE], ["run", BASELINE, "-e", "reference", "-o", tmp_path / "run"]):
        refused(capsys, *argv, "--set", f"{key}={value}", fragments=[fragment])
    assert not (tmp_path / "run").exists()


def test_a_force_driven_box_pushed_out_of_reach_is_refused(capsys):
    drive = "{kind: force, amplitude: 1.0e+27, frequency: 9.0}"
    refused(capsys, "check", SCENES / "driven_box.yaml", "--set", f"container.excitation={drive}",
            fragments=["amplitude / container.stiffness", "more than 1000 times its size"])  # fmt: skip


# -- at the pipeline's planning ---------------------------------------------------------------


def _plan(work: Path, config_text: str) -> subprocess.CompletedProcess:
    (work / "config.yaml").write_text(config_text)
    snakemake = str(Path(sys.executable).with_name("snakemake"))
    cmd = [snakemake, "-s", str(ROOT / "Snakefile"), "--directory", str(work), "--configfile",
           str(work / "config.yaml"), "--cores", "1", "-n"]  # fmt: skip
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300)


def _tiny_config(**changes) -> dict:
    cfg = yaml.safe_load((ROOT / ".test" / "config" / "config.yaml").read_text())
    cfg.update(engines=["reference"], seeds=[1], skip_unavailable_engines=False)
    cfg.update(calibration={"enabled": False}, verification={"enabled": False}, accuracy={"enabled": False})
    cfg.update(changes)
    return cfg


@pytest.mark.security
@pytest.mark.slow
def test_planning_refuses_names_out_of_the_tree_and_a_key_twice(tmp_path):
    # A hypothesis set and a stability case named out of the results tree, the config's
    # own key given twice (Snakemake's loader kept the last) and an alias bomb in it: each
    # fails the plan naming the file, and nothing is written.
    hyp = yaml.safe_load((ROOT / ".test" / "config" / "studies" / "hypotheses.yaml").read_text())
    hyp["paper"] = str(ROOT / ".test" / "config" / "studies" / hyp["paper"])
    hyp["sets"] = {"../../../tmp/x" if i == 0 else k: v for i, (k, v) in enumerate(hyp["sets"].items())}
    (tmp_path / "h.yaml").write_text(yaml.safe_dump(hyp))
    stab = yaml.safe_load(STABILITY.read_text())
    stab["base_scene"] = str(BASELINE)
    stab["cases"] = {".hidden": next(iter(stab["cases"].values()))}
    (tmp_path / "st.yaml").write_text(yaml.safe_dump(stab))
    cases = [
        (_tiny_config(hypotheses={"study": str(tmp_path / "h.yaml")}), ["h.yaml", "../../../tmp/x"]),
        (_tiny_config(stability={"study": str(tmp_path / "st.yaml"), "engines": ["reference"]}), [".hidden"]),
    ]
    for k, (cfg, fragments) in enumerate(cases):
        work = tmp_path / f"w{k}"
        work.mkdir()
        out = _plan(work, yaml.safe_dump(cfg))
        text = out.stdout + out.stderr
        assert out.returncode != 0 and all(f in text for f in fragments), text[-3000:]
        assert not (work / "results").exists()
    work = tmp_path / "twice"
    work.mkdir()
    out = _plan(work, yaml.safe_dump(_tiny_config()) + "seeds: [1, 2]\n")
    text = out.stdout + out.stderr
    assert out.returncode != 0 and "config.yaml" in text and "key 'seeds' given twice" in text, text[-3000:]
    # an alias bomb in the config file: Snakemake's loader takes it (aliases share one
    # object); the schema's walk would expand it. Refused from its node graph first.
    work = tmp_path / "bomb"
    work.mkdir()
    out = _plan(work, yaml.safe_dump(_tiny_config()) + billion_laughs())
    text = out.stdout + out.stderr
    assert out.returncode != 0 and "config.yaml" in text and "an alias bomb" in text, text[-3000:]


# -- report pages escape what they print ---------------------------------------------------------

SCRIPT = "<script>alert('x')</script>"


@pytest.mark.security
def test_the_hypothesis_table_escapes_the_study_files_text(tmp_path):
    import pandas as pd

    from damper_analysis.studies.hypotheses import html_table

    raw = yaml.safe_load(HYPOTHESES.read_text())
    raw["paper"] = str(PAPER)
    raw["sets"]["today"]["title"] = SCRIPT
    hs = load_hypotheses(_write(tmp_path, "h.yaml", yaml.safe_dump(raw)), only=["today"])
    scores = pd.DataFrame(columns=["set", "engine", "measure", "study", "kendall_tau", "p_order", "rms_log", "order"])
    verdicts = pd.DataFrame(
        [{"set": "today", "engine": "reference", "test": "overall", "verdict": "<b>x</b>", "evidence": SCRIPT}]
    )
    page = html_table(hs, scores, verdicts, {"headline": SCRIPT, "refused": {"today": {"k": SCRIPT}}})
    assert "<script>" not in page and "<b>x</b>" not in page
    assert page.count("&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt;") == 4  # title, headline, evidence, refused


@pytest.mark.security
def test_table2_escapes_study_and_case_names():
    import pandas as pd

    from damper_analysis.studies.aggregate import table2_html

    t2 = pd.DataFrame([{"study": SCRIPT, "case": "<i>c</i>", "role": "fit", "paper_simulated": 1.0,
                        "paper_measured": None}])  # fmt: skip
    page = table2_html(t2, [])
    assert "<script>" not in page and "<i>c</i>" not in page and "&lt;i&gt;c&lt;/i&gt;" in page


@pytest.mark.parametrize("engine,option", [("yade", "--threads"), ("liggghts", "--mpi")])
def test_a_hundred_thousand_workers_are_refused(engine, option, tmp_path, capsys):
    # YADE given 100,000 OpenMP threads died of SIGSEGV after the folder was cleared
    refused(capsys, "run", SCENES / "single_drop.yaml", "-e", engine, "-o", tmp_path / "run", option, "100000",
            fragments=["100000 is above 1024"])  # fmt: skip
    assert not (tmp_path / "run").exists()


def test_a_set_key_3000_parts_deep_is_refused(capsys):
    # it ran out of Python's recursion (an internal error)
    refused(
        capsys, "check", BASELINE, "--set", ".".join(["a"] * 3000) + "=1", fragments=["3000 levels deep, at most 64"]
    )


def test_an_infinite_memory_ceiling_is_refused(monkeypatch, capsys):
    # DAMPER_MEMORY_LIMIT_GB=1e400 is inf: it switched the memory check off
    monkeypatch.setenv("DAMPER_MEMORY_LIMIT_GB", "1e400")
    refused(capsys, "check", BASELINE, fragments=["DAMPER_MEMORY_LIMIT_GB", "finite number of GB"])


# -- the list of kinds (docs/hostile.md) ----------------------------------------------------------


def test_every_test_docs_hostile_cites_exists():
    # docs/hostile.md names the test that holds each kind; a renamed or removed test must
    # not leave the page citing it. `::name` alone is a test of the file last named.
    text = (ROOT / "docs" / "hostile.md").read_text()
    cited, current = [], None
    for file, name in re.findall(r"`(?:(tests/[\w/]+\.py))?::(\w+)(?:\[[^\]]*\])?`", text):
        current = file or current
        assert current is not None, name
        cited.append((current, name))
    assert len(cited) > 60, len(cited)
    missing = [f"{f}::{n}" for f, n in cited if not re.search(rf"^\s*def {n}\(", (ROOT / f).read_text(), re.MULTILINE)]
    assert not missing, missing
