"""Derived numbers of a scene: contact time scales, the stable time step, mass ratio, fill.

The contact law's formulas (effective properties, Hertz overlap and contact time, the
damping factor) are model.contact_law's.

The critical (stability) step is the paper's eq. (8), dt <= 2 sqrt(m/k) (sqrt(1+xi^2) - xi),
the velocity-Verlet limit of a damped linear oscillator, with the Hertz tangent stiffness
k = dF/d(delta) = 2 Y* sqrt(R* delta) at the largest expected overlap. With friction the
tangential mode is checked too: k_t = 8 G* sqrt(R* delta) acting on the tangential
effective mass 2/7 m* (translation plus rolling of solid spheres), which is the stiffer mode.
The damping ratio of the law is xi = sqrt(5/6) |beta|, beta = ln e / sqrt(ln^2 e + pi^2).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from damper_analysis import GRAVITY
from damper_analysis.model.contact_law import (
    INF,
    Pair,
    damping_ratio,
    hertz_contact_time,
    hertz_max_overlap,
    pair,
)
from damper_analysis.model.materials import Material
from damper_analysis.model.packing import check_placeable
from damper_analysis.model.scene import Scene, SceneError, required


def rayleigh_time(mat: Material, r: float) -> float:
    """Rayleigh-wave transit time of a sphere, pi r sqrt(rho/G) / (0.1631 nu + 0.8766)
    (Li, Xu & Thornton 2005); the customary DEM time scale."""
    return math.pi * r * math.sqrt(mat.density / mat.G) / (0.1631 * mat.nu + 0.8766)


def eq8_step(m: float, k: float, xi: float) -> float:
    """The paper's eq. (8): 2 sqrt(m/k) (sqrt(1 + xi^2) - xi)."""
    return 2 * math.sqrt(m / k) * (math.sqrt(1 + xi * xi) - xi)


def steady_amplitude(force: float, stiffness: float, mass: float, damper: float, omega: float) -> float:
    """Steady amplitude of M X'' + C X' + k X = F0 sin(omega t),
    X = F0 / sqrt((k - M omega^2)^2 + (C omega)^2) (m; infinite at an undamped resonance);
    S. S. Rao, Mechanical Vibrations, 5th ed. 2011, eq. (3.60)."""
    den = math.hypot(stiffness - mass * omega * omega, damper * omega)
    return force / den if den > 0 else math.inf


def steady_phase(stiffness: float, mass: float, damper: float, omega: float) -> float:
    """Lag phi of that steady response X sin(omega t - phi) behind the force, in [0, pi]:
    phi = atan2(C omega, k - M omega^2) (Rao 2011, eq. (3.61))."""
    return math.atan2(damper * omega, stiffness - mass * omega * omega)


def natural_frequency(stiffness: float, mass: float) -> float:
    """sqrt(k / M) / (2 pi), Hz: of the box alone (M the box's mass) or of the box with a
    fill moving rigidly with it (M the box's plus the fill's mass)."""
    return math.sqrt(stiffness / mass) / (2 * math.pi)


@dataclass(frozen=True)
class Derived:
    """Everything `damper check` prints; all in SI."""

    n_particles: int
    particle_mass: float
    box_mass: float | None
    mass_ratio: float | None
    fill_fraction: float
    natural_frequency: float | None
    max_impact_speed: float
    rayleigh_time: float
    contact_time: float
    max_overlap: float
    max_overlap_ratio: float
    critical_step_normal: float
    critical_step_tangential: float | None
    critical_step: float
    timestep: float
    timestep_fraction: float
    steps_per_contact: float
    steps: int
    settle_steps: int
    limiting_pair: str

    def as_dict(self) -> dict:
        return asdict(self)


def _driven_box_speed(scene: Scene) -> float:
    """Peak speed of a force-driven box, an estimate to size the contacts: twice (a start
    transient adds up to the steady amplitude again) omega X of the steady response, the
    larger of the box alone and the box with its fill locked, at most F0 T / M (the
    impulse of the force over the run, T the duration, when that is smaller)."""
    c, fx = scene.container, scene.effects
    force, f = required(scene.drive, "container.excitation (kind 'force')")
    k, m = required(c.stiffness, "container.stiffness"), required(c.mass, "container.mass")
    damper = required(c.damper, "container.damper") if fx.damper else 0.0
    omega = 2 * math.pi * f
    amp = max(steady_amplitude(force, k, mm, damper, omega) for mm in (m, m + scene.particles.total_mass))
    return min(2 * omega * amp, force * scene.numerics.duration / m)


def expected_impact_speed(scene: Scene, wall: bool = False) -> float:
    """Largest relative impact speed to size the contact stiffness: twice the box's peak
    speed (a particle meeting a wall head-on) plus a fall through the box height, or the
    largest given particle speed (`wall=True`: a particle on a wall) or twice it (two
    particles head-on); `numerics.max_impact_speed` overrides."""
    if scene.numerics.max_impact_speed is not None:
        return scene.numerics.max_impact_speed
    c, ex = scene.container, scene.container.excitation
    lz = c.inner_size[2]
    fall = math.sqrt(2 * GRAVITY * lz) if scene.effects.gravity else 0.0
    if ex.kind == "free_decay":
        omega = math.sqrt(required(c.stiffness, "container.stiffness") / required(c.mass, "container.mass"))
        box = omega * abs(ex.x0) + abs(ex.v0)
    elif ex.kind == "force":
        box = _driven_box_speed(scene)
    elif ex.kind == "harmonic":
        box = (
            2
            * math.pi
            * required(ex.frequency, "excitation.frequency")
            * required(ex.amplitude, "excitation.amplitude")
        )
    else:
        box = 0.0
    given = 0.0
    for g in scene.particles.groups:
        for v in g.velocities or []:
            given = max(given, math.sqrt(sum(x * x for x in v)))
    return max(2 * box + fall, (1 if wall else 2) * given, 1e-3)


def contact_pairs(scene: Scene) -> list[Pair]:
    """The contact types a scene can have: each group with the wall, and with every group
    that gives it a partner (itself only with two spheres or more), at the group's smallest
    diameter (the stiffest, lightest contact)."""
    groups = scene.particles.groups
    wall = scene.container.wall_material
    pairs = []
    for i, g in enumerate(groups):
        ri = g.min_diameter / 2
        pairs.append(pair(f"group {i} - wall", g.material, ri, wall))
        for j in range(i, len(groups)):
            if j == i and g.n < 2:
                continue  # a lone sphere has no partner in its own group
            rj = groups[j].min_diameter / 2
            pairs.append(pair(f"group {i} - group {j}", g.material, ri, groups[j].material, rj))
    return pairs


def pair_impact_speed(scene: Scene, p: Pair) -> float:
    """The expected impact speed of one contact type (expected_impact_speed)."""
    return expected_impact_speed(scene, wall=p.label.endswith("wall"))


def derived(scene: Scene) -> Derived:
    """The derived numbers of a scene, with the time step resolved (not yet checked)."""
    rest = scene.achieved_restitution
    e = min(rest.particle_particle, rest.particle_wall)
    xi = damping_ratio(e)
    crit_n, crit_t, tc, dmax, dratio, vmax = INF, None, INF, 0.0, 0.0, 0.0
    limiting_n = limiting_t = ""
    for p in contact_pairs(scene):
        vp = pair_impact_speed(scene, p)
        vmax = max(vmax, vp)
        d = hertz_max_overlap(p, vp)
        k = 2 * p.Y * math.sqrt(p.R * d)
        step = eq8_step(p.m, k, xi)
        if step < crit_n:
            crit_n, limiting_n = step, f"{p.label} (normal, impact speed {vp:.3g} m/s)"
        if scene.effects.friction:
            step_t = eq8_step(2 / 7 * p.m, 8 * p.G * math.sqrt(p.R * d), xi)
            if crit_t is None or step_t < crit_t:
                crit_t, limiting_t = step_t, f"{p.label} (tangential, impact speed {vp:.3g} m/s)"
        tc = min(tc, hertz_contact_time(p, vp))
        dmax = max(dmax, d)
        r_small = p.R if "wall" in p.label else 2 * p.R
        dratio = max(dratio, d / r_small)
    crit = crit_n if crit_t is None else min(crit_n, crit_t)
    limiting = limiting_t if crit_t is not None and crit_t < crit_n else limiting_n
    num = scene.numerics
    dt = (
        num.timestep
        if num.timestep is not None
        else required(num.timestep_fraction, "numerics.timestep_fraction") * crit
    )
    rayleigh = min(rayleigh_time(g.material, g.min_diameter / 2) for g in scene.particles.groups)
    c = scene.container
    fn = (
        natural_frequency(required(c.stiffness, "container.stiffness"), required(c.mass, "container.mass"))
        if c.excitation.drives_free_box
        else None
    )
    return Derived(
        n_particles=scene.particles.count,
        particle_mass=scene.particles.total_mass,
        box_mass=c.mass,
        mass_ratio=scene.mass_ratio,
        fill_fraction=scene.fill_fraction,
        natural_frequency=fn,
        max_impact_speed=vmax,
        rayleigh_time=rayleigh,
        contact_time=tc,
        max_overlap=dmax,
        max_overlap_ratio=dratio,
        critical_step_normal=crit_n,
        critical_step_tangential=crit_t,
        critical_step=crit,
        timestep=dt,
        timestep_fraction=dt / crit,
        steps_per_contact=tc / dt,
        steps=round(num.duration / dt),
        settle_steps=round(num.settling_time / dt) if num.settling_time else 0,
        limiting_pair=limiting,
    )


def stable_derived(scene: Scene) -> Derived:
    """`derived(scene)`, refusing a step above the stability limit unless the scene says
    `numerics.allow_unstable_timestep: true` (then the run itself must detect blow-up).
    Numbers that leave the floats on the way (each input is within 1e-30 to 1e30, their
    products need not be) are refused naming what they broke."""
    try:
        d = derived(scene)
    except (ZeroDivisionError, OverflowError, ValueError) as err:
        raise SceneError(
            f"the scene's numbers are out of the range the time step can be computed in ({err}): "
            "check the sizes, masses, moduli and speeds"
        ) from None
    bad = [k for k, v in d.as_dict().items() if isinstance(v, float) and not math.isfinite(v)]
    if bad:
        raise SceneError(
            f"the scene's numbers give non-finite derived values ({', '.join(bad)}): check the sizes, masses, "
            "moduli and speeds"
        )
    if d.timestep > d.critical_step and not scene.numerics.allow_unstable_timestep:
        raise SceneError(
            f"numerics.timestep {d.timestep:.3e} s is above the stability limit {d.critical_step:.3e} s "
            f"(eq. 8 for {d.limiting_pair}, overlap up to {d.max_overlap:.3e} m); "
            f"use timestep <= {d.critical_step:.3e} s or timestep_fraction <= 1"
        )
    check_runnable(scene, d)
    return d


# A run of more steps than this is refused: ~14 h of the cheapest engine on one sphere
# (0.5 us a step), years on a fill. The paper's runs take 5e6, a 20 s forced sweep 7e7.
MAX_STEPS = 10**10
# A periodic motion of the box (the drive, or the free box's own) must be resolved: rows
# per period for what is read from the rows (peaks, the forced fit's X'' by differences:
# error (2 pi / N)^2 / 12, 0.8 % at 20), steps per period for the leapfrog (phase error
# (omega dt)^2 / 24 a step). Below them a run gave nonsense with exit 0 (a fill mass of
# -64 times the real one).
MIN_ROWS_PER_PERIOD = 20
MIN_STEPS_PER_PERIOD = 100
# The box may move at most this many of its own sizes: beyond, positions of box + sphere
# lose the sphere to rounding (a 1e29 m displacement leaves no digit for a 4 mm sphere).
MAX_EXCURSION_SIZES = 1000


def excursion_fields(scene: Scene) -> list[tuple[str, float]]:
    """(field, |displacement| it asks of the box, m): the initial displacement, a
    prescribed amplitude, a driving force's static displacement F0 / k."""
    c, ex = scene.container, scene.container.excitation
    out = [("container.excitation.initial_displacement", abs(ex.x0))]
    if ex.kind == "harmonic" and ex.amplitude is not None:
        out.append(("container.excitation.amplitude", ex.amplitude))
    if ex.kind == "force" and ex.amplitude is not None and c.stiffness:
        out.append(("container.excitation.amplitude / container.stiffness", ex.amplitude / c.stiffness))
    return out


def periodic_motions(scene: Scene, d: Derived) -> list[tuple[str, float]]:
    """(what, frequency in Hz) of the box's periodic motions: its drive, and its own on the
    spring when it is free."""
    ex = scene.container.excitation
    out = []
    if ex.kind in ("harmonic", "force") and ex.frequency is not None:
        out.append(("container.excitation.frequency", ex.frequency))
    if d.natural_frequency is not None:
        out.append(("the box's natural frequency sqrt(k / M) / (2 pi)", d.natural_frequency))
    return out


def check_runnable(scene: Scene, d: Derived) -> None:
    """What the time step decides besides stability, and the packing: at least one step
    of duration (and of settling), at most MAX_STEPS, output rows no closer than one step
    (LIGGGHTS would silently write every step), the box's periodic motions resolved by
    rows and steps, a box that moves at most MAX_EXCURSION_SIZES of its size, and room
    for the spheres on the placement lattice."""
    num = scene.numerics
    limit = MAX_EXCURSION_SIZES * max(scene.container.inner_size)
    for field, x in excursion_fields(scene):
        if x > limit:
            raise SceneError(
                f"{field}: the box would move {x:.3g} m, more than {MAX_EXCURSION_SIZES} times its size "
                f"({limit:.3g} m); positions of box and spheres would lose the spheres to rounding"
            )
    for field, f in periodic_motions(scene, d):
        rows, steps = 1 / (f * num.output_interval), 1 / (f * d.timestep)
        if rows < MIN_ROWS_PER_PERIOD:
            raise SceneError(
                f"{field} {f:.4g} Hz: numerics.output_interval {num.output_interval:g} s gives {rows:.3g} rows a "
                f"period, at least {MIN_ROWS_PER_PERIOD} resolve it: use output_interval <= "
                f"{1 / (MIN_ROWS_PER_PERIOD * f):.3g} s"
            )
        if steps < MIN_STEPS_PER_PERIOD:
            raise SceneError(
                f"{field} {f:.4g} Hz: the time step {d.timestep:.3e} s gives {steps:.3g} steps a period, at least "
                f"{MIN_STEPS_PER_PERIOD} resolve it: use numerics.timestep <= {1 / (MIN_STEPS_PER_PERIOD * f):.3e} s"
            )
    if d.steps + d.settle_steps > MAX_STEPS:
        raise SceneError(
            f"the run would take {d.steps + d.settle_steps:.3g} steps of {d.timestep:.3e} s, more than {MAX_STEPS:.0e}: "
            "shorten numerics.duration (or the settling), or check the speeds that set the step "
            f"(impact speed up to {d.max_impact_speed:.3g} m/s)"
        )
    if d.steps < 1:
        raise SceneError(f"numerics.duration {num.duration:g} s is shorter than one time step ({d.timestep:.3e} s)")
    if scene.effects.settling and d.settle_steps < 1:
        raise SceneError(
            f"numerics.settling_time {num.settling_time:g} s is shorter than one time step ({d.timestep:.3e} s)"
        )
    if num.output_interval < d.timestep:
        raise SceneError(
            f"numerics.output_interval {num.output_interval:g} s is below the time step {d.timestep:.3e} s; "
            f"an engine cannot write more than one row per step: use output_interval >= {d.timestep:.3e} s"
        )
    check_placeable(scene)
