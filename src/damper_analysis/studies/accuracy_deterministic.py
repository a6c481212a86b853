"""The deterministic half of the accuracy study: every setting of an engine run from one
released bed, compared with the engine's finest step over the time before the runs part.

A packing seed's bed is settled once (`settled_bed`: the reference solver, at the
converged setting); every setting then starts from that bed at rest, with settling off
(`bed_scene`), so that two settings differ by their step and stiffness alone. (Each
setting settling its own bed does not do: the settling is chaotic too, and the beds of
steps 0.1 and 0.2 of the critical step differ by 0.2 mm, 1/10 of a radius, at the release.)
A scene refuses explicit positions that overlap, and the settled bed overlaps by ~1e-8 m,
so the bed is first pushed apart (`separated`) by at most ~1e-7 m. Each setting's step is
made to divide the output interval exactly (`exact_step`), so that every run's rows fall
at the same times and are compared without interpolation (interpolated, the sampling
error was 1e-6 of the release amplitude, above the errors sought).

`comparison` then gives per engine and seed: each setting's difference from the finest
step (results/divergence.py: the box displacement and the energy dissipated, running
maxima relative to the release) at given times, the time the runs part (the box differs
by `parting` x the release amplitude), the step horizon (`step_horizon`: how long the
error still rises with the step, its fitted order resolved above 0), the energy
dissipated in 3 box periods as each run has it, and the order of the step error at each
time (a power law fitted to the stiff settings' errors, results/regression.py). SI units.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, ClassVar

import numpy as np
import pandas as pd
from pydantic import Field, model_validator

from damper_analysis.model.derived import stable_derived
from damper_analysis.model.overrides import override
from damper_analysis.model.scene import Scene, SceneError, scene_from_dict
from damper_analysis.results.divergence import Difference, difference
from damper_analysis.results.metrics import period
from damper_analysis.results.regression import ORDER_BOUNDS, power_law
from damper_analysis.results.trace import Trace
from damper_analysis.studies.protocol import Run, Spec, StudyProtocol, validate_spec
from damper_analysis.studies.tables import StudyError

# The gap (m) the separated bed leaves between spheres, and between a sphere and a wall:
# far above the scene's touch tolerance (1e-9 of a diameter), far below a contact's
# overlap under the bed's weight (~1e-8 m for steel).
GAP = 1e-10
# A settled bed needs moves of ~1e-7 m to be separated; a move of more means it was not
# at rest (or not a bed), and the start would not be that packing's.
MAX_MOVE = 1e-5
# Horizontal pushes are tilted up or down by this (a fraction of the push): a row of
# spheres that spans the box exactly (24 mm = 6 diameters here) cannot be separated along
# its line of centres, only by one sphere riding a little over its neighbour.
TILT = 0.3


def settled_bed(scene: Scene) -> np.ndarray:
    """Positions (N x 3, m) of the scene's packing after its settling stage, at the
    release: the reference solver's settling of this scene, at its step and stiffness."""
    import reference_solver
    from damper_analysis.engines import get_engine
    from damper_analysis.engines.reference import problem

    if not scene.effects.settling:
        raise SceneError("settled_bed: the scene has no settling stage (effects.settling is false)")
    plan = get_engine("reference").plan(scene)
    p, _ = problem(plan)
    # one row after the release is enough: the first row is the bed at the release
    p = dataclasses.replace(p, duration=plan.dt, output_interval=plan.dt, record_particles=True)
    particles = reference_solver.simulate(p).particles
    assert particles is not None  # record_particles
    return np.asarray(particles["pos"][0], dtype=float)


def separated(
    pos: np.ndarray, radius: float, low: np.ndarray, high: np.ndarray, gap: float = GAP
) -> tuple[np.ndarray, float]:
    """`pos` moved apart until no two spheres of `radius` are closer than 2 radius + gap/2
    and every centre lies in [low + gap, high - gap] (the walls), by pushing each pair
    apart by 0.6 of its overlap in turn (Gauss-Seidel); (positions, the largest move)."""
    out = np.clip(np.array(pos, dtype=float), low + gap, high - gap)
    n = len(out)
    for _ in range(10_000):
        worst = 0.0
        for i in range(n):
            d = out[i] - out
            dist = np.linalg.norm(d, axis=1)
            dist[i] = np.inf
            over = 2 * radius + gap - dist
            for j in np.flatnonzero(over > 0):
                u = d[j] / dist[j]
                if abs(u[2]) < TILT:
                    u = u + np.array([0.0, 0.0, TILT if out[i, 2] >= out[j, 2] else -TILT])
                    u /= np.linalg.norm(u)
                out[i] = np.clip(out[i] + 0.6 * over[j] * u, low + gap, high - gap)
                out[j] = np.clip(out[j] - 0.6 * over[j] * u, low + gap, high - gap)
                worst = max(worst, float(over[j]))
        if worst <= gap / 2:
            return out, float(np.max(np.linalg.norm(out - pos, axis=1)))
    raise SceneError(f"separated: the bed still overlaps by {worst:.3g} m after 10,000 passes")


def bed_positions(scene: Scene) -> tuple[np.ndarray, float]:
    """The scene's settled bed, separated: (positions, the largest move of the separation)."""
    (group,) = _one_group(scene)
    r = group.diameter / 2
    lx, ly, lz = scene.container.inner_size
    x0 = scene.container.excitation.x0
    low = np.array([x0 - lx / 2 + r, -ly / 2 + r, r])
    high = np.array([x0 + lx / 2 - r, ly / 2 - r, lz - r])
    pos, moved = separated(settled_bed(scene), r, low, high)
    if moved > MAX_MOVE:
        raise SceneError(
            f"the settled bed needed a move of {moved:.3g} m to be separated (> {MAX_MOVE} m): not at rest"
        )
    return pos, moved


def _one_group(scene: Scene) -> tuple:
    groups = scene.particles.groups
    if len(groups) != 1 or groups[0].diameter is None:
        raise SceneError("a released bed is made for one group of spheres of one diameter (particles.groups)")
    return tuple(groups)


def exact_step(dt: float, output_interval: float) -> float:
    """The largest step <= dt that divides the output interval a whole number of times."""
    k = math.ceil(output_interval / dt * (1 - 1e-12))
    return output_interval / k


def bed_scene(scene: Scene, positions: np.ndarray, duration: float, output_interval: float) -> Scene:
    """`scene` started from `positions` at rest, without settling, for `duration` s with
    rows every `output_interval` s, at its own step made exact (`exact_step`)."""
    _one_group(scene)
    if not math.isclose(duration / output_interval, round(duration / output_interval), rel_tol=1e-9):
        raise SceneError(f"duration {duration} s is not a whole number of output intervals ({output_interval} s)")
    dt = exact_step(stable_derived(scene).timestep, output_interval)
    changes = {
        "particles.groups.0.count": None,
        "particles.groups.0.positions": np.asarray(positions, dtype=float).tolist(),
        "effects.settling": False,
        "numerics.settling_time": None,
        "numerics.duration": float(duration),
        "numerics.output_interval": float(output_interval),
        "numerics.timestep_fraction": None,
        "numerics.timestep": dt,
    }
    data = override(scene.model_dump(mode="json", exclude_none=True), changes)
    return scene_from_dict(data, source=f"the released bed of {scene.name}")


@dataclass(frozen=True)
class Setting:
    """One run of the comparison: its name, step fraction (of the scene's critical step),
    stiffness scale, engine-option variant ('' = the engine's defaults) and cost."""

    name: str
    fraction: float
    scale: float
    variant: str = ""
    cpu_seconds: float = math.nan


def energy_in_periods(trace: Trace, periods: float = 3.0) -> float:
    """e_diss_total at `periods` box periods (the period from the run's zero crossings),
    J; NaN if the run is shorter (as metrics' e_diss_3periods is read)."""
    t, x = trace.table["t"].to_numpy(float), trace.table["box_x"].to_numpy(float)
    T = period(t, x)
    when = periods * T
    if not (math.isfinite(when) and when <= t[-1]):
        return math.nan
    return float(np.interp(when, t, trace.table["e_diss_total"].to_numpy(float)))


def step_horizon(errors: Mapping[float, Difference], finest: float, times: np.ndarray, level: float = 0.95) -> float:
    """How long the difference still tells the step: the last of `times` in the first
    stretch of them at which the box errors of the stiff steps (keys: step fractions; each
    run's difference from the run at `finest`) rise with the step, the order p of a power
    law a (f^p - finest^p) fitted to them having its `level` interval above 0. The stretch
    may start late: in the first ~0.7 ms where each contact's onset falls within a step
    scatters the errors (a 0.4 step's below a 0.2 step's). Past it chaos has mixed the runs,
    and what is left is a question for the ensemble of seeds. 0 if no time resolves it."""
    last, started = 0.0, False
    for t in times:
        e = np.array([errors[f].box_at(t) for f in errors])
        if np.any(e <= 0):
            continue  # the common start: no error yet
        law = power_law(np.array(list(errors)), e, level, x0=finest)
        # against a finer run the order is sought in ORDER_BOUNDS: an interval reaching its
        # lower end is not above 0
        if law.p.low > ORDER_BOUNDS[0] * (1 + 1e-9):
            started, last = True, float(t)
        elif started:
            break
    return last


def comparison(runs: Mapping[Setting, Trace], parting: float, times: list[float]) -> tuple[pd.DataFrame, dict]:
    """The comparison of one engine's runs of one bed (see the module docstring): a table
    with one row per setting (its errors at each of `times`, its parting time, the energy
    dissipated in 3 periods), and a summary (the finest step, the step horizon, the orders
    of the box and energy errors fitted at each time, with their intervals)."""
    plain = [s for s in runs if not s.variant]
    stiff = sorted((s for s in plain if s.scale == 1.0), key=lambda s: s.fraction)
    if len(stiff) < 4:
        raise ValueError(
            f"the comparison needs 4 stiff steps or more (a finest one and 3 to fit an order), got {len(stiff)}"
        )
    finest = stiff[0]
    ref = runs[finest]
    diffs: dict[Setting, Difference] = {s: difference(tr, ref) for s, tr in runs.items() if s is not finest}
    t = ref.table["t"].to_numpy(float)
    grid = np.unique(np.concatenate([np.geomspace(t[1], t[-1], 60), times]))
    horizon = step_horizon({s.fraction: diffs[s] for s in stiff[1:]}, finest.fraction, grid)
    e3_ref = energy_in_periods(ref)
    rows = []
    for s, tr in runs.items():
        d = diffs.get(s)
        e3 = energy_in_periods(tr)
        row = {
            "setting": s.name,
            "fraction": s.fraction,
            "stiffness_scale": s.scale,
            "variant": s.variant,
            "dt": float(tr.meta.get("dt", math.nan)),
            "cpu_seconds": s.cpu_seconds,
            "finest": s is finest,
            "parting_time": math.nan if d is None else d.parting_time(parting),
            "e_diss_3periods": e3,
            "e_diss_3periods_error": (e3 - e3_ref) / e3_ref if math.isfinite(e3_ref) else math.nan,
        }
        for when in (*times, horizon):
            key = "horizon" if when == horizon and when not in times else f"{when:g}"
            row[f"box_error@{key}"] = 0.0 if d is None else d.box_at(when)
            row[f"energy_error@{key}"] = 0.0 if d is None else d.energy_at(when)
        rows.append(row)
    table = pd.DataFrame(rows)
    orders: dict = {}
    fit = table[(table["stiffness_scale"] == 1.0) & (table["variant"] == "") & (~table["finest"])]
    for when in times:
        for what in ("box", "energy"):
            col = f"{what}_error@{when:g}"
            ok = fit[fit[col] > 0]
            if len(ok) >= 3:
                law = power_law(ok["fraction"].to_numpy(float), ok[col].to_numpy(float), x0=finest.fraction)
                orders.setdefault(f"{when:g}", {})[what] = {
                    "p": law.p.estimate,
                    "p_low": law.p.low,
                    "p_high": law.p.high,
                    "a": law.a.estimate,
                    "interval": law.p.format(digits=2),
                }
    summary = {
        "finest": finest.name,
        "finest_fraction": finest.fraction,
        "parting": parting,
        "horizon": horizon,
        "orders": orders,
    }
    return table, summary


def variant_comparison(runs: Mapping[str, tuple[Trace, float]], yardstick: str) -> pd.DataFrame:
    """Engine-option variants of one setting (e.g. YADE's mid-step sampling; {name: (trace,
    CPU seconds)}) against `yardstick`: the box difference over the whole run (an option
    that only samples a tally leaves the trajectory to the bit) and the error of the energy
    dissipated in 3 periods, with each one's CPU time."""
    ref, _ = runs[yardstick]
    e3_ref = energy_in_periods(ref)
    rows = []
    for name, (tr, cpu) in runs.items():
        d = difference(tr, ref)
        e3 = energy_in_periods(tr)
        rows.append(
            {
                "variant": name,
                "yardstick": name == yardstick,
                "cpu_seconds": cpu,
                "box_difference_max": float(d.box[-1]),
                "e_diss_3periods": e3,
                "e_diss_3periods_error": (e3 - e3_ref) / e3_ref,
            }
        )
    return pd.DataFrame(rows)


def deterministic_tables(
    runs: Mapping[tuple[str, str, str, str, int], tuple[Trace, float, float]],
    scales: Mapping[str, float],
    parting: float,
    times: list[float],
    default_case: str,
) -> tuple[pd.DataFrame, pd.DataFrame, dict, dict]:
    """Every engine and seed of the comparison. `runs`: {(dstudy, dcase, engine, variant,
    seed): (trace, step fraction, CPU seconds)}; `scales`: the stiffness scale of each
    study/case (1 where absent). Returns the settings table, the variants table, the
    summaries {engine: {seed: summary}} and the figure's curves {engine: {setting: (t,
    box)}} (of each engine's first seed)."""
    tables: list[pd.DataFrame] = []
    variants: list[pd.DataFrame] = []
    summaries: dict[str, dict[int, dict]] = {}
    curves: dict[str, dict[str, tuple]] = {}
    engines = list(dict.fromkeys(k[2] for k in runs))
    for engine in engines:
        seeds = sorted({k[4] for k in runs if k[2] == engine})
        for seed in seeds:
            plain = {
                Setting(f"{ds}/{dc}", frac, float(scales.get(f"{ds}/{dc}", 1.0)), cpu_seconds=cpu): tr
                for (ds, dc, e, v, s), (tr, frac, cpu) in runs.items()
                if e == engine and s == seed and v == "default"
            }
            table, summary = comparison(plain, parting, times)
            tables.append(table.assign(engine=engine, seed=seed))
            summaries.setdefault(engine, {})[seed] = summary
            if seed == seeds[0]:
                finest = next(s for s in plain if s.name == summary["finest"])
                curves[engine] = {
                    s.name: (tr.table["t"].to_numpy(float), difference(tr, plain[finest]).box)
                    for s, tr in plain.items()
                    if s is not finest
                }
            ds, dc = default_case.split("/")
            named = {
                v: (tr, cpu)
                for (a, b, e, v, s), (tr, _, cpu) in runs.items()
                if e == engine and s == seed and (a, b) == (ds, dc)
            }
            if len(named) > 1:
                order = [v for v in named if v != "default"]
                variants.append(variant_comparison(named, order[0]).assign(engine=engine, seed=seed))
    table = pd.concat(tables, ignore_index=True)
    return table, (pd.concat(variants, ignore_index=True) if variants else pd.DataFrame()), summaries, curves


# The plan ----------------------------------------------------------------------------------
Positive = Annotated[float, Field(gt=0)]
FINER = "finer"  # the `dstudy` of the stiff steps below the converged one, run only here
DEFAULT = "default"  # the variant of a run with the engine's own options


class DeterministicSpec(Spec):
    """config accuracy.deterministic (config/config.yaml says what each key is), SI units."""

    seeds: list[int] = Field(min_length=1)
    engine_seeds: dict[str, Annotated[int, Field(ge=1)]] = Field(default_factory=dict)
    duration: Positive
    output_interval: Positive
    parting: Annotated[float, Field(gt=0, lt=1)]
    times: list[Positive] = Field(min_length=1)
    finer: dict[str, list[Annotated[float, Field(gt=0, le=1)]]]
    variants: dict[str, dict[str, dict[str, Any]]] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _rows_and_times(self) -> DeterministicSpec:
        rows = self.duration / self.output_interval
        if not math.isclose(rows, round(rows), rel_tol=1e-9):
            raise ValueError(f"duration {self.duration} s is not a whole number of output intervals")
        late = [t for t in self.times if t > self.duration]
        if late:
            raise ValueError(f"times {late} lie past the duration {self.duration} s")
        for engine, named in self.variants.items():
            if DEFAULT in named:
                raise ValueError(f"variants.{engine}: {DEFAULT!r} names the run with the engine's own options")
        return self


def step_name(fraction: float) -> str:
    """The case name of a finer step: 0.0125 -> f0p0125."""
    text = f"{fraction:g}".replace(".", "p")
    return f"f{text}"


@dataclass(frozen=True)
class DeterministicStudy(StudyProtocol):
    """The deterministic comparison as a study (studies/protocol.py): per engine its
    settings (the accuracy cases it runs, and the finer steps), each with the engine's own
    options and, at the default setting, each option variant; on the first
    `engine_seeds[engine]` of the seeds. A run's keys are (dstudy, dcase, engine, variant,
    seed); its scene is its source case's resolved scene at that seed, with the setting's
    overrides (`source`), started from the seed's bed (`bed_scene`)."""

    spec: DeterministicSpec
    base: Path  # the accuracy study's base scene
    cases: Mapping[str, tuple[tuple[str, str], ...]]  # per engine, the (study, case) it runs
    converged: tuple[str, str]
    default_case: tuple[str, str] | None = None
    figures: ClassVar[str] = "damper_analysis.studies.figures.accuracy"
    KEYS: ClassVar[tuple[str, ...]] = ("dstudy", "dcase", "engine", "variant", "seed")

    def settings(self, engine: str) -> dict[tuple[str, str], tuple[str, str, dict]]:
        """{(dstudy, dcase): (source study, source case, overrides)} of an engine."""
        out: dict[tuple[str, str], tuple[str, str, dict]] = {k: (*k, {}) for k in self.cases.get(engine, ())}
        for f in self.spec.finer.get(engine, []):
            out[(FINER, step_name(f))] = (*self.converged, {"numerics.timestep_fraction": float(f)})
        return out

    def variants(self, engine: str) -> dict[str, dict]:
        """{variant: engine options} run at the default setting beside its `default` run."""
        return dict(self.spec.variants.get(engine, {}))

    def seeds(self, engine: str) -> list[int]:
        n = self.spec.engine_seeds.get(engine)
        return list(self.spec.seeds[:n] if n else self.spec.seeds)

    def source(self, dstudy: str, dcase: str) -> tuple[str, str, dict]:
        """(source study, source case, overrides) of a setting (the same scene on every
        engine that runs it)."""
        for engine in self.cases:
            if (dstudy, dcase) in self.settings(engine):
                return self.settings(engine)[(dstudy, dcase)]
        raise ValueError(f"{dstudy}/{dcase} is no deterministic setting of any engine")

    def planned_runs(self, engines: Iterable[str]) -> list[Run]:
        runs = []
        for e in engines:
            for (ds, dc), (ss, sc, overrides) in self.settings(e).items():
                named = [DEFAULT, *self.variants(e)] if (ds, dc) == self.default_case else [DEFAULT]
                for v in named:
                    for seed in self.seeds(e):
                        keys = {"dstudy": ds, "dcase": dc, "engine": e, "variant": v, "seed": seed, "source": (ss, sc)}
                        runs.append(Run(keys, self.base, overrides))
        return runs


def deterministic_study(
    block: Mapping[str, Any],
    base: Path,
    cases: Mapping[str, Iterable[tuple[str, str]]],
    converged: tuple[str, str],
    default_case: tuple[str, str] | None,
) -> DeterministicStudy:
    """The comparison of config accuracy.deterministic (validated: a StudyError names the
    field, the value and what is allowed) over the engines' accuracy cases."""
    spec = validate_spec(dict(block), DeterministicSpec, "config.yaml accuracy.deterministic", "config block")
    from damper_analysis.engines import ENGINES

    unknown = sorted((set(spec.finer) | set(spec.variants) | set(spec.engine_seeds)) - set(ENGINES))
    if unknown:
        raise StudyError(
            f"config.yaml accuracy.deterministic: {unknown} are not engines; allowed: {', '.join(ENGINES)}"
        )
    return DeterministicStudy(spec, base, {e: tuple(c) for e, c in cases.items()}, converged, default_case)
