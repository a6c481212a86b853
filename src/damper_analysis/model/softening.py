"""Contact softening, the common DEM shortcut: every Young's modulus scaled by one factor.

Hertz gives the contact time t_c ~ E^(-2/5) and the critical step (eq. 8) the same
scaling, so E x 0.01 allows a step about 6.3 x larger; the restitution and friction
coefficients, and with them the loss per impact, are kept. What softening costs in
accuracy is measured by the accuracy study (config/studies/accuracy.yaml), not assumed.

It is not a scene field: a study case or the pipeline config asks for it with the
override key `stiffness_scale`, applied when the case is resolved, so the resolved scene
(the input every engine reads) carries explicit softened materials, named for it. A scene
with the paper's damping constant (contact.damping_constant) keeps the restitutions the
real moduli give it: softening turns the constant into those restitutions first. The
paper's tangential damping gamma_s (eq. 4, force gamma_s sqrt(delta) |v_t|) is scaled by
scale^(1/3): a given normal force then has the same viscous coefficient gamma_s sqrt(delta)
(delta ~ E^(-2/3) at a given force), so the slip decay rate and the branch speed of every
loaded contact are kept.
"""

from __future__ import annotations

import math

from damper_analysis.model.scene import Scene, SceneError, scene_from_dict

KEY = "stiffness_scale"


def softened_material(material: dict, scale: float) -> dict:
    """A material mapping with E x scale (nu and density kept, so G scales with E)."""
    out = dict(material)
    out["E"] = material["E"] * scale
    out["name"] = f"{material.get('name', 'custom')}@Ex{scale:g}"
    out["note"] = f"E scaled by {scale:g} (contact softening) from {material['E']:.4g} Pa"
    out.pop("G_reported", None)
    return out


def softened(scene: Scene, scale: float) -> Scene:
    """The scene with every material's Young's modulus (walls and all particle groups)
    multiplied by `scale`; scale 1 returns the scene unchanged."""
    if not (isinstance(scale, (int, float)) and math.isfinite(scale) and 0 < scale <= 1):
        raise SceneError(f"{KEY}: {scale!r} is not allowed; give a factor in (0, 1] (1 = no softening)")
    if scale == 1:
        return scene
    data = scene.model_dump(mode="json", exclude_none=True)
    if scene.contact.damping_constant is not None:
        # The paper's damping constant fixes a restitution through the REAL k_n; softened
        # moduli would change it, so it becomes the restitutions it gives before E scales.
        rest = scene.damping_restitution()
        data["contact"].pop("damping_constant")
        data["contact"]["restitution"] = rest
        data.setdefault("assumptions", {})["contact.restitution"] = (
            f"from contact.damping_constant = {scene.contact.damping_constant:.6g} N s/m^1.25 with the "
            f"unsoftened moduli: particle-particle {rest['particle_particle']:.4f}, particle-wall "
            f"{rest['particle_wall']:.4f} (contact softening x{scale:g} keeps these restitutions)"
        )
    if scene.contact.tangential_damping is not None:
        gamma = scene.contact.tangential_damping
        factor = scale ** (1.0 / 3.0)
        data["contact"]["tangential_damping"] = {
            "particle_particle": gamma.particle_particle * factor,
            "particle_wall": gamma.particle_wall * factor,
        }
        data.setdefault("assumptions", {})["contact.tangential_damping"] = (
            f"gamma_s x {factor:.4g} (= scale^(1/3)) from particle_particle {gamma.particle_particle:.6g}, "
            f"particle_wall {gamma.particle_wall:.6g} N s m^-3/2: the same gamma_s sqrt(delta) at a given "
            "normal force under contact softening"
        )
    data["container"]["wall_material"] = softened_material(data["container"]["wall_material"], scale)
    for group in data["particles"]["groups"]:
        group["material"] = softened_material(group["material"], scale)
    return scene_from_dict(data, source=f"{scene.name} softened x{scale:g}")
