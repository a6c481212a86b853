"""The in-house reference DEM (reference_solver) behind the engine interface.

It runs the same Hertz-Mindlin law as LIGGGHTS, so the scene's (achieved) restitution is
fed through the same mapping as for LIGGGHTS: `model.contact_law.law_coefficient`.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd

import reference_solver
from damper_analysis import GRAVITY, __version__
from damper_analysis.engines.base import (
    DUMP,
    DUMP_INTERVAL,
    EVERY_EFFECT,
    HERTZ_MINDLIN,
    RUN_SCENE,
    Capabilities,
    Engine,
    EngineError,
    Execution,
    LawPart,
    Parsed,
    Progress,
    RunPlan,
)
from damper_analysis.model.contact_law import law_coefficient
from damper_analysis.model.scene import dump_scene, required
from damper_analysis.results.paraview import POST, Frame, frames_every, write_paraview

LOG = "reference.log"
COLUMNS_DOC = {
    "all": "every column is computed by the solver itself (reference_solver/README.md, 'Columns')",
    "e_diss_*": "power of each mechanism at full-step velocities, trapezoid-integrated every step (exact tallies)",
    "balance_residual": "a real check: every term is measured or tallied on its own (closes to O(dt^2))",
}


def problem(plan: RunPlan) -> tuple[reference_solver.Problem, dict]:
    """The reference solver's Problem for a run plan, and the parameter mappings applied."""
    scene, pk, dt = plan.scene, plan.packing, plan.dt
    mats = [g.material for g in scene.particles.groups]
    per = lambda attr: np.array([getattr(mats[i], attr) for i in pk.group], dtype=float)
    c, ex, fx, ct = scene.container, scene.container.excitation, scene.effects, scene.contact
    rest = scene.achieved_restitution
    e_pp = law_coefficient(rest.particle_particle)
    e_pw = law_coefficient(rest.particle_wall)
    mappings = {
        "restitution_particle_particle": {"achieved": rest.particle_particle, "law_coefficient": e_pp},
        "restitution_particle_wall": {"achieved": rest.particle_wall, "law_coefficient": e_pw},
    }
    p = reference_solver.Problem(
        radius=pk.radius,
        density=per("density"),
        youngs=per("E"),
        poisson=per("nu"),
        pos=pk.pos,
        vel=pk.vel,
        omega=pk.omega,
        wall_youngs=c.wall_material.E,
        wall_poisson=c.wall_material.nu,
        restitution_pp=e_pp,
        restitution_pw=e_pw,
        friction_pp=required(ct.friction, "contact.friction").particle_particle if fx.friction else None,
        friction_pw=required(ct.friction, "contact.friction").particle_wall if fx.friction else None,
        rolling_pp=required(ct.rolling_friction, "contact.rolling_friction").particle_particle
        if fx.rolling_resistance
        else None,
        rolling_pw=required(ct.rolling_friction, "contact.rolling_friction").particle_wall
        if fx.rolling_resistance
        else None,
        tangential=ct.tangential,
        tangential_damping_pp=ct.tangential_damping.particle_particle if ct.tangential_damping else None,
        tangential_damping_pw=ct.tangential_damping.particle_wall if ct.tangential_damping else None,
        gravity=GRAVITY if fx.gravity else None,
        box_size=tuple(c.inner_size),
        box_motion=scene.box_motion,
        box_mass=c.mass,
        box_stiffness=c.stiffness,
        box_damper=c.damper if fx.damper else None,
        box_x0=ex.x0 if ex.kind != "harmonic" else 0.0,
        box_v0=ex.v0,
        harmonic_amplitude=ex.amplitude if ex.kind == "harmonic" else None,
        harmonic_frequency=ex.frequency if ex.kind == "harmonic" else None,
        drive_force=scene.drive[0] if scene.drive else None,
        drive_frequency=scene.drive[1] if scene.drive else None,
        settle_time=scene.numerics.settling_time if fx.settling else None,
        global_damping=fx.global_damping.kind,
        global_damping_coefficient=fx.global_damping.coefficient,
        dt=dt,
        duration=scene.numerics.duration,
        output_interval=scene.numerics.output_interval,
        record_particles=bool(plan.options.get("dump")),
    )
    return p, mappings


class ReferenceEngine(Engine):
    """The in-house solver, run in this process: its "input" is the recorded scene."""

    name = "reference"
    capabilities = Capabilities(
        label="reference solver",
        effects=EVERY_EFFECT,
        law={
            **HERTZ_MINDLIN,
            # the Hertz-Mindlin spring and the paper's eqs. 4 and 2 (reference_solver/contact.py TANGENTIAL)
            "tangential": LawPart(("mindlin", "viscous_coulomb", "coulomb", "off")),
        },
        global_damping=LawPart(("off", "viscous", "local")),  # reference_solver/damping.py
        tallies_dissipation=True,  # every mechanism's power integrated every step
        native_overlap=True,  # max_overlap_ratio in every trace
        in_process=True,
    )
    # dump: the solver records the particles at every row; the frames are the rows nearest
    # each dump_interval (the solver has no other output times)
    options = (DUMP, DUMP_INTERVAL)
    outputs = (LOG, POST)

    def version(self) -> str:
        return f"reference_solver (damper_analysis {__version__})"

    def write_inputs(self, plan: RunPlan, outdir: Path) -> Path:
        """The reference solver has no deck: the run's recorded scene is its whole input."""
        path = Path(outdir) / RUN_SCENE
        if not path.is_file():  # `render` without a run
            dump_scene(plan.scene, path)
        return path

    def execute(self, plan: RunPlan, outdir: Path, progress: Progress | None) -> Execution:
        p, mappings = problem(plan)
        log = Path(outdir) / LOG
        start = time.perf_counter()
        try:
            r = reference_solver.simulate(p, progress=progress)
        except reference_solver.InstabilityError as err:
            log.write_text(f"reference solver stopped: {err}\n")
            raise EngineError(f"reference solver: {err}", log) from None
        seconds = time.perf_counter() - start
        info = {k: v for k, v in r.info.items() if isinstance(v, (int, float, str, bool))}
        log.write_text("".join(f"{k}: {v}\n" for k, v in info.items()))
        return Execution(seconds=seconds, log=log, result=(r, mappings, info))

    def parse(self, plan: RunPlan, outdir: Path, execution: Execution) -> Parsed:
        r, mappings, info = execution.result
        if plan.options["dump"]:
            t, box_x = np.asarray(r.columns["t"]), np.asarray(r.columns["box_x"])
            frames = [
                Frame(float(t[i]), r.particles["pos"][i], plan.packing.radius, r.particles["vel"][i],
                      r.particles["omega"][i], float(box_x[i]))
                for i in frames_every(t, plan.options["dump_interval"])
            ]  # fmt: skip
            write_paraview(outdir, frames, plan.scene.container.inner_size)
        return Parsed(
            table=pd.DataFrame(r.columns),  # Trace refuses a non-standard column
            mappings=mappings,
            columns_doc=COLUMNS_DOC,
            extra={"solver_info": info, "escaped": int(info["escaped"]), "us_per_step": info["us_per_step"]},
        )
