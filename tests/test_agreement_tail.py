"""Engine agreement past the knee: a small damper followed to the decay threshold.

tests/test_agreement.py compares the engines on 40 spheres up to 80 % of the release
amplitude, before the knee. This one follows a small damper through its impact phase, the
knee and the tail, to the config's threshold (config/metrics.yaml decay_threshold, 5 % of
the release amplitude), where the paper's measure is read.

The scene: the baseline's steel 4 mm spheres (e = 0.7, mu = 0.3, gravity), 10 of them in a
short cavity (16 x 12 x 12 mm), on a light, fast box (20 g on 178 N/m: 15 Hz; C = 0.2 N s/m)
released from 3 mm. Its peak acceleration is then 2.7 g, so the fill is thrown; the knee,
where it falls below g, comes at 1.1 mm (37 %), and the threshold's 0.15 mm lies in the
tail (0.14 g), where the fill rides and slides. The project's default numerics (E x 0.1 at
0.2 of the critical step), 20 ms of settling, 0.6 s of decay. The fill takes 43 % of the
dissipation (reference, seeds 1-12: collisions 24 %, friction 20 %; the damper the rest).

Measured on seeds 1-12 (reference and LIGGGHTS, n = 12 each): the decay time 0.435 s
(seed SD 3.5 % of the mean; 0.40-0.46 s over both), the energy in 3 periods 7.95e-4 J
(seed SD 0.93 %). (The envelope fit's knee is no help here: not found on 5 of 24 runs,
after the crossing on 2; the knee is the scene's, by its layout above.) After the first impacts the runs are chaotic: the same seed on two engines is no closer
than two seeds, and the paired difference LIGGGHTS - reference has a per-seed SD of 5.6 %
(decay time) and 0.94 % (energy) of the reference's mean, with means -0.17 % and +0.13 %.

Asserted on seeds 1-4 (~1.5 CPU s on the reference, ~10 on LIGGGHTS), each measure:
- the mean paired difference lies within K = 4 standard errors of that measured spread,
  K sigma_d / sqrt(4): 11 % on the decay time, 1.9 % on the energy. Why 4: sigma_d is
  itself measured on 12 seeds (its 95 % upper bound is 1.55 sigma_d, at which 4 standard
  errors are still 2.6 of the true ones, 1 % two-sided). What it cannot see, measured on
  the reference over seeds 1-8 against seeds 1-8 above: a restitution of 0.6 for 0.7
  (decay time +2.3 %, energy -0.4 %), on the walls alone (+2.3 %, -0.1 %), a wall friction
  of 0.2 for 0.3 (decay time -5 %, 2 seeds): this chaotic scene resolves only what moves
  the tail by more than its spread; the contact laws are the closed-form tests' (e.g.
  tests/test_reference_contact.py, tests/test_oblique.py). Against the mutations of
  tests/mutation/run_mutations.py it fails on LIGGGHTS' box force with the wrong sign (the
  fill no longer damps: no decay) and on its damper's dissipation left out (the energy),
  not on its wall's Young's modulus doubled nor its restitution mapped for YADE's law;
- the pipeline's own rule on the same runs (studies.crosscheck.engine_agreement, the config's
  margins: 1.5 % on the energy, 5 % on the decay time): LIGGGHTS does not differ.
YADE is left out: 8.6-10.4 CPU s per run here (seed 1: decay time 0.451 s, +3.9 % of the
reference's, inside the spread), four times the other two together.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from conftest import SCENES

from damper_analysis.results.metrics import default_threshold
from damper_analysis.runner import case_metrics, run_scene
from damper_analysis.studies.aggregate import run_row
from damper_analysis.studies.crosscheck import engine_agreement
from damper_analysis.studies.tables import case_scene

pytestmark = [pytest.mark.engine, pytest.mark.requires_engine("liggghts")]

SEEDS = (1, 2, 3, 4)
ENGINES = ("reference", "liggghts")
OVERRIDES = {
    "particles.count": 10,
    "container.inner_size": [0.016, 0.012, 0.012],
    "container.mass": 0.02,
    "container.stiffness": 178.0,
    "container.damper": 0.2,
    "container.excitation.initial_displacement": 0.003,
    "stiffness_scale": 0.1,
    "numerics.timestep_fraction": 0.2,
    "numerics.settling_time": 0.02,
    "numerics.duration": 0.6,
}
# The per-seed SD of the paired difference LIGGGHTS - reference, as a fraction of the
# reference's mean, measured on seeds 1-12 (module docstring); K standard errors of it.
SIGMA_D = {"decay_time": 0.056, "e_diss_3periods": 0.0094}
K = 4.0
# The config's margins (config/config.yaml crosscheck.margins).
MARGIN = {"decay_time": 0.05, "e_diss_3periods": 0.015}


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> pd.DataFrame:
    """One row per engine x seed: the pipeline's flattened metrics (studies.aggregate.run_row)
    at the config's threshold and measure."""
    work = tmp_path_factory.mktemp("agreement_tail")
    rows = []
    for engine in ENGINES:
        for seed in SEEDS:
            scene = case_scene(SCENES / "baseline.yaml", {**OVERRIDES, "particles.seed": seed})
            trace, _ = run_scene(scene, engine, work / f"{engine}_seed{seed}")
            m = case_metrics(scene, trace)
            rows.append(run_row(m, scene, meta=trace.meta, study="tail", case="short10", engine=engine, seed=seed))
    return pd.DataFrame(rows)


def test_every_run_decays_past_the_knee_to_the_threshold(runs):
    assert default_threshold() == 0.05  # the scene is laid out for it (module docstring)
    assert runs["decayed"].all(), runs[["engine", "seed", "decay_time"]].to_string()
    # read in the tail, well after the 3 periods (0.2 s) of the energy: measured 0.40-0.46 s
    assert (runs["decay_time"] > 0.3).all()
    ref = runs[runs["engine"] == "reference"]
    # the fill matters: measured 0.53-0.64 of the dissipation in the damper, 0.18-0.29 in collisions
    assert (ref["frac_damper"] < 0.75).all() and (ref["frac_collision"] > 0.1).all()


@pytest.mark.parametrize("measure", ["decay_time", "e_diss_3periods"])
def test_liggghts_is_the_reference_within_the_measured_seed_spread(runs, measure):
    ref = runs[runs["engine"] == "reference"].set_index("seed")[measure]
    lig = runs[runs["engine"] == "liggghts"].set_index("seed")[measure]
    d = (lig - ref) / ref.mean()
    bound = K * SIGMA_D[measure] / math.sqrt(len(d))
    assert len(d) == len(SEEDS) and np.isfinite(d).all()
    assert abs(d.mean()) < bound, f"{measure}: {100 * d.mean():+.2f} % beyond +-{100 * bound:.2f} %"


@pytest.mark.parametrize("measure", ["decay_time", "e_diss_3periods"])
def test_the_pipelines_rule_finds_no_difference(runs, measure):
    r = engine_agreement(runs, "reference", {measure: MARGIN[measure]}).set_index("engine").loc["liggghts"]
    assert r["interval_kind"] == "paired t-CI" and r["n"] == str(len(SEEDS)), r.to_string()
    # no censored seed on either side (a note would say so); only how many seeds would settle it
    assert r["note"] == "" or r["note"].startswith("settled by"), r.to_string()
    assert r["verdict"] != "differs", f"{measure}: {r['interval']} beyond +-{100 * r['margin']:g} %"
