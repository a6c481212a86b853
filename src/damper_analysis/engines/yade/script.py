"""The YADE script of a run plan: the template context (the common keys and each active
effect's own, composed by engines/effects.py; effects.py; the step counts: steps.py), and
the script file.

The script (templates/yade/script.py.j2, one include per effect) uses the Hertz-Mindlin
law `Ip2_FrictMat_FrictMat_MindlinPhys` + `Law2_ScGeom_MindlinPhys_Mindlin(calcEnergy=True)`
(contact.py), the closed box as six `utils.box` walls in one clump (mass M set by hand, free
along x only), the box spring and damper applied by a PyRunner between InteractionLoop and
NewtonIntegrator, and a PyRunner that writes one row per output interval.
"""

from __future__ import annotations

from pathlib import Path

from damper_analysis.engines import effects as registry
from damper_analysis.engines.base import RunPlan
from damper_analysis.engines.render import write_rendered
from damper_analysis.engines.yade.contact import distinct_materials
from damper_analysis.engines.yade.effects import EFFECTS
from damper_analysis.engines.yade.reader import FINAL, RAW
from damper_analysis.engines.yade.steps import script_numbers

TARGET_VERSION = "2023.02a"  # the YADE the template is written and verified for
SCRIPT = "script.py"


def context(plan: RunPlan) -> dict:
    """Everything the script templates use (a value missing here is a RenderError): the
    common keys, then each active effect's (effects.py)."""
    scene, pk = plan.scene, plan.packing
    c, ex = scene.container, scene.container.excitation
    mats = distinct_materials(scene)
    group_mat = [mats.index(g.material) for g in scene.particles.groups]
    common = {
        "scene_name": scene.name,
        "scene_hash": scene.digest(),
        "yade_version": TARGET_VERSION,
        "plan": script_numbers(plan),
        "raw": RAW,
        "final": FINAL,
        "effects": scene.effects.model_dump(),
        "box": {
            "motion": scene.box_motion,
            "size": tuple(float(x) for x in c.inner_size),
            "x0": ex.x0 if ex.kind != "harmonic" else 0.0,
            "thickness": float(2 * pk.radius.max()),
        },
        "particles": [
            {
                "pos": tuple(float(x) for x in pk.pos[i]),
                "radius": float(pk.radius[i]),
                "material": group_mat[pk.group[i]],
                "vel": tuple(float(x) for x in pk.vel[i]),
                "omega": tuple(float(x) for x in pk.omega[i]),
            }
            for i in range(pk.n)
        ],
    }
    ctx = registry.context(EFFECTS, plan, common)
    for option in ("overlap", "dump"):  # run options: None when not asked for
        ctx.setdefault(option, None)
    return ctx


def write_script(plan: RunPlan, outdir: Path) -> Path:
    """Write the script into outdir; returns it."""
    return write_rendered("yade", "script.py.j2", context(plan), Path(outdir) / SCRIPT)
