"""Single contacts of the reference solver against closed-form results.

Steel 4 mm spheres (45Mn2, PAPER.md Table 1: E 2.04e11 Pa, nu 0.23, rho 7800 kg/m^3)
against a steel floor or each other, box fixed, gravity off.
"""
import math

import numpy as np
import pytest

from reference_solver import (
    Problem,
    achieved_restitution,
    law_coefficient_for_restitution,
    simulate,
)
from reference_solver import restitution as R

RADIUS, RHO, E, NU = 2e-3, 7800.0, 2.04e11, 0.23
MASS = 4.0 / 3.0 * math.pi * RADIUS ** 3 * RHO
# particle-wall and particle-particle (same material) effective modulus
YEFF = 1.0 / (2.0 * (1.0 - NU ** 2) / E)


def sphere_on_floor(vn, e, dt, vt=0.0, mu=None, duration=4e-5, record_every=None):
    """One sphere 0.1 um above the floor, moving down at vn (and along x at vt)."""
    return Problem(
        radius=np.array([RADIUS]), density=np.array([RHO]), youngs=np.array([E]),
        poisson=np.array([NU]), pos=np.array([[0.0, 0.0, RADIUS + 1e-7]]),
        vel=np.array([[vt, 0.0, -vn]]), omega=np.zeros((1, 3)),
        wall_youngs=E, wall_poisson=NU, restitution_pp=e, restitution_pw=e,
        friction_pp=mu, friction_pw=mu, box_size=(0.05, 0.01, 0.01),
        dt=dt, duration=duration, output_interval=record_every or duration, record_particles=True)


def head_on_pair(v_rel, e, dt, duration=4e-5):
    """Two spheres 0.2 um apart on the x axis closing at v_rel (centre-of-mass frame)."""
    return Problem(
        radius=np.full(2, RADIUS), density=np.full(2, RHO), youngs=np.full(2, E),
        poisson=np.full(2, NU),
        pos=np.array([[-RADIUS - 1e-7, 0.0, 5e-3], [RADIUS + 1e-7, 0.0, 5e-3]]),
        vel=np.array([[v_rel / 2, 0.0, 0.0], [-v_rel / 2, 0.0, 0.0]]), omega=np.zeros((2, 3)),
        wall_youngs=E, wall_poisson=NU, restitution_pp=e, restitution_pw=e,
        box_size=(0.05, 0.01, 0.01), dt=dt, duration=duration, output_interval=dt,
        record_particles=True)


def hertz_closed_form(mstar, rstar, ystar, v):
    dmax = (15.0 * mstar * v ** 2 / (16.0 * ystar * math.sqrt(rstar))) ** 0.4
    fmax = 4.0 / 3.0 * ystar * math.sqrt(rstar) * dmax ** 1.5
    tc = 2.868 * (mstar ** 2 / (rstar * ystar ** 2 * v)) ** 0.2
    return dmax, fmax, tc


def contact_interval(t, gap):
    """Start and end of gap < 0 by linear interpolation between output rows."""
    idx = np.nonzero(gap < 0.0)[0]
    i0, i1 = idx[0], idx[-1]
    ts = t[i0 - 1] + (t[i0] - t[i0 - 1]) * gap[i0 - 1] / (gap[i0 - 1] - gap[i0])
    te = t[i1] + (t[i1 + 1] - t[i1]) * gap[i1] / (gap[i1] - gap[i1 + 1])
    return ts, te


# dt = 2e-8 s resolves the 16 us contact with ~800 steps: the Verlet error on delta_max,
# F_max is ~1e-5 and the duration, from interpolated crossings, ~1e-4 (measured), far
# inside the 0.5 % asked for; 2.868 is the closed-form constant rounded to 4 digits
# (exact 2.86807), which alone is 2e-5.
@pytest.mark.parametrize("case", ["wall", "pair"])
def test_elastic_hertz_contact_matches_closed_form(case):
    v, dt = 0.5, 2e-8
    if case == "wall":
        res = simulate(sphere_on_floor(v, 1.0, dt, record_every=dt))
        mstar, rstar = MASS, RADIUS
        gap = res.particles["pos"][:, 0, 2] - RADIUS
    else:
        res = simulate(head_on_pair(v, 1.0, dt))
        mstar, rstar = MASS / 2, RADIUS / 2
        p = res.particles["pos"]
        gap = (p[:, 1, 0] - p[:, 0, 0]) - 2 * RADIUS
    dmax, fmax, tc = hertz_closed_form(mstar, rstar, YEFF, v)
    ts, te = contact_interval(res.columns["t"], gap)
    assert res.info["max_overlap_ratio"] * RADIUS == pytest.approx(dmax, rel=5e-3)
    assert float(np.max(-gap)) == pytest.approx(dmax, rel=5e-3)
    assert res.info["max_normal_force"] == pytest.approx(fmax, rel=5e-3)
    assert te - ts == pytest.approx(tc, rel=5e-3)
    # e = 1: the rebound is elastic (Verlet on a smooth contact: ~1e-6)
    v_out = res.particles["vel"][-1]
    if case == "wall":
        assert v_out[0, 2] == pytest.approx(v, rel=1e-4)
    else:
        assert v_out[1, 0] - v_out[0, 0] == pytest.approx(v, rel=1e-4)
    # the stored elastic energy is zero again and nothing was dissipated
    assert res.columns["e_diss_total"][-1] == pytest.approx(0.0, abs=1e-15)


# ----------------------------------------------------------------------- restitution
def test_restitution_ode_is_converged_and_clip_raises_it():
    """The nondimensional ODE integration behind the mapping: halving the RK4 step moves the
    result by < 1e-6; clipping the attractive tail raises the restitution (0.5 -> 0.5503)."""
    c = math.sqrt(5.0) * (-R.beta_from_coefficient(0.5))
    e_h = R._rebound(c, False, 2e-5)[0]
    e_h2 = R._rebound(c, False, 1e-5)[0]
    assert abs(e_h - e_h2) < 1e-6
    # e = 1: elastic, nondimensional duration 3.21807 = 2.86807 / (3/4)^(2/5)
    e1, tc1, xmax1 = R._rebound(0.0, False, 1e-5)
    assert e1 == pytest.approx(1.0, abs=1e-9)
    assert tc1 * 0.75 ** 0.4 == pytest.approx(2.868, rel=1e-4)
    assert xmax1 == pytest.approx(1.25 ** 0.4, rel=1e-6)
    assert achieved_restitution(0.5, clip=True) == pytest.approx(0.5503, abs=2e-4)
    for e in (0.3, 0.5, 0.6, 0.9):
        assert achieved_restitution(e, clip=True) > e


@pytest.mark.parametrize("clip", [False, True])
@pytest.mark.parametrize("e_target", [0.3, 0.5, 0.6, 0.9])
def test_law_coefficient_inverts_achieved_restitution(e_target, clip):
    coef = law_coefficient_for_restitution(e_target, clip=clip)
    assert 0.0 < coef <= 1.0
    assert achieved_restitution(coef, clip=clip) == pytest.approx(e_target, abs=1e-7)


def test_unreachable_restitution_is_refused():
    with pytest.raises(ValueError, match="e_target"):
        law_coefficient_for_restitution(0.1, clip=True)   # clipped law cannot go below 0.135
    with pytest.raises(ValueError, match="coefficient"):
        achieved_restitution(0.0)


# dt = 5e-8 s gives ~300 steps per contact; the first-order error of dashpots evaluated
# at half-step velocities is then < 5e-4 (measured: 0.3 -> -4e-4, 0.6 -> 2e-4, 0.9 -> 7e-5)
# at both 0.1 and 1 m/s, inside the 0.5 % asked for.
@pytest.mark.parametrize("e_target", [0.3, 0.6, 0.9])
def test_full_solver_achieves_mapped_restitution(e_target):
    coef = law_coefficient_for_restitution(e_target)
    for vn in (0.1, 1.0):
        res = simulate(sphere_on_floor(vn, coef, 5e-8, duration=8e-5))
        e_ach = res.particles["vel"][-1, 0, 2] / vn
        assert e_ach == pytest.approx(e_target, rel=5e-3), (vn, e_ach)


@pytest.mark.parametrize("coef", [0.3, 0.6])
def test_raw_coefficient_achieves_what_the_ode_predicts(coef):
    """Unmapped input: the solver's rebound equals achieved_restitution(coef), for a wall
    contact and a particle pair (velocity- and mass-independent, as the scaling says).
    Measured: without clipping this is the coefficient itself to ~1e-7 (LIGGGHTS' beta
    formula is exact for the delta^(1/4) dashpot)."""
    expected = achieved_restitution(coef)
    res = simulate(sphere_on_floor(0.5, coef, 5e-8, duration=8e-5))
    assert res.particles["vel"][-1, 0, 2] / 0.5 == pytest.approx(expected, rel=5e-3)
    res = simulate(head_on_pair(0.5, coef, 5e-8, duration=8e-5))
    v = res.particles["vel"][-1]
    assert (v[1, 0] - v[0, 0]) / 0.5 == pytest.approx(expected, rel=5e-3)
    assert expected == pytest.approx(coef, abs=1e-6)


# ----------------------------------------------------------------------- oblique impact
def _oblique(e, vn=0.5, vt=2.0, mu=0.3, dt=2e-8):
    assert vt > 3.5 * mu * (1 + e) * vn          # gross sliding throughout the contact
    res = simulate(sphere_on_floor(vn, e, dt, vt=vt, mu=mu))
    v = res.particles["vel"][-1, 0]
    w = res.particles["omega"][-1, 0]
    dvt_rigid = -mu * (1 + e) * vn
    dw_rigid = 5.0 * mu * (1 + e) * vn / (2.0 * RADIUS)
    return (v[0] - vt) / dvt_rigid, w[1] / dw_rigid, v[2] / vn, res


@pytest.mark.parametrize("e", [1.0, 0.9])
def test_oblique_impact_gross_sliding_matches_rigid_body(e):
    """Rebound tangential velocity and spin vs dvt = -mu(1+e)vn, dw = 5 mu(1+e) vn/(2r).

    Measured deviations: e = 1: dvt 0.000 %, dw -0.06 % (LIGGGHTS' lever arm is
    r - delta/2, not r); e = 0.9: +0.40 % and +0.35 %, from the tangential dashpot, which
    LIGGGHTS adds whenever the spring alone is below mu|Fn| (it is not re-capped), and from
    mu|Fn| acting in the short attractive tail of the unclipped normal force.  The micro-
    slip at the start of contact is negligible here.  Tolerance 1 %.
    """
    rvt, rw, en, res = _oblique(e)
    assert en == pytest.approx(e, rel=5e-3)
    assert rvt == pytest.approx(1.0, abs=1e-2)
    assert rw == pytest.approx(1.0, abs=1e-2)
    c = res.columns
    # sliding: Coulomb slip is the main loss; with e = 1 the only one besides the residual
    assert c["e_diss_friction"][-1] > 0.8 * c["e_diss_total"][-1]


def test_oblique_impact_low_restitution_exceeds_coulomb_impulse():
    """Characterises a property of the LIGGGHTS history law (not a solver error): at e = 0.5
    the tangential impulse is ~17 % above mu times the normal impulse.  Two causes,
    measured: mu|Fn| with |Fn| over the attractive tail of the unclipped normal force
    (+6.7 %, from the contact ODE), and the tangential dashpot that is added uncapped on the
    steps where the loading normal force outgrows the spring.  Converged in dt (5e-9 to
    5e-8 s: 1.166-1.169)."""
    rvt, rw, en, _ = _oblique(0.5)
    assert en == pytest.approx(0.5, rel=5e-3)
    assert 1.12 < rvt < 1.22
    assert rw == pytest.approx(rvt, rel=2e-3)
