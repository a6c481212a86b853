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


SLIDING_ENGINES = [
    "reference",
    pytest.param("liggghts", marks=[pytest.mark.requires_engine("liggghts"), pytest.mark.engine]),
]


def sliding_scene(law: str, gamma_s: float | None, duration: float) -> dict:
    data = sphere_scene(law, gamma_s, duration=duration)
    data["particles"]["velocities"] = [[V0, 0.0, 0.0]]
    data["numerics"]["output_interval"] = 2e-4
    return data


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
    if engine == "liggghts":
        assert "no_history" in trace.meta["mappings"]["tangential"]


def test_eq_4_with_a_large_gamma_s_slides_as_eq_2(tmp_path):
    """gamma_s 1e4 N s m^-3/2: the branch speed is ~1 mm/s, so the slide is Coulomb."""
    table = get_engine("reference").run(scene_from_dict(sliding_scene("viscous_coulomb", 1e4, 0.02)), tmp_path).table
    t, v, _ = speeds(table)
    t_roll = 2 * V0 / (7 * MU * 9.81)
    sliding = (t > 1e-3) & (t < 0.8 * t_roll)
    assert np.polyfit(t[sliding], v[sliding], 1)[0] == pytest.approx(-MU * 9.81, rel=3e-5)  # measured 2.4e-6
    assert v[t > 1.2 * t_roll] == pytest.approx(5 / 7 * V0, rel=2e-4)  # measured 8e-7


def test_a_slow_slide_decays_at_the_rate_of_eq_4(tmp_path):
    """Below the branch speed mu m g / (gamma_s sqrt(delta)) the slip decays as
    exp(-lambda t), lambda = 7/2 gamma_s sqrt(delta) / m (contact_law.slip_rate), and the
    sphere ends rolling at 5/7 v0: v(t) = v0 (1 - (1 - exp(-lambda t)) / 3.5)."""
    gamma_s = 20.0
    p = floor_pair()
    delta = contact_law.static_overlap(p, p.m * 9.81)
    assert contact_law.branch_speed(MU, p.m * 9.81, gamma_s, delta) > 3 * V0  # viscous throughout
    lam = contact_law.slip_rate(p, gamma_s, delta)
    table = (
        get_engine("reference").run(scene_from_dict(sliding_scene("viscous_coulomb", gamma_s, 0.08)), tmp_path).table
    )
    t, v, w = speeds(table)
    slip = v - w * R
    keep = (t > 2e-3) & (t < 0.07)
    rate = -np.polyfit(t[keep], np.log(slip[keep]), 1)[0]
    # measured 4e-6 and 2.4e-5 off (the overlap rings down to the static one in ~1e-4 s)
    assert rate == pytest.approx(lam, rel=5e-5)
    assert v[-1] == pytest.approx(V0 * (1 - (1 - math.exp(-lam * t[-1])) / 3.5), rel=3e-4)
    # nothing of this slide is Coulomb: it is booked in the viscous branch (measured 2e-5)
    assert table["e_diss_friction"].iloc[-1] < 1e-3 * table["e_diss_tangential"].iloc[-1]


@pytest.mark.slow
def test_a_loaded_contact_creeps_and_never_sticks(tmp_path):
    """On the floor of a box shaken as A sin(Omega t) the slip obeys ds/dt = -a_box - lambda s:
    it never stops, and in the steady state it creeps with the amplitude
    A Omega^2 / sqrt(lambda^2 + Omega^2), the contact dissipating pi gamma_s sqrt(delta) |s|^2 / Omega
    per cycle (the sustained-load analogue of a resting sphere creeping down a slope at
    contact_law.creep_speed). Under Hertz-Mindlin the sphere sticks and rolls with the box."""
    gamma_s, amplitude, freq = 20.0, 1e-3, 5.0
    omega = 2 * math.pi * freq
    p = floor_pair()
    delta = contact_law.static_overlap(p, p.m * 9.81)
    lam = contact_law.slip_rate(p, gamma_s, delta)
    s_amp = amplitude * omega**2 / math.hypot(lam, omega)
    c = gamma_s * math.sqrt(delta)
    assert c * s_amp < 0.5 * MU * p.m * 9.81  # the creep stays in the viscous branch
    per_cycle = math.pi * c * s_amp**2 / omega
    shake = {"kind": "harmonic", "amplitude": amplitude, "frequency": freq}
    cycles = {}
    for law, g in (("viscous_coulomb", gamma_s), ("mindlin", None)):
        data = sphere_scene(law, g, duration=0.6, excitation=shake)
        table = get_engine("reference").run(scene_from_dict(data), tmp_path / law).table
        t, e = table["t"].to_numpy(), table["e_diss_total"].to_numpy()
        start = int(np.argmin(np.abs(t - 0.2)))  # 0.2 s = 4 slip decay times: the transient is gone
        cycles[law] = (e[-1] - e[start]) / 2  # the last 2 whole cycles, J per cycle
    assert cycles["viscous_coulomb"] == pytest.approx(per_cycle, rel=1e-3)  # measured 6.5e-5 off
    assert abs(cycles["mindlin"]) < 1e-4 * per_cycle  # measured 3.5e-11


@pytest.mark.slow
@pytest.mark.parametrize("law, gamma_s", [("coulomb", None), ("viscous_coulomb", 5.0), ("viscous_coulomb", 1e3)])
def test_damper_energy_tallies_close_under_each_law(law, gamma_s):
    from dataclasses import replace

    from damper_analysis.results.trace import STORED
    from reference_solver import simulate
    from reference_solver.scenes import baseline_free_decay

    p = replace(
        baseline_free_decay(30), duration=0.03, tangential=law, tangential_damping_pp=gamma_s,
        tangential_damping_pw=gamma_s,
    )  # fmt: skip
    c = {k: np.asarray(v) for k, v in simulate(p, progress=None).columns.items()}
    e_mech = sum(c[k] for k in STORED if k in c)
    residual = e_mech + c["e_diss_total"] - e_mech[0]
    # the Hertz-Mindlin baseline closes to ~1e-5 of E(0) at this step (reference_solver/README.md)
    assert np.max(np.abs(residual)) < 1e-4 * e_mech[0]
    assert c["e_diss_friction"][-1] > 0
    assert "e_diss_history" not in c  # no spring, no history
    assert ("e_diss_tangential" in c) == (law == "viscous_coulomb")
