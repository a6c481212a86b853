"""Contact damping as the paper writes it: one damping constant for every contact.

The paper's normal force (eq. 1, exponents corrected; docs/paper.md) is

    f_n = k_n delta^(3/2) + c_n delta^(1/4) d(delta)/dt,     k_n = 4/3 E* sqrt(R*),

with c_n "the damping constant between particles and between particles and walls": one
number for every contact. Scaling delta = delta0 x, t = (delta0 / v0) s with
k_n delta0^(5/2) = m* v0^2 leaves x'' = -x^(3/2) - c x^(1/4) x' with

    c = c_n / sqrt(m* k_n),

so a binary collision's restitution depends on c alone (on material and size through m*
and k_n, not on the impact speed). This damped Hertzian spring has an exact solution
(Antypov & Elliott 2011, EPL 94, 50004): with beta = -c / sqrt(5),

    e = exp(pi beta / sqrt(1 - beta^2)) = exp(-pi c / sqrt(5 - c^2)),   c < sqrt(5),

and no rebound at all for c >= sqrt(5). It is LIGGGHTS' hertz damping term exactly:
gamma_n = 2 sqrt(5/6) |beta| sqrt(2 E* sqrt(R* delta) m*) = sqrt(5) |beta| sqrt(m* k_n)
delta^(1/4) (reference_solver/restitution.py integrates the same law and finds the
achieved restitution equal to e within 1e-7). So `contact.damping_constant` is mapped to
each contact type's achieved restitution by this closed form, and every engine then
takes that restitution through its own mapping (YADE's clipped law included).

Contact softening (`stiffness_scale`) lowers k_n; the restitution follows the REAL
moduli: `softened` turns the damping constant into restitutions before scaling E.

What is supported: a fill of one material and one diameter (two contact types,
particle-particle and particle-wall, as `contact.restitution` has). Several groups or a
size distribution would need a restitution per pair of sizes and materials, which the
engines do not take yet; such a scene is refused.
"""

from __future__ import annotations

import math

from damper_analysis.model.contact_law import Pair, hertz_constant, law_beta, pair, restitution_of_beta
from damper_analysis.model.materials import Material

# c_n / sqrt(m* k_n) at and beyond which a collision does not rebound.
NO_REBOUND = math.sqrt(5.0)
PAIRS = ("particle_particle", "particle_wall")


def reduced_damping(c_n: float, p: Pair) -> float:
    """c = c_n / sqrt(m* k_n), the one number the restitution depends on."""
    return c_n / math.sqrt(p.m * hertz_constant(p))


def restitution_of(c: float) -> float:
    """The restitution of a binary collision at reduced damping c (0 for c >= sqrt(5))."""
    return restitution_of_beta(-c / NO_REBOUND) if c < NO_REBOUND else 0.0


def damping_constant_for(e: float, p: Pair) -> float:
    """The c_n that gives restitution e (in (0, 1]) to contact p: the inverse mapping."""
    if not 0.0 < e <= 1.0:
        raise ValueError(f"restitution {e!r}: must be in (0, 1]")
    return NO_REBOUND * abs(law_beta(e)) * math.sqrt(p.m * hertz_constant(p))


def fill_pairs(material: Material, diameter: float, wall: Material) -> dict[str, Pair]:
    """The two contact types of a fill of one material and one diameter: particle-particle
    and particle-wall (model/scene.py `Scene.damping_pairs` checks the fill is one)."""
    r = diameter / 2
    return {
        "particle_particle": pair("particle-particle", material, r, material, r),
        "particle_wall": pair("particle-wall", material, r, wall),
    }


def damping_restitution(c_n: float, pairs: dict[str, Pair], fill: str) -> dict[str, float]:
    """{particle_particle, particle_wall: achieved restitution} of the damping constant c_n
    on these contact types, refusing (ValueError) a type at or beyond the no-rebound limit,
    the numbers in the message (`fill`: how the message names the spheres)."""
    out = {}
    for key, p in pairs.items():
        c = reduced_damping(c_n, p)
        if c >= NO_REBOUND:
            largest = min(NO_REBOUND * math.sqrt(q.m * hertz_constant(q)) for q in pairs.values())
            raise ValueError(
                f"contact.damping_constant {c_n:g} N s/m^1.25 gives the {key.replace('_', '-')} contacts of "
                f"{fill} c_n / sqrt(m* k_n) = {c:.4g} "
                f"(m* = {p.m:.4g} kg, k_n = {hertz_constant(p):.4g} N/m^1.5), at or beyond the no-rebound "
                f"limit sqrt(5) = {NO_REBOUND:.4f} of this law: they would not rebound (restitution 0), "
                f"which no engine here takes as a restitution; the largest damping constant this fill "
                f"allows is below {largest:.4g}"
            )
        out[key] = restitution_of(c)
    return out


def damping_mapping(c_n: float, pairs: dict[str, Pair]) -> dict:
    """What the damping constant became, per contact type (for sidecars and scene notes)."""
    out: dict = {"damping_constant": c_n, "law": "f_n = k_n delta^1.5 + c_n delta^0.25 d(delta)/dt (paper eq. 1)"}
    for key, p in pairs.items():
        c = reduced_damping(c_n, p)
        out[key] = {"m_eff": p.m, "k_n": hertz_constant(p), "reduced_damping": c, "restitution": restitution_of(c)}
    return out
