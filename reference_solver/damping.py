"""Global damping of the particles' motion: the damping dynamic-relaxation DEM codes add to
every particle (docs/laws.md, "Global damping"), one small function per form (``@njit``,
pure, scalars and 3-tuples in and out), selected as the contact law's parts are
(``GLOBAL``, a ``contact.LawPart`` per form, the OFF variant folded away at compile time).

Every form acts on the motion **relative to the box** (``vr = v - v_box``; the box does not
spin, so the spin itself): a damping of the absolute velocity would also damp the box's
own motion through the bed.  The kernels put the reaction of the translational part on the
box (a drag by a medium carried with the box: an internal force of the damper, which only
dissipates; its power -F . vr - T . omega >= 0 is the tally ``e_diss_global_damping``).

Signature: ``(f, t, vr, w, m, inertia, alpha) -> (force, torque)`` on the particle, with
``f``, ``t`` its unbalanced force and torque (contacts and gravity) of this force pass,
``vr`` its velocity relative to the box, ``w`` its spin, ``m``, ``inertia`` its mass and
moment of inertia, ``alpha`` the scene's coefficient.

Sources:
- viscous: mass-proportional (Rayleigh) damping F = -alpha m v, the "global" or
  "viscous" damping of dynamic relaxation (Cundall 1987, "Distinct element models of rock
  and soil structure", in Analytical and Computational Methods in Engineering Rock
  Mechanics, ch. 4; Itasca PFC manual, "Mechanical Damping"); applied to the spin as
  -alpha I omega (every degree of freedom, as mass-proportional damping is).
- local: Cundall's local (non-viscous) damping, F_k = -alpha_l |f_k| sign(v_k) per
  component, torque likewise with the spin (Cundall 1987; Itasca PFC "local damping";
  YADE's ``NewtonIntegrator.damping``, which writes it f_k (1 - alpha_l sign(f_k v_k))).
  sign(0) = 0 (YADE's Mathr::Sign).
"""

from __future__ import annotations

from numba import njit

from .contact import LawPart, _stable_module_identities

_ZERO3 = (0.0, 0.0, 0.0)


@njit(cache=True, error_model="numpy")
def global_damping_off(f, t, vr, w, m, inertia, alpha):
    """The OFF variant (never called: its branch is folded away)."""
    return _ZERO3, _ZERO3


@njit(cache=True, error_model="numpy")
def viscous_damping(f, t, vr, w, m, inertia, alpha):
    """F = -alpha m vr, T = -alpha I omega (alpha in 1/s)."""
    a = alpha * m
    b = alpha * inertia
    return (-a * vr[0], -a * vr[1], -a * vr[2]), (-b * w[0], -b * w[1], -b * w[2])


@njit(cache=True, error_model="numpy")
def _sign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@njit(cache=True, error_model="numpy")
def local_damping(f, t, vr, w, m, inertia, alpha):
    """F_k = -alpha |f_k| sign(vr_k), T_k = -alpha |t_k| sign(omega_k) (alpha dimensionless)."""
    force = (
        -alpha * abs(f[0]) * _sign(vr[0]),
        -alpha * abs(f[1]) * _sign(vr[1]),
        -alpha * abs(f[2]) * _sign(vr[2]),
    )
    torque = (
        -alpha * abs(t[0]) * _sign(w[0]),
        -alpha * abs(t[1]) * _sign(w[1]),
        -alpha * abs(t[2]) * _sign(w[2]),
    )
    return force, torque


GLOBAL = {
    "off": LawPart("off", global_damping_off, acts=False),
    "viscous": LawPart("viscous", viscous_damping),
    "local": LawPart("local", local_damping),
}

_stable_module_identities(globals(), __name__)
