"""Oblique impact of a sphere on a wall or on a free identical sphere: the cases, the
rigid-body formulas, the rebound.

A solid sphere (radius r, no spin) hits a held wall at speed v, at angle theta from the
wall normal: v_n = v cos(theta) towards the wall, v_t = v sin(theta) along it. With
restitution e (normal impulse J_n = m (1 + e) v_n) and Coulomb friction mu, rigid-body
impact theory (Maw, Barber & Fawcett 1976, Wear 38, 101-114; the benchmark of Di Renzo
& Di Maio 2004, Chem. Eng. Sci. 59, 525-541, eqs. 17-20; Thornton, Cummins & Cleary 2013,
Powder Technol. 233, 30-46) says:

- gross sliding, when the contact point slides throughout, i.e. v_t / v_n >=
  7/2 mu (1 + e): the tangential impulse is mu J_n, so
  v_t' = v_t - mu (1 + e) v_n and omega' = 5/2 mu (1 + e) v_n / r;
- otherwise the contact point sticks before the end and the rebound depends on the
  tangential compliance (partial slip): there the engines are compared with each other.

The rebound is read from a trace's energies (no velocity column exists): omega' from the
rotational energy, |v_t'| from the translational one less the normal rebound's,
v_n'^2 = 2 KE_0 / m - v_t^2 of the same impact run without friction (the normal law does
not see the tangential motion).

Sphere on sphere (target "sphere"): the striker (v_n along the line of centres, v_t
across it, no spin) hits an identical free sphere at rest. The same impulse theory for
two spheres (Walton 1993, in Roco (ed.), Particulate Two-Phase Flow, ch. 25; Foerster,
Louge, Chang & Allia 1994, Phys. Fluids 6, 1108-1115) with the pair's reduced
mass m* = m/2 gives J_n = m/2 (1 + e) v_n. A tangential impulse J_t (opposing the slip)
changes the slip velocity of the contact points, g_t = v1_t - v2_t - r (w1 + w2) (both
spins about the same axis: the torque r x F_t is the same on both spheres), by
-J_t (2/m + 2 r^2 / I) = -7 J_t / m (I = 2/5 m r^2): half the wall's 2/7 m of tangential
effective mass, as m* is half the wall's m. So the contact slides throughout when
m v_t / 7 >= mu J_n, i.e. v_t / v_n >= 7/2 mu (1 + e): the wall's threshold. In gross
sliding J_t = mu J_n and

- striker: v1_t' = v_t - mu (1 + e) v_n / 2, v1_n' = (1 - e) v_n / 2;
- target:  v2_t' = mu (1 + e) v_n / 2,       v2_n' = (1 + e) v_n / 2;
- both spins w1' = w2' = r J_t / I = 5/4 mu (1 + e) v_n / r (same sense).

From the energies of a pair run: momentum is conserved (no walls reach it) and both spins
are equal, so w' = sqrt(E_rot / I); the normal parts (v1_n'^2 + v2_n'^2) come from the
frictionless run as for the wall, and the tangential split from v1_t' + v2_t' = v_t and
v1_t'^2 + v2_t'^2 = 2 KE / m less the normal parts (v2_t' the smaller root: J_t / m is at
most v_t / 7). The line of centres turns while the spheres slide past each other (by
about v_t t_c / 2r over the contact time t_c), tilting the normal impulse into the
tangential direction by that angle, a relative error of about the angle / mu on v2_t':
at 80 degrees and 1 m/s (t_c ~ 43 us) the reference's spin and v2_t' read from the energies
are 1.0 % below the formulas (v2_t' in the lab frame 1.6 %), at 0.1 m/s within 0.03 %. So
the pair impacts run slower (config verification.oblique.pair_speed; the angle scales as
speed^(4/5)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pandas as pd

from damper_analysis.engines import get_engine
from damper_analysis.results.trace import Trace

# Case names: `a<angle>f<mu>`, e.g. a70f0.3 (70 degrees from the normal, mu = 0.3), on the
# wall; `s<angle>f<mu>` on a sphere.
PREFIX = {"wall": "a", "sphere": "s"}
TARGETS = tuple(PREFIX)
# The pair's line of centres is along x at mid-height of the verification box (the single
# drop's, 100 mm tall): the nearest wall is 6 mm from either sphere during the run.
PAIR_HEIGHT = 0.05  # m
# The sphere starts GAP above the wall and the run lasts DURATION: at the smallest normal
# speed verified (1 m/s at 85 degrees, 0.087 m/s) the approach takes 11 us and a steel
# contact ~20 us (Hertz: t_c ~ v_n^(-1/5)), so the rebound is in flight at the end.
GAP = 1e-6  # m
DURATION = 1e-4  # s
OUTPUT_INTERVAL = 1e-5  # s
# A pair at 0.1 m/s and 80 degrees (v_n = 0.017 m/s): approach 57 us, contact ~68 us (m* = m/2).
PAIR_DURATION = 3e-4  # s


@dataclass(frozen=True)
class Impact:
    """One oblique impact: angle from the contact normal (degrees), friction, speed (m/s),
    on the wall or on a free identical sphere at rest (target "sphere")."""

    angle: float
    friction: float
    speed: float
    target: str = "wall"

    def __post_init__(self) -> None:
        if self.target not in PREFIX:
            raise ValueError(f"oblique impact target {self.target!r}: allowed are {', '.join(TARGETS)}")

    @property
    def normal_speed(self) -> float:
        return self.speed * math.cos(math.radians(self.angle))

    @property
    def tangential_speed(self) -> float:
        return self.speed * math.sin(math.radians(self.angle))

    @property
    def name(self) -> str:
        return f"{PREFIX[self.target]}{self.angle:g}f{self.friction:g}"

    @property
    def frictionless(self) -> Impact:
        return Impact(self.angle, 0.0, self.speed, self.target)


@dataclass(frozen=True)
class Rebound:
    """Rebound tangential speed |v_t'| (m/s) and spin |omega'| (rad/s) of the striker; on a
    sphere also the target's tangential speed (its spin equals the striker's)."""

    tangential_speed: float
    spin: float
    target_tangential_speed: float | None = None


def is_gross_sliding(impact: Impact, e: float) -> bool:
    """v_t / v_n >= 7/2 mu (1 + e): the contact slides throughout (solid spheres, I = 2/5 m r^2;
    the same threshold on a wall and on an identical sphere, module docstring)."""
    return impact.tangential_speed >= 3.5 * impact.friction * (1.0 + e) * impact.normal_speed


def gross_sliding_rebound(impact: Impact, e: float, radius: float) -> Rebound:
    """Rigid-body gross-sliding rebound (Maw et al. 1976; Di Renzo & Di Maio 2004 eqs. 17-20):
    v_t' = v_t - mu (1 + e) v_n, omega' = 5/2 mu (1 + e) v_n / r."""
    if not is_gross_sliding(impact, e):
        raise ValueError(
            f"impact at {impact.angle:g} degrees with mu = {impact.friction:g}, e = {e:g} is not gross sliding "
            f"(needs tan(angle) >= 3.5 mu (1 + e) = {3.5 * impact.friction * (1 + e):.3g})"
        )
    kick = impact.friction * (1.0 + e) * impact.normal_speed
    if impact.target == "sphere":  # J_t / m = mu (1 + e) v_n / 2 (Walton 1993; Foerster et al. 1994)
        half = 0.5 * kick
        return Rebound(impact.tangential_speed - half, 2.5 * half / radius, half)
    return Rebound(impact.tangential_speed - kick, 2.5 * kick / radius)


def case_overrides(impact: Impact, restitution: float, radius: float) -> dict:
    """Overrides of the single-drop scene (a sphere of `radius`) for one verification case."""
    over = impact_overrides(impact, radius, GAP)
    over["contact"] = {
        **over.get("contact", {}),
        "restitution": {"particle_particle": restitution, "particle_wall": restitution},
    }
    duration = PAIR_DURATION if impact.target == "sphere" else DURATION
    over["numerics"] = {"duration": duration, "output_interval": OUTPUT_INTERVAL}
    return over


def impact_overrides(impact: Impact, radius: float, gap: float) -> dict:
    """Scene overrides of the single-drop scene for this impact: no gravity, friction on
    when mu > 0. On the wall: the sphere `gap` above the floor moving at the impact's
    velocity (x along the wall). On a sphere: the target at rest at (r, 0, PAIR_HEIGHT),
    the striker moving at (v_n, v_t, 0) from where it touches the target at (-r, 0,
    PAIR_HEIGHT) after crossing `gap` along x: the normal at first contact is x exactly."""
    vn, vt = impact.normal_speed, impact.tangential_speed
    if impact.target == "sphere":
        particles = {
            "positions": [[-radius - gap, -gap * vt / vn, PAIR_HEIGHT], [radius, 0.0, PAIR_HEIGHT]],
            "velocities": [[vn, vt, 0.0], [0.0, 0.0, 0.0]],
        }
    else:
        particles = {"positions": [[0.0, 0.0, radius + gap]], "velocities": [[vt, 0.0, -vn]]}
    over: dict = {"effects": {"gravity": False, "friction": impact.friction > 0}, "particles": particles}
    if impact.friction > 0:
        over["contact"] = {"friction": {"particle_particle": impact.friction, "particle_wall": impact.friction}}
    return over


def rebound(trace: Trace, frictionless: Trace, mass: float, radius: float, impact: Impact) -> Rebound:
    """The rebound read from the energies at the end of the run (after the impact):
    omega' = sqrt(2 E_rot / I), I = 2/5 m r^2; |v_t'| = sqrt(2 KE / m - v_n'^2), v_n'^2 from
    the frictionless run of the same impact (2 KE_0 / m - v_t^2). On a sphere (`mass` is
    one sphere's) the pair's sums, split by momentum and the equal spins (module docstring)."""
    for t in (trace, frictionless):
        if t.has("e_contact") and t.table.e_contact.iloc[-1] > 0:
            raise ValueError("the run ends inside the contact: make it longer")
    vt = impact.tangential_speed
    vn2 = 2.0 * frictionless.table.e_part_kin.iloc[-1] / mass - vt**2
    vt2 = 2.0 * trace.table.e_part_kin.iloc[-1] / mass - vn2
    rot = trace.table.e_part_rot.iloc[-1] if trace.has("e_part_rot") else 0.0
    inertia = 0.4 * mass * radius**2
    if impact.target == "sphere":  # v1_t' + v2_t' = v_t, v1_t'^2 + v2_t'^2 = vt2, two equal spins
        split = math.sqrt(max(2.0 * vt2 - vt**2, 0.0))
        return Rebound(0.5 * (vt + split), math.sqrt(rot / inertia), 0.5 * (vt - split))
    return Rebound(math.sqrt(max(vt2, 0.0)), math.sqrt(2.0 * rot / inertia))


def rebound_table(
    rebounds: dict[tuple[str, str], Rebound],
    impacts: list[Impact],
    engines: list[str],
    reference: str,
    restitution: float,
    radius: float,
    gross_tolerance: float,
    partial_tolerance: float,
    measured_only: tuple[str, ...] | None = None,
) -> pd.DataFrame:
    """One row per impact with friction and engine: the rebound (on a sphere also the
    target's tangential speed), and its relative error against the gross-sliding formulas
    (gross sliding) or the reference engine's rebound (partial slip), with the verdict
    against the tolerance of its regime (on the largest error of the row). In partial slip
    an engine of `measured_only` (default: those whose tangential law is not the exact
    history law, Capabilities.law: YADE's incremental spring) gets its difference measured
    and no verdict."""
    if measured_only is None:
        measured_only = tuple(e for e in engines if not get_engine(e).capabilities.law["tangential"].exact)
    rows = []
    for impact in impacts:
        gross = is_gross_sliding(impact, restitution)
        formula = gross_sliding_rebound(impact, restitution, radius) if gross else None
        for engine in engines:
            got = rebounds[(impact.name, engine)]
            yardstick = formula if formula is not None else rebounds[(impact.name, reference)]
            errors = {
                "tangential_speed": got.tangential_speed / yardstick.tangential_speed - 1.0,
                "spin": got.spin / yardstick.spin - 1.0,
            }
            if got.target_tangential_speed is not None and yardstick.target_tangential_speed is not None:
                errors["target_tangential_speed"] = (
                    got.target_tangential_speed / yardstick.target_tangential_speed - 1.0
                )
            tolerance = gross_tolerance if gross else partial_tolerance
            row = {
                "case": impact.name,
                "target": impact.target,
                "angle": impact.angle,
                "friction": impact.friction,
                "speed": impact.speed,
                "engine": engine,
                "regime": "gross sliding" if gross else "partial slip",
                "against": "formula" if gross else reference,
            }
            for key, err in errors.items():
                row[key] = getattr(got, key)
                row[f"expected_{key}"] = getattr(yardstick, key)
                row[f"error_{key}"] = err
            row["tolerance"] = tolerance
            row["within_tolerance"] = (
                None if not gross and engine in measured_only else max(abs(e) for e in errors.values()) <= tolerance
            )
            rows.append(row)
    return pd.DataFrame(rows)
