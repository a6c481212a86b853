"""Each effect once, as LIGGGHTS sees it: when it is on, the deck keys its template piece
(templates/liggghts/<piece>.j2) reads, the trace columns it provides (with where each
comes from, for the sidecar's columns_doc, and how it is read from the deck's rows), and
its mapping note (a scene -> LIGGGHTS translation that is not one-to-one).

`deck.context` and `reader.build_trace` compose the pieces that are on; an effect that
is off adds no deck key, no column and no note.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from damper_analysis import GRAVITY
from damper_analysis.engines.base import RunPlan
from damper_analysis.engines.liggghts.types import pair_matrix
from damper_analysis.model.scene import PairValues, required

# Option max_overlap: the largest overlap is looked for every k steps, k giving at least
# this many samples per (shortest) Hertz contact: the peak of a half-sine pulse is then
# missed by at most 1 - cos(pi / 20) = 1.2 %. Each look re-evaluates the contacts (about
# 2/3 of a step's cost), hence an option, not the default.
OVERLAP_SAMPLES_PER_CONTACT = 10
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


Reader = Callable[[pd.DataFrame, RunPlan], np.ndarray]


@dataclass(frozen=True)
class Column:
    """A trace column an effect provides: its doc line and how it is read from the rows."""

    name: str
    doc: str
    read: Reader


@dataclass(frozen=True)
class Effect:
    name: str
    on: Callable[[RunPlan], bool]
    deck: Callable[[RunPlan], dict] = lambda plan: {}
    columns: tuple[Column, ...] = ()
    mapping: Callable[[RunPlan], dict] = lambda plan: {}
    powers: tuple[str, ...] = ()  # per-step powers the deck integrates (output.j2), for the doc
    notes: dict = field(default_factory=dict)


def _measured(name: str) -> Reader:
    return lambda rows, plan: rows[name].to_numpy()


def overlap_every(plan: RunPlan) -> int:
    """Steps between looks for the largest overlap: the largest divisor of the row interval
    (fix ave/histo needs one) that still gives OVERLAP_SAMPLES_PER_CONTACT per contact."""
    d, out_every = plan.derived, plan.output_every
    target = max(1, int(d.contact_time / (OVERLAP_SAMPLES_PER_CONTACT * d.timestep)))
    return max(k for k in range(1, min(target, out_every) + 1) if out_every % k == 0)


def _overlap_deck(plan: RunPlan) -> dict:
    every = overlap_every(plan)
    per_contact = round(plan.derived.contact_time / (every * plan.dt), 1)
    return {"overlap": {"every": every, "file": OVERLAP, "per_contact": per_contact}}


def _dump_deck(plan: RunPlan) -> dict:
    interval = plan.options.get("dump_interval")
    every = plan.output_every if interval is None else max(1, round(interval / plan.dt))
    return {"dump": {"every": every, "file": f"{POST}/{PARTICLES_DUMP}"}}


def _free_box_deck(plan: RunPlan) -> dict:
    c, ex = plan.scene.container, plan.scene.container.excitation
    box = {"motion": "free", "ghost_id": plan.packing.n + 1, "mass": c.mass, "stiffness": c.stiffness, "v0": ex.v0}
    if plan.scene.effects.damper:
        box["damper"] = c.damper
    return {"box": box}


def _drive_deck(plan: RunPlan) -> dict:
    """The driving force's keys, added to the free box's (box.drive)."""
    force, frequency = required(plan.scene.drive, "container.excitation (kind 'force')")
    box = dict(_free_box_deck(plan)["box"])
    box["drive"] = {"force": force, "omega": 2 * math.pi * frequency}
    return {"box": box}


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


def _pair_deck(plan: RunPlan, values: PairValues | None, field: str) -> list[list[float]]:
    """The per-type-pair matrix of a contact coefficient (`field`) whose effect is on."""
    given = required(values, field)
    return pair_matrix(plan.scene, given.particle_particle, given.particle_wall)


def _friction_mapping(plan: RunPlan) -> dict:
    return {
        "friction": "off: tangential no_history requires a coefficientFriction property; it is set to 0, which "
        "makes its force min(mu |Fn|, gamma_t |v_t|) exactly zero"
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


EFFECTS: tuple[Effect, ...] = (
    Effect(
        "box_force",
        on=lambda p: True,
        columns=(
            Column(
                "f_particles",
                "measured: minus the x force of fix wall/gran on the particles (compute reduce sum of "
                "f_force_walls[1], store_force) at the row's step",
                lambda rows, p: -rows["wall_fx"].to_numpy(),
            ),
        ),
    ),
    Effect(
        "gravity",
        on=lambda p: p.scene.effects.gravity,
        deck=lambda p: {"gravity": GRAVITY},
        columns=(Column("e_part_pot", "measured: sum of m g z", _measured("e_part_pot")),),
    ),
    Effect(
        "friction",
        on=lambda p: p.scene.effects.friction,
        deck=lambda p: {"friction": _pair_deck(p, p.scene.contact.friction, "contact.friction")},
    ),
    Effect(
        "frictionless",
        on=lambda p: not p.scene.effects.friction,
        deck=lambda p: {"zero_friction": pair_matrix(p.scene, 0.0, 0.0)},
        mapping=_friction_mapping,
    ),
    Effect(
        "rolling",
        on=lambda p: p.scene.effects.rolling_resistance,
        deck=lambda p: {
            "rolling_friction": _pair_deck(p, p.scene.contact.rolling_friction, "contact.rolling_friction")
        },
    ),
    Effect("settling", on=lambda p: p.scene.effects.settling, deck=lambda p: {"settle_steps": p.settle_steps}),
    Effect(
        "box_free",
        on=lambda p: p.scene.box_motion == "free",
        deck=_free_box_deck,
        columns=(
            Column(
                "box_x", "the ghost atom's position (checks.mesh_follows_box_max_error: the mesh's)", _measured("box_x")
            ),
            Column("e_box_kin", "measured: 1/2 M V^2 of the ghost atom", _measured("e_box_kin")),
            Column("e_spring", "measured: 1/2 k X^2", _measured("e_spring")),
        ),
        mapping=_free_box_mapping,
        powers=("p_box",),
    ),
    Effect(
        "damper",
        on=lambda p: p.scene.effects.damper,
        columns=(
            Column(
                "e_diss_damper",
                "integral of C V^2 over every step",
                lambda rows, p: time_integral(rows, "p_damper", p.dt),
            ),
        ),
        powers=("p_damper",),
    ),
    Effect(
        "drive",
        on=lambda p: p.scene.drive is not None,
        deck=_drive_deck,
        columns=(
            Column(
                "e_input",
                "integral of F0 sin(omega t) V_box over every step (the driving force's work on the box)",
                lambda rows, p: time_integral(rows, "p_input", p.dt),
            ),
        ),
        mapping=_drive_mapping,
        powers=("p_input",),
    ),
    Effect(
        "box_harmonic",
        on=lambda p: p.scene.box_motion == "harmonic",
        deck=_harmonic_box_deck,
        columns=(
            Column("box_x", "the mesh position", _measured("mesh_x")),
            Column(
                "e_input",
                "integral of F_wall,x V_box over every step",
                lambda rows, p: time_integral(rows, "p_input", p.dt),
            ),
        ),
        mapping=_harmonic_mapping,
        powers=("p_input",),
    ),
    Effect(
        "box_fixed",
        on=lambda p: p.scene.box_motion == "fixed",
        deck=lambda p: {"box": {"motion": "fixed"}},
        columns=(Column("box_x", "the mesh position", _measured("mesh_x")),),
    ),
    Effect("max_overlap", on=lambda p: bool(p.options["max_overlap"]), deck=_overlap_deck),
    Effect("dump", on=lambda p: bool(p.options["dump"]), deck=_dump_deck),
)


def active(plan: RunPlan) -> list[Effect]:
    """The effects (and run options) of a plan that are on, in a fixed order."""
    return [e for e in EFFECTS if e.on(plan)]
