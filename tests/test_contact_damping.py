"""Contact damping as the paper writes it (contact.damping_constant): the closed-form
restitution of f_n = k_n delta^1.5 + c_n delta^0.25 d(delta)/dt, the refusals, softening,
and real binary collisions on every engine.

The engine test runs one scene per material x size: two equal spheres collide head-on
(the particle-particle contact), then a third hits the floor (the particle-wall contact);
no gravity, no friction, a held box. The kinetic energy between and after the impacts
gives each contact's achieved restitution, which must be the closed form's within 0.005.
"""

from __future__ import annotations

import math
import shutil

import pytest

from damper_analysis.engines import get_engine
from damper_analysis.model.contact_damping import (
    NO_REBOUND,
    damping_constant_for,
    reduced_damping,
    restitution_of,
)
from damper_analysis.model.contact_law import hertz_constant, pair
from damper_analysis.model.materials import library
from damper_analysis.model.scene import SceneError, scene_from_dict
from damper_analysis.model.softening import softened
from reference_solver import restitution as R

STEEL = library()["steel_45Mn2"]
# anchored so that two steel 4 mm spheres rebound at 0.7 (one of the hypothesis sets)
C_N = damping_constant_for(0.7, pair("pp", STEEL, 0.002, STEEL, 0.002))
SPEED = 0.5  # m/s of each sphere: well inside the Hertz range, no plasticity questions


def collision_scene(material: str, diameter: float, c_n: float = C_N, **contact) -> dict:
    """Spheres A, B head-on at the box's mid-height (relative speed 2 v, meeting after
    ~1.2 ms), sphere C towards the floor (impact at ~5 ms, after A and B parted); the
    box is large enough that nothing else is touched in the 12 ms run."""
    d = diameter
    size = [15 * d, 8 * d, 8 * d]
    z = 4 * d
    gap = 0.6e-3
    return {
        "name": f"binary_{material}_{d * 1e3:g}mm",
        "container": {"inner_size": size, "wall_material": "steel_45Mn2", "excitation": {"kind": "fixed"}},
        "particles": {
            "material": material,
            "diameter": d,
            "positions": [[-d / 2 - gap / 2, -2 * d, z], [d / 2 + gap / 2, -2 * d, z], [3 * d, 2 * d, d / 2 + 2.5e-3]],
            "velocities": [[SPEED, 0, 0], [-SPEED, 0, 0], [0, 0, -SPEED]],
        },
        "contact": {"damping_constant": c_n, **contact},
        "effects": {"gravity": False, "friction": False},
        "numerics": {"timestep_fraction": 0.02, "duration": 0.012, "output_interval": 5e-5},
    }


# -- closed form ----------------------------------------------------------------------------


@pytest.mark.parametrize("c", [0.05, 0.3, 0.8, 1.5, 2.1])
def test_closed_form_is_the_integrated_collision(c):
    """e = exp(-pi c / sqrt(5 - c^2)) (Antypov & Elliott 2011) against the RK4 integration
    of x'' = -x^1.5 - c x^0.25 x' in reference_solver.restitution, accurate to ~1e-7
    (its step-halving test); tolerance 1e-6."""
    integrated = R._rebound(c, False, 2e-5)[0]
    assert restitution_of(c) == pytest.approx(integrated, abs=1e-6)


def test_restitution_depends_on_material_and_size_through_m_and_k_only():
    """c = c_n / sqrt(m* k_n): a pair with 4 x the mass and k_n / 4 has the same c."""
    p = pair("pp", STEEL, 0.002, STEEL, 0.002)
    c = reduced_damping(C_N, p)
    assert c == pytest.approx(C_N / math.sqrt(p.m * hertz_constant(p)))
    assert restitution_of(c) == pytest.approx(0.7, abs=1e-12)
    # the paper's own k_n for two equal spheres, sqrt(2R) E / (3 (1 - nu^2)) (eq. 3)
    assert hertz_constant(p) == pytest.approx(math.sqrt(2 * 0.002) * STEEL.E / (3 * (1 - STEEL.nu**2)), rel=1e-12)
    # larger spheres of the same material rebound better (c ~ r^-7/4)
    assert reduced_damping(C_N, pair("pp", STEEL, 0.004, STEEL, 0.004)) == pytest.approx(c / 2**1.75, rel=1e-12)


def test_a_damping_constant_beyond_the_no_rebound_limit_is_refused_with_numbers():
    """Resin (E 2.4 GPa, 1200 kg/m^3) at the steel-anchored constant: c ~ 5.7 > sqrt(5)."""
    with pytest.raises(SceneError) as err:
        scene_from_dict(collision_scene("polyacrylic_resin", 0.004))
    text = str(err.value)
    assert "no-rebound" in text and "sqrt(5) = 2.2361" in text and "5.7" in text and "largest damping constant" in text


def test_only_a_one_material_one_size_fill_takes_a_damping_constant():
    data = collision_scene("steel_45Mn2", 0.004)
    del data["particles"]["diameter"]
    data["particles"]["size_distribution"] = {"min": 0.0035, "max": 0.0045}
    with pytest.raises(SceneError, match="one material and one diameter"):
        scene_from_dict(data)
    data = collision_scene("steel_45Mn2", 0.004)
    data["contact"]["restitution"] = {"particle_particle": 0.7, "particle_wall": 0.7}
    with pytest.raises(SceneError, match="exactly one of restitution or damping_constant"):
        scene_from_dict(data)


def test_softening_keeps_the_restitution_of_the_real_moduli():
    scene = scene_from_dict(collision_scene("lead", 0.004))
    real = scene.damping_restitution()
    soft = softened(scene, 0.1)
    assert soft.contact.damping_constant is None
    assert soft.contact.restitution.particle_particle == pytest.approx(real["particle_particle"], abs=1e-15)
    assert soft.contact.restitution.particle_wall == pytest.approx(real["particle_wall"], abs=1e-15)
    assert "unsoftened moduli" in soft.assumptions["contact.restitution"]
    # the softened k_n would have given a different (higher-damped) restitution
    p = pair("pp", soft.particles.groups[0].material, 0.002, soft.particles.groups[0].material, 0.002)
    assert restitution_of(reduced_damping(C_N, p)) < real["particle_particle"] - 0.05


# -- binary collisions on every engine -------------------------------------------------------

ENGINES = ["reference", "liggghts", "yade"]
INSTALLED = {
    "reference": True,
    "liggghts": shutil.which("liggghts") is not None,
    "yade": shutil.which("yade") is not None,
}


def achieved(trace, scene) -> tuple[float, float]:
    """(e_pp, e_pw) from the kinetic energy: before (3 spheres at v), between the two
    impacts, and after. The pair loses (1 - e_pp^2) m v^2 (m* = m/2, relative speed 2v),
    sphere C (1 - e_pw^2) m v^2 / 2. No gravity and no friction: free flight keeps the
    kinetic energy exactly, and no sphere spins."""
    g = scene.particles.groups[0]
    m = g.material.density * math.pi / 6 * g.diameter**3
    tab = trace.table
    ke = tab["e_part_kin"].to_numpy()
    t = tab["t"].to_numpy()
    between = ke[(t > 3.5e-3) & (t < 4.5e-3)].mean()  # the pair parted, C not yet down
    after = ke[t > 9e-3].mean()
    e_pp = math.sqrt(1 - (ke[0] - between) / (m * SPEED**2))
    e_pw = math.sqrt(1 - (between - after) / (0.5 * m * SPEED**2))
    return e_pp, e_pw


@pytest.mark.engine
@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize(
    ("material", "diameter"), [("steel_45Mn2", 0.004), ("steel_45Mn2", 0.008), ("lead", 0.004), ("lead", 0.008)]
)
def test_binary_collisions_achieve_the_closed_form_restitution(tmp_path, engine, material, diameter):
    """Tolerance 0.005 (issue 11). Each contact is resolved by ~110 steps (timestep
    fraction 0.02); measured errors <= 0.001 on every engine (the reference and LIGGGHTS
    agree to 1e-5: the same law and integrator; the residual is time stepping at the
    start and end of a strongly damped contact, -0.0007 at fraction 0.0125 and -0.0001
    at 0.003 for lead 4 mm)."""
    if not INSTALLED[engine]:
        pytest.skip(f"{engine} is not installed")
    scene = scene_from_dict(collision_scene(material, diameter))
    expected = scene.damping_restitution()
    assert 0.3 < expected["particle_particle"] < expected["particle_wall"] < 0.96
    trace = get_engine(engine).run(scene, tmp_path)
    e_pp, e_pw = achieved(trace, scene)
    assert e_pp == pytest.approx(expected["particle_particle"], abs=0.005)
    assert e_pw == pytest.approx(expected["particle_wall"], abs=0.005)
    assert trace.meta["mappings"]["contact_damping"]["damping_constant"] == pytest.approx(C_N)
    assert NO_REBOUND > reduced_damping(
        C_N,
        pair("pp", scene.particles.groups[0].material, diameter / 2, scene.particles.groups[0].material, diameter / 2),
    )
