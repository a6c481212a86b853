"""The compiled time-step kernels.

``make_stepper(gravity, tangential, rolling, damper, box_motion, parallel=, drive=, normal=, damping=)``
returns the ``@njit`` kernels of one combination of effects and law parts (``Kernels``).
The flags and the parts' declarations (contact.LawPart) are closure constants, which numba
freezes at compile time: the branch of an effect or law part that is off is folded away,
so a scene without friction runs, and even contains, no tangential code (tests check the
LLVM IR).  Kernels are cached per combination in-process (``functools.cache``) and on disk
(numba ``cache=True``; see "disk cache" below).

State is passed as a few named structures (``Bodies``, ``Params``, ``Neighbours``,
``Walls``, ``Contacts`` for the pairs and the walls, ``Tallies`` and the ``box`` array),
not as positional arrays.

One step (``run_steps``) is LIGGGHTS' ``fix nve/sphere`` velocity Verlet, and reads as
jax-md's ``velocity_verlet``, part by part:

    half kick    v += dt/2 F/m,  omega += dt/2 T/I     (I = 2/5 m r^2)
    drift        x += dt v
    box          its half kick and drift (X += dt V, or X = A sin(2 pi f t))
    neighbours   a new Verlet list if a sphere went more than skin/2
    pair pass    F, T of the pairs at x_{n+1}, v_{n+1/2} (dashpots see the half step)
    walls        the six planes' contacts
    damping      the global damping of each sphere's motion relative to the box (damping.py;
                 none when off); then the closing half kick v += dt/2 F/m
    box          its force and closing half kick
    tallies      each mechanism's power at v_{n+1}, trapezoid-integrated

A part works block by block (``half_kick``, ``drift``, ``pair_block``, ``wall_block``,
``power_block`` take a block's range), and the loops over blocks are threaded in the
threaded build.  The contact law is one composer (``contact``) of three parts, normal,
tangential and rolling (contact.py: NORMAL, TANGENTIAL, ROLLING), the same for pairs and
walls.

Contacts.  Candidate pairs come from a Verlet list (``Neighbours``): every pair i < j
closer than r_i + r_j + skin, sorted by (i, j), rebuilt from linked cells only when some
sphere has moved more than skin/2 since the last build (then no pair outside the list
can touch; LIGGGHTS' ``neighbor skin`` / ``neigh_modify check yes``).  The tangential
history lives in the pair's slot and is carried to the new list by a merge of the two
sorted lists.  The six walls are analytic planes tested per sphere.  The pair pass and the
walls write the contacts that touch into ``Contacts``: compacted (each block's touching
contacts in its own rows, in the order met) and in columns, which is what the power
samples read.

Determinism with threads.  Each pair writes its force and torques into its own load
(``Neighbours.load``), and each sphere then gathers the loads of its pairs in a fixed
order (its partners by increasing index): no two threads add into the same number.  The
serial build skips the loads: its pair pass adds each pair into its two spheres at
once, and since the list is sorted by (i, j) a sphere receives its pairs in that same
order (first those it is the second sphere of, then its own), so the sums are the
gather's, bit for bit, at a third less memory traffic.
Sums over contacts (energies, tallies, counts) are taken in nblk fixed blocks of the
pair or sphere range, each summed in order, and the blocks are then added in block
order: the result is bit-identical for any thread count (the serial kernel runs the
very same blocks).  nblk = Tallies.blk rows, set by the driver from the number of spheres.
The threaded loops take the blocks in a spread order (block_order) so that the threads share
the dense bottom of a bed; a block's sums do not depend on when it is computed.

Energy tallies.  The two half-kicks that force F_n gives change the kinetic energy by
dt/2 F_n . (v_{n-1/2} + v_n)/2 + dt/2 F_n . (v_n + v_{n+1/2})/2 = dt F_n . v_n + O(dt^3),
so the power of every dissipative force is sampled as F_n . v_n *after* the closing
half-kick and integrated with the trapezoid rule.  The power of one mechanism's force g
at a contact (on i; -g on j, or the reaction on the wall) with torques -cr (en x g) is
g . (v_i - v_j - (cr_i omega_i + cr_j omega_j) x en): the velocity of the contact
points, from the contact's columns: en, lever arms and force parts (normal dashpot,
tangential dashpot, tangential spring, rolling torque; particle-particle and particle-wall
apart).
Coulomb slip is booked per contact when the spring is capped (mu |Fn| times the slip).
The Hertz spring, the box spring and gravity are conservative: their energy is stored,
not tallied, and the balance closes to the O(dt^2) energy error of velocity Verlet.
"""

from __future__ import annotations

import math
from functools import cache
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .contact import NORMAL as NORMAL_PARTS
from .contact import ROLLING as ROLLING_PARTS
from .contact import TANGENTIAL as TANGENTIAL_PARTS
from .contact import _stable_module_identities, effective_moduli
from .damping import GLOBAL as DAMPING_PARTS

# --- mechanism categories of the power tallies: plast/pnow and acc[category]
C_NDAMP_PP, C_NDAMP_PW = 0, 1  # normal dashpot
C_TDAMP_PP, C_TDAMP_PW = 2, 3  # tangential dashpot
C_TSPR_PP, C_TSPR_PW = 4, 5  # tangential spring (its work; slip and storage split later)
C_ROLL_PP, C_ROLL_PW = 6, 7  # rolling (CDT) torque
NCAT = 8
# --- further power-integrated tallies
A_DAMPER = 8  # box dashpot C V^2
A_INPUT = 9  # harmonic: power of the walls on the particles; drive: power of the force on the box
A_GDAMP = 10  # global damping: -F . (v - v_box) - T . omega
NPOW = 11  # the sampled powers (plast/pnow): the mechanisms, then A_DAMPER .. A_GDAMP
A_SLIP_PP, A_SLIP_PW = 11, 12  # Coulomb slip work (booked per contact, not a power)
NACC = 13
# --- box state
B_X, B_V, B_VH, B_F, B_REACT, B_STEP = 0, 1, 2, 3, 4, 5
NBOX = 6
# --- instantaneous state / diagnostics
S_EN, S_ET_PP, S_ET_PW, S_MAXOV, S_MAXFN, S_OVERFLOW, S_NCONT_PP, S_NCONT_PW = range(8)
NST = 8

# --- a pair's load (Neighbours.load[k]), what the threaded gather reads: force on i, torques on i and j
L_F, L_TI, L_TJ = 0, 3, 6
NLOAD = 9
# --- a pair's constants (Neighbours.const[k]), set when the list is built
P_REFF, P_MEFF, P_YEFF, P_GEFF = 0, 1, 2, 3
NCONST = 4

# --- the per-block sums (Tallies.blk[block, column]); see "Determinism" above
(
    K_EN,
    K_ET_PP,
    K_ET_PW,
    K_NC_PP,
    K_NC_PW,
    K_SLIP_PP,
    K_SLIP_PW,
    K_REACT,
    K_MAXOV,
    K_MAXFN,
    K_DISP,
    K_GX_ND,
    K_GX_TD,
    K_GX_TS,
    K_GDAMP,
    K_DREACT,
) = range(16)
K_POW = 16  # K_POW + category: power of that mechanism
NBS = K_POW + NCAT
NBLK = 64  # at most; the count depends on the number of spheres only, never on the threads

FREE, HARMONIC, FIXED = 0, 1, 2
_MOTION_CODE = {"free": FREE, "harmonic": HARMONIC, "fixed": FIXED}

# the six planes: x-min, x-max, y-min, y-max, floor, lid; normals point into the box
_WALL_NORMALS = np.array(
    [(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, -1.0)]
)


class Bodies(NamedTuple):
    """The spheres: state (n, 3) and constants (n,).  ``amat = (1-nu^2)/E`` and
    ``bmat = 2(2-nu)(1+nu)/E`` are the per-body parts of Yeff and Geff (the pairs' are
    combined in ``Neighbours.const`` at each list build); ``yeff_wall``, ``geff_wall``
    are the sphere's Yeff and Geff against the walls, set once by the driver.  ``fdamp``,
    ``tdamp``: the global damping's force and torque of the last force pass (one row when
    it is off)."""

    pos: np.ndarray
    vel: np.ndarray
    omega: np.ndarray
    force: np.ndarray
    torque: np.ndarray
    mass: np.ndarray
    inv_mass: np.ndarray
    inv_inertia: np.ndarray
    radius: np.ndarray
    amat: np.ndarray
    bmat: np.ndarray
    yeff_wall: np.ndarray
    geff_wall: np.ndarray
    fdamp: np.ndarray
    tdamp: np.ndarray


class Params(NamedTuple):
    """Constants of a run (SI).  beta = ln e / sqrt(ln^2 e + pi^2) of the law's coefficient;
    a_wall, b_wall as Bodies.amat/bmat for the wall material; omega_h = 2 pi f."""

    dt: float
    lx: float
    ly: float
    lz: float
    gravity: float
    beta_pp: float
    beta_pw: float
    mu_pp: float
    mu_pw: float
    mur_pp: float
    mur_pw: float
    gamma_pp: float  # gamma_s of the paper's eq. 4 (tangential part viscous_coulomb), N s m^-3/2
    gamma_pw: float
    a_wall: float
    b_wall: float
    box_mass: float
    box_stiffness: float
    box_damper: float
    amplitude: float
    omega_h: float
    drive_force: float
    omega_d: float
    skin: float
    damping: float  # the global damping's coefficient: alpha (1/s, viscous) or alpha_l (local)


class Neighbours(NamedTuple):
    """Verlet list of the pairs i < j within r_i + r_j + skin, sorted by (i, j), and per pair
    its tangential history (a law part with ``history``), open flag and constants.  The pairs of sphere i, by increasing
    partner index, are ``adj[adj_start[i]:adj_mid[i]]`` (i is the pair's second sphere)
    and ``adj[adj_mid[i]:adj_start[i+1]]`` (its first).  The force and torques of a pair
    that does not touch are zero in its ``load``, so the gather reads them unconditionally.
    ``const`` holds the pair's reff = ri rj/(ri+rj), meff = mi mj/(mi+mj), Yeff, Geff.
    ``meta = [pairs, builds]``.  The cell arrays are the linked cells the list is built
    from (edge >= 2 r_max + skin)."""

    pi: np.ndarray
    pj: np.ndarray
    active: np.ndarray
    shear: np.ndarray
    load: np.ndarray
    const: np.ndarray
    adj_start: np.ndarray
    adj_mid: np.ndarray
    adj: np.ndarray
    adj_fill: np.ndarray
    x_ref: np.ndarray
    old_pi: np.ndarray
    old_pj: np.ndarray
    old_shear: np.ndarray
    meta: np.ndarray
    grid: np.ndarray
    cellsz: np.ndarray
    cell_head: np.ndarray
    cell_fill: np.ndarray
    cell_items: np.ndarray
    pcell: np.ndarray


class Walls(NamedTuple):
    """Sphere-wall contacts, per sphere i and plane w: history and open flag."""

    shear: np.ndarray
    active: np.ndarray


class Contacts(NamedTuple):
    """The touching contacts of the last force pass, compacted and in columns: what the
    power samples of the tallies read (one for the pairs, one for the walls).

    Block b's contacts (see "Determinism") are rows ``first .. first + count[b] - 1`` with
    ``first`` the block's first pair (pairs) or 6 x its first sphere (walls), in pair (or
    sphere, then plane) order: each block writes its own rows, and a block's sums run over
    its contacts in the order the pair pass met them.  ``i``, ``j``: the spheres (a wall's
    j is its plane, 0..5); ``en`` (3, m): the unit normal to i; ``fnd``: the normal dashpot
    force along en; ``cri``, ``crj``: the lever arms; ``fd``, ``fs`` (3, m): the tangential
    dashpot and spring parts on i; ``rt`` (3, m): the rolling torque on i.  The columns of a
    part that is off have one row and are never touched."""

    count: np.ndarray
    i: np.ndarray
    j: np.ndarray
    en: np.ndarray
    fnd: np.ndarray
    cri: np.ndarray
    crj: np.ndarray
    fd: np.ndarray
    fs: np.ndarray
    rt: np.ndarray


class Tallies(NamedTuple):
    """acc: integrated energies [NACC]; st: instantaneous state [NST]; plast/pnow: the
    sampled powers of the last and this step; blk: the per-block sums; order: the blocks
    in the order the threaded loops take them (block_order)."""

    acc: np.ndarray
    st: np.ndarray
    plast: np.ndarray
    pnow: np.ndarray
    blk: np.ndarray
    order: np.ndarray


def block_order(nblk: int) -> np.ndarray:
    """0 .. nblk-1 in bit-reversed order (0, 32, 16, 48, ... for 64 blocks, those >= nblk
    left out). numba hands each thread one run of consecutive loop indices; in this order
    every such run holds blocks spread evenly over the spheres. In block order one thread
    would take the dense bottom of a settled bed, whose spheres come first: at 7,000 spheres
    the first half of the pair list holds 63 % of the touching pairs and every floor
    contact. The order changes no sum (see "Determinism"); the serial build keeps 0 .. nblk-1."""
    bits = max(1, (nblk - 1).bit_length())
    rev = [int(format(q, f"0{bits}b")[::-1], 2) for q in range(1 << bits)]
    return np.array([b for b in rev if b < nblk], dtype=np.int64)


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
    for f in ("contact.py", "damping.py", "kernels.py"):
        h.update((pathlib.Path(__file__).with_name(f)).read_bytes())
    return int(h.hexdigest()[:15], 16) | 1  # never 0


_SOURCE_KEY = _source_key()


def _stable_identity(dispatcher, name, key):
    """Give a kernel built inside make_stepper a reproducible identity.

    numba keys its disk cache of a closure on a pickle of the closure's variables; the
    kernels here close over each other, and a numba dispatcher pickles with a random uuid,
    so without this every process would miss the cache and recompile.  The uuid is
    derived from the flags and the source hash instead.  (Semi-private numba API: if it
    ever goes away the kernels still work, they are just compiled every time.)
    """
    try:
        dispatcher._set_uuid(f"reference_solver.kernels.{name}:{key}")
    except Exception:  # pragma: no cover - numba internals changed
        pass
    return dispatcher


# ------------------------------------------------------------------ 3-vectors as tuples
@njit(cache=True, error_model="numpy", inline="always")
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=True, error_model="numpy", inline="always")
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True, error_model="numpy", inline="always")
def axpy(s, a, b):
    """s a + b."""
    return (s * a[0] + b[0], s * a[1] + b[1], s * a[2] + b[2])


@njit(cache=True, error_model="numpy", inline="always")
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(cache=True, error_model="numpy", inline="always")
def row(a, i, c=0):
    """a[i, c:c+3] as a tuple."""
    return (a[i, c], a[i, c + 1], a[i, c + 2])


@njit(cache=True, error_model="numpy", inline="always")
def put(a, i, c, v):
    """a[i, c:c+3] = v."""
    a[i, c] = v[0]
    a[i, c + 1] = v[1]
    a[i, c + 2] = v[2]


@njit(cache=True, error_model="numpy", inline="always")
def col(a, c):
    """a[0:3, c] as a tuple (a column of a (3, m) array)."""
    return (a[0, c], a[1, c], a[2, c])


@njit(cache=True, error_model="numpy", inline="always")
def put_col(a, c, v):
    """a[0:3, c] = v."""
    a[0, c] = v[0]
    a[1, c] = v[1]
    a[2, c] = v[2]


@njit(cache=True, error_model="numpy", inline="always")
def block(b, m, nblk):
    """Range [lo, hi) of block b of nblk over m items."""
    return (b * m) // nblk, ((b + 1) * m) // nblk


@njit(cache=True, error_model="numpy")
def build_cells(pos, x_lo, ly, cell, grid, cell_head, cell_fill, cell_items, pcell):
    """Linked cells in the box frame by counting sort: O(N + n_cells), deterministic order.

    Indices are clamped, so a particle that left the box still bins (escape is detected
    and reported by the driver).  After the call the particles of cell c are
    cell_items[cell_head[c]:cell_head[c+1]], in increasing index order.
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


_stable_module_identities(globals(), __name__)

ZERO3 = (0.0, 0.0, 0.0)


class Kernels(NamedTuple):
    """The compiled functions of one combination of effects and law parts (setup and
    run_steps drive a run; the step's parts and the law are exposed for inspection, tests
    and bench/bench_reference.py's split of a step)."""

    setup: object
    run_steps: object
    neighbours: object
    pair_pass: object
    wall_pass: object
    sample_powers: object
    contact: object
    pair_contact: object
    wall_contact: object
    damping: object


def _law_part(table, kind, name):
    try:
        return table[name]
    except KeyError:
        raise ValueError(f"{kind}={name!r}: must be one of {sorted(table)}") from None


@cache
def make_stepper(
    gravity: bool,
    tangential: str,
    rolling: str,
    damper: bool,
    box_motion: str,
    cache: bool = True,
    parallel: bool = False,
    drive: bool = False,
    normal: str = "hertz",
    damping: str = "off",
):
    """Build the kernels for one combination of effects and law parts (module docstring).

    ``normal``, ``tangential``, ``rolling``: the names of the law's parts in
    contact.NORMAL, contact.TANGENTIAL, contact.ROLLING ("off" is the OFF variant);
    ``damping``: the global damping's form in damping.GLOBAL ("off": none).
    setup(hold, bodies, nb, walls, pairs, wall_contacts, prm, box, tallies): build the
        neighbour list, evaluate forces without advancing the tangential history (as
        LIGGGHTS' setup before a run) and sample the tally powers at the current state.
    run_steps(nsteps, hold, bodies, nb, walls, pairs, wall_contacts, prm, box, tallies):
        advance nsteps steps.
    ``hold`` (runtime) keeps the box at rest at its current X (settling stage).
    ``parallel`` compiles the loops over blocks as threaded loops (numba prange); the
    serial kernels run the same blocks in order, so the results are the same bits.
    ``drive`` (free box only) adds F0 sin(omega_d t) to the box force, t = step dt from
    the release, and tallies its power F V into the input work.
    """
    NORMAL_PART = _law_part(NORMAL_PARTS, "normal", normal)
    TANGENTIAL_PART = _law_part(TANGENTIAL_PARTS, "tangential", tangential)
    ROLLING_PART = _law_part(ROLLING_PARTS, "rolling", rolling)
    normal_force = NORMAL_PART.fn
    tangential_force = TANGENTIAL_PART.fn
    rolling_torque = ROLLING_PART.fn
    TANGENTIAL = TANGENTIAL_PART.acts  # a tangential force: lever arms, its contact columns, its tallies
    HISTORY = TANGENTIAL_PART.history  # ... that carries a history from step to step
    ROLLING = ROLLING_PART.acts
    DAMPING_PART = _law_part(DAMPING_PARTS, "damping", damping)
    damping_law = DAMPING_PART.fn
    DAMPING = DAMPING_PART.acts
    GRAVITY = bool(gravity)
    DAMPER = bool(damper)
    MOTION = _MOTION_CODE[box_motion]
    PARALLEL = bool(parallel)
    DRIVE = bool(drive)
    if DAMPER and MOTION != FREE:
        raise ValueError("damper needs box_motion='free'")
    if DRIVE and MOTION != FREE:
        raise ValueError("drive needs box_motion='free'")
    WALL_NORMALS = _WALL_NORMALS
    SRC = _SOURCE_KEY  # see "disk cache" above
    LAW = f"{NORMAL_PART.name}_{TANGENTIAL_PART.name}_{ROLLING_PART.name}" + (
        f"_{DAMPING_PART.name}" if DAMPING else ""  # (the names of the kernels without it as before)
    )
    KEY = f"{GRAVITY}-{LAW}-{DAMPER}-{MOTION}-{PARALLEL}-{DRIVE}-{cache}-{SRC}"
    TAG = f"g{GRAVITY:d}d{DAMPER:d}p{PARALLEL:d}" + ("F" if DRIVE else "") + f"_{box_motion}_{LAW}"

    def kernel(fn, inline="never", threaded=False):
        """@njit, named per flag combination (see "disk cache" above)."""
        fn.__name__ = f"{fn.__name__}_{TAG}"
        fn.__qualname__ = f"{fn.__qualname__}_{TAG}"
        jit = njit(cache=cache, error_model="numpy", inline=inline, parallel=threaded and PARALLEL)
        return _stable_identity(jit(fn), fn.__name__, KEY)

    def inlined_kernel(fn):
        # the per-contact kernels take several structures of arrays: as real calls, numba's
        # reference counting of every array would cost ~1 us per contact; inlined it vanishes
        return kernel(fn, inline="always")

    def block_kernel(fn):
        # a block's share of a step part, which takes the structures: inlined into the
        # serial loops; a real call (a few ns) in the threaded build, where numba (0.68)
        # drops the stores into a structure's arrays made by a function inlined into a
        # prange loop (bench/trace_identity.py caught it: no force at all on two threads)
        return kernel(fn, inline="never" if PARALLEL else "always")

    def threaded_kernel(fn):
        return kernel(fn, threaded=True)

    def step_kernel(fn):
        # a part of the step: inlined into the serial stepping loop (a real call costs the
        # reference counting of every array of the structures, ~1 us a step at 70 spheres);
        # a real call in the threaded build, whose loops numba outlines per call site
        return kernel(fn, inline="never" if PARALLEL else "always", threaded=True)

    # ------------------------------------------------------------- the contact law
    @inlined_kernel
    def contact(
        en, delta, vr, w_arm, w_roll, yeff, geff, reff, meff, beta, mu, mur, roll_arm, gamma_s, history, dt_history
    ):
        """One contact, sphere-sphere or sphere-wall (LIGGGHTS: one model for both): the
        normal, tangential and rolling parts (contact.py), each as built.

        en: unit normal to i; delta: overlap; vr: v_i - v_j (the wall's velocity for a wall);
        w_arm = cr_i omega_i + cr_j omega_j (lever arms: LIGGGHTS' contact radii r - delta/2),
        so that the contact points slide at vr - vn en - w_arm x en (surface_model_default.h);
        w_roll: the relative spin the rolling torque opposes, roll_arm its arm.
        Returns (fn_elastic, fn_damping, elastic energy, new history, spring and dashpot
        parts of the tangential force on i, Coulomb slip work, tangential stored energy,
        rolling torque on i).
        """
        vn = dot(vr, en)
        fn_el, fn_damp, e_el = normal_force(yeff, reff, meff, beta, delta, vn)
        fs = ZERO3
        fd = ZERO3
        slip = 0.0
        stored = 0.0
        rt = ZERO3
        if TANGENTIAL:
            vt = sub(axpy(-vn, en, vr), cross(w_arm, en))
            history, fs, fd, slip, stored = tangential_force(
                history, vt, en, delta, geff, reff, meff, beta, mu, gamma_s, fn_el + fn_damp, dt_history
            )
        if ROLLING:
            rt = rolling_torque(w_roll, en, mur, fn_el, roll_arm)
        return fn_el, fn_damp, e_el, history, fs, fd, slip, stored, rt

    # (a plain call for numba, inlined by LLVM: scalars and 3-tuples in and out, so no
    # reference counting; inlined into the threaded loops at numba's level instead, it
    # trips the parfors array analysis on the unpacked tuples)
    @kernel
    def contact_load(en, fn, fs, fd, rt, cri, crj):
        """Force on i and torques on i and j of one contact from its parts: the normal force
        fn along en, the tangential force Ft = fs + fd at the contact point, the rolling
        torque rt on i.  Ft acts at -cri en from i's centre and -Ft at +crj en from j's:
        torque on i (-cri en) x Ft, on j (crj en) x (-Ft)  (tangential_model_history.h);
        rolling: +rt on i, -rt on j (rolling_model_cdt.h).  Force on j: -F."""
        f = (fn * en[0], fn * en[1], fn * en[2])
        ti = ZERO3
        tj = ZERO3
        if TANGENTIAL:
            ft = axpy(1.0, fs, fd)
            f = axpy(1.0, f, ft)
            c = cross(en, ft)
            ti = (-cri * c[0], -cri * c[1], -cri * c[2])
            tj = (-crj * c[0], -crj * c[1], -crj * c[2])
        if ROLLING:
            ti = axpy(1.0, ti, rt)
            tj = sub(tj, rt)
        return f, ti, tj

    # (the per-contact functions take and return scalars and 3-tuples only: an inlined
    # function with array arguments and branches keeps numba's reference counting of
    # every array, ~50 ns a call; the block loops below read and write the arrays)
    @inlined_kernel
    def pair_contact(d, rsq, ri, rj, reff, meff, yeff, geff, vr, wi, wj, history, prm, dt_history):
        """Sphere i on sphere j (touching), d = x_i - x_j: the force on i and the torques
        on i and j, and the parts the contact's columns keep (see Contacts)."""
        r = math.sqrt(rsq)
        inv_r = 1.0 / r
        en = (d[0] * inv_r, d[1] * inv_r, d[2] * inv_r)
        delta = ri + rj - r
        cri = 0.0
        crj = 0.0
        w_arm = ZERO3
        w_roll = ZERO3
        if TANGENTIAL:
            cri = ri - 0.5 * delta
            crj = rj - 0.5 * delta
            w_arm = axpy(cri, wi, axpy(crj, wj, ZERO3))
        if ROLLING:
            w_roll = sub(wi, wj)
        fn_el, fn_damp, e_el, history, fs, fd, slip, stored, rt = contact(
            en, delta, vr, w_arm, w_roll, yeff, geff, reff, meff, prm.beta_pp, prm.mu_pp, prm.mur_pp, reff, prm.gamma_pp,
            history, dt_history,
        )  # fmt: skip
        fn = fn_el + fn_damp
        f, ti, tj = contact_load(en, fn, fs, fd, rt, cri, crj)
        ov = delta / min(ri, rj)
        return f, ti, tj, en, fn_damp, cri, crj, fd, fs, rt, history, e_el, slip, stored, abs(fn), ov

    @inlined_kernel
    def wall_contact(en, dist, ri, mi, yeff, geff, vr, wi, history, prm, dt_history):
        """Sphere i on a plane with unit normal en (into the box) at distance dist < r_i,
        vr = v_i - v_wall.  As fix wall/gran: reff = r_i, meff = m_i, the wall's own E, nu.
        Returns the force and torque on i (the box gets the reaction -F, its x part) and
        the parts the contact's columns keep."""
        delta = ri - dist
        cr = ri - 0.5 * delta  # LIGGGHTS' lever arm for walls too (surface_model_default.h)
        w_arm = ZERO3
        w_roll = ZERO3
        if TANGENTIAL:
            w_arm = (cr * wi[0], cr * wi[1], cr * wi[2])
        if ROLLING:
            w_roll = wi
        # rolling arm r_i: what LIGGGHTS 3.8.0 does for walls (measured, see rolling_cdt)
        fn_el, fn_damp, e_el, history, fs, fd, slip, stored, rt = contact(
            en, delta, vr, w_arm, w_roll, yeff, geff, ri, mi, prm.beta_pw, prm.mu_pw, prm.mur_pw, ri, prm.gamma_pw,
            history, dt_history,
        )  # fmt: skip
        fn = fn_el + fn_damp
        f, t, _ = contact_load(en, fn, fs, fd, rt, cr, 0.0)  # the wall's torque is not needed
        return f, t, fn_damp, cr, fd, fs, rt, history, e_el, slip, stored, abs(fn), delta / ri

    @inlined_kernel
    def contact_powers(en, fnd, cri, crj, fd, fs, rt, vr, wi, wj):
        """Power of each mechanism (normal dashpot, tangential dashpot, tangential spring,
        rolling) of one contact at velocities vr = v_i - v_j (or - v_wall), spins wi, wj
        (a wall: wj = 0, crj = 0): g . (vr - (cri wi + crj wj) x en) for a force g,
        rt . (wi - wj) for the rolling torque."""
        p_nd = fnd * dot(en, vr)
        p_td = 0.0
        p_ts = 0.0
        p_roll = 0.0
        if TANGENTIAL:
            vc = sub(vr, cross(axpy(cri, wi, axpy(crj, wj, ZERO3)), en))
            p_td = dot(fd, vc)
            p_ts = dot(fs, vc)
        if ROLLING:
            p_roll = dot(rt, sub(wi, wj))
        return p_nd, p_td, p_ts, p_roll

    @inlined_kernel
    def global_damping(f, t, vr, w, m, inertia, alpha):
        """The global damping's force and torque on one sphere (damping.py, as built):
        f, t its unbalanced force and torque, vr its velocity relative to the box."""
        if DAMPING:
            return damping_law(f, t, vr, w, m, inertia, alpha)
        return ZERO3, ZERO3

    # ------------------------------------------------------------- a block's share of a part
    # (spheres lo .. hi-1 or pairs lo .. hi-1; inlined into the step's loops over blocks)
    @block_kernel
    def half_kick(bodies, lo, hi, dth):
        """v += dt/2 F/m,  omega += dt/2 T/I."""
        vel = bodies.vel
        omega = bodies.omega
        for i in range(lo, hi):
            im = dth * bodies.inv_mass[i]
            ii = dth * bodies.inv_inertia[i]
            for d in range(3):
                vel[i, d] += im * bodies.force[i, d]
                omega[i, d] += ii * bodies.torque[i, d]

    @block_kernel
    def damping_block(b, lo, hi, bodies, prm, box, blk):
        """Spheres lo .. hi-1 of block b: the global damping at the half-step velocities
        relative to the box's (which the dashpots see too), added to their force and torque
        and kept for the power samples; its reaction on the box (x) into blk[b]."""
        vel = bodies.vel
        omega = bodies.omega
        vb = box[B_VH]
        react = 0.0
        for i in range(lo, hi):
            f = row(bodies.force, i)
            t = row(bodies.torque, i)
            vr = (vel[i, 0] - vb, vel[i, 1], vel[i, 2])
            fd, td = global_damping(f, t, vr, row(omega, i), bodies.mass[i], 1.0 / bodies.inv_inertia[i], prm.damping)
            put(bodies.force, i, 0, axpy(1.0, f, fd))
            put(bodies.torque, i, 0, axpy(1.0, t, td))
            put(bodies.fdamp, i, 0, fd)
            put(bodies.tdamp, i, 0, td)
            react -= fd[0]
        blk[b, K_DREACT] = react

    @block_kernel
    def damping_power_block(b, lo, hi, bodies, box, blk):
        """The global damping's power on spheres lo .. hi-1 at the current velocities,
        relative to the box: F . (v - v_box) + T . omega, into blk[b]."""
        V = box[B_V]
        vel = bodies.vel
        p = 0.0
        for i in range(lo, hi):
            fd = row(bodies.fdamp, i)
            vr = (vel[i, 0] - V, vel[i, 1], vel[i, 2])
            p += dot(fd, vr) + dot(row(bodies.tdamp, i), row(bodies.omega, i))
        blk[b, K_GDAMP] = p

    @block_kernel
    def drift(bodies, x_ref, lo, hi, dt):
        """x += dt v; returns the largest squared distance a sphere has gone since the
        neighbour list was built."""
        pos = bodies.pos
        far = 0.0
        for i in range(lo, hi):
            d2 = 0.0
            for d in range(3):
                pos[i, d] += dt * bodies.vel[i, d]
                s = pos[i, d] - x_ref[i, d]
                d2 += s * s
            far = max(far, d2)
        return far

    @block_kernel
    def gather(bodies, nb, prm, lo, hi):
        """Threaded build: each sphere's force and torque from gravity and its pairs' loads,
        in partner order (see "Determinism")."""
        mass = bodies.mass
        load = nb.load
        adj = nb.adj
        for i in range(lo, hi):
            f = ZERO3
            if GRAVITY:
                f = (0.0, 0.0, -mass[i] * prm.gravity)
            t = ZERO3
            for a in range(nb.adj_start[i], nb.adj_mid[i]):  # i second: -F and the torque on j
                k = adj[a]
                f = sub(f, row(load, k, L_F))
                t = axpy(1.0, t, row(load, k, L_TJ))
            for a in range(nb.adj_mid[i], nb.adj_start[i + 1]):  # i first
                k = adj[a]
                f = axpy(1.0, f, row(load, k, L_F))
                t = axpy(1.0, t, row(load, k, L_TI))
            put(bodies.force, i, 0, f)
            put(bodies.torque, i, 0, t)

    @block_kernel
    def pair_block(b, lo, hi, dt_history, bodies, nb, pc, prm, blk):
        """The listed pairs lo .. hi-1 of block b: the law on those that touch, their
        force into the spheres (serial) or into their loads (threaded), their columns into
        the block's rows of ``pc``, the block's sums into ``blk[b]``."""
        pos = bodies.pos
        vel = bodies.vel
        omega = bodies.omega
        radius = bodies.radius
        force = bodies.force
        torque = bodies.torque
        pi = nb.pi
        pj = nb.pj
        active = nb.active
        shear = nb.shear
        load = nb.load
        const = nb.const
        # the block's sums in locals, stored once at the end of the block: the same
        # additions in the same order as into blk (the same bits), and no thread writes
        # into the cache line of a neighbouring block's row for every contact (false sharing)
        e_sum = 0.0
        nc = 0.0
        slip_sum = 0.0
        stored_sum = 0.0
        max_ov = 0.0
        max_fn = 0.0
        c = lo  # the block's next row of pc
        for k in range(lo, hi):
            i = pi[k]
            j = pj[k]
            d = sub(row(pos, i), row(pos, j))
            rsq = dot(d, d)
            radsum = radius[i] + radius[j]
            if rsq >= radsum * radsum:
                if active[k]:  # it opened: no force, and no history carried over
                    active[k] = 0
                    if PARALLEL:
                        for q in range(NLOAD):
                            load[k, q] = 0.0
                    if HISTORY:
                        put(shear, k, 0, ZERO3)
                continue
            active[k] = 1
            h_old = ZERO3
            if HISTORY:
                h_old = row(shear, k)
            (f, ti, tj, en, fnd, cri, crj, fd, fs, rt, h_new, e_el, slip, stored, fn, ov) = pair_contact(
                d, rsq, radius[i], radius[j], const[k, P_REFF], const[k, P_MEFF], const[k, P_YEFF],
                const[k, P_GEFF], sub(row(vel, i), row(vel, j)), row(omega, i), row(omega, j), h_old, prm,
                dt_history,
            )  # fmt: skip
            if PARALLEL:
                put(load, k, L_F, f)
                put(load, k, L_TI, ti)
                put(load, k, L_TJ, tj)
            else:  # pair order is each sphere's gather order: the same sums, the same bits
                put(force, i, 0, axpy(1.0, row(force, i), f))
                put(torque, i, 0, axpy(1.0, row(torque, i), ti))
                put(force, j, 0, sub(row(force, j), f))
                put(torque, j, 0, axpy(1.0, row(torque, j), tj))
            if HISTORY:
                put(shear, k, 0, h_new)
            pc.i[c] = i
            pc.j[c] = j
            put_col(pc.en, c, en)
            pc.fnd[c] = fnd
            if TANGENTIAL:
                pc.cri[c] = cri
                pc.crj[c] = crj
                put_col(pc.fd, c, fd)
                put_col(pc.fs, c, fs)
                slip_sum += slip
                stored_sum += stored
            if ROLLING:
                put_col(pc.rt, c, rt)
            c += 1
            e_sum += e_el
            nc += 1.0
            max_ov = max(max_ov, ov)
            max_fn = max(max_fn, fn)
        pc.count[b] = c - lo
        blk[b, K_EN] = e_sum
        blk[b, K_NC_PP] = nc
        blk[b, K_SLIP_PP] = slip_sum
        blk[b, K_ET_PP] = stored_sum
        blk[b, K_MAXOV] = max_ov
        blk[b, K_MAXFN] = max_fn

    @block_kernel
    def wall_block(b, lo, hi, dt_history, bodies, walls, wc, prm, box, blk):
        """Spheres lo .. hi-1 of block b on the six analytic planes moving with the box at
        (vh, 0, 0): their force added into the spheres', their columns into the block's
        rows of ``wc``, the block's sums into ``blk[b]`` (its energy, overlap and force
        continue the pair pass's sums of block b, as in one pass)."""
        pos = bodies.pos
        vel = bodies.vel
        omega = bodies.omega
        radius = bodies.radius
        mass = bodies.mass
        force = bodies.force
        torque = bodies.torque
        wact = walls.active
        wshear = walls.shear
        vh = box[B_VH]
        x_lo = box[B_X] - 0.5 * prm.lx
        x_hi = box[B_X] + 0.5 * prm.lx
        half_ly = 0.5 * prm.ly
        e_sum = blk[b, K_EN]
        max_ov = blk[b, K_MAXOV]
        max_fn = blk[b, K_MAXFN]
        nc = 0.0
        react = 0.0
        slip_pw = 0.0
        stored_pw = 0.0
        gx_nd = 0.0
        gx_td = 0.0
        gx_ts = 0.0
        c = 6 * lo  # the block's next row of wc
        for i in range(lo, hi):
            f = row(force, i)
            t = row(torque, i)
            ri = radius[i]
            for w in range(6):
                if w == 0:
                    dist = pos[i, 0] - x_lo
                elif w == 1:
                    dist = x_hi - pos[i, 0]
                elif w == 2:
                    dist = pos[i, 1] + half_ly
                elif w == 3:
                    dist = half_ly - pos[i, 1]
                elif w == 4:
                    dist = pos[i, 2]
                else:
                    dist = prm.lz - pos[i, 2]
                if dist >= ri:
                    if wact[i, w]:
                        wact[i, w] = 0
                        if HISTORY:
                            # contact open: forget its history (LIGGGHTS zeroes c_history)
                            wshear[i, w, 0] = 0.0
                            wshear[i, w, 1] = 0.0
                            wshear[i, w, 2] = 0.0
                    continue
                wact[i, w] = 1
                en = (WALL_NORMALS[w, 0], WALL_NORMALS[w, 1], WALL_NORMALS[w, 2])
                h_old = ZERO3
                if HISTORY:
                    h_old = (wshear[i, w, 0], wshear[i, w, 1], wshear[i, w, 2])
                vr = (vel[i, 0] - vh, vel[i, 1], vel[i, 2])
                (fw, tw, fnd, cr, fd, fs, rt, h_new, e_el, slip, stored, fn, ov) = wall_contact(
                    en, dist, ri, mass[i], bodies.yeff_wall[i], bodies.geff_wall[i], vr, row(omega, i), h_old, prm,
                    dt_history,
                )  # fmt: skip
                f = axpy(1.0, f, fw)
                t = axpy(1.0, t, tw)
                wc.i[c] = i
                wc.j[c] = w
                put_col(wc.en, c, en)
                wc.fnd[c] = fnd
                gx_nd += fnd * en[0]
                if HISTORY:
                    wshear[i, w, 0] = h_new[0]
                    wshear[i, w, 1] = h_new[1]
                    wshear[i, w, 2] = h_new[2]
                if TANGENTIAL:
                    wc.cri[c] = cr
                    put_col(wc.fd, c, fd)
                    put_col(wc.fs, c, fs)
                    gx_td += fd[0]
                    gx_ts += fs[0]
                    slip_pw += slip
                    stored_pw += stored
                if ROLLING:
                    put_col(wc.rt, c, rt)
                c += 1
                e_sum += e_el
                nc += 1.0
                react -= fw[0]  # the wall pushes the box back (x: the only free direction)
                max_ov = max(max_ov, ov)
                max_fn = max(max_fn, fn)
            put(force, i, 0, f)
            put(torque, i, 0, t)
        wc.count[b] = c - 6 * lo
        blk[b, K_EN] = e_sum
        blk[b, K_MAXOV] = max_ov
        blk[b, K_MAXFN] = max_fn
        blk[b, K_NC_PW] = nc
        blk[b, K_REACT] = react
        blk[b, K_SLIP_PW] = slip_pw
        blk[b, K_ET_PW] = stored_pw
        blk[b, K_GX_ND] = gx_nd
        blk[b, K_GX_TD] = gx_td
        blk[b, K_GX_TS] = gx_ts

    @block_kernel
    def power_block(b, first, bodies, cs, wall, blk):
        """The powers of block b's contacts in ``cs`` (rows first .. first + count[b] - 1)
        at the current velocities, summed into blk[b] (pairs, or with ``wall`` the spheres'
        share of their wall contacts; the box's share, -g_x V, is added by sample_powers)."""
        vel = bodies.vel
        omega = bodies.omega
        p_nd = 0.0
        p_td = 0.0
        p_ts = 0.0
        p_roll = 0.0
        for c in range(first, first + cs.count[b]):
            i = cs.i[c]
            # (the columns of a part that is off have one row: never read)
            cri = 0.0
            crj = 0.0
            fd = ZERO3
            fs = ZERO3
            rt = ZERO3
            if TANGENTIAL:
                cri = cs.cri[c]
                fd = col(cs.fd, c)
                fs = col(cs.fs, c)
            if ROLLING:
                rt = col(cs.rt, c)
            if wall:  # the sphere's share: the wall does not move in the sphere's frame of the tally
                vr = row(vel, i)
                wj = ZERO3
            else:
                j = cs.j[c]
                if TANGENTIAL:
                    crj = cs.crj[c]
                vr = sub(row(vel, i), row(vel, j))
                wj = row(omega, j)
            q_nd, q_td, q_ts, q_roll = contact_powers(
                col(cs.en, c), cs.fnd[c], cri, crj, fd, fs, rt, vr, row(omega, i), wj
            )
            p_nd += q_nd
            if TANGENTIAL:
                p_td += q_td
                p_ts += q_ts
            if ROLLING:
                p_roll += q_roll
        k = C_NDAMP_PW if wall else C_NDAMP_PP
        blk[b, K_POW + k] = p_nd
        blk[b, K_POW + k + (C_TDAMP_PP - C_NDAMP_PP)] = p_td
        blk[b, K_POW + k + (C_TSPR_PP - C_NDAMP_PP)] = p_ts
        blk[b, K_POW + k + (C_ROLL_PP - C_NDAMP_PP)] = p_roll

    # ------------------------------------------------------------- the step's parts
    @kernel
    def neighbours(bodies, nb, prm, box, st):
        """Build the Verlet list at the current positions (see Neighbours), carry the
        tangential history of the pairs that stay over, and index the pairs per sphere."""
        if SRC == 0:  # never true; makes SRC part of the cache key (see "disk cache")
            return
        pos = bodies.pos
        radius = bodies.radius
        n = pos.shape[0]
        skin = prm.skin
        n_old = nb.meta[0]
        for k in range(n_old):
            nb.old_pi[k] = nb.pi[k]
            nb.old_pj[k] = nb.pj[k]
            if HISTORY:
                nb.old_shear[k, 0] = nb.shear[k, 0]
                nb.old_shear[k, 1] = nb.shear[k, 1]
                nb.old_shear[k, 2] = nb.shear[k, 2]
        grid = nb.grid
        build_cells(
            pos, box[B_X] - 0.5 * prm.lx, prm.ly, nb.cellsz, grid, nb.cell_head, nb.cell_fill, nb.cell_items, nb.pcell
        )
        ncx, ncy, ncz = grid[0], grid[1], grid[2]
        cap = nb.pi.shape[0]
        partners = np.empty(n, dtype=np.int64)
        m = 0
        for i in range(n):
            c = nb.pcell[i]
            ix = c % ncx
            iy = (c // ncx) % ncy
            iz = c // (ncx * ncy)
            cnt = 0
            for jz in range(max(iz - 1, 0), min(iz + 2, ncz)):
                for jy in range(max(iy - 1, 0), min(iy + 2, ncy)):
                    for jx in range(max(ix - 1, 0), min(ix + 2, ncx)):
                        c2 = (jz * ncy + jy) * ncx + jx
                        for q in range(nb.cell_head[c2], nb.cell_head[c2 + 1]):
                            j = nb.cell_items[q]
                            if j <= i:
                                continue
                            d1 = pos[i, 0] - pos[j, 0]
                            d2 = pos[i, 1] - pos[j, 1]
                            d3 = pos[i, 2] - pos[j, 2]
                            cut = radius[i] + radius[j] + skin
                            if d1 * d1 + d2 * d2 + d3 * d3 < cut * cut:
                                # insertion into the sorted partners of i
                                t = cnt
                                while t > 0 and partners[t - 1] > j:
                                    partners[t] = partners[t - 1]
                                    t -= 1
                                partners[t] = j
                                cnt += 1
            for t in range(cnt):
                if m < cap:
                    nb.pi[m] = i
                    nb.pj[m] = partners[t]
                    m += 1
                else:
                    st[S_OVERFLOW] = 1.0
        nb.meta[0] = m
        nb.meta[1] += 1
        if HISTORY:
            # both lists are sorted by (i, j): one merge carries the histories over
            a = 0
            for k in range(m):
                i = nb.pi[k]
                j = nb.pj[k]
                while a < n_old and (nb.old_pi[a] < i or (nb.old_pi[a] == i and nb.old_pj[a] < j)):
                    a += 1
                if a < n_old and nb.old_pi[a] == i and nb.old_pj[a] == j:
                    nb.shear[k, 0] = nb.old_shear[a, 0]
                    nb.shear[k, 1] = nb.old_shear[a, 1]
                    nb.shear[k, 2] = nb.old_shear[a, 2]
                else:
                    nb.shear[k, 0] = 0.0
                    nb.shear[k, 1] = 0.0
                    nb.shear[k, 2] = 0.0
        # pairs per sphere, in pair order (= by increasing partner index)
        for i in range(n + 1):
            nb.adj_start[i] = 0
        for i in range(n):
            nb.adj_mid[i] = 0
        for k in range(m):
            nb.adj_start[nb.pi[k] + 1] += 1
            nb.adj_start[nb.pj[k] + 1] += 1
            nb.adj_mid[nb.pj[k]] += 1
        for i in range(n):
            nb.adj_start[i + 1] += nb.adj_start[i]
            nb.adj_mid[i] += nb.adj_start[i]
            nb.adj_fill[i] = nb.adj_start[i]
        for k in range(m):
            # a pair's second sphere j > i sees it after all its pairs with partners < j
            # (rows before j's own), so filling in pair order keeps both ranges sorted
            i = nb.pi[k]
            j = nb.pj[k]
            nb.adj[nb.adj_fill[i]] = k
            nb.adj_fill[i] += 1
            nb.adj[nb.adj_fill[j]] = k
            nb.adj_fill[j] += 1
            # a new slot counts as touching until the next pair pass has looked at it:
            # the pass then writes its load, or clears it (and its history)
            nb.active[k] = 1
            ri = radius[i]
            rj = radius[j]
            mi = bodies.mass[i]
            mj = bodies.mass[j]
            nb.const[k, P_REFF] = ri * rj / (ri + rj)
            nb.const[k, P_MEFF] = mi * mj / (mi + mj)
            yeff, geff = effective_moduli(bodies.amat[i], bodies.amat[j], bodies.bmat[i], bodies.bmat[j])
            nb.const[k, P_YEFF] = yeff
            nb.const[k, P_GEFF] = geff
        for i in range(n):
            nb.x_ref[i, 0] = pos[i, 0]
            nb.x_ref[i, 1] = pos[i, 1]
            nb.x_ref[i, 2] = pos[i, 2]

    @step_kernel
    def pair_pass(dt_history, bodies, nb, pc, prm, tallies):
        """Every listed pair at the current positions (velocities: the half step), block by
        block; serial: each sphere's sums start from gravity and take its pairs in turn."""
        if SRC == 0:  # never true; makes SRC part of the cache key (see "disk cache")
            return
        blk = tallies.blk
        nblk = blk.shape[0]
        n = bodies.pos.shape[0]
        npair = nb.meta[0]
        for b in range(nblk):
            for c in range(NBS):
                blk[b, c] = 0.0
        if not PARALLEL:
            # serial: the pairs add into the spheres' sums directly (see "Determinism"),
            # which start from gravity as the threaded gather does
            for i in range(n):
                put(bodies.force, i, 0, (0.0, 0.0, -bodies.mass[i] * prm.gravity) if GRAVITY else ZERO3)
                put(bodies.torque, i, 0, ZERO3)
        for q in prange(nblk):
            b = tallies.order[q] if PARALLEL else q
            lo, hi = block(b, npair, nblk)
            pair_block(b, lo, hi, dt_history, bodies, nb, pc, prm, blk)

    @step_kernel
    def wall_pass(dt_history, dth, bodies, nb, walls, wc, prm, box, tallies):
        """Per sphere: (threaded) gather its pairs and gravity, add its wall contacts, then
        the closing half-kick (dth = 0: none, for setup); then the block sums in block
        order (energies, counts, the walls' reaction on the box)."""
        if SRC == 0:  # never true; makes SRC part of the cache key (see "disk cache")
            return
        blk = tallies.blk
        nblk = blk.shape[0]
        st = tallies.st
        acc = tallies.acc
        n = bodies.pos.shape[0]
        for q in prange(nblk):
            b = tallies.order[q] if PARALLEL else q
            lo, hi = block(b, n, nblk)
            if PARALLEL:
                gather(bodies, nb, prm, lo, hi)
            wall_block(b, lo, hi, dt_history, bodies, walls, wc, prm, box, blk)
            if DAMPING:
                damping_block(b, lo, hi, bodies, prm, box, blk)
            if dth != 0.0:
                half_kick(bodies, lo, hi, dth)
        # ---- the block sums, in block order
        e = 0.0
        et_pp = 0.0
        et_pw = 0.0
        nc_pp = 0.0
        nc_pw = 0.0
        react = 0.0
        for b in range(nblk):
            e += blk[b, K_EN]
            nc_pp += blk[b, K_NC_PP]
            nc_pw += blk[b, K_NC_PW]
            react += blk[b, K_REACT]
            if DAMPING:
                react += blk[b, K_DREACT]  # the damping's reaction: a force of the particles on the box
            st[S_MAXOV] = max(st[S_MAXOV], blk[b, K_MAXOV])
            st[S_MAXFN] = max(st[S_MAXFN], blk[b, K_MAXFN])
            if TANGENTIAL:
                et_pp += blk[b, K_ET_PP]
                et_pw += blk[b, K_ET_PW]
                acc[A_SLIP_PP] += blk[b, K_SLIP_PP]
                acc[A_SLIP_PW] += blk[b, K_SLIP_PW]
        st[S_EN] = e
        st[S_ET_PP] = et_pp
        st[S_ET_PW] = et_pw
        st[S_NCONT_PP] = nc_pp
        st[S_NCONT_PW] = nc_pw
        box[B_REACT] = react

    @inlined_kernel
    def box_force(hold, prm, box):
        """The free box: M X'' = -k X - C V + (wall reactions)_x, at this force pass."""
        if MOTION == FREE:
            if hold:
                box[B_F] = 0.0
            else:
                fb = -prm.box_stiffness * box[B_X] + box[B_REACT]
                if DAMPER:
                    fb -= prm.box_damper * box[B_VH]  # dashpot sees the half-step velocity, like the particles
                if DRIVE:
                    fb += prm.drive_force * math.sin(prm.omega_d * box[B_STEP] * prm.dt)  # at this force pass's time
                box[B_F] = fb

    @inlined_kernel
    def box_half_kick(hold, prm, box, closing):
        """The box's half-kick: V += dt/2 F/M (free), or its prescribed velocity at the
        step's end (harmonic, the closing one)."""
        if MOTION == FREE:
            if not hold:
                box[B_V] += 0.5 * prm.dt * box[B_F] / prm.box_mass
        elif MOTION == HARMONIC:
            if closing and not hold:
                box[B_V] = prm.amplitude * prm.omega_h * math.cos(prm.omega_h * box[B_STEP] * prm.dt)

    @inlined_kernel
    def box_drift(hold, prm, box):
        """The box's drift over the step, and the velocity its walls move at meanwhile."""
        dt = prm.dt
        box[B_STEP] += 1.0
        if hold:
            box[B_VH] = 0.0
        elif MOTION == FREE:
            box[B_VH] = box[B_V]
            box[B_X] += dt * box[B_V]
        elif MOTION == HARMONIC:
            # prescribed: the drift velocity is the exact chord of X(t) over the step
            xn = prm.amplitude * math.sin(prm.omega_h * box[B_STEP] * dt)
            box[B_VH] = (xn - box[B_X]) / dt
            box[B_X] = xn

    @step_kernel
    def sample_powers(hold, bodies, nb, pc, wc, prm, box, tallies, pw):
        """Power delivered by each mechanism at the current (full-step) velocities, from the
        contacts of the last force pass, into pw."""
        if SRC == 0:  # never true; makes SRC part of the cache key (see "disk cache")
            return
        blk = tallies.blk
        nblk = blk.shape[0]
        n = bodies.pos.shape[0]
        npair = nb.meta[0]
        for q in prange(nblk):
            b = tallies.order[q] if PARALLEL else q
            power_block(b, block(b, npair, nblk)[0], bodies, pc, False, blk)
            power_block(b, 6 * block(b, n, nblk)[0], bodies, wc, True, blk)
            if DAMPING:
                lo, hi = block(b, n, nblk)
                damping_power_block(b, lo, hi, bodies, box, blk)
        V = box[B_V]
        for c in range(NPOW):
            pw[c] = 0.0
        gx_nd = 0.0
        gx_td = 0.0
        gx_ts = 0.0
        for b in range(nblk):
            for c in range(NCAT):
                pw[c] += blk[b, K_POW + c]
            gx_nd += blk[b, K_GX_ND]
            gx_td += blk[b, K_GX_TD]
            gx_ts += blk[b, K_GX_TS]
            if DAMPING:
                pw[A_GDAMP] += blk[b, K_GDAMP]
        # the box's share of the wall contacts: the reaction -g_x at the wall's velocity V
        pw[C_NDAMP_PW] -= gx_nd * V
        if TANGENTIAL:
            pw[C_TDAMP_PW] -= gx_td * V
            pw[C_TSPR_PW] -= gx_ts * V
        if DAMPER:
            if not hold:
                pw[A_DAMPER] = -prm.box_damper * box[B_VH] * V
        if MOTION == HARMONIC:
            if not hold:
                # walls on particles: -(reaction on the box), times the wall velocity
                pw[A_INPUT] = -box[B_REACT] * V
        if DRIVE:
            if not hold:
                # the driving force on the box, times its velocity
                pw[A_INPUT] = prm.drive_force * math.sin(prm.omega_d * box[B_STEP] * prm.dt) * V

    @block_kernel
    def integrate_tallies(prm, tallies):
        """The trapezoid of the last and this step's sampled powers into the energies."""
        acc = tallies.acc
        plast = tallies.plast
        pnow = tallies.pnow
        dth = 0.5 * prm.dt
        for c in range(NCAT + 1):  # mechanisms and damper: dissipated energy
            acc[c] -= dth * (plast[c] + pnow[c])
            plast[c] = pnow[c]
        acc[A_INPUT] += dth * (plast[A_INPUT] + pnow[A_INPUT])
        plast[A_INPUT] = pnow[A_INPUT]
        if DAMPING:
            acc[A_GDAMP] -= dth * (plast[A_GDAMP] + pnow[A_GDAMP])
            plast[A_GDAMP] = pnow[A_GDAMP]

    # ------------------------------------------------------------- a run
    @kernel
    def setup(hold, bodies, nb, walls, pc, wc, prm, box, tallies):
        if SRC == 0:  # never true; makes SRC part of the cache key (see "disk cache")
            return
        neighbours(bodies, nb, prm, box, tallies.st)
        pair_pass(0.0, bodies, nb, pc, prm, tallies)
        wall_pass(0.0, 0.0, bodies, nb, walls, wc, prm, box, tallies)
        box_force(hold, prm, box)
        sample_powers(hold, bodies, nb, pc, wc, prm, box, tallies, tallies.plast)

    @threaded_kernel
    def run_steps(nsteps, hold, bodies, nb, walls, pc, wc, prm, box, tallies):
        """nsteps of velocity Verlet (fix nve/sphere), as jax-md's velocity_verlet reads:
        half kick, drift, forces, half kick; then the tallies."""
        if SRC == 0:  # never true; makes SRC part of the cache key (see "disk cache")
            return
        n = bodies.pos.shape[0]
        dt = prm.dt
        dth = 0.5 * dt
        blk = tallies.blk
        nblk = blk.shape[0]
        trigger = (0.5 * prm.skin) ** 2
        for _ in range(nsteps):
            # ---- half kick and drift: v += dt/2 F/m, x += dt v; the box likewise
            for q in prange(nblk):
                b = tallies.order[q] if PARALLEL else q
                lo, hi = block(b, n, nblk)
                half_kick(bodies, lo, hi, dth)
                blk[b, K_DISP] = drift(bodies, nb.x_ref, lo, hi, dt)
            box_half_kick(hold, prm, box, False)
            box_drift(hold, prm, box)
            # ---- neighbours: a new list once a sphere has gone more than skin/2
            far = 0.0
            for b in range(nblk):
                far = max(far, blk[b, K_DISP])
            if far > trigger:
                neighbours(bodies, nb, prm, box, tallies.st)
            # ---- forces at x_{n+1} with the half-step velocities: pairs, then walls and
            #      the closing half kick v += dt/2 F/m; the box's force and half kick
            pair_pass(dt, bodies, nb, pc, prm, tallies)
            wall_pass(dt, dth, bodies, nb, walls, wc, prm, box, tallies)
            box_force(hold, prm, box)
            box_half_kick(hold, prm, box, True)
            # ---- tallies: the powers at the full-step velocities, trapezoid-integrated
            sample_powers(hold, bodies, nb, pc, wc, prm, box, tallies, tallies.pnow)
            integrate_tallies(prm, tallies)
            if tallies.st[S_OVERFLOW] != 0.0:
                return

    return Kernels(
        setup,
        run_steps,
        neighbours,
        pair_pass,
        wall_pass,
        sample_powers,
        contact,
        pair_contact,
        wall_contact,
        global_damping,
    )
