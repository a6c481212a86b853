"""The contact law as parts, one small function per effect (all ``@njit``, pure, scalars and
3-tuples in and out), composed as LAMMPS' GRANULAR package composes its pair styles: a
normal part, a tangential part and a rolling part, the tangential and rolling ones each with
an OFF variant.  ``NORMAL``, ``TANGENTIAL`` and ``ROLLING`` name the parts a kernel can be
built with (``kernels.make_stepper``); one composer (``kernels.make_stepper.contact``) serves
sphere-sphere and sphere-wall contacts alike.  How to add a part: reference_solver/README.md,
"Adding a law part".

Sources (LIGGGHTS-PUBLIC 3.8):
- effective properties: ``MODEL_PARAMS::createYeff/createGeff`` (``contact_model_constants``
  / ``global_properties.cpp``), ``pair_gran_base.h`` (meff = mi mj/(mi+mj)),
  ``fix_wall_gran.cpp`` / ``granular_wall.h`` (wall: reff = r_i, meff = m_i).
- geometry and relative velocity at the contact: ``surface_model_default.h``.
- normal force: ``normal_model_hertz.h`` (limitForce off, tangential_damping on).
- tangential force: ``tangential_model_history.h``; without a spring, the paper's eq. 4
  (viscous capped by Coulomb: the form of ``tangential_model_no_history.h`` with the
  paper's coefficient gamma_s sqrt(delta)) and eq. 2 (Coulomb sliding) (YANG, ZHAO, HE
  2017; docs/paper.md).
- rolling torque: ``rolling_model_cdt.h``.

Conventions (as LIGGGHTS): ``en`` is the unit normal pointing from j (or the wall) to i;
``vn = (v_i - v_j) . en`` is negative while approaching; forces returned are those on i.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

SQRT_FIVE_SIXTHS = 0.91287092917527685576161630466800355658790782499663875


@njit(cache=True, error_model="numpy")
def effective_moduli(a_i, a_j, b_i, b_j):
    """Yeff = 1/((1-nu_i^2)/E_i + (1-nu_j^2)/E_j),  Geff = 1/(2(2-nu_i)(1+nu_i)/E_i + ...).

    ``a = (1-nu^2)/E`` and ``b = 2(2-nu)(1+nu)/E`` are precomputed per body.
    """
    return 1.0 / (a_i + a_j), 1.0 / (b_i + b_j)


@njit(cache=True, error_model="numpy")
def hertz_normal(yeff, reff, meff, beta, delta, vn):
    """Hertz normal force with the LIGGGHTS delta^(1/4)-weighted dashpot.

    sqrtval = sqrt(reff delta);  Sn = 2 Yeff sqrtval;  kn = 4/3 Yeff sqrtval
    gamman = -2 sqrt(5/6) beta sqrt(Sn meff)   (beta = ln e / sqrt(ln^2 e + pi^2) <= 0)
    Fn = kn delta - gamman vn                  (not clipped at zero: limitForce off)

    Returns (fn_elastic, fn_damping, kn, elastic_energy) with
    elastic_energy = integral of kn delta d(delta) = 2/5 kn delta^2 = 8/15 Yeff sqrt(reff) delta^(5/2).
    """
    sqrtval = math.sqrt(reff * delta)
    sn = 2.0 * yeff * sqrtval
    kn = 4.0 / 3.0 * yeff * sqrtval
    gamman = -2.0 * SQRT_FIVE_SIXTHS * beta * math.sqrt(sn * meff)
    fn_el = kn * delta
    fn_damp = -gamman * vn
    return fn_el, fn_damp, kn, 0.4 * fn_el * delta


@njit(cache=True, error_model="numpy")
def mindlin_tangential_coefficients(geff, reff, meff, beta, delta):
    """kt = St = 8 Geff sqrt(reff delta);  gammat = -2 sqrt(5/6) beta sqrt(St meff)."""
    st = 8.0 * geff * math.sqrt(reff * delta)
    gammat = -2.0 * SQRT_FIVE_SIXTHS * beta * math.sqrt(st * meff)
    return st, gammat


@njit(cache=True, error_model="numpy")
def tangential_history(s1, s2, s3, vt1, vt2, vt3, en1, en2, en3, kt, gammat, mu, fn, dt_shear):
    """LIGGGHTS ``tangential_model_history``: an incremental tangential spring with Coulomb cap.

    shear += vt dt, then its normal component is removed (the history is projected onto
    the current tangent plane, not rotated).  Ft = -kt shear - gammat vt; if the spring
    part exceeds mu |Fn| the spring force is scaled down to mu |Fn|, the history is reset to
    -Ft/kt and the dashpot is dropped for this step (as LIGGGHTS does).

    ``dt_shear`` = 0 evaluates without advancing the history (LIGGGHTS' setup call).

    Returns (s1, s2, s3, fs1, fs2, fs3, fd1, fd2, fd3, slip_energy, stored_energy):
    the new history, the spring (fs) and dashpot (fd) parts of the force on i, the Coulomb
    slip work of this step (mu |Fn| times the slip), 1/2 kt |shear|^2 stored after it.
    """
    if dt_shear > 0.0:
        s1 += vt1 * dt_shear
        s2 += vt2 * dt_shear
        s3 += vt3 * dt_shear
        rsht = s1 * en1 + s2 * en2 + s3 * en3
        s1 -= rsht * en1
        s2 -= rsht * en2
        s3 -= rsht * en3
    shrmag2 = s1 * s1 + s2 * s2 + s3 * s3
    fs1 = -kt * s1
    fs2 = -kt * s2
    fs3 = -kt * s3
    ft_friction = mu * abs(fn)
    fd1 = 0.0
    fd2 = 0.0
    fd3 = 0.0
    slip = 0.0
    # kt |shear| > mu |Fn|, compared squared: the square root only where the spring slips
    if kt * kt * shrmag2 > ft_friction * ft_friction:  # so |shear| > 0 here
        shrmag = math.sqrt(shrmag2)
        ratio = ft_friction / (kt * shrmag)
        fs1 *= ratio
        fs2 *= ratio
        fs3 *= ratio
        s1 = -fs1 / kt
        s2 = -fs2 / kt
        s3 = -fs3 / kt
        # Coulomb work: the capped force times the slip (the part of the displacement the
        # spring did not take), kt (s_trial - s_new) . s_new; YADE's frictionDissipation
        # is defined the same way.  (The spring also loses 1/2 kt |s_trial - s_new|^2
        # more than this, an O(dt^2)-per-step artefact of the truncation; the energy
        # tally books that under the history residual.)
        slip = kt * shrmag2 * ratio * (1.0 - ratio)
    else:
        fd1 = -gammat * vt1
        fd2 = -gammat * vt2
        fd3 = -gammat * vt3
    stored = 0.5 * kt * (s1 * s1 + s2 * s2 + s3 * s3)
    return s1, s2, s3, fs1, fs2, fs3, fd1, fd2, fd3, slip, stored


@njit(cache=True, error_model="numpy")
def viscous_coulomb(vt1, vt2, vt3, gamma_s, mu, fn, delta):
    """The paper's eq. 4 (the Haff-Werner form with a sqrt(delta) coefficient):
    f_t = -min(mu |Fn|, gamma_s sqrt(delta) |v_t|) v_t / |v_t|, no spring and no history,
    v_t the slip velocity of the contact points. LIGGGHTS' ``tangential_model_no_history``
    has the same form with its normal model's gammat instead of gamma_s sqrt(delta).

    Returns (fv1, fv2, fv3, fc1, fc2, fc3): the force on i in the viscous branch (fv) or
    in the Coulomb branch (fc); the other is zero, so the tallies book the two apart."""
    gamma = gamma_s * math.sqrt(delta)
    ft_friction = mu * abs(fn)
    vmag2 = vt1 * vt1 + vt2 * vt2 + vt3 * vt3
    if gamma * gamma * vmag2 <= ft_friction * ft_friction:
        return -gamma * vt1, -gamma * vt2, -gamma * vt3, 0.0, 0.0, 0.0
    c = ft_friction / math.sqrt(vmag2)  # vmag2 > 0 here
    return 0.0, 0.0, 0.0, -c * vt1, -c * vt2, -c * vt3


@njit(cache=True, error_model="numpy")
def coulomb(vt1, vt2, vt3, mu, fn):
    """The paper's eq. 2: f_t = -mu |Fn| v_t / |v_t| (zero while v_t = 0): Coulomb sliding,
    no spring, so no static stick (in explicit steps a contact at rest chatters about
    v_t = 0 by about mu |Fn| dt (1/m* + r^2/I*) a step). Returns the force on i."""
    vmag2 = vt1 * vt1 + vt2 * vt2 + vt3 * vt3
    if vmag2 > 0.0:
        c = mu * abs(fn) / math.sqrt(vmag2)
        return -c * vt1, -c * vt2, -c * vt3
    return 0.0, 0.0, 0.0


@njit(cache=True, error_model="numpy")
def rolling_cdt(w1, w2, w3, en1, en2, en3, mur, fn_elastic, arm):
    """LIGGGHTS ``rolling_model_cdt``: constant directional torque against relative rolling.

    r_torque = mur * (kn delta) * arm * w/|w| with its normal (torsion) part removed;
    the torque on i is -r_torque (on j +r_torque).  Particle-particle: w = omega_i - omega_j,
    arm = reff; wall: w = omega_i, arm = r_i.  (The public source's wall branch multiplies by
    the contact radius cri = r_i - delta/2, but LIGGGHTS 3.8.0 as installed here gives
    exactly r_i: an elastic spin-down on a wall ends at d(omega) = -mur/(0.4 r_i) to 1e-9,
    and the reference matches its final state to ~1e-12 with r_i, but only to ~1e-3 of the
    spin with cri.)
    Note that LIGGGHTS uses the elastic normal force kn delta here, not the total Fn.
    Returns the torque on i.
    """
    wmag = math.sqrt(w1 * w1 + w2 * w2 + w3 * w3)
    if wmag > 0.0:
        c = mur * fn_elastic * arm / wmag
        r1 = c * w1
        r2 = c * w2
        r3 = c * w3
        rn = r1 * en1 + r2 * en2 + r3 * en3
        return -(r1 - rn * en1), -(r2 - rn * en2), -(r3 - rn * en3)
    return 0.0, 0.0, 0.0


@njit(cache=True, error_model="numpy")
def cross(a1, a2, a3, b1, b2, b3):
    return a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1


# ------------------------------------------------------------------ the law's parts
# Each kind of part has one signature, so that the composer calls any part of the kind the
# same way; the 3-vectors are tuples.
#   normal:     (yeff, reff, meff, beta, delta, vn) -> (fn_elastic, fn_damping, elastic_energy)
#   tangential: (history, vt, en, delta, geff, reff, meff, beta, mu, gamma_s, fn, dt_history)
#               -> (history, f_spring, f_dashpot, slip_work, stored_energy)
#   rolling:    (w_rel, en, mur, fn_elastic, arm) -> torque on i
# vn = (v_i - v_j) . en, vt the tangential velocity of the contact points, fn = fn_elastic +
# fn_damping; dt_history = 0: evaluate without advancing the history (a run's set-up).


@njit(cache=True, error_model="numpy")
def normal_hertz(yeff, reff, meff, beta, delta, vn):
    """Hertz with its dashpot (hertz_normal): the elastic and damping parts and the energy."""
    fn_el, fn_damp, _kn, e_el = hertz_normal(yeff, reff, meff, beta, delta, vn)
    return fn_el, fn_damp, e_el


@njit(cache=True, error_model="numpy")
def tangential_off(history, vt, en, delta, geff, reff, meff, beta, mu, gamma_s, fn, dt_history):
    """No tangential force (frictionless); never called: the composer's branch is folded away."""
    z = (0.0, 0.0, 0.0)
    return history, z, z, 0.0, 0.0


@njit(cache=True, error_model="numpy")
def tangential_mindlin_history(history, vt, en, delta, geff, reff, meff, beta, mu, gamma_s, fn, dt_history):
    """Mindlin's stiffness and dashpot (mindlin_tangential_coefficients) on LIGGGHTS' history
    spring with its Coulomb cap (tangential_history)."""
    kt, gammat = mindlin_tangential_coefficients(geff, reff, meff, beta, delta)
    (s1, s2, s3, fs1, fs2, fs3, fd1, fd2, fd3, slip, stored) = tangential_history(
        history[0], history[1], history[2], vt[0], vt[1], vt[2], en[0], en[1], en[2], kt, gammat, mu, fn, dt_history
    )
    return (s1, s2, s3), (fs1, fs2, fs3), (fd1, fd2, fd3), slip, stored


@njit(cache=True, error_model="numpy")
def tangential_viscous_coulomb(history, vt, en, delta, geff, reff, meff, beta, mu, gamma_s, fn, dt_history):
    """The paper's eq. 4 (viscous_coulomb): the viscous branch as the dashpot part, the
    Coulomb branch as the other; nothing stored, no history, no slip booked apart."""
    fv1, fv2, fv3, fc1, fc2, fc3 = viscous_coulomb(vt[0], vt[1], vt[2], gamma_s, mu, fn, delta)
    return history, (fc1, fc2, fc3), (fv1, fv2, fv3), 0.0, 0.0


@njit(cache=True, error_model="numpy")
def tangential_coulomb(history, vt, en, delta, geff, reff, meff, beta, mu, gamma_s, fn, dt_history):
    """The paper's eq. 2 (coulomb): all of the force in the Coulomb part."""
    return history, coulomb(vt[0], vt[1], vt[2], mu, fn), (0.0, 0.0, 0.0), 0.0, 0.0


@njit(cache=True, error_model="numpy")
def rolling_off(w_rel, en, mur, fn_elastic, arm):
    """No rolling resistance; never called: the composer's branch is folded away."""
    return (0.0, 0.0, 0.0)


@njit(cache=True, error_model="numpy")
def rolling_torque_cdt(w_rel, en, mur, fn_elastic, arm):
    """CDT rolling (rolling_cdt)."""
    return rolling_cdt(w_rel[0], w_rel[1], w_rel[2], en[0], en[1], en[2], mur, fn_elastic, arm)


class LawPart(NamedTuple):
    """One part of the contact law and what it needs from the kernels.

    ``fn``: the part's function (the kind's signature above).  ``acts``: False for an OFF
    variant, whose branch in the composer is folded away at compile time (no code, no cost,
    no columns).  ``history``: the part carries a 3-vector per contact from step to step
    (the kernels then keep one per listed pair and per sphere-wall contact, carry it over a
    list rebuild and clear it when the contact opens).  ``spring``: the tangential part's
    f_spring is a spring (its work less what it stores and less the slip work is the
    history residual); False: it is the Coulomb branch of a law without a spring, whose
    work is the friction dissipation (no history column)."""

    name: str
    fn: object
    acts: bool = True
    history: bool = False
    spring: bool = True


NORMAL = {"hertz": LawPart("hertz", normal_hertz)}
TANGENTIAL = {
    "off": LawPart("off", tangential_off, acts=False),
    "mindlin": LawPart("mindlin", tangential_mindlin_history, history=True),
    "viscous_coulomb": LawPart("viscous_coulomb", tangential_viscous_coulomb, spring=False),
    "coulomb": LawPart("coulomb", tangential_coulomb, spring=False),
}
ROLLING = {"off": LawPart("off", rolling_off, acts=False), "cdt": LawPart("cdt", rolling_torque_cdt)}


def _stable_module_identities(namespace, module):
    """Reproducible identities for this module's kernels (see kernels._stable_identity):
    the cached closures of kernels.py pickle the functions they call into their cache key."""
    from numba.core.registry import CPUDispatcher

    for name, obj in list(namespace.items()):
        if isinstance(obj, CPUDispatcher):
            try:
                obj._set_uuid(f"{module}.{name}")
            except Exception:  # pragma: no cover - numba internals changed / already set
                pass


_stable_module_identities(globals(), __name__)
