"""Ready-made problems for tests and benchmarks (not used by the solver itself).

``baseline_free_decay(n)``: steel (45Mn2, docs/paper.md Table 1) spheres of 4 mm in a box on a
spring, the paper's number study.  Assumptions (the paper leaves them out): box 40 x 20 x
20 mm for 70 spheres (fill fraction 15 %), scaled with n^(1/3) to keep that fill; box mass
0.1 kg for 70 spheres (docs/paper.md: the stated mass ratios imply 0.1 kg), scaled with n so the
particle/box mass ratio stays 18.3 %; spring for f = 10 Hz; X0 = 5 mm; steel walls.
"""

from __future__ import annotations

import math

import numpy as np

from .problem import Problem

STEEL = dict(youngs=2.04e11, poisson=0.23, density=7800.0)


def lattice_positions(n, radius, box_size, gap=None, seed=0, x_center=0.0, stacking="cubic"):
    """n sphere centres on a lattice filling the box from the floor up, jittered by up to
    gap/4 (reproducible with ``seed``), no overlaps.

    ``stacking="cubic"``: simple cubic, pitch d + gap (a loose start).  ``"fcc"``: square
    layers of pitch d + gap, each shifted by half a pitch in x and y so that a sphere sits
    in the hollow of the four below, layer spacing sqrt(d^2 - pitch^2/2) + 2 gap (face-centred
    cubic for gap -> 0): with a small gap it settles at once into a close-packed bed with
    four contacts a sphere below it and four above.
    """
    if stacking not in ("cubic", "fcc"):
        raise ValueError(f"stacking={stacking!r}: must be 'cubic' or 'fcc'")
    Lx, Ly, Lz = box_size
    d = 2.0 * radius
    gap = 0.1 * d if gap is None else gap
    step = d + gap
    fcc = stacking == "fcc"
    dz = math.sqrt(d * d - 0.5 * step * step) + 2.0 * gap if fcc else step  # 2 gap: room for the jitter
    shift = 0.5 * step if fcc else 0.0  # of the odd layers, in x and y
    nx, ny = (int((L - gap - shift) // step) for L in (Lx, Ly))  # every layer the same count
    nz = int((Lz - gap - d) // dz) + 1
    if nx * ny * nz < n:
        raise ValueError(f"n={n}: only {nx * ny * nz} spheres of d={d} fit the lattice in box {box_size}")
    x0 = x_center - Lx / 2 + gap + radius + 0.5 * (Lx - 2 * gap - shift - (nx * step - gap))
    y0 = -Ly / 2 + gap + radius + 0.5 * (Ly - 2 * gap - shift - (ny * step - gap))
    rng = np.random.default_rng(seed)
    pts = []
    for k in range(nz):
        o = shift * (k % 2)
        for j in range(ny):
            for i in range(nx):
                pts.append((x0 + o + i * step, y0 + o + j * step, gap + radius + k * dz))
    pos = np.array(pts[:n], dtype=float)
    pos += rng.uniform(-gap / 4, gap / 4, size=pos.shape)
    return pos


def steel_spheres(n, box, **overrides) -> Problem:
    """n steel 4 mm spheres at rest on a loose cubic lattice in a fixed box of inner size
    `box` with steel walls, e = 0.5, no other effect, dt = 2e-7 s, 1 ms with a row every
    0.1 ms; `overrides` replace or add any Problem field."""
    r = 2e-3
    kw = dict(
        radius=np.full(n, r),
        density=np.full(n, STEEL["density"]),
        youngs=np.full(n, STEEL["youngs"]),
        poisson=np.full(n, STEEL["poisson"]),
        pos=lattice_positions(n, r, box),
        vel=np.zeros((n, 3)),
        omega=np.zeros((n, 3)),
        wall_youngs=STEEL["youngs"],
        wall_poisson=STEEL["poisson"],
        restitution_pp=0.5,
        restitution_pw=0.5,
        box_size=box,
        dt=2e-7,
        duration=1e-3,
        output_interval=1e-4,
    )
    kw.update(overrides)
    return Problem(**kw)


def baseline_free_decay(
    n=70,
    *,
    dt=2e-7,
    duration=0.05,
    output_interval=1e-3,
    settle_time=0.01,
    restitution=0.5,
    friction=0.3,
    rolling=None,
    gravity=9.81,
    damper=0.5,
    x0=5e-3,
    frequency=10.0,
    seed=0,
    lattice_gap=None,
    stacking="cubic",
    **overrides,
) -> Problem:
    """The project's free-decay baseline with n steel 4 mm spheres (see module docstring).

    ``damper`` is C in N s/m (assumed 0.5: rail friction stand-in, box damping ratio
    C / (2 sqrt(k M)) = 0.04 for 70 spheres); None switches the damper off.
    The spheres start at rest on a jittered lattice (``stacking``, see lattice_positions)
    with gaps ``lattice_gap`` (default 0.1 d) and fall onto the floor during ``settle_time``.
    """
    r = 2e-3
    scale = (n / 70.0) ** (1.0 / 3.0)
    box = (0.04 * scale, 0.02 * scale, 0.02 * scale)
    M = 0.1 * n / 70.0
    k = M * (2 * math.pi * frequency) ** 2
    pos = lattice_positions(n, r, box, gap=lattice_gap, seed=seed, x_center=x0, stacking=stacking)
    kw = dict(
        radius=np.full(n, r),
        density=np.full(n, STEEL["density"]),
        youngs=np.full(n, STEEL["youngs"]),
        poisson=np.full(n, STEEL["poisson"]),
        pos=pos,
        vel=np.zeros((n, 3)),
        omega=np.zeros((n, 3)),
        wall_youngs=STEEL["youngs"],
        wall_poisson=STEEL["poisson"],
        restitution_pp=restitution,
        restitution_pw=restitution,
        friction_pp=friction,
        friction_pw=friction,
        rolling_pp=rolling,
        rolling_pw=rolling,
        gravity=gravity,
        box_size=box,
        box_motion="free",
        box_mass=M,
        box_stiffness=k,
        box_damper=damper,
        box_x0=x0,
        box_v0=0.0,
        settle_time=settle_time,
        dt=dt,
        duration=duration,
        output_interval=output_interval,
    )
    kw.update(overrides)
    return Problem(**kw)
