"""Oblique impacts of a sphere on a wall and on a free identical sphere (studies/oblique.py):
the rigid-body formulas, and the real engines against them (gross sliding) and against
each other (partial slip)."""

from __future__ import annotations

import math

import pytest
from conftest import SCENES

from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene
from damper_analysis.results.paraview import read_collection, read_points
from damper_analysis.studies import oblique
from damper_analysis.studies.oblique import Impact

E = 0.9  # where the laws' friction impulse is mu times the normal impulse (config/config.yaml)
MU = 0.3
R = 0.002  # the single-drop sphere
PAIR_SPEED = 0.1  # m/s, config/config.yaml verification.oblique.pair_speed
ENGINES = [
    "reference",
    pytest.param("liggghts", marks=pytest.mark.requires_engine("liggghts")),
    pytest.param("yade", marks=pytest.mark.requires_engine("yade")),
]


def test_gross_sliding_formulas_meet_rolling_at_the_threshold():
    # At tan(theta) = 7/2 mu (1 + e) the contact point comes to rest exactly as the
    # impact ends: v_t' = omega' r (rolling), and both are 5/7 of v_t (Maw et al. 1976).
    angle = math.degrees(math.atan(3.5 * MU * (1 + E)))
    impact = Impact(angle + 1e-9, MU, 1.0)
    out = oblique.gross_sliding_rebound(impact, E, R)
    assert out.tangential_speed == pytest.approx(out.spin * R, rel=1e-9)
    assert out.tangential_speed == pytest.approx(5 / 7 * impact.tangential_speed, rel=1e-9)
    # beyond it the contact point still slides at the end: v_t' > omega' r
    far = oblique.gross_sliding_rebound(Impact(80.0, MU, 1.0), E, R)
    assert far.tangential_speed > far.spin * R
    with pytest.raises(ValueError, match="not gross sliding"):
        oblique.gross_sliding_rebound(Impact(angle - 1.0, MU, 1.0), E, R)


def test_pair_formulas_two_equal_spheres():
    # The pair's threshold is the wall's: tan(theta) = 7/2 mu (1 + e) (m* = m/2 normally,
    # m/7 tangentially); at it the contact points roll apart, v1_t' - v2_t' = 2 r omega'
    # (Foerster et al. 1994); momentum v1_t' + v2_t' = v_t; the tangential impulse is half
    # the wall's, as the normal one is.
    angle = math.degrees(math.atan(3.5 * MU * (1 + E)))
    pair = Impact(angle + 1e-9, MU, 1.0, "sphere")
    out = oblique.gross_sliding_rebound(pair, E, R)
    assert out.target_tangential_speed is not None
    assert out.tangential_speed - out.target_tangential_speed == pytest.approx(2 * R * out.spin, rel=1e-9)
    assert out.tangential_speed + out.target_tangential_speed == pytest.approx(pair.tangential_speed, rel=1e-12)
    wall = oblique.gross_sliding_rebound(Impact(angle + 1e-9, MU, 1.0), E, R)
    assert out.spin == pytest.approx(wall.spin / 2, rel=1e-12)
    assert oblique.is_gross_sliding(pair, E) and not oblique.is_gross_sliding(Impact(angle - 1, MU, 1.0, "sphere"), E)
    assert pair.name == f"s{angle + 1e-9:g}f{MU:g}" and pair.frictionless.target == "sphere"
    with pytest.raises(ValueError, match="target 'floor': allowed are wall, sphere"):
        Impact(30.0, MU, 1.0, "floor")


def rebound(engine: str, impact: Impact, friction: dict | None = None) -> oblique.Rebound:
    """The rebound of `impact` on `engine`; `friction` ({particle_particle, particle_wall})
    replaces the scene's friction coefficients of the run with friction."""

    def run(i: Impact, name: str):
        over = oblique.case_overrides(i, E, R)
        if friction is not None and i.friction > 0:
            over["contact"]["friction"] = friction
        scene = load_scene(SCENES / "single_drop.yaml", over)
        # on a sphere, also the particles' last state (post/, ParaView files) to check the
        # energies' reading: both spins equal and of one sense, momentum kept
        options = {"dump": True, "dump_interval": oblique.PAIR_DURATION} if i.target == "sphere" else {}
        return get_engine(engine).run(scene, run_dir / name, **options), scene

    run_dir = rebound.tmp / engine / impact.name
    trace, scene = run(impact, "friction")
    free, _ = run(impact.frictionless, "frictionless")
    (group,) = scene.particles.groups
    assert group.diameter / 2 == R
    if impact.target == "sphere":
        *_, (_, _, last) = [
            f for f in read_collection(run_dir / "friction" / "post" / "damper.pvd") if "particles" in f[2].name
        ]
        state = read_points(last)
        spin, vel = state["spin"], state["velocity"]
        assert spin[0] == pytest.approx(spin[1], rel=1e-6)  # both about -z: the same torque r x F_t
        assert vel[:, 1].sum() == pytest.approx(impact.tangential_speed, rel=1e-6)
        assert vel[:, 0].sum() == pytest.approx(impact.normal_speed, rel=1e-6)
    return oblique.rebound(trace, free, group.mean_mass, R, impact)


@pytest.fixture(autouse=True)
def _tmp(tmp_path):
    rebound.tmp = tmp_path


@pytest.mark.engine
@pytest.mark.parametrize("engine", ENGINES)
def test_grazing_impact_follows_the_gross_sliding_formulas(engine):
    # 80 degrees: tan = 5.7 > 3.5 mu (1 + e) = 2.0, gross sliding throughout. Measured
    # (e = 0.9, the scene's step): spin +0.19 % (reference, LIGGGHTS), v_t' -0.02 %; asked 1 %
    # (issue 12). At e = 0.7 the spin is +4.4 %: the unclipped law's attractive tail adds
    # friction impulse mu |F_n| where F_n < 0 (+11 % at e = 0.5; config/config.yaml).
    impact = Impact(80.0, MU, 1.0)
    got = rebound(engine, impact)
    want = oblique.gross_sliding_rebound(impact, E, R)
    assert got.tangential_speed == pytest.approx(want.tangential_speed, rel=0.01)
    assert got.spin == pytest.approx(want.spin, rel=0.01)


@pytest.mark.engine
@pytest.mark.requires_engine("liggghts")
def test_partial_slip_liggghts_agrees_with_the_reference():
    # 35 degrees: the contact sticks before the end, the rebound depends on the tangential
    # spring; LIGGGHTS' history law is the reference's (measured: equal to 1e-6), asked 2 %.
    impact = Impact(35.0, MU, 1.0)
    assert not oblique.is_gross_sliding(impact, E)
    ref, lig = rebound("reference", impact), rebound("liggghts", impact)
    assert lig.tangential_speed == pytest.approx(ref.tangential_speed, rel=0.02)
    assert lig.spin == pytest.approx(ref.spin, rel=0.02)


@pytest.mark.engine
@pytest.mark.parametrize("engine", ENGINES)
def test_grazing_pair_impact_follows_the_gross_sliding_formulas(engine):
    # A sphere grazing a free identical one at 80 degrees and 0.1 m/s: gross sliding. Measured
    # (e = 0.9, the scene's step): reference and LIGGGHTS +0.03 % (target's v_t'), +0.02 %
    # (spin), YADE -0.19 %, -0.19 %; asked 1 % (issue 12).
    impact = Impact(80.0, MU, PAIR_SPEED, "sphere")
    got = rebound(engine, impact)
    want = oblique.gross_sliding_rebound(impact, E, R)
    assert got.tangential_speed == pytest.approx(want.tangential_speed, rel=0.01)
    assert got.target_tangential_speed == pytest.approx(want.target_tangential_speed, rel=0.01)
    assert got.spin == pytest.approx(want.spin, rel=0.01)


@pytest.mark.engine
@pytest.mark.requires_engine("liggghts")
def test_partial_slip_pair_liggghts_agrees_with_the_reference():
    # 35 degrees on a sphere: partial slip; measured equal to 1e-11 (the same history law),
    # asked 2 %. YADE: +0.4 % (striker v_t'), -2.3 % (target v_t'), -1.7 % (spin), measured
    # and stated in its sidecar mappings.tangential_spring.
    impact = Impact(35.0, MU, PAIR_SPEED, "sphere")
    assert not oblique.is_gross_sliding(impact, E)
    ref, lig = rebound("reference", impact), rebound("liggghts", impact)
    assert lig.tangential_speed == pytest.approx(ref.tangential_speed, rel=0.02)
    assert lig.target_tangential_speed == pytest.approx(ref.target_tangential_speed, rel=0.02)
    assert lig.spin == pytest.approx(ref.spin, rel=0.02)


@pytest.mark.engine
@pytest.mark.requires_engine("yade")
def test_partial_slip_pair_yade_differs_as_its_mappings_state():
    # YADE's incremental tangential spring against the history law, 35 degrees on a sphere:
    # the differences its sidecar states (mappings.tangential_spring.measured_pair: target
    # v_t' -2.3 %, spin -1.7 %, striker v_t' +0.4 %; deterministic runs). Asked within 0.3 %
    # of the stated values, so a change of YADE's tangential law shows here and the
    # statement is revised with it.
    impact = Impact(35.0, MU, PAIR_SPEED, "sphere")
    ref, yade = rebound("reference", impact), rebound("yade", impact)
    assert ref.target_tangential_speed is not None and yade.target_tangential_speed is not None
    assert yade.target_tangential_speed / ref.target_tangential_speed - 1 == pytest.approx(-0.023, abs=0.003)
    assert yade.spin / ref.spin - 1 == pytest.approx(-0.017, abs=0.003)
    assert yade.tangential_speed / ref.tangential_speed - 1 == pytest.approx(0.004, abs=0.003)


# Particle-particle and particle-wall friction apart (mu_pp = 0.15, mu_pw = 0.45): each
# impact follows the formulas of its own pair's coefficient, on every engine, so an adapter
# that swapped the two (or gave both one) fails here: the spins differ 3x.
MU_APART = {"particle_particle": 0.15, "particle_wall": 0.45}


@pytest.mark.engine
@pytest.mark.parametrize("engine", ENGINES)
def test_wall_and_pair_impacts_each_take_their_own_friction(engine):
    """Grazing at 80 degrees on the wall (mu_pw) and on a free sphere (mu_pp): both gross
    sliding (tan 80 = 5.7 > 3.5 mu (1 + e) = 3.0 and 1.0). Asked 1 %, as the single-mu
    tests above (measured there 0.02-0.19 %); the swapped coefficient is 3x off."""
    wall = Impact(80.0, MU_APART["particle_wall"], 1.0)
    pair = Impact(80.0, MU_APART["particle_particle"], PAIR_SPEED, "sphere")
    for impact in (wall, pair):
        assert oblique.is_gross_sliding(impact, E)
        got = rebound(engine, impact, friction=MU_APART)
        want = oblique.gross_sliding_rebound(impact, E, R)
        assert got.spin == pytest.approx(want.spin, rel=0.01), impact.target
        assert got.tangential_speed == pytest.approx(want.tangential_speed, rel=0.01), impact.target
