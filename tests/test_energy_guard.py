"""The energy-growth guard (engines.base.energy_growth): a stable run never trips it,
wherever its output rows fall, and a blow-up still does.

The false alarm it had: one elastic sphere hitting a wall, rows written every step so
that several fall inside the 12 us contact. Sampled there, the stored energy exceeds E(0)
in a stable run, by velocity Verlet's O(dt^2) energy error (LIGGGHTS and the reference:
+2.4 % at 0.25 of the critical step) or by YADE's velocities half a step behind its
positions (+17 % at 0.2), while after the contact the sphere leaves with its energy to
0.7 %. The guard now tests the energy outside the contacts (Trace.excess_outside_contacts),
which a stable run cannot raise above E(0) + input by more than its integration error.
"""

from __future__ import annotations

import shutil

import numpy as np
import pandas as pd
import pytest

from damper_analysis.engines import EngineError, get_engine
from damper_analysis.engines.base import energy_growth
from damper_analysis.model.derived import stable_derived
from damper_analysis.model.scene import scene_from_dict
from damper_analysis.results.trace import Trace
from reference_solver.solver import ENERGY_GROWTH_TOLERANCE

IMPACT = {
    "name": "elastic_impact",
    "container": {"inner_size": [0.02, 0.02, 0.02], "wall_material": "steel_45Mn2", "excitation": {"kind": "fixed"}},
    # 10 um from the x+ wall at 0.5 m/s: the contact starts at 20 us and lasts ~14 us
    "particles": {
        "material": "steel_45Mn2",
        "diameter": 0.004,
        "positions": [[0.00799, 0.0, 0.01]],
        "velocities": [[0.5, 0.0, 0.0]],
    },
    "contact": {"restitution": {"particle_particle": 1.0, "particle_wall": 1.0}},
    "effects": {"gravity": False, "friction": False},
    "numerics": {"timestep_fraction": 0.2, "duration": 6e-5, "output_interval": 1e-5},
}


def impact(fraction: float):
    """The impact at `fraction` of its critical step, a row every step."""
    crit = stable_derived(scene_from_dict(IMPACT)).critical_step
    data = {**IMPACT, "numerics": {"timestep": fraction * crit, "duration": 6e-5, "output_interval": fraction * crit}}
    if fraction > 1:
        data["numerics"]["allow_unstable_timestep"] = True
    return scene_from_dict(data)


def engine_param(engine: str, **marks):
    skip = pytest.mark.skipif(engine != "reference" and shutil.which(engine) is None, reason=f"{engine} missing")
    return pytest.param(engine, marks=[skip, *marks.get("marks", [])], id=engine)


@pytest.mark.engine
@pytest.mark.parametrize("engine", [engine_param("reference"), engine_param("liggghts"), engine_param("yade")])
def test_stable_elastic_impact_sampled_inside_the_contact_finishes(engine, tmp_path):
    trace = get_engine(engine).run(impact(0.25), tmp_path)
    e0 = trace.mechanical_energy()[0]
    # rows did fall inside the contact, and there the stored energy is above E(0) by more
    # than the tolerance (what the old guard tripped on) ...
    assert trace.table["e_contact"].max() > 0.5 * e0
    assert trace.energy_excess().max() > ENERGY_GROWTH_TOLERANCE * e0
    # ... while the sphere leaves with its energy: the rebound of an elastic Hertz impact
    # at 0.25 of the step limit keeps it to 0.7 % (measured; velocity Verlet, either sign)
    assert trace.table["e_contact"].iloc[-1] == 0
    assert abs(trace.energy_excess()[-1]) < ENERGY_GROWTH_TOLERANCE * e0


@pytest.mark.engine
@pytest.mark.parametrize("engine", [engine_param("reference"), engine_param("liggghts"), engine_param("yade")])
def test_impact_at_three_times_the_step_limit_is_a_blow_up(engine, tmp_path):
    # three steps per contact: the sphere leaves with 7x its energy (measured, every engine)
    with pytest.raises(EngineError, match="energy growth"):
        get_engine(engine).run(impact(3.0), tmp_path)
    assert not (tmp_path / "trace.json").exists()


def _trace(**columns) -> Trace:
    n = len(next(iter(columns.values())))
    return Trace(pd.DataFrame({"t": np.arange(n) * 1e-6, **columns}), {"dt": 1e-6})


def test_energy_held_in_a_contact_is_not_growth():
    # a synthetic impact: kinetic energy into the contact and back, stored energy 5 % high
    # while in contact (as a sampled stable run shows it), the same energy afterwards
    kin = np.array([1.0, 0.6, 0.1, 0.6, 1.0])
    contact = np.array([0.0, 0.45, 0.95, 0.45, 0.0])
    assert energy_growth(_trace(e_part_kin=kin, e_contact=contact)) is None


def test_energy_that_reaches_the_motion_is_growth():
    kin = np.array([1.0, 0.6, 0.1, 0.6, 1.03])
    contact = np.array([0.0, 0.45, 0.95, 0.45, 0.0])
    message = energy_growth(_trace(e_part_kin=kin, e_contact=contact))
    assert message is not None and message.startswith("energy growth at t = 4e-06 s")
    # a blow-up inside a contact that never ends: the motion's energy grows with it
    kin = np.array([1.0, 0.5, 3.0, 20.0])
    contact = np.array([0.0, 0.6, 5.0, 30.0])
    assert energy_growth(_trace(e_part_kin=kin, e_contact=contact)).startswith("energy growth at t = 2e-06 s")


def test_check_derives_the_contact_of_the_pair_that_exists(tmp_path):
    # One sphere at 0.5 m/s onto a wall: the only contact is sphere-wall at 0.5 m/s (not a
    # sphere-sphere pair at twice the speed). Its Hertz duration (Johnson 11.24) is what
    # the reference solver's rows show, to the step's resolution.
    from damper_analysis.model.derived import contact_pairs, hertz_contact_time

    scene = scene_from_dict({**IMPACT, "numerics": {**IMPACT["numerics"], "timestep_fraction": 0.05}})
    d = stable_derived(scene)
    (wall,) = contact_pairs(scene)
    assert wall.label == "group 0 - wall" and d.limiting_pair.startswith("group 0 - wall")
    assert d.max_impact_speed == 0.5
    assert d.contact_time == pytest.approx(hertz_contact_time(wall, 0.5), rel=1e-12)
    fine = scene_from_dict(
        {**IMPACT, "numerics": {"timestep": d.timestep, "duration": 6e-5, "output_interval": d.timestep}}
    )
    trace = get_engine("reference").run(fine, tmp_path)
    in_contact = np.count_nonzero(trace.table["e_contact"].to_numpy() > 0) * d.timestep
    assert in_contact == pytest.approx(d.contact_time, abs=2 * d.timestep)
