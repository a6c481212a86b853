"""The step counts of a YADE run as its script reads them (`plan.*` in the templates):
how long the box force is held, and how the dissipation tallies' mid-step term is sampled
(templates/yade/midstep.py.j2; the run options midstep_*)."""

from __future__ import annotations

from damper_analysis.engines.base import RunPlan
from damper_analysis.model.scene import required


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


# The box's spring/damper (or driving) force is held for a number of steps, since a
# PyRunner call costs about a step (docs/results/yade.md): at most SDOF_MAX_STEPS steps,
# and at least SDOF_UPDATES_PER_PERIOD updates per box period.
SDOF_MAX_STEPS = 100
SDOF_UPDATES_PER_PERIOD = 2000


def sdof_every(plan: RunPlan) -> int | None:
    """Steps the spring/damper (or driving) force is held: at least SDOF_UPDATES_PER_PERIOD
    updates per period, at most SDOF_MAX_STEPS steps; None for a fixed box."""
    period = box_period(plan)
    if period is None:
        return None
    if plan.options.get("sdof_every"):  # the run option (bench/engine_ladder.py: N = 1)
        return int(plan.options["sdof_every"])
    return max(1, min(SDOF_MAX_STEPS, int(period / (SDOF_UPDATES_PER_PERIOD * plan.derived.timestep))))


def midstep_release_steps(plan: RunPlan) -> int:
    """Steps of the release phase, sampled every `midstep_release_every` steps: the first
    `midstep_release_periods` box periods, the whole run for a held box."""
    period = box_period(plan)
    if period is None:
        return plan.run_steps
    return min(plan.run_steps, round(plan.options["midstep_release_periods"] * period / plan.dt))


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


# The defaults of the mid-step sampling (run options midstep_*; what each costs and what it
# leaves in the energy balance, measured: docs/results/yade.md "Mid-step samples"). A
# sample is a Python pass over the contacts, so the term is sampled, not summed every step:
MIDSTEP_EVERY = 10  # steps between samples after the release phase
MIDSTEP_RELEASE_EVERY = 3  # ... in the release phase, where the impacts are short and violent
MIDSTEP_RELEASE_PERIODS = 3.0  # box periods of the release phase (a held box: all of the run)
# ... thinned once the box's energy is below MIDSTEP_THIN_BELOW of its release energy, the
# interval growing as MIDSTEP_THIN_BELOW E_release / E_box, up to MIDSTEP_THIN_MAX times
# MIDSTEP_EVERY: the term is ~1 % of the dissipation, so the energy left in the box bounds
# what the thinned samples can miss, while a settled bed's many contacts make each dear.
MIDSTEP_THIN_BELOW = 0.05
MIDSTEP_THIN_MAX = 100
