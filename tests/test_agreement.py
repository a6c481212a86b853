"""Engine agreement on a multi-sphere damper over several packing seeds (project issue 17).

The scene: the baseline damper (0.1 kg box on 400 N/m, 10 Hz, released from 5 mm, steel
walls, the paper's steel 4 mm spheres, e = 0.7, mu = 0.3, gravity, C = 0.06 N s/m) with 40
spheres, where all three mechanisms matter (reference: collision 38 %, friction 45 %, box
damper 18 % of the dissipation); the project's default numerics (E x 0.1 at 0.2 of the
critical step, README "What accuracy costs"); 20 ms of settling (the lattice starts at the
floor) and 0.25 s of free decay, 2.5 box periods. Seeds 1-4 on every engine: ~30 s of CPU.

Two yardsticks, each where it is sharp:
- Over the seeds, by the pipeline's own rule (damper_analysis.studies.crosscheck, paired by
  seed): no engine *differs* from the reference (a 95 % paired t-CI wholly beyond the margin)
  on the decay time to 80 % of the release amplitude, the energy dissipated, and for YADE
  each mechanism's share, and the interval is narrow enough for that to mean something. On 4
  seeds equivalence itself is shown only where the spread is small (YADE's decay time: 90 %
  paired t-CI [-3.6, +3.9] %, measured); elsewhere the runs are inconclusive, not different.
- Seed by seed, while the runs are not yet chaotic: the same packing under the same law
  gives the same trajectory on every engine until collisions amplify round-off (here after
  ~0.1 s). Over the first half period (the fill's first throw against a wall) the
  cumulative dissipation is compared row by row, at 10x the measured difference: this is
  the independent check of LIGGGHTS' contact dissipation, which its adapter closes from
  the energy balance (so the balance itself cannot test it).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from conftest import SCENES

from damper_analysis.results.trace import STORED
from damper_analysis.runner import case_metrics, run_scene
from damper_analysis.studies.aggregate import run_row
from damper_analysis.studies.crosscheck import engine_agreement
from damper_analysis.studies.stability import escaped
from damper_analysis.studies.tables import case_scene

pytestmark = [pytest.mark.engine, pytest.mark.requires_engine("liggghts", "yade")]

SEEDS = (1, 2, 3, 4)
ENGINES = ("reference", "liggghts", "yade")
OVERRIDES = {
    "particles.count": 40,
    "stiffness_scale": 0.1,
    "numerics.timestep_fraction": 0.2,
    "numerics.settling_time": 0.02,
    "numerics.duration": 0.25,
}
THRESHOLD = 0.8  # the envelope falls to 80 % at 0.11-0.14 s on every seed and engine
HALF_PERIOD = 0.05  # s: the window of the seed-by-seed comparison
# The margins: the pipeline's (config/config.yaml crosscheck.margins) for the decay time and
# the energy; a mechanism's share is held to the decay time's 5 % of itself.
MARGIN = {"decay_time": 0.05, "e_diss_total": 0.015, "frac_collision": 0.05, "frac_friction": 0.05, "frac_damper": 0.05}


@pytest.fixture(scope="module")
def ensemble(tmp_path_factory):
    """{(engine, seed): (trace, row)} for every engine and seed; row = the pipeline's
    flattened metrics (studies.aggregate.run_row) with the decay time at THRESHOLD."""
    work = tmp_path_factory.mktemp("agreement")
    out = {}
    for engine in ENGINES:
        for seed in SEEDS:
            scene = case_scene(SCENES / "baseline.yaml", {**OVERRIDES, "particles.seed": seed})
            trace, _ = run_scene(scene, engine, work / f"{engine}_seed{seed}")
            m = case_metrics(scene, trace, THRESHOLD)
            row = run_row(m, scene, meta=trace.meta, study="agreement", case="baseline40", engine=engine, seed=seed)
            out[(engine, seed)] = (trace, row)
    return out


def _judged(ensemble, value: str) -> pd.Series:
    """The crosscheck rule on one per-run value, per engine (index: engine)."""
    runs = pd.DataFrame([row for _, row in ensemble.values()])
    return engine_agreement(runs, "reference", {value: MARGIN[value]}).set_index("engine")


@pytest.mark.parametrize("value", ["decay_time", "e_diss_total"])
def test_no_engine_differs_from_the_reference_over_the_seeds(ensemble, value):
    a = _judged(ensemble, value)
    assert set(a.index) == {"liggghts", "yade"}
    for engine in ("liggghts", "yade"):
        r = a.loc[engine]
        # every seed counts: a run that did not reach the threshold would be censored
        assert r["note"] == "" or r["note"].startswith("settled by"), r.to_string()
        assert r["interval_kind"] == "paired t-CI" and r["n"] == str(len(SEEDS))
        assert r["verdict"] != "differs", f"{engine} {value}: {r['interval']} beyond +-{100 * r['margin']:g} %"
        # the rule has teeth here: the 95 % interval spans a fraction of the mean (measured 8-27 %
        # on 4 seeds), so a wrong law or tally (tens of %) would differ
        assert r["ci95_high"] - r["ci95_low"] < 0.5, r.to_string()


@pytest.mark.parametrize("share", ["frac_collision", "frac_friction", "frac_damper"])
def test_yade_dissipates_by_each_mechanism_as_the_reference_does(ensemble, share):
    """YADE tallies every mechanism itself (Law2's normDampDissip, shearDampDissip +
    frictionDissipation, the script's damper): normal damping, tangential damping plus
    Coulomb slip, and the box damper each take the reference's share of the dissipation,
    by the pipeline's rule over the seeds (none differs; LIGGGHTS does not split them)."""
    r = _judged(ensemble, share).loc["yade"]
    assert r["reference_mean"] > 0.1  # a mechanism that matters in this scene
    assert r["verdict"] != "differs", f"yade {share}: {r['interval']} beyond +-{100 * r['margin']:g} %"
    assert r["ci95_high"] - r["ci95_low"] < 0.5, r.to_string()  # measured 10-35 %: a missing tally (-100 %) differs


def _paired(ensemble, engine: str, seed: int, columns: list[str]) -> tuple[np.ndarray, np.ndarray, float]:
    """The cumulative sum of `columns` over the first half period on the engine and on the
    reference (interpolated at the engine's rows), and E0."""
    ref, _ = ensemble[("reference", seed)]
    other, _ = ensemble[(engine, seed)]
    t = other.table["t"].to_numpy()
    t = t[t <= HALF_PERIOD + 1e-12]
    tr, to = ref.table, other.table
    a = np.interp(t, tr["t"], tr[columns].sum(axis=1))
    b = np.interp(t, to["t"], to[columns].sum(axis=1))
    e0 = float(tr[[c for c in STORED if c in tr]].iloc[0].sum())
    assert t[-1] == pytest.approx(HALF_PERIOD, abs=2e-3) and len(t) > 40  # rows every ~1 ms
    return a, b, e0


@pytest.mark.parametrize("seed", SEEDS)
def test_liggghts_contact_dissipation_matches_the_reference_tallies(ensemble, seed):
    """LIGGGHTS' contact dissipation is closed from its balance (work of the walls on the
    particles minus the change of their energy); the reference tallies every contact's
    dashpots and slip itself. Same packing, same law: over the first half period the two
    cumulative curves agree to 3.1e-4 of E0 (measured, seeds 1-4; the contact dissipation
    by then is ~6 % of E0); asked: 3e-3 of E0, 10x. The damper's dissipation, integrated
    every step on both, agrees to 1.3e-5 of E0: asked 2e-4."""
    ref_c, lig_c, e0 = _paired(ensemble, "liggghts", seed, ["e_diss_total"])
    ref_d, lig_d, _ = _paired(ensemble, "liggghts", seed, ["e_diss_damper"])
    contact_ref, contact_lig = ref_c - ref_d, lig_c - lig_d
    assert contact_ref[-1] > 0.03 * e0  # the fill was thrown: contacts dissipated
    assert np.max(np.abs(contact_lig - contact_ref)) < 3e-3 * e0
    assert np.max(np.abs(lig_d - ref_d)) < 2e-4 * e0


@pytest.mark.parametrize("seed", SEEDS)
def test_yade_follows_the_reference_over_the_first_half_period(ensemble, seed):
    """The same trajectory until chaos: the box displacement over the first half period
    agrees to 0.08 % of the release amplitude (measured, seeds 1-4); asked 1 %. YADE's
    contact tallies are O(dt) (Law2 uses the velocity half a step before the kick): by the
    end of the window its normal dissipation is +1.3 to +3.2 % and its tangential + slip
    -0.7 to -2.9 % of the reference's (measured); asked 15 %, ~5x the largest (10x would
    pass a restitution mapping off by 0.05). The shares over the whole run are judged by
    the seed spread above."""
    ref, yade, x0 = ensemble[("reference", seed)][0], ensemble[("yade", seed)][0], 0.005
    t = yade.table["t"].to_numpy()
    w = t <= HALF_PERIOD + 1e-12
    x_ref = np.interp(t[w], ref.table["t"], ref.table["box_x"])
    assert np.max(np.abs(yade.table["box_x"].to_numpy()[w] - x_ref)) < 0.01 * x0
    for columns in (["e_diss_normal"], ["e_diss_tangential", "e_diss_friction"]):
        a, b, e0 = _paired(ensemble, "yade", seed, columns)
        assert a[-1] > 0.02 * e0, columns
        assert abs(b[-1] - a[-1]) < 0.15 * a[-1], (columns, b[-1] / a[-1] - 1)


def test_the_runs_are_what_the_comparison_needs(ensemble):
    # every run started from the same energy (same packing, same box) and kept its contacts
    # inside the container; the reference and YADE tally every mechanism, LIGGGHTS none
    e0 = {k: float(tr.mechanical_energy()[0]) for k, (tr, _) in ensemble.items()}
    for seed in SEEDS:
        assert e0[("liggghts", seed)] == pytest.approx(e0[("reference", seed)], rel=1e-6)
        # (YADE's stored energies use velocities half a step behind: 7e-7 measured)
        assert e0[("yade", seed)] == pytest.approx(e0[("reference", seed)], rel=1e-5)
    for (engine, _), (trace, row) in ensemble.items():
        assert escaped(trace) == 0
        assert math.isfinite(row["decay_time"]), engine
        assert trace.has("e_diss_normal") == (engine != "liggghts")
