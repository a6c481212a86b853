"""The Hertz-Mindlin contact law's formulas, in one place for the whole package: the
derived numbers (model.derived), the engines' mappings (LIGGGHTS, YADE) and the LIGGGHTS
contact-energy reader all call these.

The law is LIGGGHTS 3.8's `model hertz tangential history` (normal_model_hertz.h,
tangential_model_history.h), which the reference solver implements too:

- effective moduli Y* = 1 / ((1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j),
  G* = 1 / (2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j),
  R* = r_i r_j / (r_i + r_j), m* = m_i m_j / (m_i + m_j); a wall has r, m -> infinity;
- normal force k_n delta with k_n = 4/3 Y* sqrt(R* delta), stored energy
  8/15 Y* sqrt(R*) delta^(5/2); tangential stiffness k_t = 8 G* sqrt(R* delta), stored
  energy 1/2 k_t |s|^2;
- damping gamma = -2 sqrt(5/6) beta sqrt(S m*), S_n = 2 Y* sqrt(R* delta), with
  beta = ln e / sqrt(ln^2 e + pi^2) for the law's coefficient e.

The tangential laws without a spring (model.scene TANGENTIAL_LAWS: the paper's eq. 4,
f_t = -min(mu |f_n|, gamma_s sqrt(delta) |v_t|) v_t/|v_t|, and eq. 2, its gamma_s -> inf
limit) have the closed forms below (slip_rate, branch_speed, creep_speed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

from damper_analysis.model.materials import Material

INF = math.inf


def normal_compliance(m: Material) -> float:
    """(1 - nu^2) / E: Y* = 1 / (c_i + c_j) (Hertz)."""
    return (1.0 - m.nu**2) / m.E


def shear_compliance(m: Material) -> float:
    """(2 - nu) / G = 2 (2 - nu)(1 + nu) / E: G* = 1 / (s_i + s_j) (Mindlin)."""
    return (2.0 - m.nu) / m.G


@dataclass(frozen=True)
class Pair:
    """Effective Hertz-Mindlin properties of one contact type."""

    label: str
    Y: float
    G: float
    R: float
    m: float

    def normal_energy(self, delta: float) -> float:
        """Elastic energy of the Hertz normal spring, 8/15 Y* sqrt(R*) delta^(5/2), J."""
        return 8.0 / 15.0 * self.Y * math.sqrt(self.R) * delta**2.5

    def tangential_energy(self, delta: float, shear_squared: float) -> float:
        """Elastic energy of the tangential spring, 1/2 k_t |s|^2 with k_t = 8 G* sqrt(R* delta), J."""
        return 0.5 * 8.0 * self.G * math.sqrt(self.R * delta) * shear_squared


def pair(label: str, mi: Material, ri: float, mj: Material, rj: float = INF) -> Pair:
    """Effective properties of sphere i against sphere j (or a wall if rj is infinite)."""
    Y = 1.0 / (normal_compliance(mi) + normal_compliance(mj))
    G = 1.0 / (shear_compliance(mi) + shear_compliance(mj))
    massi = mi.density * 4 / 3 * math.pi * ri**3
    if math.isinf(rj):
        return Pair(label, Y, G, ri, massi)
    massj = mj.density * 4 / 3 * math.pi * rj**3
    return Pair(label, Y, G, ri * rj / (ri + rj), massi * massj / (massi + massj))


def law_beta(e: float) -> float:
    """beta = ln e / sqrt(ln^2 e + pi^2) (<= 0), the damping factor of LIGGGHTS' Hertz law
    for the law's coefficient e: reference_solver.restitution.beta_from_coefficient, its
    one home (the solver uses it, and it knows nothing of this package)."""
    # imported here: reference_solver loads numba (see law_coefficient)
    from reference_solver.restitution import beta_from_coefficient

    return beta_from_coefficient(e)


def restitution_of_beta(beta: float) -> float:
    """The inverse of law_beta: e = exp(pi beta / sqrt(1 - beta^2)) for beta in (-1, 0]
    (0 at beta = -1: no rebound)."""
    if beta <= -1.0:
        return 0.0
    return math.exp(math.pi * beta / math.sqrt(1.0 - beta * beta))


def hertz_constant(p: Pair) -> float:
    """k_n of the Hertz force k_n delta^(3/2): 4/3 Y* sqrt(R*) (the paper's eq. 3 for two
    equal spheres, sqrt(2R) E / (3 (1 - nu^2)), is the same number)."""
    return 4.0 / 3.0 * p.Y * math.sqrt(p.R)


def damping_ratio(e: float) -> float:
    """The law's damping ratio xi = sqrt(5/6) |beta(e)| (gamma_n = 2 xi sqrt(S_n m*))."""
    return math.sqrt(5.0 / 6.0) * abs(law_beta(e))


@cache
def law_coefficient(e: float, clip: bool = False) -> float:
    """The coefficient to give the law so that a binary collision achieves restitution e
    (reference_solver.restitution; `clip` for a law that clips the normal force at zero, as
    YADE's). Cached: each evaluation integrates the contact ODE over the restitution range."""
    # imported here: reference_solver loads numba, which reads its thread count
    # (NUMBA_NUM_THREADS) on import, and a pipeline job sets that first
    from reference_solver.restitution import law_coefficient_for_restitution

    return law_coefficient_for_restitution(e, clip=clip)


def hertz_max_overlap(p: Pair, v: float) -> float:
    """Elastic Hertz impact at relative speed v: delta_max = (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5)."""
    return (15 * p.m * v * v / (16 * p.Y * math.sqrt(p.R))) ** 0.4


def hertz_contact_time(p: Pair, v: float) -> float:
    """Elastic Hertz contact duration, 2.868 (m*^2 / (R* Y*^2 v))^(1/5) (Johnson 1985, 11.24)."""
    return 2.868 * (p.m * p.m / (p.R * p.Y * p.Y * v)) ** 0.2


def mindlin_tangential_damping(p: Pair, e: float, delta: float) -> float:
    """The Hertz model's tangential dashpot gamma_t = 2 sqrt(5/6) |beta(e)| sqrt(S_t m*),
    S_t = 8 G* sqrt(R* delta), N s/m (LIGGGHTS normal_model_hertz.h; the viscous coefficient
    of its `tangential no_history`), for the law's coefficient e."""
    s_t = 8.0 * p.G * math.sqrt(p.R * delta)
    return 2.0 * math.sqrt(5.0 / 6.0) * abs(law_beta(e)) * math.sqrt(s_t * p.m)


def static_overlap(p: Pair, force: float) -> float:
    """The Hertz overlap that carries a steady normal force: (F / (4/3 Y* sqrt(R*)))^(2/3), m."""
    return (force / hertz_constant(p)) ** (2.0 / 3.0)


# A solid sphere's contact point answers a tangential force F with the acceleration
# F (1/m + r^2/I) = 7/2 F/m (I = 2/5 m r^2); for a pair, 7/2 F/m* with m* = m_i m_j/(m_i + m_j).
SLIP_INERTIA = 3.5


def slip_rate(p: Pair, gamma_s: float, delta: float) -> float:
    """Decay rate of the slip velocity of a contact in eq. 4's viscous branch, 1/s: with
    f_t = -gamma_s sqrt(delta) v_t and nothing else tangential, dv_t/dt = -lambda v_t with
    lambda = 7/2 gamma_s sqrt(delta) / m* (solid spheres, no rolling resistance)."""
    return SLIP_INERTIA * gamma_s * math.sqrt(delta) / p.m


def branch_speed(mu: float, normal_force: float, gamma_s: float, delta: float) -> float:
    """The slip speed where eq. 4's two branches meet, mu |f_n| / (gamma_s sqrt(delta)), m/s:
    slower slips are viscous, faster ones Coulomb."""
    return mu * abs(normal_force) / (gamma_s * math.sqrt(delta))


def creep_speed(tangential_load: float, gamma_s: float, delta: float) -> float:
    """The steady slip speed under a steady tangential load F below mu |f_n| (eq. 4, viscous
    branch), F / (gamma_s sqrt(delta)), m/s: a contact under load never sticks; at the
    friction limit F = mu |f_n| it creeps at branch_speed."""
    return tangential_load / (gamma_s * math.sqrt(delta))
