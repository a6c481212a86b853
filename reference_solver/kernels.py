"""The compiled time-step kernels.

``make_stepper(gravity, friction, rolling, damper, box_motion)`` returns the ``@njit``
kernels of one combination of effects (``Kernels``: ``setup``, ``run_steps`` and the parts
they are made of).  The five flags are closure constants, which numba freezes at compile
time: the branch of an effect that is off is constant-folded away, so a scene without
friction runs, and even contains, no tangential code (tests check the LLVM IR).  Kernels
are cached per combination in-process (``functools.lru_cache``) and on disk (numba
``cache=True``; see "disk cache" below for what that takes with closures).

One step is LIGGGHTS' ``fix nve/sphere`` velocity Verlet:

    v += dt/2 F/m,  omega += dt/2 T/I          (I = 2/5 m r^2)
    x += dt v                                   (box: X += dt V, or X = A sin(2 pi f t))
    F, T = forces(x, v_half, omega_half)        (dashpots see the half-step velocities)
    v += dt/2 F/m,  omega += dt/2 T/I

The force evaluation is composed of one small function per effect (contact.py): Hertz
normal force, history tangential force, CDT rolling torque; gravity and the box force
(spring, dashpot, wall reactions) are a few lines in ``compute_forces``.

Energy tallies.  The two half-kicks that force F_n gives change the kinetic energy by
dt/2 F_n . (v_{n-1/2} + v_n)/2 + dt/2 F_n . (v_n + v_{n+1/2})/2 = dt F_n . v_n + O(dt^3),
so the power of every dissipative force is sampled as F_n . v_n *after* the closing
half-kick and integrated with the trapezoid rule.  To get those powers without a second
pass over the contacts, the force and torque of each mechanism (normal dashpot, tangential
dashpot, tangential spring, rolling torque; particle-particle and particle-wall apart)
are accumulated per body in ``catF``/``catT`` (the box gets the wall reactions in
``catFbox``); sum_i F_i . v_i + T_i . omega_i (+ F_box V) is then the total power of that
mechanism at the contact points.  Coulomb slip is booked per contact when the spring is
capped (mu |Fn| times the slip).  The Hertz spring, the box spring and gravity are
conservative: their energy is stored, not tallied, and the balance closes to the O(dt^2)
energy error of velocity Verlet.
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numba import njit

from .contact import (
    _stable_module_identities,
    cross,
    effective_moduli,
    hertz_normal,
    mindlin_tangential_coefficients,
    rolling_cdt,
    tangential_history,
)

# --- mechanism categories for the power tallies: catF/catT[body, category, xyz], catFbox,
#     plast/pnow and acc[category]
C_NDAMP_PP, C_NDAMP_PW = 0, 1     # normal dashpot
C_TDAMP_PP, C_TDAMP_PW = 2, 3     # tangential dashpot
C_TSPR_PP, C_TSPR_PW = 4, 5       # tangential spring (its work; slip and storage split later)
C_ROLL_PP, C_ROLL_PW = 6, 7       # rolling (CDT) torque
NCAT = 8
# --- further power-integrated tallies
A_DAMPER = 8                      # box dashpot C V^2
A_INPUT = 9                       # harmonic: power of the walls on the particles
A_SLIP_PP, A_SLIP_PW = 10, 11     # Coulomb slip work (booked per contact, not a power)
NACC = 12
# --- box state
B_X, B_V, B_VH, B_F, B_REACT, B_STEP = 0, 1, 2, 3, 4, 5
NBOX = 6
# --- parameters
(P_DT, P_LX, P_LY, P_LZ, P_G, P_BETA_PP, P_BETA_PW, P_MU_PP, P_MU_PW, P_MUR_PP, P_MUR_PW,
 P_AW, P_BW, P_M, P_K, P_C, P_A, P_OMH) = range(18)
NPRM = 18
# --- instantaneous state / diagnostics
S_EN, S_ET_PP, S_ET_PW, S_MAXOV, S_MAXFN, S_OVERFLOW, S_NCONT_PP, S_NCONT_PW = range(8)
NST = 8

FREE, HARMONIC, FIXED = 0, 1, 2
_MOTION_CODE = {"free": FREE, "harmonic": HARMONIC, "fixed": FIXED}

# half-shell stencil: the 13 neighbour cells "after" a cell, so that each pair of cells is
# visited once (pairs inside one cell are handled separately)
_STENCIL = np.array([(dx, dy, dz) for dz in (-1, 0, 1) for dy in (-1, 0, 1) for dx in (-1, 0, 1)
                     if (dz > 0) or (dz == 0 and dy > 0) or (dz == 0 and dy == 0 and dx > 0)],
                    dtype=np.int64)


# the six planes: x-min, x-max, y-min, y-max, floor, lid; normals point into the box
_WALL_NORMALS = np.array([(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0),
                          (0.0, 0.0, 1.0), (0.0, 0.0, -1.0)])

# --- disk cache.  numba keys the cache of a closure on its bytecode and a pickle of its
# closure variables, and it checks only the source file of the function itself.  Three
# things follow for the kernels below, which are closures calling closures and inlining
# the law from contact.py:
#  1. the source hash of contact.py and kernels.py is a closure constant (SRC), so editing
#     the law invalidates the cached kernels;
#  2. a numba dispatcher pickles with a random uuid, so each kernel gets a reproducible one
#     (_stable_identity) or every process would miss the cache;
#  3. compiled closures are named by qualified name plus a per-process counter, so each
#     kernel's name carries its flag combination (see make_stepper.kernel), or two
#     combinations loaded from the cache in one process could link each other's code.


def _source_key() -> int:
    import hashlib
    import pathlib
    h = hashlib.sha256()
    for f in ("contact.py", "kernels.py"):
        h.update((pathlib.Path(__file__).with_name(f)).read_bytes())
    return int(h.hexdigest()[:15], 16) | 1          # never 0


_SOURCE_KEY = _source_key()


def _stable_identity(dispatcher, name, key):
    """Give a kernel built inside make_stepper a reproducible identity.

    numba keys its disk cache of a closure on a pickle of the closure's variables; the
    kernels here close over each other, and a numba dispatcher pickles with a random uuid,
    so without this every process would miss the cache and recompile (~6 s).  The uuid
    is derived from the flags and the source hash instead.  (Semi-private numba API: if it
    ever goes away the kernels still work, they are just compiled every time.)
    """
    try:
        dispatcher._set_uuid(f"reference_solver.kernels.{name}:{key}")
    except Exception:  # pragma: no cover - numba internals changed
        pass
    return dispatcher


@njit(cache=True, error_model="numpy", inline="always")
def touching(pos, radius, i, j):
    """Cheap overlap test, so that the contact evaluation only runs for touching pairs."""
    d1 = pos[i, 0] - pos[j, 0]
    d2 = pos[i, 1] - pos[j, 1]
    d3 = pos[i, 2] - pos[j, 2]
    rs = radius[i] + radius[j]
    return d1 * d1 + d2 * d2 + d3 * d3 < rs * rs


@njit(cache=True, error_model="numpy")
def build_cells(pos, x_lo, ly, cell, grid, cell_head, cell_fill, cell_items, pcell):
    """Linked cells in the box frame by counting sort: O(N + n_cells), deterministic order.

    The cell edge is >= the largest diameter, so every contact is between the same or
    adjacent cells.  Indices are clamped, so a particle that left the box still bins
    (escape is detected and reported by the driver).  After the call the particles of
    cell c are cell_items[cell_head[c]:cell_head[c+1]], in increasing index order.
    """
    ncx, ncy, ncz = grid[0], grid[1], grid[2]
    ncell = ncx * ncy * ncz
    n = pos.shape[0]
    for c in range(ncell + 1):
        cell_head[c] = 0
    for i in range(n):
        ix = int((pos[i, 0] - x_lo) / cell[0])
        iy = int((pos[i, 1] + 0.5 * ly) / cell[1])
        iz = int(pos[i, 2] / cell[2])
        ix = min(max(ix, 0), ncx - 1)
        iy = min(max(iy, 0), ncy - 1)
        iz = min(max(iz, 0), ncz - 1)
        c = (iz * ncy + iy) * ncx + ix
        pcell[i] = c
        cell_head[c + 1] += 1
    for c in range(ncell):
        cell_head[c + 1] += cell_head[c]
        cell_fill[c] = cell_head[c]
    for i in range(n):
        c = pcell[i]
        cell_items[cell_fill[c]] = i
        cell_fill[c] += 1


@njit(cache=True, error_model="numpy", inline="always")
def add_pair_category(catF, catT, cat, i, j, g1, g2, g3, en1, en2, en3, cri, crj, with_torque):
    """Book the tangential/normal force g (on i; -g on j) of one mechanism on both bodies."""
    catF[i, cat, 0] += g1
    catF[i, cat, 1] += g2
    catF[i, cat, 2] += g3
    catF[j, cat, 0] -= g1
    catF[j, cat, 1] -= g2
    catF[j, cat, 2] -= g3
    if with_torque:
        q1, q2, q3 = cross(en1, en2, en3, g1, g2, g3)
        catT[i, cat, 0] -= cri * q1
        catT[i, cat, 1] -= cri * q2
        catT[i, cat, 2] -= cri * q3
        catT[j, cat, 0] -= crj * q1
        catT[j, cat, 1] -= crj * q2
        catT[j, cat, 2] -= crj * q3


@njit(cache=True, error_model="numpy", inline="always")
def add_wall_category(catF, catT, catFbox, cat, i, g1, g2, g3, en1, en2, en3, cr, with_torque):
    """Book the force g of one mechanism on particle i; the box gets the reaction -g (x only
    matters: the box moves along x)."""
    catF[i, cat, 0] += g1
    catF[i, cat, 1] += g2
    catF[i, cat, 2] += g3
    catFbox[cat] -= g1
    if with_torque:
        q1, q2, q3 = cross(en1, en2, en3, g1, g2, g3)
        catT[i, cat, 0] -= cr * q1
        catT[i, cat, 1] -= cr * q2
        catT[i, cat, 2] -= cr * q3


_stable_module_identities(globals(), __name__)


class Kernels(NamedTuple):
    """The compiled functions of one flag combination (setup and run_steps drive a run;
    the others are exposed for inspection)."""
    setup: object
    run_steps: object
    compute_forces: object
    pp_contact: object
    pw_contact: object
    sample_powers: object


@lru_cache(maxsize=None)
def make_stepper(gravity: bool, friction: bool, rolling: bool, damper: bool, box_motion: str,
                 cache: bool = True):
    """Build the kernels for one combination of effects (see module docstring).

    setup(hold, *state): evaluate forces without advancing the tangential history (as
        LIGGGHTS' setup before a run) and sample the tally powers at the current state.
    run_steps(nsteps, hold, *state): advance nsteps Verlet steps.
    ``hold`` (runtime) keeps the box at rest at its current X (settling stage).
    """
    GRAVITY = bool(gravity)
    FRICTION = bool(friction)
    ROLLING = bool(rolling)
    DAMPER = bool(damper)
    MOTION = _MOTION_CODE[box_motion]
    if DAMPER and MOTION != FREE:
        raise ValueError("damper needs box_motion='free'")
    STENCIL = _STENCIL
    NSTENCIL = _STENCIL.shape[0]
    WALL_NORMALS = _WALL_NORMALS
    SRC = _SOURCE_KEY            # see "disk cache" above
    KEY = f"{GRAVITY}-{FRICTION}-{ROLLING}-{DAMPER}-{MOTION}-{cache}-{SRC}"
    TAG = f"g{GRAVITY:d}f{FRICTION:d}r{ROLLING:d}d{DAMPER:d}_{box_motion}"

    def kernel(fn, inline="never"):
        """@njit, named per flag combination (see "disk cache" above)."""
        fn.__name__ = f"{fn.__name__}_{TAG}"
        fn.__qualname__ = f"{fn.__qualname__}_{TAG}"
        jit = njit(cache=cache, error_model="numpy", inline=inline)
        return _stable_identity(jit(fn), fn.__name__, KEY)

    def inlined_kernel(fn):
        # the contact kernels take ~25 arrays: as real calls, numba's reference counting
        # of every array argument would cost ~1 us per contact; inlined it vanishes
        return kernel(fn, inline="always")

    # ------------------------------------------------------------- particle-particle
    @inlined_kernel
    def pp_contact(i, j, dt_shear, pos, vel, omega, force, torque, mass, radius, amat, bmat,
                   prm, h_par, h_sh, h_cnt, h_par2, h_sh2, h_cnt2, catF, catT, acc, st):
        """One sphere-sphere contact, i < j (the history is stored in row i)."""
        if SRC == 0:           # never true; makes SRC part of the cache key (see "disk cache")
            return
        d1 = pos[i, 0] - pos[j, 0]
        d2 = pos[i, 1] - pos[j, 1]
        d3 = pos[i, 2] - pos[j, 2]
        rsq = d1 * d1 + d2 * d2 + d3 * d3
        ri = radius[i]
        rj = radius[j]
        radsum = ri + rj
        if rsq >= radsum * radsum:
            return                    # not touching: no force, and no history carried over
        r = math.sqrt(rsq)
        en1 = d1 / r
        en2 = d2 / r
        en3 = d3 / r
        delta = radsum - r
        reff = ri * rj / radsum
        meff = mass[i] * mass[j] / (mass[i] + mass[j])
        yeff, geff = effective_moduli(amat[i], amat[j], bmat[i], bmat[j])
        vr1 = vel[i, 0] - vel[j, 0]
        vr2 = vel[i, 1] - vel[j, 1]
        vr3 = vel[i, 2] - vel[j, 2]
        vn = vr1 * en1 + vr2 * en2 + vr3 * en3
        fn_el, fn_damp, kn, e_el = hertz_normal(yeff, reff, meff, prm[P_BETA_PP], delta, vn)
        fn = fn_el + fn_damp
        f1 = fn * en1
        f2 = fn * en2
        f3 = fn * en3
        ti1 = ti2 = ti3 = 0.0          # torque on i
        tj1 = tj2 = tj3 = 0.0          # torque on j
        add_pair_category(catF, catT, C_NDAMP_PP, i, j, fn_damp * en1, fn_damp * en2,
                          fn_damp * en3, en1, en2, en3, 0.0, 0.0, False)
        st[S_EN] += e_el
        st[S_NCONT_PP] += 1.0
        if FRICTION:
            # relative velocity of the contact points (surface_model_default.h), lever arms
            # are LIGGGHTS' contact radii cr = r - delta/2
            cri = ri - 0.5 * delta
            crj = rj - 0.5 * delta
            x1, x2, x3 = cross(cri * omega[i, 0] + crj * omega[j, 0],
                               cri * omega[i, 1] + crj * omega[j, 1],
                               cri * omega[i, 2] + crj * omega[j, 2], en1, en2, en3)
            vt1 = vr1 - vn * en1 - x1
            vt2 = vr2 - vn * en2 - x2
            vt3 = vr3 - vn * en3 - x3
            kt, gammat = mindlin_tangential_coefficients(geff, reff, meff, prm[P_BETA_PP], delta)
            s1 = s2 = s3 = 0.0                       # a new contact starts unloaded
            for k in range(h_cnt[i]):
                if h_par[i, k] == j:
                    s1 = h_sh[i, k, 0]
                    s2 = h_sh[i, k, 1]
                    s3 = h_sh[i, k, 2]
                    break
            (s1, s2, s3, fs1, fs2, fs3, fd1, fd2, fd3, slip, stored) = tangential_history(
                s1, s2, s3, vt1, vt2, vt3, en1, en2, en3, kt, gammat, prm[P_MU_PP], fn, dt_shear)
            k = h_cnt2[i]
            if k < h_par2.shape[1]:
                h_par2[i, k] = j
                h_sh2[i, k, 0] = s1
                h_sh2[i, k, 1] = s2
                h_sh2[i, k, 2] = s3
                h_cnt2[i] = k + 1
            else:
                st[S_OVERFLOW] = 1.0
            ft1 = fs1 + fd1
            ft2 = fs2 + fd2
            ft3 = fs3 + fd3
            f1 += ft1
            f2 += ft2
            f3 += ft3
            # torque on i: (-cri en) x Ft, on j: (crj en) x (-Ft)   (tangential_model_history.h)
            c1, c2, c3 = cross(en1, en2, en3, ft1, ft2, ft3)
            ti1 = -cri * c1
            ti2 = -cri * c2
            ti3 = -cri * c3
            tj1 = -crj * c1
            tj2 = -crj * c2
            tj3 = -crj * c3
            add_pair_category(catF, catT, C_TDAMP_PP, i, j, fd1, fd2, fd3, en1, en2, en3, cri, crj, True)
            add_pair_category(catF, catT, C_TSPR_PP, i, j, fs1, fs2, fs3, en1, en2, en3, cri, crj, True)
            acc[A_SLIP_PP] += slip
            st[S_ET_PP] += stored
        if ROLLING:
            rt1, rt2, rt3 = rolling_cdt(omega[i, 0] - omega[j, 0], omega[i, 1] - omega[j, 1],
                                        omega[i, 2] - omega[j, 2], en1, en2, en3,
                                        prm[P_MUR_PP], fn_el, reff)
            ti1 += rt1
            ti2 += rt2
            ti3 += rt3
            tj1 -= rt1
            tj2 -= rt2
            tj3 -= rt3
            catT[i, C_ROLL_PP, 0] += rt1
            catT[i, C_ROLL_PP, 1] += rt2
            catT[i, C_ROLL_PP, 2] += rt3
            catT[j, C_ROLL_PP, 0] -= rt1
            catT[j, C_ROLL_PP, 1] -= rt2
            catT[j, C_ROLL_PP, 2] -= rt3
        force[i, 0] += f1
        force[i, 1] += f2
        force[i, 2] += f3
        force[j, 0] -= f1
        force[j, 1] -= f2
        force[j, 2] -= f3
        torque[i, 0] += ti1
        torque[i, 1] += ti2
        torque[i, 2] += ti3
        torque[j, 0] += tj1
        torque[j, 1] += tj2
        torque[j, 2] += tj3
        ov = delta / min(ri, rj)
        if ov > st[S_MAXOV]:
            st[S_MAXOV] = ov
        if abs(fn) > st[S_MAXFN]:
            st[S_MAXFN] = abs(fn)

    # ------------------------------------------------------------- particle-wall
    @inlined_kernel
    def pw_contact(i, w, dist, en1, en2, en3, vwx, dt_shear, vel, omega, force, torque, mass,
                   radius, amat, bmat, prm, wsh, catF, catT, catFbox, acc, st, box):
        """Particle i against analytic plane w at distance dist (centre to plane), unit
        normal en pointing into the box, plane velocity (vwx, 0, 0).  As fix wall/gran:
        reff = r_i, meff = m_i, the wall's own E, nu."""
        if SRC == 0:           # never true; makes SRC part of the cache key (see "disk cache")
            return
        ri = radius[i]
        delta = ri - dist
        if delta <= 0.0:
            if FRICTION:
                wsh[i, w, 0] = 0.0
                wsh[i, w, 1] = 0.0
                wsh[i, w, 2] = 0.0
            return
        meff = mass[i]
        yeff, geff = effective_moduli(amat[i], prm[P_AW], bmat[i], prm[P_BW])
        vr1 = vel[i, 0] - vwx
        vr2 = vel[i, 1]
        vr3 = vel[i, 2]
        vn = vr1 * en1 + vr2 * en2 + vr3 * en3
        fn_el, fn_damp, kn, e_el = hertz_normal(yeff, ri, meff, prm[P_BETA_PW], delta, vn)
        fn = fn_el + fn_damp
        f1 = fn * en1
        f2 = fn * en2
        f3 = fn * en3
        t1 = t2 = t3 = 0.0
        add_wall_category(catF, catT, catFbox, C_NDAMP_PW, i, fn_damp * en1, fn_damp * en2,
                          fn_damp * en3, en1, en2, en3, 0.0, False)
        st[S_EN] += e_el
        st[S_NCONT_PW] += 1.0
        cr = ri - 0.5 * delta     # LIGGGHTS' lever arm for walls too (surface_model_default.h)
        if FRICTION:
            x1, x2, x3 = cross(cr * omega[i, 0], cr * omega[i, 1], cr * omega[i, 2], en1, en2, en3)
            vt1 = vr1 - vn * en1 - x1
            vt2 = vr2 - vn * en2 - x2
            vt3 = vr3 - vn * en3 - x3
            kt, gammat = mindlin_tangential_coefficients(geff, ri, meff, prm[P_BETA_PW], delta)
            (s1, s2, s3, fs1, fs2, fs3, fd1, fd2, fd3, slip, stored) = tangential_history(
                wsh[i, w, 0], wsh[i, w, 1], wsh[i, w, 2], vt1, vt2, vt3, en1, en2, en3,
                kt, gammat, prm[P_MU_PW], fn, dt_shear)
            wsh[i, w, 0] = s1
            wsh[i, w, 1] = s2
            wsh[i, w, 2] = s3
            ft1 = fs1 + fd1
            ft2 = fs2 + fd2
            ft3 = fs3 + fd3
            f1 += ft1
            f2 += ft2
            f3 += ft3
            c1, c2, c3 = cross(en1, en2, en3, ft1, ft2, ft3)
            t1 = -cr * c1
            t2 = -cr * c2
            t3 = -cr * c3
            add_wall_category(catF, catT, catFbox, C_TDAMP_PW, i, fd1, fd2, fd3, en1, en2, en3, cr, True)
            add_wall_category(catF, catT, catFbox, C_TSPR_PW, i, fs1, fs2, fs3, en1, en2, en3, cr, True)
            acc[A_SLIP_PW] += slip
            st[S_ET_PW] += stored
        if ROLLING:
            # arm r_i: what LIGGGHTS 3.8.0 does for walls (measured, see rolling_cdt)
            rt1, rt2, rt3 = rolling_cdt(omega[i, 0], omega[i, 1], omega[i, 2], en1, en2, en3,
                                        prm[P_MUR_PW], fn_el, ri)
            t1 += rt1
            t2 += rt2
            t3 += rt3
            catT[i, C_ROLL_PW, 0] += rt1
            catT[i, C_ROLL_PW, 1] += rt2
            catT[i, C_ROLL_PW, 2] += rt3
        force[i, 0] += f1
        force[i, 1] += f2
        force[i, 2] += f3
        torque[i, 0] += t1
        torque[i, 1] += t2
        torque[i, 2] += t3
        box[B_REACT] -= f1        # the wall pushes the box back (x: the only free direction)
        ov = delta / ri
        if ov > st[S_MAXOV]:
            st[S_MAXOV] = ov
        if abs(fn) > st[S_MAXFN]:
            st[S_MAXFN] = abs(fn)

    # ------------------------------------------------------------- all forces
    @kernel
    def compute_forces(dt_shear, hold, pos, vel, omega, force, torque, mass, radius, amat, bmat,
                       box, prm, grid, cellsz, cell_head, cell_fill, cell_items, pcell,
                       h_par, h_sh, h_cnt, h_par2, h_sh2, h_cnt2, wsh, catF, catT, catFbox, acc, st):
        if SRC == 0:           # never true; makes SRC part of the cache key (see "disk cache")
            return
        n = pos.shape[0]
        for i in range(n):
            for d in range(3):
                force[i, d] = 0.0
                torque[i, d] = 0.0
        for c in range(NCAT):
            catFbox[c] = 0.0
        # per-body mechanism accumulators (only those of effects that are on are used)
        for i in range(n):
            for d in range(3):
                catF[i, C_NDAMP_PP, d] = 0.0
                catF[i, C_NDAMP_PW, d] = 0.0
                if FRICTION:
                    for c in range(C_TDAMP_PP, C_TSPR_PW + 1):
                        catF[i, c, d] = 0.0
                        catT[i, c, d] = 0.0
                if ROLLING:
                    catT[i, C_ROLL_PP, d] = 0.0
                    catT[i, C_ROLL_PW, d] = 0.0
        st[S_EN] = 0.0
        st[S_ET_PP] = 0.0
        st[S_ET_PW] = 0.0
        st[S_NCONT_PP] = 0.0
        st[S_NCONT_PW] = 0.0
        box[B_REACT] = 0.0
        if GRAVITY:
            g = prm[P_G]
            for i in range(n):
                force[i, 2] -= mass[i] * g
        X = box[B_X]
        lx, ly, lz = prm[P_LX], prm[P_LY], prm[P_LZ]
        x_lo = X - 0.5 * lx
        # ---- particle-particle: linked cells, half-shell stencil
        build_cells(pos, x_lo, ly, cellsz, grid, cell_head, cell_fill, cell_items, pcell)
        if FRICTION:
            for i in range(n):
                h_cnt2[i] = 0
        ncx, ncy, ncz = grid[0], grid[1], grid[2]
        for iz in range(ncz):
            for iy in range(ncy):
                for ix in range(ncx):
                    c = (iz * ncy + iy) * ncx + ix
                    for p in range(cell_head[c], cell_head[c + 1]):
                        i = cell_items[p]
                        # s = 0: the rest of i's own cell; s >= 1: the half-shell neighbours
                        # (one call site, so the contact kernel is inlined once)
                        for s in range(NSTENCIL + 1):
                            if s == 0:
                                q0 = p + 1
                                q1 = cell_head[c + 1]
                            else:
                                jx = ix + STENCIL[s - 1, 0]
                                jy = iy + STENCIL[s - 1, 1]
                                jz = iz + STENCIL[s - 1, 2]
                                if jx < 0 or jx >= ncx or jy < 0 or jy >= ncy or jz < 0 or jz >= ncz:
                                    continue
                                c2 = (jz * ncy + jy) * ncx + jx
                                q0 = cell_head[c2]
                                q1 = cell_head[c2 + 1]
                            for q in range(q0, q1):
                                j = cell_items[q]
                                if not touching(pos, radius, i, j):
                                    continue
                                pp_contact(min(i, j), max(i, j), dt_shear, pos, vel, omega,
                                           force, torque, mass, radius, amat, bmat, prm, h_par,
                                           h_sh, h_cnt, h_par2, h_sh2, h_cnt2, catF, catT, acc, st)
        if FRICTION:
            # the new contact list becomes the history (contacts that opened are dropped)
            for i in range(n):
                m = h_cnt2[i]
                h_cnt[i] = m
                for k in range(m):
                    h_par[i, k] = h_par2[i, k]
                    h_sh[i, k, 0] = h_sh2[i, k, 0]
                    h_sh[i, k, 1] = h_sh2[i, k, 1]
                    h_sh[i, k, 2] = h_sh2[i, k, 2]
        # ---- particle-wall: six analytic planes moving with the box at (vh, 0, 0)
        vh = box[B_VH]
        x_hi = X + 0.5 * lx
        for i in range(n):
            ri = radius[i]
            for w in range(6):
                # plane w: distance of the centre to it and its unit normal into the box
                if w == 0:
                    dist = pos[i, 0] - x_lo
                elif w == 1:
                    dist = x_hi - pos[i, 0]
                elif w == 2:
                    dist = pos[i, 1] + 0.5 * ly
                elif w == 3:
                    dist = 0.5 * ly - pos[i, 1]
                elif w == 4:
                    dist = pos[i, 2]
                else:
                    dist = lz - pos[i, 2]
                if dist >= ri:
                    if FRICTION:
                        # contact open: forget its history (LIGGGHTS zeroes c_history)
                        wsh[i, w, 0] = 0.0
                        wsh[i, w, 1] = 0.0
                        wsh[i, w, 2] = 0.0
                    continue
                pw_contact(i, w, dist, WALL_NORMALS[w, 0], WALL_NORMALS[w, 1], WALL_NORMALS[w, 2],
                           vh, dt_shear, vel, omega, force, torque, mass, radius, amat, bmat, prm,
                           wsh, catF, catT, catFbox, acc, st, box)
        # ---- the box: M X'' = -k X - C V + (wall reactions)_x
        if MOTION == FREE:
            if hold:
                box[B_F] = 0.0
            else:
                fb = -prm[P_K] * X + box[B_REACT]
                if DAMPER:
                    fb -= prm[P_C] * vh      # dashpot sees the half-step velocity, like the particles
                box[B_F] = fb

    # ------------------------------------------------------------- tally powers
    @kernel
    def sample_powers(hold, vel, omega, box, prm, catF, catT, catFbox, pw):
        """Power delivered by each mechanism at the current (full-step) velocities."""
        if SRC == 0:           # never true; makes SRC part of the cache key (see "disk cache")
            return
        n = vel.shape[0]
        V = box[B_V]
        for c in range(NCAT + 2):
            pw[c] = 0.0
        for c in range(NCAT):
            pw[c] = catFbox[c] * V          # the box's share (zero for particle-particle)
        # one pass over the bodies: power = F . v + T . omega per mechanism
        for i in range(n):
            v1, v2, v3 = vel[i, 0], vel[i, 1], vel[i, 2]
            w1, w2, w3 = omega[i, 0], omega[i, 1], omega[i, 2]
            for c in (C_NDAMP_PP, C_NDAMP_PW):
                pw[c] += catF[i, c, 0] * v1 + catF[i, c, 1] * v2 + catF[i, c, 2] * v3
            if FRICTION:
                for c in range(C_TDAMP_PP, C_TSPR_PW + 1):
                    pw[c] += (catF[i, c, 0] * v1 + catF[i, c, 1] * v2 + catF[i, c, 2] * v3
                              + catT[i, c, 0] * w1 + catT[i, c, 1] * w2 + catT[i, c, 2] * w3)
            if ROLLING:
                for c in (C_ROLL_PP, C_ROLL_PW):
                    pw[c] += catT[i, c, 0] * w1 + catT[i, c, 1] * w2 + catT[i, c, 2] * w3
        if DAMPER:
            if not hold:
                pw[A_DAMPER] = -prm[P_C] * box[B_VH] * V
        if MOTION == HARMONIC:
            if not hold:
                # walls on particles: -(reaction on the box), times the wall velocity
                pw[A_INPUT] = -box[B_REACT] * V

    @kernel
    def setup(hold, pos, vel, omega, force, torque, mass, radius, amat, bmat, box, prm, grid,
              cellsz, cell_head, cell_fill, cell_items, pcell, h_par, h_sh, h_cnt, h_par2, h_sh2,
              h_cnt2, wsh, catF, catT, catFbox, acc, st, plast):
        if SRC == 0:           # never true; makes SRC part of the cache key (see "disk cache")
            return
        compute_forces(0.0, hold, pos, vel, omega, force, torque, mass, radius, amat, bmat, box,
                       prm, grid, cellsz, cell_head, cell_fill, cell_items, pcell, h_par, h_sh,
                       h_cnt, h_par2, h_sh2, h_cnt2, wsh, catF, catT, catFbox, acc, st)
        sample_powers(hold, vel, omega, box, prm, catF, catT, catFbox, plast)

    @kernel
    def run_steps(nsteps, hold, pos, vel, omega, force, torque, mass, inv_mass, inv_inertia,
                  radius, amat, bmat, box, prm, grid, cellsz, cell_head, cell_fill, cell_items,
                  pcell, h_par, h_sh, h_cnt, h_par2, h_sh2, h_cnt2, wsh, catF, catT, catFbox,
                  acc, st, plast, pnow):
        if SRC == 0:           # never true; makes SRC part of the cache key (see "disk cache")
            return
        n = pos.shape[0]
        dt = prm[P_DT]
        dth = 0.5 * dt
        for _ in range(nsteps):
            # ---- first half-kick
            for i in range(n):
                for d in range(3):
                    vel[i, d] += dth * force[i, d] * inv_mass[i]
                    omega[i, d] += dth * torque[i, d] * inv_inertia[i]
            if MOTION == FREE:
                if not hold:
                    box[B_V] += dth * box[B_F] / prm[P_M]
            # ---- drift
            for i in range(n):
                for d in range(3):
                    pos[i, d] += dt * vel[i, d]
            box[B_STEP] += 1.0
            if hold:
                box[B_VH] = 0.0
            elif MOTION == FREE:
                box[B_VH] = box[B_V]
                box[B_X] += dt * box[B_V]
            elif MOTION == HARMONIC:
                # prescribed: the drift velocity is the exact chord of X(t) over the step
                xn = prm[P_A] * math.sin(prm[P_OMH] * box[B_STEP] * dt)
                box[B_VH] = (xn - box[B_X]) / dt
                box[B_X] = xn
            # ---- forces at x_{n+1} with half-step velocities
            compute_forces(dt, hold, pos, vel, omega, force, torque, mass, radius, amat, bmat,
                           box, prm, grid, cellsz, cell_head, cell_fill, cell_items, pcell,
                           h_par, h_sh, h_cnt, h_par2, h_sh2, h_cnt2, wsh, catF, catT, catFbox,
                           acc, st)
            # ---- second half-kick
            for i in range(n):
                for d in range(3):
                    vel[i, d] += dth * force[i, d] * inv_mass[i]
                    omega[i, d] += dth * torque[i, d] * inv_inertia[i]
            if MOTION == FREE:
                if not hold:
                    box[B_V] += dth * box[B_F] / prm[P_M]
            elif MOTION == HARMONIC:
                if not hold:
                    box[B_V] = prm[P_A] * prm[P_OMH] * math.cos(prm[P_OMH] * box[B_STEP] * dt)
            # ---- tallies: trapezoid of the sampled powers
            sample_powers(hold, vel, omega, box, prm, catF, catT, catFbox, pnow)
            for c in range(NCAT + 1):           # mechanisms and damper: dissipated energy
                acc[c] -= dth * (plast[c] + pnow[c])
                plast[c] = pnow[c]
            acc[A_INPUT] += dth * (plast[A_INPUT] + pnow[A_INPUT])
            plast[A_INPUT] = pnow[A_INPUT]
            if st[S_OVERFLOW] != 0.0:
                return

    return Kernels(setup, run_steps, compute_forces, pp_contact, pw_contact, sample_powers)
