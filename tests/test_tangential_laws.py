"""The tangential laws without a spring (the paper's eq. 4 `viscous_coulomb` and eq. 2
`coulomb`, model.scene TANGENTIAL_LAWS): the scene option's validation, an engine without
the law refusing it before anything is written, and the closed forms on every engine that
has the law, through the standard trace: one steel 4 mm sphere sliding on the floor of a
box, read from its kinetic and rotational energies (v = sqrt(2 E_kin / m),
omega = sqrt(2 E_rot / I)). A sphere sliding without spin decelerates at mu g until it
rolls, at t = 2 v0 / (7 mu g), with v = omega r = 5/7 v0 (the slip falls at 7/2 mu g)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from damper_analysis.engines import get_engine
from damper_analysis.engines.base import EngineError
from damper_analysis.model import contact_law
from damper_analysis.model.scene import SceneError, scene_from_dict

MU = 0.3
G = 9.81
R = 0.002
V0 = 0.1  # m/s
STEEL = "steel_45Mn2"


def sphere_scene(law: str, gamma_s: float | None, *, duration: float, excitation: dict | None = None) -> dict:
    contact: dict = {
        "restitution": {"particle_particle": 0.7, "particle_wall": 0.7},
        "friction": {"particle_particle": MU, "particle_wall": MU},
        "tangential": law,
    }
    if gamma_s is not None:
        contact["tangential_damping"] = {"particle_particle": gamma_s, "particle_wall": gamma_s}
    moving = excitation is not None
    return {
        "name": f"slide_{law}",
        "container": {
            "inner_size": [0.1, 0.02, 0.02],
            "wall_material": STEEL,
            "excitation": excitation or {"kind": "fixed"},
        },
        "particles": {
            "material": STEEL,
            "diameter": 2 * R,
            "positions": [[0.0, 0.0, R]],
            "velocities": [[0.0 if moving else V0, 0.0, 0.0]],
        },
        "contact": contact,
        "effects": {"gravity": True, "friction": True},
        "numerics": {"timestep_fraction": 0.1, "duration": duration, "output_interval": 2e-4},
    }


def floor_pair():
    from damper_analysis.model.materials import library

    steel = library()[STEEL]
    return contact_law.pair("pw", steel, R, steel)


def run(engine: str, data: dict, tmp_path):
    scene = scene_from_dict(data)
    trace = get_engine(engine).run(scene, tmp_path / engine / data["name"])
    return trace.table


def speeds(table):
    p = floor_pair()
    m = p.m
    inertia = 0.4 * m * R * R
    v = np.sqrt(2 * table["e_part_kin"].to_numpy() / m)
    w = np.sqrt(2 * table["e_part_rot"].to_numpy() / inertia)
    return table["t"].to_numpy(), v, w


@pytest.mark.parametrize(
    "contact, fragment",
    [
        ({"tangential": "viscous_coulomb"}, r"needs contact\.tangential_damping"),
        (
            {"tangential": "coulomb", "tangential_damping": {"particle_particle": 1.0, "particle_wall": 1.0}},
            "belongs to 'viscous_coulomb'",
        ),
        ({"tangential": "stick"}, "tangential"),
        (
            {"tangential": "viscous_coulomb", "tangential_damping": {"particle_particle": -1.0, "particle_wall": 1.0}},
            "greater than 0",
        ),
    ],
)
def test_a_bad_tangential_law_is_refused_naming_the_field(contact, fragment):
    data = sphere_scene("mindlin", None, duration=0.01)
    data["contact"] = {**data["contact"], **contact}
    with pytest.raises(SceneError, match=fragment):
        scene_from_dict(data)


def test_a_friction_law_needs_friction():
    data = sphere_scene("coulomb", None, duration=0.01)
    data["effects"]["friction"] = False
    del data["contact"]["friction"]
    with pytest.raises(SceneError, match=r"needs effects\.friction"):
        scene_from_dict(data)


def test_the_default_law_keeps_the_scene_hash():
    data = sphere_scene("mindlin", None, duration=0.01)
    explicit = scene_from_dict(data)
    del data["contact"]["tangential"]
    assert scene_from_dict(data).digest() == explicit.digest()
    assert scene_from_dict(sphere_scene("coulomb", None, duration=0.01)).digest() != explicit.digest()


@pytest.mark.parametrize(
    "engine, law, gamma_s, why",
    [
        ("reference", "coulomb", None, "not built yet"),
        ("liggghts", "viscous_coulomb", 60.0, "gamma_t"),
        ("yade", "coulomb", None, "no contact law without a tangential spring"),
        ("yade", "viscous_coulomb", 60.0, "no contact law without a tangential spring"),
    ],
)
def test_an_engine_without_the_law_refuses_it_before_writing(engine, law, gamma_s, why, tmp_path):
    scene = scene_from_dict(sphere_scene(law, gamma_s, duration=0.01))
    with pytest.raises(EngineError, match=f"contact.tangential '{law}'.*{why}"):
        get_engine(engine).run(scene, tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_softening_keeps_the_viscous_coefficient_of_a_loaded_contact():
    from damper_analysis.model.materials import library
    from damper_analysis.model.softening import softened

    scene = scene_from_dict(sphere_scene("viscous_coulomb", 20.0, duration=0.01))
    soft = softened(scene, 0.1)
    p = floor_pair()
    q = contact_law.pair("pw", soft.particles.groups[0].material, R, soft.container.wall_material)
    weight = p.m * 9.81
    c = 20.0 * math.sqrt(contact_law.static_overlap(p, weight))
    gamma = soft.contact.tangential_damping.particle_wall
    assert gamma * math.sqrt(contact_law.static_overlap(q, weight)) == pytest.approx(c, rel=1e-12)
    assert library()[STEEL].E == scene.container.wall_material.E  # the scene itself is unchanged


SLIDING_ENGINES = [pytest.param("liggghts", marks=pytest.mark.requires_engine("liggghts"))]


def sliding_scene(law: str, gamma_s: float | None, duration: float) -> dict:
    data = sphere_scene(law, gamma_s, duration=duration)
    data["particles"]["velocities"] = [[V0, 0.0, 0.0]]
    data["numerics"]["output_interval"] = 2e-4
    return data


@pytest.mark.engine
@pytest.mark.parametrize("engine", SLIDING_ENGINES)
def test_a_sliding_sphere_decelerates_at_mu_g_until_it_rolls(engine, tmp_path):
    trace = get_engine(engine).run(scene_from_dict(sliding_scene("coulomb", None, 0.02)), tmp_path / engine)
    t, v, w = speeds(trace.table)
    t_roll = 2 * V0 / (7 * MU * 9.81)
    sliding = (t > 1e-3) & (t < 0.8 * t_roll)  # after the first contact's ring-down (~1e-5 s)
    slope = np.polyfit(t[sliding], v[sliding], 1)[0]
    # reference (its own test): 2.4e-6 off; LIGGGHTS' no_history is eq. 2 above its branch
    # speed (0.3 mm/s here, trace.json mappings), so the slide is eq. 2's
    assert slope == pytest.approx(-MU * 9.81, rel=3e-5)
    rolling = t > 1.2 * t_roll
    assert v[rolling] == pytest.approx(5 / 7 * V0, rel=2e-4)
    assert w[rolling] * R == pytest.approx(5 / 7 * V0, rel=2e-4)
    assert "no_history" in trace.meta["mappings"]["tangential"]
