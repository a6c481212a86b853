"""The forced-response study (studies/forced.py, workflow/rules/forced.smk, target `forced`):
its cases, its refusals, its plan, and the tiny version run end to end on every engine."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from conftest import drawn_png

from damper_analysis import GRAVITY
from damper_analysis.studies.forced import ForcedStudyError, load_study
from damper_analysis.studies.tables import study_table

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))
FULL = REPO / "config" / "studies" / "forced.yaml"
TINY_CONFIG = REPO / ".test" / "config" / "config.yaml"


def snakemake(workdir: Path, config: Path, *args: str) -> str:
    cmd = [SNAKEMAKE, "-s", str(REPO / "Snakefile"), "--directory", str(workdir), "--configfile", str(config)]
    out = subprocess.run([*cmd, "--cores", "2", *args], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    return out.stdout + out.stderr


def planned(text: str, rule: str) -> int:
    found = re.search(rf"^{rule}\s+(\d+)$", text, re.M)
    return int(found.group(1)) if found else 0


def test_cases_are_named_from_their_values_and_drive_at_gamma():
    study = load_study(FULL)
    assert len(study.cases) == 10 and "f10_G0p3" in study.cases and "f25_G4" in study.cases
    scene = study.scene("f25_G0p3", seed=2)
    ex = scene.container.excitation
    assert ex.kind == "harmonic" and ex.frequency == 25.0 and scene.particles.seed == 2
    assert ex.amplitude * (2 * math.pi * ex.frequency) ** 2 / GRAVITY == pytest.approx(0.3, rel=1e-12)
    # 6 cycles and one row; 100 rows per cycle
    assert scene.numerics.duration * ex.frequency == pytest.approx(6.01)
    assert scene.numerics.output_interval * ex.frequency == pytest.approx(0.01)
    # every case x engine x its seeds (LIGGGHTS two, YADE one and at 25 Hz only)
    assert len(study.runs()) == 10 * (3 + 2) + 5
    # the resonance sweep: 5 frequencies with the fill (2 seeds) and without (1: not chaotic)
    assert len(study.resonance_runs()) == 5 * (2 + 1)
    start = study.scene("res_empty_f10p07", seed=1)
    ex, box = start.container.excitation, start.container
    # the empty box starts on its steady orbit: X(0) = -X sin(phi), V(0) = X omega cos(phi)
    w = 2 * math.pi * 10.07
    x = ex.amplitude / math.hypot(box.stiffness - box.mass * w**2, box.damper * w)
    assert ex.kind == "force" and math.hypot(ex.initial_displacement, ex.initial_velocity / w) == pytest.approx(x)
    assert start.particles.count == 1 and not start.effects.gravity
    assert study.natural_frequencies()["with_fill"] == pytest.approx(
        math.sqrt(box.stiffness / (box.mass + study.scene("res_fill_f10p07", 1).particles.total_mass)) / (2 * math.pi)
    )


@pytest.mark.parametrize(
    "change, words",
    [
        ({"gamma": [0.5, -1]}, ["gamma.1", "-1", "greater than 0"]),
        ({"frequencies": []}, ["frequencies", "at least 1 item"]),
        ({"engines": ["lammps"]}, ["lammps", "reference"]),
        ({"cycles": 1}, ["cycles", "greater than or equal to 2"]),
        ({"overrides": {"particles.count": 0}}, ["particles", "count"]),
        ({"gammas": [1.0]}, ["gammas", "not permitted"]),
        ({"engine_frequencies": {"yade": [12.0]}}, ["engine_frequencies.yade", "12.0", "frequencies"]),
        ({"engine_seeds": {"yade": 0}}, ["engine_seeds.yade", "0", "greater than or equal to 1"]),
        ({"engines": ["reference"], "engine_seeds": {"yade": 1}}, ["engine_seeds", "yade", "engines"]),
        ({"frequencies": [10.0, float("inf")]}, ["frequencies.1", "inf", "finite"]),
        ({"engine_seeds": {"lammps": 1}}, ["engine_seeds", "lammps", "reference"]),
        ({"resonance": {"force": 0.06, "frequencies": [9.0]}}, ["resonance.empty", "required"]),
        ({"resonance": {"force": -1, "frequencies": [9.0], "empty": {}}}, ["resonance.force", "-1", "greater than 0"]),
        ({"resonance": {"force": 1, "frequencies": [], "empty": {}}}, ["resonance.frequencies", "at least 1 item"]),
        (
            {"resonance": {"force": 1, "frequencies": [9.0], "empty": {}, "cycle": 3}},
            ["resonance.cycle", "not permitted"],
        ),
    ],
)
def test_bad_study_input_is_refused_naming_the_field(change, words, tmp_path):
    raw = yaml.safe_load(FULL.read_text())
    raw.update(change)
    raw["base_scene"] = str(REPO / "config" / "scenes" / "baseline.yaml")
    path = tmp_path / "forced.yaml"
    path.write_text(yaml.safe_dump(raw))
    with pytest.raises((ForcedStudyError, ValueError)) as err:
        load_study(path)
    assert all(w in str(err.value) for w in words), str(err.value)


def test_target_plans_every_run_and_is_not_part_of_rule_all(default_plan, tmp_path):
    text = default_plan["targets"]
    study = load_study(FULL)
    assert planned(text, "forced_run_case") == len(study.runs()) + len(study.resonance_runs()) == 70
    assert planned(text, "forced_figure") == planned(text, "forced_resonance_figure") == 1
    text = snakemake(tmp_path, TINY_CONFIG, "-n")  # the default target
    assert planned(text, "all") == 1 and planned(text, "forced_run_case") == 0
    # rule all has the figures from data already there: damping vs amplitude and the energy
    # budget, one each per study
    studies = study_table(REPO / ".test" / "config" / "studies" / "tiny.yaml").studies
    assert planned(text, "plot_damping") == planned(text, "plot_energy_budget") == len(studies) > 0


@pytest.mark.engine
@pytest.mark.slow
@pytest.mark.requires_engine("liggghts", "yade")
def test_tiny_forced_study_on_every_engine(tiny_pipeline):
    tmp_path = tiny_pipeline
    runs = pd.read_csv(tmp_path / "results" / "forced" / "runs.csv")
    assert len(runs) == 2 * 3 and set(runs["engine"]) == {"reference", "liggghts", "yade"}
    assert drawn_png(tmp_path / "results" / "report" / "forced_response.png")
    low, high = runs[runs["gamma"] == 0.1], runs[runs["gamma"] == 2.0]
    # 12 spheres on a floor that holds ~60: each rolls alone at Gamma = 0.1 < 3.5 mu, so the
    # fill's effective mass is 2/7 of its mass (measured 0.28653 on all three, 2.8e-3 above
    # 2/7: the fit's one-harmonic model, not an engine error, so the bound is the model's, 0.01)
    # and it dissipates nothing (eta <= 2e-4 measured, YADE's tangential dashpot)
    assert low["effective_mass_ratio"].to_numpy() == pytest.approx(2 / 7, rel=0.01)
    assert (low["loss_factor"].abs() < 1e-3).all()
    # Gamma = 2: every sphere slips; the fit agrees between the engines (lone spheres in
    # Coulomb slip are not chaotic: measured to 1.7e-11 between all three; 1e-9 leaves room
    # for another machine's round-off, a slip of a law or a mapping moves it by far more) and
    # the fill damps (eta 0.107)
    for col in ("effective_mass_ratio", "effective_damping", "loss_factor"):
        values = high[col].to_numpy()
        assert values == pytest.approx(values[0], rel=1e-9), col
    assert (high["loss_factor"] > 0.05).all()
    # the resonance sweep's tiny version: the empty box on its closed-form orbit on every
    # engine (it starts there; measured within 1.6e-4 over 3 cycles, asked 2e-3), the filled
    # one beside it
    res = pd.read_csv(tmp_path / "results" / "forced" / "resonance_runs.csv")
    assert len(res) == 2 * 3
    empty, filled = res[res["fill"] == "without"], res[res["fill"] == "with"]
    assert empty["amplitude"].to_numpy() == pytest.approx(empty["closed_form_empty"].to_numpy(), rel=2e-3)
    assert (filled["cycles"] == 3).all()
    # 12 lone spheres in Coulomb slip are not chaotic: the engines' filled amplitudes agree
    # (measured to 1.6e-4, asked 2e-3; 1.370 mm against the empty box's 1.299 mm at 9.5 Hz,
    # just below this light fill's locked natural frequency 9.91 Hz, so the fill's mass raises it)
    assert filled["amplitude"].to_numpy() == pytest.approx(filled["amplitude"].iloc[0], rel=2e-3)
    reduction = pd.read_csv(tmp_path / "results" / "summary" / "forced_amplitude_reduction.csv")
    assert set(reduction["engine"]) == {"reference", "liggghts", "yade"}
    assert drawn_png(tmp_path / "results" / "report" / "forced_frequency_response.png")
