"""Rolling resistance takes its own pair's coefficient (particle-particle apart from
particle-wall), through each engine's adapter, so an adapter that swaps the two or gives
both one fails here.

The scene: one 8 mm steel sphere on the floor of a horizontally shaken box
(config/scenes/rolling_sphere.yaml) with CDT rolling resistance, mu_r = 0.01 on the wall and
0.04 between particles. The constant directional torque (LIGGGHTS `rolling_friction cdt`;
Ai et al. 2011, model A) is mu_r R* |F_n| against the relative rolling; on a sphere resting
on the floor |F_n| = m g and R* = R, so the energy it takes is

    E_roll = mu_r,pw m g R * integral |omega| dt,

|omega| read from the rotational energy, |omega| = sqrt(2 E_rot / I), I = 2/5 m R^2 (the box
does not rotate, so the relative rolling is the sphere's spin). YADE has no rolling
resistance and refuses the scene (tests/test_capabilities.py).
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENES

from damper_analysis import GRAVITY
from damper_analysis.engines import get_engine
from damper_analysis.model.scene import load_scene

MU_R = {"particle_particle": 0.04, "particle_wall": 0.01}
RADIUS = 0.004  # m, the scene's sphere
# The release is a velocity jump of the box; the sphere slips until it rolls (~2.8 ms). The
# engines start that slip ~58 us apart (the reference's spin leads LIGGGHTS' by that time
# throughout the slip, with equal friction forces), and both reach the same rolling state:
# from 5 ms on they agree to 1e-8 without rolling resistance. Compared from there.
AFTER_RELEASE = 0.005  # s


def rolling_run(engine: str, tmp_path, mu_r: dict):
    over = {"contact": {"rolling_friction": mu_r}, "effects": {"rolling_resistance": True}}
    scene = load_scene(SCENES / "rolling_sphere.yaml", over)
    return scene, get_engine(engine).run(scene, tmp_path / engine).table


@pytest.mark.engine
def test_the_wall_rolling_torque_takes_the_wall_coefficient(tmp_path):
    """Reference: the tallied rolling dissipation is mu_r,pw m g R * integral |omega| dt
    (measured to 1.7e-6 of it: the normal force's rocking about m g and the rows' trapezoid;
    asked 1e-4). With the pair's coefficient it would be 4x."""
    scene, t = rolling_run("reference", tmp_path, MU_R)
    m = scene.particles.total_mass
    inertia = 0.4 * m * RADIUS**2
    spin = np.sqrt(2 * t["e_part_rot"].to_numpy() / inertia)
    expected = MU_R["particle_wall"] * m * GRAVITY * RADIUS * np.trapezoid(spin, t["t"].to_numpy())
    assert expected > 0
    assert t["e_diss_rolling"].iloc[-1] == pytest.approx(expected, rel=1e-4)
    assert t["e_diss_pp"].abs().max() == 0.0  # one sphere: no pair contact


@pytest.mark.engine
@pytest.mark.requires_engine("liggghts")
def test_liggghts_rolls_as_the_reference_with_coefficients_apart(tmp_path):
    """LIGGGHTS through its adapter: the same spin as the reference once the release slip is
    over (measured 8.7e-6 of the largest rotational energy; asked 1e-4), while the run with
    the two coefficients swapped is 0.041 away (asked > 0.02); and its deck lists the pair's coefficient for
    the particle type pair and the wall's for the others."""
    _, ref = rolling_run("reference", tmp_path, MU_R)
    _, lig = rolling_run("liggghts", tmp_path, MU_R)
    swapped = {"particle_particle": MU_R["particle_wall"], "particle_wall": MU_R["particle_particle"]}
    _, ref_swapped = rolling_run("reference", tmp_path / "swapped", swapped)
    late = ref["t"].to_numpy() >= AFTER_RELEASE
    assert np.abs(ref["t"].to_numpy() - lig["t"].to_numpy()).max() < 1e-9  # the same rows (printed digits apart)
    rot, scale = ref["e_part_rot"].to_numpy()[late], ref["e_part_rot"].abs().max()
    assert np.abs(lig["e_part_rot"].to_numpy()[late] - rot).max() < 1e-4 * scale
    assert np.abs(ref_swapped["e_part_rot"].to_numpy()[late] - rot).max() > 0.02 * scale  # measured 0.041
    deck = (tmp_path / "liggghts" / "in.liggghts").read_text()
    pp, pw = MU_R["particle_particle"], MU_R["particle_wall"]
    assert f"coefficientRollingFriction peratomtypepair 2 {pp:g} {pw:g} {pw:g} {pw:g}" in deck
