"""Each effect once, as LIGGGHTS sees it (the registry of engines/effects.py): when it
is on, the deck keys its template piece (templates/liggghts/<piece>.j2) reads, the trace
columns it provides (with where each comes from, for the sidecar's columns_doc, and how it
is read from the deck's rows), the per-step powers the deck integrates for it, and its
mapping note (a scene -> LIGGGHTS translation that is not one-to-one).

`deck.context`, `deck.row_names` and `reader.build_trace` compose the pieces that are on;
an effect that is off adds no deck key, no row, no column and no note. A column read from
the deck's row under its own name is a row the deck writes (templates/liggghts/output.j2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from damper_analysis import GRAVITY
from damper_analysis.engines import effects as registry
from damper_analysis.engines.base import RunPlan, dump_every
from damper_analysis.engines.base import overlap_every as base_overlap_every
from damper_analysis.engines.effects import Column, Reader
from damper_analysis.engines.liggghts.types import pair_matrix, restitution_mapping
from damper_analysis.model.scene import PairValues, required

# Option max_overlap (engines/base.py overlap_every): each look re-evaluates the contacts
# (about 2/3 of a step's cost), hence an option, not the default.
OVERLAP = "overlap_max.histo"
POST = "post"
PARTICLES_DUMP = "particles.dump"  # LIGGGHTS' text dump in post/, turned into ParaView files by the adapter


def time_integral(rows: pd.DataFrame, power: str, dt: float) -> np.ndarray:
    """Trapezoidal integral from the release of a power sampled at every step: the deck's
    running mean a_p over steps 0..n times (n+1) samples, less half the end samples."""
    n = rows["step_now"].to_numpy()
    total = rows["a_" + power].to_numpy() * (n + 1)
    p = rows[power].to_numpy()
    out = dt * (total - 0.5 * (p[0] + p))
    out[0] = 0.0
    return out


@dataclass(frozen=True)
class Effect(registry.Effect):
    """An effect of the LIGGGHTS deck: a registry Effect with the per-step powers its
    piece defines, which output.j2 integrates (`powers`)."""

    powers: tuple[str, ...] = ()


def overlap_every(plan: RunPlan) -> int:
    """Steps between looks for the largest overlap: the largest divisor of the row interval
    (fix ave/histo needs one) no larger than base.overlap_every (enough looks per contact)."""
    target, out_every = base_overlap_every(plan), plan.output_every
    return max(k for k in range(1, min(target, out_every) + 1) if out_every % k == 0)


def _overlap_deck(plan: RunPlan) -> dict:
    every = overlap_every(plan)
    per_contact = round(plan.derived.contact_time / (every * plan.dt), 1)
    return {"overlap": {"every": every, "file": OVERLAP, "per_contact": per_contact}}


def _dump_deck(plan: RunPlan) -> dict:
    return {"dump": {"every": dump_every(plan), "file": f"{POST}/{PARTICLES_DUMP}"}}


def _free_box_deck(plan: RunPlan) -> dict:
    c, ex = plan.scene.container, plan.scene.container.excitation
    return {
        "box": {"motion": "free", "ghost_id": plan.packing.n + 1, "mass": c.mass, "stiffness": c.stiffness, "v0": ex.v0}
    }


def _drive_deck(plan: RunPlan) -> dict:
    """The driving force's keys, beside the free box's (box.drive)."""
    force, frequency = required(plan.scene.drive, "container.excitation (kind 'force')")
    return {"box": {"drive": {"force": force, "omega": 2 * math.pi * frequency}}}


def _drive_mapping(plan: RunPlan) -> dict:
    return {
        "drive": "F0 sin(omega step dt) added to the ghost atom's fix addforce (evaluated at the step's new "
        "positions, as the spring); its power F V sampled every step after the final kick (output.j2)"
    }


def _harmonic_box_deck(plan: RunPlan) -> dict:
    ex = plan.scene.container.excitation
    frequency = required(ex.frequency, "container.excitation.frequency")
    return {
        "box": {
            "motion": "harmonic",
            "amplitude": ex.amplitude,
            "period": 1.0 / frequency,
            "omega": 2 * math.pi * frequency,
        }
    }


def _global_damping_mapping(plan: RunPlan) -> dict:
    return {
        "global_damping": {
            "kind": "viscous",
            "alpha": plan.scene.effects.global_damping.coefficient,
            "force": "exact: fix addforce of -alpha m (v - v_box) on every particle, its x reaction on the box",
            "spin": "not damped (the reference solver damps it by -alpha I omega): LIGGGHTS 3.8 has no per-atom "
            "torque fix",
        }
    }


def _pair_deck(plan: RunPlan, values: PairValues | None, field: str) -> list[list[float]]:
    """The per-type-pair matrix of a contact coefficient (`field`) whose effect is on."""
    given = required(values, field)
    return pair_matrix(plan.scene, given.particle_particle, given.particle_wall)


def contact_model(law: dict) -> str:
    """The granular model of `pair_style gran` and `fix wall/gran` from the law's parts
    (normal, tangential, rolling: each the keyword of its LIGGGHTS sub-model; rolling only
    when that part is on)."""
    rolling = f" rolling_friction {law['rolling']}" if "rolling" in law else ""
    return f"model {law['normal']} tangential {law['tangential']}{rolling}"


def _contact_mapping(plan: RunPlan) -> dict:
    law = registry.context([e for e in EFFECTS if e.name in LAW_PARTS], plan)["law"]
    return {
        "restitution": restitution_mapping(plan.scene),
        "contact_model": contact_model(law),
        "wall_contact": "same law as pairs; LIGGGHTS uses R* = r and m* = m for a wall",
    }


def _friction_mapping(plan: RunPlan) -> dict:
    return {
        "friction": "off: tangential no_history requires a coefficientFriction property; it is set to 0, which "
        "makes its force min(mu |Fn|, gamma_t |v_t|) exactly zero"
    }


def _coulomb_mapping(plan: RunPlan) -> dict:
    """contact.tangential 'coulomb' (the paper's eq. 2) as `tangential no_history`: what
    LIGGGHTS does below the branch speed, with its size for a sphere resting on the floor."""
    scene = plan.scene
    if scene.contact.tangential != "coulomb":
        return {}
    from damper_analysis import GRAVITY
    from damper_analysis.model.contact_law import law_coefficient, mindlin_tangential_damping, pair, static_overlap

    g = scene.particles.groups[0]
    p = pair("pw", g.material, g.placed_radius, scene.container.wall_material)
    weight = p.m * GRAVITY
    delta = static_overlap(p, weight)
    e = law_coefficient(scene.achieved_restitution.particle_wall)
    gamma_t = mindlin_tangential_damping(p, e, delta)
    mu = required(scene.contact.friction, "contact.friction").particle_wall
    return {
        "tangential": "contact.tangential 'coulomb' (eq. 2, f_t = -mu |Fn| v_t/|v_t|) as `tangential no_history`, "
        "f_t = -min(mu |Fn|, gamma_t |v_t|) v_t/|v_t|: eq. 2 above the branch speed mu |Fn| / gamma_t, viscous "
        "below it, gamma_t = 2 sqrt(5/6) |beta| sqrt(8 G* sqrt(R* delta) m*) (the Hertz model's tangential "
        f"dashpot, from the restitution). A sphere of the first group resting on the floor: gamma_t = "
        f"{gamma_t:.4g} N s/m, branch speed {mu * weight / gamma_t:.3g} m/s. contact.tangential "
        "'viscous_coulomb' is not taken: LIGGGHTS' viscous coefficient is this gamma_t (~ delta^1/4, set by e "
        "and G*), not the scene's gamma_s sqrt(delta)"
    }


def _free_box_mapping(plan: RunPlan) -> dict:
    damper = " - C V" if plan.scene.effects.damper else ""
    return {
        "box": "ghost atom of mass M (excluded from all contacts) integrated by fix nve; force -k X"
        + damper
        + " + F_px via fix addforce; mesh moved by fix move/mesh linear/variable with the ghost's velocity"
    }


def _harmonic_mapping(plan: RunPlan) -> dict:
    return {
        "box": "prescribed: fix move/mesh linear/variable with V = A omega cos(omega t) at mid-step, so "
        "X(t) = A sin(2 pi f t) from the release (wiggle would lag one step)"
    }


def max_overlap_doc(plan: RunPlan) -> str:
    every = overlap_every(plan)
    per = plan.derived.contact_time / (every * plan.dt)
    return (
        f"largest overlap delta seen every {every} steps since the previous row ({per:.1f} samples per Hertz "
        "contact), over the smallest particle radius (exact for one size, an upper bound otherwise); at a last "
        "row off the row grid only that row's contacts"
    )


def _integral(power: str) -> Reader:
    return lambda rows, plan: time_integral(rows, power, plan.dt)


def _mesh_x(rows: pd.DataFrame, plan: RunPlan) -> np.ndarray:
    return rows["mesh_x"].to_numpy()


# The contact law's parts (LAMMPS GRANULAR's normal / tangential / rolling sub-models):
# the effects that give `law.<part>`, one of them on per part (rolling: none when off).
LAW_PARTS = ("contact", "friction", "frictionless", "rolling")

EFFECTS: tuple[Effect, ...] = (
    Effect(
        "contact",
        on=lambda p: True,
        context=lambda p: {"law": {"normal": "hertz"}},
        mapping=_contact_mapping,
    ),
    Effect(
        "box_force",
        on=lambda p: True,
        columns=(
            Column(
                "f_particles",
                "measured: minus the x force of fix wall/gran on the particles (compute reduce sum of "
                "f_force_walls[1], store_force) at the row's step, and of the global damping when it is on",
                lambda rows, p: -rows["wall_fx"].to_numpy(),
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
        context=lambda p: {
            "friction": _pair_deck(p, p.scene.contact.friction, "contact.friction"),
            "law": {"tangential": "history" if p.scene.shear_history else "no_history"},
        },
        mapping=_coulomb_mapping,
    ),
    Effect(
        "frictionless",
        on=lambda p: not p.scene.effects.friction,
        context=lambda p: {"zero_friction": pair_matrix(p.scene, 0.0, 0.0), "law": {"tangential": "no_history"}},
        mapping=_friction_mapping,
    ),
    Effect(
        "rolling",
        on=lambda p: p.scene.effects.rolling_resistance,
        context=lambda p: {
            "rolling_friction": _pair_deck(p, p.scene.contact.rolling_friction, "contact.rolling_friction"),
            "law": {"rolling": "cdt"},
        },
    ),
    Effect("settling", on=lambda p: p.scene.effects.settling, context=lambda p: {"settle_steps": p.settle_steps}),
    Effect(
        "box_free",
        on=lambda p: p.scene.box_motion == "free",
        context=_free_box_deck,
        columns=(
            Column("box_x", "the ghost atom's position (checks.mesh_follows_box_max_error: the mesh's)"),
            Column("e_box_kin", "measured: 1/2 M V^2 of the ghost atom"),
            Column("e_spring", "measured: 1/2 k X^2"),
        ),
        mapping=_free_box_mapping,
        powers=("p_box",),
    ),
    Effect(
        "damper",
        on=lambda p: p.scene.effects.damper,
        context=lambda p: {"box": {"damper": p.scene.container.damper}},
        columns=(Column("e_diss_damper", "integral of C V^2 over every step", _integral("p_damper")),),
        powers=("p_damper",),
    ),
    Effect(
        "global_damping",
        on=lambda p: p.scene.effects.global_damping.kind == "viscous",
        context=lambda p: {"global_damping": {"alpha": p.scene.effects.global_damping.coefficient}},
        columns=(
            Column(
                "e_diss_global_damping",
                "integral of alpha m |v - v_box|^2 summed over the particles, every step",
                _integral("p_global_damping"),
            ),
        ),
        mapping=_global_damping_mapping,
        powers=("p_global_damping",),
    ),
    Effect(
        "drive",
        on=lambda p: p.scene.drive is not None,
        context=_drive_deck,
        columns=(
            Column(
                "e_input",
                "integral of F0 sin(omega t) V_box over every step (the driving force's work on the box)",
                _integral("p_input"),
            ),
        ),
        mapping=_drive_mapping,
        powers=("p_input",),
    ),
    Effect(
        "box_harmonic",
        on=lambda p: p.scene.box_motion == "harmonic",
        context=_harmonic_box_deck,
        columns=(
            Column("box_x", "the mesh position", _mesh_x),
            Column("e_input", "integral of F_wall,x V_box over every step", _integral("p_input")),
        ),
        mapping=_harmonic_mapping,
        powers=("p_input",),
    ),
    Effect(
        "box_fixed",
        on=lambda p: p.scene.box_motion == "fixed",
        context=lambda p: {"box": {"motion": "fixed"}},
        columns=(Column("box_x", "the mesh position", _mesh_x),),
    ),
    Effect("max_overlap", on=lambda p: bool(p.options["max_overlap"]), context=_overlap_deck),
    Effect("dump", on=lambda p: bool(p.options["dump"]), context=_dump_deck),
)


def active(plan: RunPlan) -> list[Effect]:
    """The effects (and run options) of a plan that are on, in the registry's order."""
    return [e for e in EFFECTS if e.on(plan)]


def powers(plan: RunPlan) -> list[str]:
    """The per-step powers the deck integrates (output.j2), in the registry's order; a
    power two effects both define is a RegistryError."""
    out: list[str] = []
    for e in active(plan):
        for p in e.powers:
            if p in out:
                raise registry.RegistryError(f"power {p} is defined by two effects (the second: {e.name!r})")
            out.append(p)
    return out
