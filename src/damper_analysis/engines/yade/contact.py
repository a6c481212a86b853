"""The scene's contact law as YADE's Hertz-Mindlin takes it (Ip2_FrictMat_FrictMat_MindlinPhys
+ Law2_ScGeom_MindlinPhys_Mindlin): the damping ratios and the effective wall material.

- Normal damping. YADE's c_n = 2 betan sqrt(m* k_n) with k_n = 3/2 kno sqrt(delta)
  = 2 E* sqrt(R* delta) (Ip2_FrictMat_FrictMat_MindlinPhys docs) is LIGGGHTS'
  gamma_n = -2 sqrt(5/6) beta sqrt(m* S_n), S_n = 2 Y* sqrt(R* delta): the same law with
  betan = sqrt(5/6) |beta|. But YADE clips the total normal force at zero (no pull at the
  end of a contact), so the achieved restitution is higher than the law's coefficient.
  betan is taken from `law_coefficient(e, clip=True)`, so the achieved restitution equals
  the scene's (YADE's own `en` input, the fit of Thornton et al. 2013 eq. B6, agrees:
  docs/results/yade.md; betan keeps the mapping the project's one).
- Tangential damping. YADE's c_s = 2 betas sqrt(m* k_s), k_s = 8 G* sqrt(R* delta), is
  LIGGGHTS' gamma_t; YADE would reuse betan for it. betas is taken from the unclipped
  coefficient (the value LIGGGHTS and the reference solver use): the tangential
  direction has no clipping.
- Wall contacts. `Ig2_Box_Sphere_ScGeom` reports both radii as the sphere's r, so Ip2
  uses R* = r/2 instead of r for a plane. YADE computes E* and G* from the two materials
  only, so each wall is given an effective material whose compliance makes
  kno = 4/3 E* sqrt(R*) and kso = 8 G* sqrt(R*) those of a sphere on a plane with the real
  wall (`plane_contact_wall_material`); one wall set per particle material, kept apart by
  collision masks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from damper_analysis.engines.base import EngineError, RunPlan
from damper_analysis.model.contact_law import damping_ratio, law_coefficient, normal_compliance, shear_compliance
from damper_analysis.model.materials import Material
from damper_analysis.model.scene import Scene, required

PAIRS = {"pp": "particle_particle", "pw": "particle_wall"}


def betan_for_restitution(e: float) -> float:
    """YADE's normal damping ratio betan that achieves restitution e with the clipped law:
    betan = sqrt(5/6) |beta(e_law)|, e_law = law_coefficient(e, clip=True)."""
    return damping_ratio(law_coefficient(e, clip=True))


def betas_for_restitution(e: float) -> float:
    """YADE's tangential damping ratio betas equal to the LIGGGHTS/reference tangential
    damping for restitution e: sqrt(5/6) |beta(law_coefficient(e))|."""
    return damping_ratio(law_coefficient(e))


def plane_contact_wall_material(particle: Material, wall: Material) -> tuple[float, float]:
    """(E, nu) of the wall material to give YADE so that its box-sphere contact, computed
    with R* = r/2, has the stiffness of a sphere on a plane (R* = r) of the real wall.

    kno = 4/3 E* sqrt(R*) must not change when R* is halved, so E* must grow by sqrt(2):
    the wall's normal compliance a = (c_p + c_w)/sqrt(2) - c_p, and likewise its shear
    compliance b = (s_p + s_w)/sqrt(2) - s_p. A material with compliances (a, b) has
    b/a = 2(2 - nu)/(1 - nu), hence nu = (q - 4)/(q - 2) with q = b/a, and E = (1 - nu^2)/a.
    q is a weighted mean of the two materials' own b/a ratios, so nu stays in [0, 0.5) for
    physical inputs; E is negative when the particle is much softer than the wall
    (a < 0), which YADE accepts: only E* enters the law.
    """
    cp, cw = normal_compliance(particle), normal_compliance(wall)
    sp, sw = shear_compliance(particle), shear_compliance(wall)
    a = (cp + cw) / math.sqrt(2.0) - cp
    b = (sp + sw) / math.sqrt(2.0) - sp
    if a == 0.0:  # an exactly rigid effective wall: any huge modulus, same ratio
        a = 1e-30 * cp
    q = b / a
    nu = (q - 4.0) / (q - 2.0)
    return (1.0 - nu * nu) / a, nu


@dataclass(frozen=True)
class ContactValues:
    """What YADE's contact law is given for a plan: the particle materials (distinct, in
    group order), each one's effective wall material (E, nu), the achieved restitution,
    betan and, with friction, the friction coefficients and betas, per contact type
    (keys `pp`, `pw`)."""

    materials: list[Material]
    walls: list[tuple[float, float]]
    restitution: dict[str, float]
    betan: dict[str, float]
    friction: dict[str, float] | None
    betas: dict[str, float] | None


def distinct_materials(scene: Scene) -> list[Material]:
    """The particle materials of a scene, each once, in group order."""
    out: list[Material] = []
    for g in scene.particles.groups:
        if g.material not in out:
            out.append(g.material)
    return out


def contact_values(plan: RunPlan) -> ContactValues:
    """The contact law's inputs for a plan; an EngineError for a restitution the clipped
    law cannot reach."""
    scene = plan.scene
    mats = distinct_materials(scene)
    rest = scene.achieved_restitution
    e = {"pp": rest.particle_particle, "pw": rest.particle_wall}
    try:
        betan = {k: betan_for_restitution(v) for k, v in e.items()}
    except ValueError as err:  # below what the clipped law reaches at any damping
        raise EngineError(
            f"YADE's Mindlin law clips the normal force, so {err}; run it on the reference engine"
        ) from None
    # Frictionless: the materials' friction angle is zero, so YADE's Coulomb limit is zero
    # and there is no tangential force (nor tangential damping) at all.
    friction = betas = None
    if scene.effects.friction:
        mu = required(scene.contact.friction, "contact.friction")
        friction = {"pp": mu.particle_particle, "pw": mu.particle_wall}
        betas = {k: betas_for_restitution(v) for k, v in e.items()}
    walls = [plane_contact_wall_material(m, scene.container.wall_material) for m in mats]
    return ContactValues(mats, walls, e, betan, friction, betas)
