"""YADE 2023.02a behind the engine interface: scene -> script -> run -> standard trace.

The script (templates/yade/script.py.j2) is run headless as `yade -n -x script.py` would
run it, by the system python3 of the Debian package (not the venv), but without YADE's TCP
Python prompt and XML-RPC server (engines/yade/headless.py: the launcher run as a module). It uses the Hertz-Mindlin law
`Ip2_FrictMat_FrictMat_MindlinPhys` + `Law2_ScGeom_MindlinPhys_Mindlin(calcEnergy=True)`,
the closed box as six `utils.box` walls in one clump (mass M set by hand, free along x
only), the box spring and damper applied by a PyRunner between InteractionLoop and
NewtonIntegrator, and a PyRunner that writes one row per output interval.

What YADE does differently from the LIGGGHTS-type law of the other engines, and what
this adapter does about it (every item is written to the sidecar's `mappings`):

- Normal damping. YADE's c_n = 2 betan sqrt(m* k_n) with k_n = 3/2 kno sqrt(delta)
  = 2 E* sqrt(R* delta) (Ip2_FrictMat_FrictMat_MindlinPhys docs) is LIGGGHTS'
  gamma_n = -2 sqrt(5/6) beta sqrt(m* S_n), S_n = 2 Y* sqrt(R* delta): the same law with
  betan = sqrt(5/6) |beta|. But YADE clips the total normal force at zero (no pull at the
  end of a contact), so the achieved restitution is higher than the law's coefficient.
  We give betan from `law_coefficient_for_restitution(e, clip=True)`, so the achieved
  restitution equals the scene's (0.5 -> betan 0.2330; YADE's own `en` input, the fit of
  Thornton et al. 2013 eq. B6, gives 0.2330 too: the two agree to 0.1 %; we give betan
  so that the mapping is the project's one).
- Tangential damping. YADE's c_s = 2 betas sqrt(m* k_s), k_s = 8 G* sqrt(R* delta), is
  LIGGGHTS' gamma_t; YADE would reuse betan for it. We give betas from the unclipped
  coefficient (the value LIGGGHTS and the reference solver use), since the tangential
  direction has no clipping.
- Wall contacts. `Ig2_Box_Sphere_ScGeom` reports both radii as the sphere's r, so Ip2
  uses R* = r/2 instead of r for a plane (facets would give 2r/3). YADE computes E* and G* from the two materials
  only, so each wall is given an effective material whose compliance makes
  kno = 4/3 E* sqrt(R*) and kso = 8 G* sqrt(R*) those of a sphere on a plane with the real
  wall (see `plane_contact_wall_material`). Its Young's modulus is a contact parameter,
  not a material: it may be negative for a soft particle on a stiff wall. One wall set
  per particle material, kept apart by collision masks.
- Wall mass. The walls are clump members marked non-dynamic, so the contact law uses the
  particle's mass as m* (a wall of infinite mass, as a LIGGGHTS mesh).
- NewtonIntegrator's default numerical damping (0.2) is set to 0.
- Energy tallies, second order in dt (templates/yade/midstep.py.j2). Law2's
  normDampDissip, shearDampDissip and frictionDissipation pair the force of step n with
  the velocity half a step before its kick, an O(dt) over-count (+1.2 % of the
  dissipation at ~40 steps per contact; a full baseline's balance residual was 1.47 % of
  E0). The leapfrog's kinetic energy changes by F^n . u^n dt, u^n the mid-step velocity,
  so each tally is completed by F^n . (u^(n+1/2) - u^(n-1/2)) dt / 2, from the kick each
  body got, sampled every `midstep_release_every` steps in the first
  `midstep_release_periods` box periods and every `midstep_every` steps after them (an
  unbiased estimate of the per-step sum; 1 = every step, exact). The incremental
  tangential spring is not conservative when k_s changes: its work while it sticks
  (sampled the same way) less what it stores is e_diss_history; a sliding step's work is
  all in e_diss_friction (so either can be negative). The box's held spring force is taken at the mean of the positions the
  leapfrog's kicks pair with (a force at the interval's mean x is a hidden damper K dt/2).
  Stored energies are sampled by the output PyRunner, velocities half a step behind
  positions (a sampling error, not cumulative).
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from damper_analysis import GRAVITY
from damper_analysis.engines.base import (
    DUMP,
    DUMP_INTERVAL,
    MAX_OVERLAP,
    TIMEOUT,
    EngineError,
    Execution,
    Option,
    Parsed,
    RunPlan,
)
from damper_analysis.engines.process import ProcessEngine
from damper_analysis.engines.render import write_rendered
from damper_analysis.model.contact_damping import scene_restitution
from damper_analysis.model.contact_law import damping_ratio, law_coefficient, normal_compliance, shear_compliance
from damper_analysis.model.materials import Material
from damper_analysis.model.scene import Scene, required
from damper_analysis.results.paraview import POST, Frame, write_paraview

TARGET_VERSION = "2023.02a"  # the YADE the template is written and verified for
SCRIPT = "script.py"
RAW = "yade_trace.txt"  # the rows the script writes (whitespace table with a header)
FINAL = "yade_final.txt"  # particle positions at the end of the run
LOG = "yade.log"
PARTICLES_DUMP = "particles.txt"  # the script's particle states in post/ (run option dump)
ANSI = re.compile(r"\x1b\[[0-9;]*m")
# Lines that carry YADE's error: a Python traceback ends with "SomeError: message"; C++
# assertions and fatal log lines name themselves.
ERROR_MARKERS = ("Error:", "FATAL ERROR", "Assertion", "Segmentation fault", "Aborted")

# Spring/damper force held for a number of steps (a PyRunner call costs ~20-25 us, as
# much as a step): at most this many steps, and at least this many updates per period.
SDOF_MAX_STEPS = 100
SDOF_UPDATES_PER_PERIOD = 2000
# Option max_overlap: the largest overlap is looked for every k steps, k giving at least
# this many samples per (shortest) Hertz contact, so the peak of a half-sine pulse is
# missed by at most 1 - cos(pi / 20) = 1.2 %. Each look is a PyRunner call with a Python
# loop over the wall contacts (~ a step's cost), hence an option, not the default.
OVERLAP_SAMPLES_PER_CONTACT = 10
# Second-order dissipation tallies (templates/yade/midstep.py.j2): Law2's half-step-lagged
# tally is completed by its mid-step term, sampled every MIDSTEP_EVERY steps. A sample is a
# Python pass over the contacts: on the 70-sphere baseline every 10 steps costs 83 us/step
# against 36 without (measured side by side); every 50 steps 1.7x less, but the sampled
# stick work then moves the balance by ~1e-3 of E0 (2e-4 at 10).
MIDSTEP_EVERY = 10
# ... except in the release phase, the first MIDSTEP_RELEASE_PERIODS box periods, sampled
# every MIDSTEP_RELEASE_EVERY steps. There the bed is thrown and its impacts last ~26 steps
# (4 mm steel at the default step): 2.6 samples an impact at 10 steps, and the estimate's
# error is the run's largest balance term (number study, 9 YADE runs: |residual| up to
# 1.3e-3 of E0, all but <= 3.4e-5 of it built in the first 3 periods). Measured on the
# worst of them (n70 seed 2, 0.3 s): residual -9.7e-4 of E0 sampled every 10 steps,
# -2.15e-4 every 3, -2.37e-4 every step (the rest is the O(dt^2) integration error, as
# the reference's -2.7e-4 to -3.3e-4); over the whole 1.35 s run the three worst seeds
# (n30 seed 1, n70 seed 2, n100 seed 1) end at -6.1e-4, -2.0e-4, -2.6e-4 of E0 (-1.31e-3,
# -1.02e-3, -1.07e-3 every 10 steps throughout). A box without a period (held) is all
# release phase.
MIDSTEP_RELEASE_EVERY = 3
MIDSTEP_RELEASE_PERIODS = 3.0
# ... and thinned once the box's energy is below MIDSTEP_THIN_BELOW of its release energy:
# the interval grows as MIDSTEP_THIN_BELOW E_release / E_box, up to MIDSTEP_THIN_MAX times
# MIDSTEP_EVERY. The term is ~1 % of the dissipation, so the energy left in the box bounds
# what the thinned samples can miss. It is the settled bed's cost: 181 contacts in the
# steel bed after 1.5 s make a sample 3.3 ms (16 us a contact in Python), 33 steps of
# YADE's own, so sampling every 10 steps quadrupled the tail's cost.
MIDSTEP_THIN_BELOW = 0.05
MIDSTEP_THIN_MAX = 100


HEADLESS = Path(__file__).with_name("headless.py")  # runs the launcher as a module: no servers


def yade_executable() -> str:
    path = shutil.which("yade")
    if path is None:
        raise EngineError("yade is not installed (Debian package `yade`; expected `yade` on PATH)")
    return path


def yade_interpreter(launcher: str) -> str:
    """The Python that YADE's launcher names on its #! line (Debian's python3.11)."""
    try:
        with open(launcher, "rb") as f:
            first = f.readline(4096).decode(errors="replace")
    except OSError as err:
        raise EngineError(f"cannot read YADE's launcher {launcher}: {err.strerror}") from None
    words = first[2:].split() if first.startswith("#!") else []
    if not words:
        raise EngineError(f"YADE's launcher {launcher} is not a Python script (no #! line)")
    return words[1] if Path(words[0]).name == "env" and len(words) > 1 else words[0]


@lru_cache(maxsize=1)
def yade_version() -> str:
    try:
        out = subprocess.run([yade_executable(), "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    found = re.search(r"Yade version:\s*(\S+)", out)
    return found.group(1) if found else "unknown"


# -- contact mappings ----------------------------------------------------------------------


def betan_for_restitution(e: float) -> float:
    """YADE's normal damping ratio betan that achieves restitution e with the clipped law:
    betan = sqrt(5/6) |beta(e_law)|, e_law = law_coefficient_for_restitution(e, clip=True)."""
    return damping_ratio(law_coefficient(e, clip=True))


def betas_for_restitution(e: float) -> float:
    """YADE's tangential damping ratio betas equal to the LIGGGHTS/reference tangential
    damping for restitution e: sqrt(5/6) |beta(law_coefficient_for_restitution(e))|."""
    return damping_ratio(law_coefficient(e))


def plane_contact_wall_material(particle: Material, wall: Material) -> tuple[float, float]:
    """(E, nu) of the wall material to give YADE so that its box-sphere contact, computed
    with R* = r/2, has the stiffness of a sphere on a plane (R* = r) of the real wall.

    kno = 4/3 E* sqrt(R*) must not change when R* is halved, so E* must grow by sqrt(2):
    the wall's normal compliance a = (c_p + c_w)/sqrt(2) - c_p, and likewise its shear
    compliance b = (s_p + s_w)/sqrt(2) - s_p. A material with compliances (a, b) has
    b/a = 2(2 - nu)/(1 - nu), hence nu = (q - 4)/(q - 2) with q = b/a, and E = (1 - nu^2)/a.
    q is a weighted mean of the two materials' own b/a ratios, so nu stays in [0, 0.5) for
    physical inputs; E is negative when the particle is much softer than the wall
    (a < 0), which YADE accepts: only E* enters the law.
    """
    cp, cw = normal_compliance(particle), normal_compliance(wall)
    sp, sw = shear_compliance(particle), shear_compliance(wall)
    a = (cp + cw) / math.sqrt(2.0) - cp
    b = (sp + sw) / math.sqrt(2.0) - sp
    if a == 0.0:  # an exactly rigid effective wall: any huge modulus, same ratio
        a = 1e-30 * cp
    q = b / a
    nu = (q - 4.0) / (q - 2.0)
    return (1.0 - nu * nu) / a, nu


# -- context for the template ----------------------------------------------------------------


def sdof_every(plan: RunPlan) -> int | None:
    """Steps the spring/damper (or driving) force is held: at least SDOF_UPDATES_PER_PERIOD
    updates per period, at most SDOF_MAX_STEPS steps; None for a fixed box."""
    period = box_period(plan)
    if period is None:
        return None
    if plan.options.get("sdof_every"):  # the run option (bench/engine_ladder.py: N = 1)
        return int(plan.options["sdof_every"])
    return max(1, min(SDOF_MAX_STEPS, int(period / (SDOF_UPDATES_PER_PERIOD * plan.derived.timestep))))


def script_numbers(plan: RunPlan) -> dict:
    """The step counts of a run as the script reads them (`plan.*` in the templates)."""
    return {
        "dt": plan.dt,
        "settle_steps": plan.settle_steps,
        "run_steps": plan.run_steps,
        "output_every": plan.output_every,
        "sdof_every": sdof_every(plan),
        "midstep_every": plan.options["midstep_every"],
        "midstep_release_every": plan.options["midstep_release_every"],
        "midstep_release_steps": midstep_release_steps(plan),
        # thinning reads the box's energy: a free box only
        "midstep_thin_below": plan.options["midstep_thin_below"] if plan.scene.box_motion == "free" else None,
        "midstep_thin_max": plan.options["midstep_thin_max"],
        "rows": plan.rows,
    }


def box_period(plan: RunPlan) -> float | None:
    """The box's period, s: natural (free decay) or driving (harmonic, force-driven: the
    faster of the two); None for a held box."""
    scene, d = plan.scene, plan.derived
    if scene.box_motion == "fixed":
        return None
    ex = scene.container.excitation
    frequency = d.natural_frequency if scene.box_motion == "free" else ex.frequency
    if scene.drive is not None and frequency is not None:
        frequency = max(frequency, scene.drive[1])
    return 1.0 / required(frequency, "the box's natural or driving frequency")


def midstep_release_steps(plan: RunPlan) -> int:
    """Steps of the release phase, sampled every `midstep_release_every` steps: the first
    `midstep_release_periods` box periods, the whole run for a held box."""
    period = box_period(plan)
    if period is None:
        return plan.run_steps
    return min(plan.run_steps, round(plan.options["midstep_release_periods"] * period / plan.dt))


def _distinct(materials: list[Material]) -> list[Material]:
    out: list[Material] = []
    for m in materials:
        if m not in out:
            out.append(m)
    return out


def overlap_plan(plan: RunPlan) -> dict:
    """Steps between looks for the largest overlap (option max_overlap), and the samples
    per Hertz contact they give."""
    d = plan.derived
    every = max(1, int(d.contact_time / (OVERLAP_SAMPLES_PER_CONTACT * d.timestep)))
    return {"every": every, "per_contact": round(d.contact_time / (every * d.timestep), 1)}


def dump_plan(plan: RunPlan) -> dict:
    """Steps between ParaView frames (dump_interval, default the row interval) and the file."""
    interval = plan.options.get("dump_interval")
    every = plan.output_every if interval is None else max(1, round(interval / plan.dt))
    return {"every": every, "file": f"{POST}/{PARTICLES_DUMP}"}


def paraview_frames(plan: RunPlan, outdir: Path) -> Path:
    """post/damper.pvd and its frames from the script's particle dump (dump.py.j2)."""
    frames, lines = [], (Path(outdir) / POST / PARTICLES_DUMP).read_text().splitlines()
    k = 0
    while k < len(lines):
        _, t, n, box_x = lines[k].split()
        rows = np.array([ln.split() for ln in lines[k + 1 : k + 1 + int(n)]], dtype=float).reshape(int(n), 10)
        frames.append(Frame(float(t), rows[:, 0:3], rows[:, 3], rows[:, 4:7], rows[:, 7:10], float(box_x)))
        k += 1 + int(n)
    return write_paraview(outdir, frames, plan.scene.container.inner_size)


def context(plan: RunPlan) -> tuple[dict, dict]:
    """The template context of a run plan (with the run option max_overlap, the
    max_overlap_ratio column), and the mappings applied (for the sidecar)."""
    scene, pk = plan.scene, plan.packing
    p = script_numbers(plan)
    c, ex, fx, ct = scene.container, scene.container.excitation, scene.effects, scene.contact
    mats = _distinct([g.material for g in scene.particles.groups])
    group_mat = [mats.index(g.material) for g in scene.particles.groups]
    walls = [plane_contact_wall_material(m, c.wall_material) for m in mats]
    rest = scene_restitution(scene)
    e = {"pp": rest.particle_particle, "pw": rest.particle_wall}
    try:
        betan = {k: betan_for_restitution(v) for k, v in e.items()}
    except ValueError as err:  # below what the clipped law reaches at any damping
        raise EngineError(
            f"YADE's Mindlin law clips the normal force, so {err}; run it on the reference engine"
        ) from None
    # Frictionless: the materials' friction angle is zero, so YADE's Coulomb limit is zero
    # and there is no tangential force (nor tangential damping) at all.
    mu = required(ct.friction, "contact.friction") if fx.friction else None
    friction = {"pp": mu.particle_particle, "pw": mu.particle_wall} if mu is not None else None
    betas = {k: betas_for_restitution(v) for k, v in e.items()} if fx.friction else None

    def floats(v: Iterable[float]) -> tuple[float, ...]:
        return tuple(float(x) for x in v)

    ctx = dict(
        scene_name=scene.name,
        scene_hash=scene.digest(),
        yade_version=TARGET_VERSION,
        plan=p,
        raw=RAW,
        final=FINAL,
        box=dict(
            motion=scene.box_motion,
            size=floats(c.inner_size),
            x0=ex.x0 if ex.kind != "harmonic" else 0.0,
            v0=ex.v0,
            thickness=float(2 * pk.radius.max()),
            mass=c.mass,
            stiffness=c.stiffness,
            damper=c.damper if fx.damper else None,
            amplitude=ex.amplitude if ex.kind == "harmonic" else None,
            frequency=ex.frequency if ex.kind == "harmonic" else None,
            drive=dict(force=scene.drive[0], frequency=scene.drive[1]) if scene.drive else None,
        ),
        particles=[
            dict(
                pos=floats(pk.pos[i]),
                radius=float(pk.radius[i]),
                material=group_mat[pk.group[i]],
                vel=floats(pk.vel[i]),
                omega=floats(pk.omega[i]),
            )
            for i in range(pk.n)
        ],
        particle_materials=[dict(E=m.E, nu=m.nu, density=m.density, name=m.name) for m in mats],
        wall_materials=[
            dict(E=E, nu=nu, density=c.wall_material.density, name=f"{c.wall_material.name} seen by {m.name}")
            for (E, nu), m in zip(walls, mats)
        ],
        use_masks=len(mats) > 1,
        gravity=GRAVITY if fx.gravity else None,
        settling=fx.settling,
        betan=betan,
        betas=betas,
        friction=friction,
        overlap=overlap_plan(plan) if plan.options["max_overlap"] else None,
        dump=dump_plan(plan) if plan.options["dump"] else None,
    )
    return ctx, mappings(scene, p, mats, walls, e, betan, betas)


def mappings(
    scene: Scene,
    p: dict,
    mats: list[Material],
    walls: list[tuple[float, float]],
    e: dict,
    betan: dict,
    betas: dict | None,
) -> dict:
    """What the adapter gave YADE instead of the scene's values, and why (the sidecar)."""
    pairs = {"pp": "particle_particle", "pw": "particle_wall"}
    wall = scene.container.wall_material
    out = {
        "restitution_normal": {
            "rule": "YADE clips the normal force at zero, so betan = sqrt(5/6) |beta(e_law)| with "
            "e_law = law_coefficient_for_restitution(e, clip=True): the achieved restitution is the scene's",
            **{
                pairs[k]: {
                    "achieved": e[k],
                    "law_coefficient_clipped": law_coefficient(e[k], clip=True),
                    "betan": betan[k],
                }
                for k in pairs
            },
        },
        "wall_contact_stiffness": {
            "rule": "Ig2_Box_Sphere_ScGeom gives R* = r/2 for a wall; each wall set gets an effective material so that "
            "kno = 4/3 E* sqrt(r) and kso = 8 G* sqrt(r) of a sphere on a plane of the real wall",
            "walls": [
                {"particle_material": m.name, "wall_material": wall.name, "young": E, "poisson": nu}
                for (E, nu), m in zip(walls, mats)
            ],
        },
        "wall_mass": "walls are non-dynamic clump members: m* of a wall contact is the particle's mass (an immovable wall)",
        "newton_damping": "NewtonIntegrator damping 0 (YADE's default 0.2 is numerical damping)",
        "e_contact": "normElastEnergy() plus |F_s|^2 / (2 k_s) of the tangential springs (not the drifting shearEnergy sum)",
        "energy_tallies": {
            "rule": "Law2's dissipation tallies pair F^n with the velocity half a step before its kick (first order); "
            "each is completed by F^n . (u^(n+1/2) - u^(n-1/2)) dt / 2, sampled every release_every_steps steps "
            "in the first release_steps steps (the release phase, where the impacts are violent), then every "
            "every_steps steps, thinned once the box's energy is below thin_below of its release energy to "
            "every_steps x thin_below E_release / E_box (at most thin_max x every_steps; thin_below null: never)",
            "every_steps": p["midstep_every"],
            "release_every_steps": p["midstep_release_every"],
            "release_steps": p["midstep_release_steps"],
            "thin_below": p["midstep_thin_below"],
            "thin_max": p["midstep_thin_max"],
        },
    }
    if betas is not None:
        out["tangential_spring"] = {
            "rule": "Law2_ScGeom_MindlinPhys_Mindlin builds the tangential spring incrementally, F_s -= k_s(delta) "
            "u_s dt with k_s at each step's overlap; LIGGGHTS and the reference use the history law "
            "F_t = -k_t(delta) xi of the total tangential displacement: the same in gross sliding, not in partial slip",
            "measured": "oblique sphere-wall impacts at 1 m/s, mu 0.3, e 0.9 (results/verification_oblique.csv, "
            "tests/test_oblique.py): gross sliding (70, 80 degrees) within 0.05 % of the rigid-body formulas; "
            "partial slip against the reference, rebound tangential speed / spin: 5 degrees +9.0 % / +31 % "
            "(both small: 0.08 m/s, 8.5 rad/s), 20 degrees -0.1 % / +1.1 %, 35 degrees +0.6 % / -1.6 %, "
            "50 degrees -1.8 % / +3.0 %",
            "measured_pair": "oblique impacts on a free identical sphere at 0.1 m/s, mu 0.3, e 0.9 (same table): "
            "gross sliding (70, 80 degrees) within 0.19 % of the rigid-body formulas; partial slip against the "
            "reference, striker tangential speed / target tangential speed / spin: 5 degrees -1.8 % / +52 % / "
            "+41 % (all small: 0.4 mm/s, 0.56 rad/s), 20 degrees -0.1 % / +0.7 % / +2.6 %, 35 degrees "
            "+0.4 % / -2.3 % / -1.7 %, 50 degrees -0.7 % / +3.0 % / +3.0 %",
        }
        out["tangential_damping"] = {
            "rule": "betas = sqrt(5/6) |beta(law_coefficient_for_restitution(e))|, the unclipped value LIGGGHTS and the "
            "reference solver use, instead of YADE's default betas = betan",
            **{pairs[k]: {"law_coefficient": law_coefficient(e[k]), "betas": betas[k]} for k in pairs},
        }
    if scene.box_motion == "free":
        out["box_force"] = {
            "every_steps": p["sdof_every"],
            "rule": "spring and damper force held for every_steps steps, evaluated at the predicted mean of the "
            "positions and velocities the leapfrog's kicks pair with (half a step behind the interval: no lag, no "
            "hidden damping); damper work tallied from the force applied",
        }
        if scene.drive is not None:
            out["drive"] = {
                "every_steps": p["sdof_every"],
                "rule": "F0 sin(omega t) held for every_steps steps, taken at the mean time of the kicks it is held "
                "over; its work on the box tallied from the force applied, as the damper's (templates/yade/drive.py.j2)",
            }
    elif scene.box_motion == "harmonic":
        out["input_work"] = {
            "every_steps": p["sdof_every"],
            "rule": "HarmonicMotionEngine drives the box; input work W = p V - p0 V0 - int p A dt from the fill's x "
            "momentum p (trapezoid over samples every every_steps steps)",
        }
    return out


# -- the engine ------------------------------------------------------------------------------


class YadeEngine(ProcessEngine):
    name = "yade"
    executable = "yade"
    log_name = LOG
    error_markers = ERROR_MARKERS
    options = (
        Option("threads", int, 1, "OpenMP threads (yade -j; -j2 is slower for ~100 spheres)", minimum=1),
        TIMEOUT,
        MAX_OVERLAP,
        DUMP,
        DUMP_INTERVAL,
        Option(
            "midstep_every",
            int,
            MIDSTEP_EVERY,
            "steps between samples of the dissipation tallies' mid-step term after the release phase "
            "(1: every step, exact, slow)",
            minimum=1,
        ),
        Option(
            "midstep_release_every",
            int,
            MIDSTEP_RELEASE_EVERY,
            "steps between samples of the mid-step term in the release phase",
            minimum=1,
        ),
        Option(
            "midstep_release_periods",
            float,
            MIDSTEP_RELEASE_PERIODS,
            "box periods of the release phase (its violent impacts need the denser sampling)",
            minimum=0.0,
        ),
        Option(
            "midstep_thin_below",
            float,
            MIDSTEP_THIN_BELOW,
            "fraction of the box's release energy below which the mid-step samples thin out "
            "(interval x fraction E_release / E_box; 0: never, free box only)",
            minimum=0.0,
        ),
        Option(
            "midstep_thin_max",
            int,
            MIDSTEP_THIN_MAX,
            "largest thinned interval of the mid-step samples, in midstep_every",
            minimum=1,
        ),
        Option(
            "sdof_every", int, None, "steps the box spring/damper force is held (default: from the period)", minimum=1
        ),
    )
    outputs = (SCRIPT, RAW, FINAL, LOG, POST)

    def version(self) -> str:
        return yade_version()

    def unsupported(self, scene: Scene) -> str | None:
        if scene.contact.tangential != "mindlin":
            return (
                f"YADE has no contact law without a tangential spring (contact.tangential "
                f"{scene.contact.tangential!r}, the paper's eq. 2 or 4): every Law2 for spheres in YADE 2023.02a "
                "keeps an incremental shear spring (CundallStrack, Mindlin, ViscEl, Luding), and ViscEl with "
                "ks = 0 leaves its viscous shear force uncapped by Coulomb, on a linear normal spring; use the "
                "reference engine"
            )
        if scene.effects.rolling_resistance:
            return (
                "the YADE adapter does not model rolling resistance (effects.rolling_resistance); "
                "switch it off or use the reference or LIGGGHTS engine"
            )
        return None

    def write_inputs(self, plan: RunPlan, outdir: Path) -> Path:
        if plan.options["dump"]:
            (Path(outdir) / POST).mkdir(parents=True, exist_ok=True)
        return write_rendered("yade", "script.py.j2", context(plan)[0], Path(outdir) / SCRIPT)

    def command(self, plan: RunPlan) -> list[str]:
        """`yade -n -x -j N script.py` without YADE's servers: the launcher run as a
        module by its own interpreter."""
        launcher = yade_executable()
        threads = str(plan.options["threads"])
        return [yade_interpreter(launcher), str(HEADLESS), launcher, "-n", "-x", "-j", threads, SCRIPT]

    def progress_of(self, line: str, plan: RunPlan) -> float | None:
        # "PROGRESS settling|run <fraction of the stage>" -> fraction of all steps
        if not line.startswith("PROGRESS "):
            return None
        settle, run = plan.settle_steps, plan.run_steps
        try:
            _, stage, frac = line.split()
            done = float(frac) * (settle if stage == "settling" else run) + (settle if stage == "run" else 0)
        except ValueError:
            return None
        return done / (settle + run)

    def failure(self, err: EngineError, log: Path) -> EngineError:
        """YADE colours its log lines: quote them plain."""
        return EngineError(ANSI.sub("", err.reason), log)

    def parse(self, plan: RunPlan, outdir: Path, execution: Execution) -> Parsed:
        log = execution.log
        table = parse_output(Path(outdir) / RAW, log)
        steps, run_seconds, samples = run_report(log)
        version = self.version()
        notes = (
            []
            if version == TARGET_VERSION
            else [f"YADE {version} is not {TARGET_VERSION}, for which the script and its mappings were verified"]
        )
        ctx, maps = context(plan)
        if plan.options["dump"]:
            paraview_frames(plan, outdir)
        return Parsed(
            table=table,
            mappings=maps,
            columns_doc=columns_doc(plan.scene, ctx["overlap"]),
            warnings=notes,
            extra={
                "escaped": 0,  # the script stops at the first row with a particle outside the box
                "threads": plan.options["threads"],
                "command": " ".join(self.command(plan)),
                "run_seconds": run_seconds,
                "us_per_step": 1e6 * run_seconds / steps,
                "midstep_samples": samples,
            },
        )


DISSIPATION = ["e_diss_damper", "e_diss_normal", "e_diss_tangential", "e_diss_friction", "e_diss_history"]


def columns_doc(scene: Scene, overlap: dict | None) -> dict:
    """Where each column of a YADE trace comes from, for the sidecar."""
    fx, motion = scene.effects, scene.box_motion
    measured = [
        "t",
        "box_x",
        "box_v (half a step behind box_x)",
        "e_part_kin, e_part_rot (velocities half a step behind the positions)",
    ]
    if motion == "free":
        measured.append("e_box_kin, e_spring")
    if fx.gravity:
        measured.append("e_part_pot")
    measured.append("e_contact (normElastEnergy() + |F_s|^2 / (2 k_s) of the tangential springs)")
    mid = " + its mid-step term F . du dt / 2 (second order; sampled, densely in the release phase)"
    tallied = ["e_diss_normal = Law2 normDampDissip" + mid]
    if fx.friction:
        tallied += [
            "e_diss_tangential = Law2 shearDampDissip" + mid,
            "e_diss_friction = Law2 frictionDissipation" + mid + ": the capped force's work in sliding steps",
            "e_diss_history = the tangential spring's work in sticking steps (mid-step velocity, sampled) "
            "less its stored energy |F_s|^2 / (2 k_s): the incremental spring's non-conservative rest",
        ]
    if fx.damper and motion == "free":
        tallied.append("e_diss_damper = work of the damper force the script applied")
    if motion == "harmonic":
        tallied.append("e_input = work of the walls on the fill, from the fill's x momentum")
    if scene.drive is not None:
        tallied.append("e_input = work of the driving force the script applied on the box")
    doc = {
        "measured": measured,
        "tallied": tallied,
        "e_diss_total": "the sum of the tallied dissipation mechanisms",
        "balance_residual": (
            "a real check: every term is measured or tallied on its own, nothing is closed by "
            "the balance. The tallies are second order in dt (Law2's half-step-lagged tallies "
            "plus their mid-step terms); what is left is the leapfrog's own O(dt^2) energy error "
            "at each impact, the sampling of the mid-step terms, and the stored energies sampled "
            "with half-step velocities"
        ),
        "escaped": "0 in a finished run: the script stops at the first row with a particle centre outside the box",
    }
    doc["f_particles"] = "measured: sum of O.forces.f(wall)[0] over the six box walls at the row's step (force.py.j2)"
    if overlap:
        doc["max_overlap_ratio"] = (
            f"largest overlap seen every {overlap['every']} steps since the previous row "
            f"({overlap['per_contact']} samples per Hertz contact): particle pairs "
            "delta / (2 r1 r2 / (r1 + r2)) (utils.maxOverlapRatio; = delta / r for one size), "
            "wall contacts delta / r"
        )
    else:
        doc["absent"] = "max_overlap_ratio (run option max_overlap)"
    return doc


def parse_output(path: Path, log: Path | None = None) -> pd.DataFrame:
    """The script's rows as a standard trace table, with e_diss_total the sum of the
    mechanisms present (each already counted from the release)."""
    if not path.is_file():
        raise EngineError(f"yade wrote no output table {path.name}", log)
    table = pd.read_csv(path, sep=r"\s+")
    if table.empty or not np.all(np.isfinite(table.to_numpy(dtype=float))):
        raise EngineError(f"yade output {path.name} is empty or has non-finite values (NaN or inf)", log)
    present = [c for c in DISSIPATION if c in table.columns]
    table["e_diss_total"] = table[present].sum(axis=1)
    return table


def run_report(log: Path) -> tuple[int, float, int | None]:
    """(steps, seconds, mid-step samples) of the run from release, as the script's log
    reports them (samples None: a log without its MIDSTEP line)."""
    text = log.read_text(errors="replace")
    found = re.findall(r"^TIMING steps (\d+) seconds (\S+)", text, re.M)
    if not found:
        raise EngineError("yade finished without its TIMING line (the script did not complete)", log)
    samples = re.findall(r"^MIDSTEP samples (\d+)", text, re.M)
    return int(found[-1][0]), float(found[-1][1]), int(samples[-1]) if samples else None
