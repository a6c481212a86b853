"""The LIGGGHTS deck of a run plan: the template context (the common keys and each active
effect's own, composed by engines/effects.py; effects.py), the deck's output rows, and the
files a run reads (deck, data file, mesh)."""

from __future__ import annotations

from pathlib import Path

from damper_analysis.engines import effects as registry
from damper_analysis.engines.base import RunPlan
from damper_analysis.engines.liggghts.effects import EFFECTS, POST, contact_model, powers
from damper_analysis.engines.liggghts.stl import write_box_stl
from damper_analysis.engines.liggghts.types import (
    atom_types,
    pair_matrix,
    restitution_mapping,
    type_materials,
    write_data,
)
from damper_analysis.engines.render import write_rendered

DECK = "in.liggghts"
DATA = "particles.data"
MESH = "container.stl"
ROWS = "rows.txt"
CONTACTS_PP = "contacts_pp.dump"
CONTACTS_PW = "contacts_pw.dump"
# the contacts at the last step when it is off the row grid (output.j2)
CONTACTS_LAST = {CONTACTS_PP: "contacts_pp_last.dump", CONTACTS_PW: "contacts_pw_last.dump"}
FINAL = "final_particles.dump"

# fix check/timestep/gran thresholds: the customary DEM limits (dt below 20 % of the
# Rayleigh time; at least 10 steps per Hertz contact).
RAYLEIGH_FRACTION = 0.2
HERTZ_FRACTION = 0.1
# The deck's variables every row holds, whatever is on; each active effect's columns read
# under their own name follow (effects.py), then its powers and their running means.
ROW_VARIABLES = ("step_now", "t", "n_particles", "mesh_x", "box_v", "wall_fx", "e_part_kin", "e_part_rot")


def row_names(plan: RunPlan) -> list[str]:
    """The variables of the deck's rows file, in order (templates/liggghts/output.j2):
    ROW_VARIABLES, the active effects' columns the deck writes by name, their per-step
    powers, and the powers' running means a_* (a_step_now first, which checks them)."""
    measured = [c.name for c in registry.columns(EFFECTS, plan) if c.read is None]
    integrated = ["step_now", *powers(plan)]
    return [*ROW_VARIABLES, *measured, *powers(plan), *("a_" + p for p in integrated)]


def context(plan: RunPlan) -> dict:
    """Everything the deck templates use; a value missing here is a RenderError."""
    scene, pk, d = plan.scene, plan.packing, plan.derived
    fx, c = scene.effects, scene.container
    types = atom_types(scene)
    mats = type_materials(scene)
    rest = restitution_mapping(scene)
    out_every = plan.output_every
    skin = 0.2 * 2 * float(pk.radius.min())
    ctx = {
        "scene_name": scene.name,
        "scene_hash": scene.digest(),
        "data_file": DATA,
        "mesh_file": MESH,
        "rows_file": ROWS,
        "contacts_pp_file": CONTACTS_PP,
        "contacts_pw_file": CONTACTS_PW,
        "contacts_pp_last_file": CONTACTS_LAST[CONTACTS_PP],
        "contacts_pw_last_file": CONTACTS_LAST[CONTACTS_PW],
        "final_file": FINAL,
        "effects": fx.model_dump(),
        "n_particles": pk.n,
        "type_names": [
            f"{t} group {i} ({scene.particles.groups[i].material.name})" for i, t in enumerate(types["particle_types"])
        ]
        + [f"{types['wall_type']} wall ({c.wall_material.name})"]
        + ([f"{types['ghost_type']} ghost atom = the box"] if types["ghost_type"] else []),
        **types,
        "youngs": [m.E for m in mats],
        "poisson": [m.nu for m in mats],
        "restitution": pair_matrix(
            scene,
            rest["particle_particle"]["coefficientRestitution"],
            rest["particle_wall"]["coefficientRestitution"],
        ),
        "skin": skin,
        "margin": 2 * float(pk.radius.max()) + skin,
        "x0": c.excitation.x0,
        "dt": d.timestep,
        "steps": d.steps,
        "out_every": out_every,
        "progress_every": max(out_every, d.steps // 100),
        "check": {"nevery": 10 * out_every, "fraction_r": RAYLEIGH_FRACTION, "fraction_h": HERTZ_FRACTION},
        "contact_columns": 3 + (3 if plan.scene.shear_history else 0) + 1,
        "shear_history": plan.scene.shear_history,
        "static_mesh": plan.options["static_mesh"],
        "row_names": row_names(plan),
        "integrated": ["step_now", *powers(plan)],
    }
    ctx = registry.context(EFFECTS, plan, ctx)
    ctx["contact_model"] = contact_model(ctx["law"])
    for option in ("dump", "overlap"):  # run options: None when not asked for
        ctx.setdefault(option, None)
    return ctx


def write_deck(plan: RunPlan, outdir: Path) -> Path:
    """Write deck, data file and mesh into outdir; returns the deck."""
    outdir = Path(outdir)
    ctx = context(plan)
    write_data(outdir / DATA, plan.scene, plan.packing, ctx["margin"])
    write_box_stl(outdir / MESH, plan.scene.container.inner_size)
    if ctx["dump"]:
        (outdir / POST).mkdir(exist_ok=True)
    return write_rendered("liggghts", "deck.liggghts.j2", ctx, outdir / DECK)
