"""Each effect once, as YADE sees it (the registry of engines/effects.py, as LIGGGHTS'
engines/liggghts/effects.py): when it is on, the template keys its script piece
(templates/yade/<piece>.py.j2) reads, the trace columns it provides with where each comes
from (the piece registers the column in the script's COLUMNS; the sidecar's columns_doc
says how it got it), and its mapping note (what YADE is given instead of the scene's
value, and why: the sidecar's `mappings`).

`script.context` and the adapter's `parse` compose the pieces that are on; an effect that
is off adds no key, no column and no note, and the script writes exactly the columns the
active effects declare (checked when a run is parsed).

What YADE does differently from the LIGGGHTS-type law of the other engines, and so what
the notes say: the contact law's inputs (contact.py: betan for the clipped normal force,
betas, the wall's effective material for R* = r/2); the walls are clump members marked
non-dynamic, so the contact law takes the particle's mass as m* (an immovable wall, as a
LIGGGHTS mesh); NewtonIntegrator's numerical damping (default 0.2) is set to 0; the energy
tallies are second order in dt (templates/yade/midstep.py.j2: Law2's tallies pair the force
of step n with the velocity half a step before its kick, an O(dt) over-count, completed by
the sampled mid-step term F^n . (u^(n+1/2) - u^(n-1/2)) dt / 2); the incremental tangential
spring's work while it sticks less what it stores is e_diss_history; the box's held
spring force is taken at the mean of the positions the leapfrog's kicks pair with. What
each of these measured to: docs/results/yade.md.
"""

from __future__ import annotations

from damper_analysis import GRAVITY
from damper_analysis.engines.base import RunPlan, dump_every, overlap_every
from damper_analysis.engines.effects import Column, Effect
from damper_analysis.engines.yade.contact import PAIRS, contact_values
from damper_analysis.engines.yade.reader import PARTICLES_DUMP
from damper_analysis.engines.yade.steps import midstep_release_steps, sdof_every
from damper_analysis.model.contact_law import law_coefficient
from damper_analysis.model.scene import required
from damper_analysis.results.paraview import POST

MID = " + its mid-step term F . du dt / 2 (second order; sampled, densely in the release phase)"


def _contact_context(plan: RunPlan) -> dict:
    values = contact_values(plan)
    wall = plan.scene.container.wall_material
    return {
        "particle_materials": [dict(E=m.E, nu=m.nu, density=m.density, name=m.name) for m in values.materials],
        "wall_materials": [
            dict(E=E, nu=nu, density=wall.density, name=f"{wall.name} seen by {m.name}")
            for (E, nu), m in zip(values.walls, values.materials)
        ],
        "use_masks": len(values.materials) > 1,
        "betan": values.betan,
    }


def _contact_mapping(plan: RunPlan) -> dict:
    values = contact_values(plan)
    e, wall = values.restitution, plan.scene.container.wall_material
    return {
        "restitution_normal": {
            "rule": "YADE clips the normal force at zero, so betan = sqrt(5/6) |beta(e_law)| with "
            "e_law = law_coefficient_for_restitution(e, clip=True): the achieved restitution is the scene's",
            **{
                PAIRS[k]: {
                    "achieved": e[k],
                    "law_coefficient_clipped": law_coefficient(e[k], clip=True),
                    "betan": values.betan[k],
                }
                for k in PAIRS
            },
        },
        "wall_contact_stiffness": {
            "rule": "Ig2_Box_Sphere_ScGeom gives R* = r/2 for a wall; each wall set gets an effective material so that "
            "kno = 4/3 E* sqrt(r) and kso = 8 G* sqrt(r) of a sphere on a plane of the real wall",
            "walls": [
                {"particle_material": m.name, "wall_material": wall.name, "young": E, "poisson": nu}
                for (E, nu), m in zip(values.walls, values.materials)
            ],
        },
        "wall_mass": "walls are non-dynamic clump members: m* of a wall contact is the particle's mass (an immovable wall)",
        "newton_damping": "NewtonIntegrator damping 0 (YADE's default 0.2 is numerical damping)",
        "e_contact": "normElastEnergy() plus |F_s|^2 / (2 k_s) of the tangential springs (not the drifting shearEnergy sum)",
    }


def _e_contact_doc(plan: RunPlan) -> str:
    springs = " + |F_s|^2 / (2 k_s) of the tangential springs" if plan.scene.effects.friction else ""
    return f"measured: normElastEnergy() (Hertz normal){springs}"


def _midstep_mapping(plan: RunPlan) -> dict:
    thin = plan.options["midstep_thin_below"] if plan.scene.box_motion == "free" else None
    return {
        "energy_tallies": {
            "rule": "Law2's dissipation tallies pair F^n with the velocity half a step before its kick (first order); "
            "each is completed by F^n . (u^(n+1/2) - u^(n-1/2)) dt / 2, sampled every release_every_steps steps "
            "in the first release_steps steps (the release phase, where the impacts are violent), then every "
            "every_steps steps, thinned once the box's energy is below thin_below of its release energy to "
            "every_steps x thin_below E_release / E_box (at most thin_max x every_steps; thin_below null: never)",
            "every_steps": plan.options["midstep_every"],
            "release_every_steps": plan.options["midstep_release_every"],
            "release_steps": midstep_release_steps(plan),
            "thin_below": thin,
            "thin_max": plan.options["midstep_thin_max"],
        }
    }


def _friction_context(plan: RunPlan) -> dict:
    values = contact_values(plan)
    return {"friction": values.friction, "betas": values.betas}


def _friction_mapping(plan: RunPlan) -> dict:
    values = contact_values(plan)
    e, betas = values.restitution, values.betas or {}
    return {
        "tangential_spring": {
            "rule": "Law2_ScGeom_MindlinPhys_Mindlin builds the tangential spring incrementally, F_s -= k_s(delta) "
            "u_s dt with k_s at each step's overlap; LIGGGHTS and the reference use the history law "
            "F_t = -k_t(delta) xi of the total tangential displacement: the same in gross sliding, not in partial slip",
            "measured": "oblique impacts on a wall and on a free identical sphere against the rigid-body formulas "
            "and the reference: docs/results/oblique.md (table docs/results/verification_oblique.csv)",
        },
        "tangential_damping": {
            "rule": "betas = sqrt(5/6) |beta(law_coefficient_for_restitution(e))|, the unclipped value LIGGGHTS and the "
            "reference solver use, instead of YADE's default betas = betan",
            **{PAIRS[k]: {"law_coefficient": law_coefficient(e[k]), "betas": betas[k]} for k in PAIRS},
        },
    }


def _free_box_context(plan: RunPlan) -> dict:
    c = plan.scene.container
    return {"box": {"mass": c.mass, "stiffness": c.stiffness, "v0": c.excitation.v0}}


def _free_box_mapping(plan: RunPlan) -> dict:
    return {
        "box_force": {
            "every_steps": sdof_every(plan),
            "rule": "spring and damper force held for every_steps steps, evaluated at the predicted mean of the "
            "positions and velocities the leapfrog's kicks pair with (half a step behind the interval: no lag, no "
            "hidden damping); damper work tallied from the force applied",
        }
    }


def _drive_context(plan: RunPlan) -> dict:
    force, frequency = required(plan.scene.drive, "container.excitation (kind 'force')")
    return {"box": {"drive": {"force": force, "frequency": frequency}}}


def _drive_mapping(plan: RunPlan) -> dict:
    return {
        "drive": {
            "every_steps": sdof_every(plan),
            "rule": "F0 sin(omega t) held for every_steps steps, taken at the mean time of the kicks it is held "
            "over; its work on the box tallied from the force applied, as the damper's (templates/yade/drive.py.j2)",
        }
    }


def _harmonic_context(plan: RunPlan) -> dict:
    ex = plan.scene.container.excitation
    return {"box": {"amplitude": ex.amplitude, "frequency": ex.frequency}}


def _harmonic_mapping(plan: RunPlan) -> dict:
    return {
        "input_work": {
            "every_steps": sdof_every(plan),
            "rule": "HarmonicMotionEngine drives the box; input work W = p V - p0 V0 - int p A dt from the fill's x "
            "momentum p (trapezoid over samples every every_steps steps)",
        }
    }


def _overlap_context(plan: RunPlan) -> dict:
    d, every = plan.derived, overlap_every(plan)
    return {"overlap": {"every": every, "per_contact": round(d.contact_time / (every * d.timestep), 1)}}


def _overlap_doc(plan: RunPlan) -> str:
    o = _overlap_context(plan)["overlap"]
    return (
        f"largest overlap seen every {o['every']} steps since the previous row "
        f"({o['per_contact']} samples per Hertz contact): particle pairs "
        "delta / (2 r1 r2 / (r1 + r2)) (utils.maxOverlapRatio; = delta / r for one size), "
        "wall contacts delta / r"
    )


def _dump_context(plan: RunPlan) -> dict:
    return {"dump": {"every": dump_every(plan), "file": f"{POST}/{PARTICLES_DUMP}"}}


EFFECTS: tuple[Effect, ...] = (
    Effect(
        "kinematics",
        on=lambda p: True,
        columns=(
            Column("t", "measured: O.time from the release"),
            Column("box_x", "measured: the box clump's x displacement"),
            Column("box_v", "measured: the box clump's x velocity (half a step behind box_x)"),
            Column("e_part_kin", "measured: sum of 1/2 m v^2 (velocities half a step behind the positions)"),
            Column("e_part_rot", "measured: sum of 1/2 I w^2 (velocities half a step behind the positions)"),
        ),
    ),
    Effect(
        "contact",
        on=lambda p: True,
        context=_contact_context,
        columns=(
            Column("e_contact", _e_contact_doc),
            Column("e_diss_normal", "tallied: Law2 normDampDissip" + MID),
        ),
        mapping=_contact_mapping,
    ),
    Effect("midstep", on=lambda p: True, mapping=_midstep_mapping),
    Effect(
        "box_force",
        on=lambda p: True,
        columns=(
            Column(
                "f_particles",
                "measured: sum of O.forces.f(wall)[0] over the six box walls at the row's step (force.py.j2)",
            ),
        ),
    ),
    Effect(
        "gravity",
        on=lambda p: p.scene.effects.gravity,
        context=lambda p: {"gravity": GRAVITY},
        columns=(Column("e_part_pot", "measured: sum of m g z"),),
    ),
    Effect(
        "friction",
        on=lambda p: p.scene.effects.friction,
        context=_friction_context,
        columns=(
            Column("e_diss_tangential", "tallied: Law2 shearDampDissip" + MID),
            Column(
                "e_diss_friction",
                "tallied: Law2 frictionDissipation" + MID + ": the capped force's work in sliding steps",
            ),
            Column(
                "e_diss_history",
                "tallied: the tangential spring's work in sticking steps (mid-step velocity, sampled) less its "
                "stored energy |F_s|^2 / (2 k_s): the incremental spring's non-conservative rest",
            ),
        ),
        mapping=_friction_mapping,
    ),
    Effect(
        "box_free",
        on=lambda p: p.scene.box_motion == "free",
        context=_free_box_context,
        columns=(
            Column("e_box_kin", "measured: 1/2 M V^2 of the box (V half a step behind X)"),
            Column("e_spring", "measured: 1/2 K X^2"),
        ),
        mapping=_free_box_mapping,
    ),
    Effect(
        "damper",
        on=lambda p: p.scene.effects.damper,
        context=lambda p: {"box": {"damper": p.scene.container.damper}},
        columns=(Column("e_diss_damper", "tallied: work of the damper force the script applied"),),
    ),
    Effect(
        "drive",
        on=lambda p: p.scene.drive is not None,
        context=_drive_context,
        columns=(Column("e_input", "tallied: work of the driving force the script applied on the box"),),
        mapping=_drive_mapping,
    ),
    Effect(
        "box_harmonic",
        on=lambda p: p.scene.box_motion == "harmonic",
        context=_harmonic_context,
        columns=(Column("e_input", "tallied: work of the walls on the fill, from the fill's x momentum"),),
        mapping=_harmonic_mapping,
    ),
    Effect("settling", on=lambda p: p.scene.effects.settling),
    Effect(
        "max_overlap",
        on=lambda p: bool(p.options["max_overlap"]),
        context=_overlap_context,
        columns=(Column("max_overlap_ratio", _overlap_doc),),
    ),
    Effect("dump", on=lambda p: bool(p.options["dump"]), context=_dump_context),
)
