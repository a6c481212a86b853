"""The forced-response study (config/studies/forced.yaml, target `forced`): a fill in a box
driven by a prescribed X = A sin(2 pi f t) at several frequencies f and dimensionless
accelerations Gamma = A omega^2 / g, each on several engines and packing seeds; from every
run the fill's effective mass and damping, energy per cycle and loss factor
(results.forced), and their seed mean and spread per case and engine.

A case is named from its values, `f{f}_G{Gamma}` (e.g. f10_G0p5): the amplitude is
A = Gamma g / omega^2, the run lasts `cycles` periods plus one output row (the fit takes
the whole cycles after the first) at `rows_per_cycle` rows per period.

A `resonance:` block adds the force-driven box swept through its resonance: the box on
its spring k and damper C pushed by F0 sin(2 pi f t) (excitation kind `force`) at each of
its `frequencies`, with the fill (`res_fill_f9p25`) and without it (`res_empty_f9p25`:
the block's `empty` overrides, one sphere floating without gravity at the box's centre,
never touched, so the box is the textbook driven oscillator). Every run starts on the
empty box's steady orbit, X(0) = -X sin(phi), V(0) = X omega cos(phi) (the closed form of
model.derived.steady_amplitude / steady_phase): the empty box has no start transient at
all, the filled one only the fill's. Its steady amplitude is fitted over the second half
of its `cycles` whole periods (results.forced.steady_response, the metrics' `steady`).
Natural frequencies: of the box alone sqrt(k / M) / (2 pi), and with the fill
sqrt(k / (M + m_fill)) / (2 pi), the fill moving rigidly with the box (a locked fill; a
sliding fill takes part of its mass out of the motion, so the filled peak lies between
the two).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any, ClassVar

import numpy as np
import pandas as pd
from pydantic import AfterValidator, Field, model_validator

from damper_analysis import GRAVITY
from damper_analysis.engines import ENGINES
from damper_analysis.model.derived import natural_frequency, steady_amplitude, steady_phase
from damper_analysis.model.scene import Scene, required
from damper_analysis.results.forced import amplitude_reduction
from damper_analysis.results.metrics import read_metrics
from damper_analysis.studies.plan import Matrix
from damper_analysis.studies.protocol import Run, Spec, StudyProtocol, load_spec
from damper_analysis.studies.tables import SEED_KEY, StudyError, case_scene, compose, value_label

RESONANCE_PREFIX = "res_"
FORCED_METRICS = ("effective_mass", "effective_damping", "effective_mass_ratio", "energy_per_cycle", "loss_factor")


class ForcedStudyError(StudyError):
    """A forced study file that cannot be expanded; the message names the field."""


@dataclass(frozen=True)
class ForcedCase:
    """One drive: frequency f (Hz) and Gamma = A omega^2 / g."""

    frequency: float
    gamma: float

    @property
    def name(self) -> str:
        return f"f{value_label(self.frequency)}_G{value_label(self.gamma)}"

    @property
    def amplitude(self) -> float:
        """A = Gamma g / omega^2, m."""
        return self.gamma * GRAVITY / (2 * math.pi * self.frequency) ** 2


@dataclass(frozen=True)
class ResonanceCase:
    """One frequency f (Hz) of the force-driven sweep, with the fill or without it."""

    frequency: float
    fill: bool

    @property
    def name(self) -> str:
        return f"{RESONANCE_PREFIX}{'fill' if self.fill else 'empty'}_f{value_label(self.frequency)}"


@dataclass(frozen=True)
class Resonance:
    """The force-driven sweep of a forced study (see the module docstring)."""

    force: float
    cases: dict[str, ResonanceCase]
    matrix: Matrix
    overrides: dict = field(default_factory=dict)
    empty: dict = field(default_factory=dict)
    cycles: int = 16
    rows_per_cycle: int = 50


@dataclass(frozen=True)
class ForcedStudy(StudyProtocol):
    """The forced study as a study (studies/protocol.py): the Gamma sweep at each frequency
    and the resonance sweep, each run a case's overrides of the base scene."""

    path: Path
    base: Path
    cases: dict[str, ForcedCase]
    matrix: Matrix
    overrides: dict = field(default_factory=dict)
    cycles: int = 8
    rows_per_cycle: int = 100
    resonance: Resonance | None = None
    engine_frequencies: dict = field(default_factory=dict)  # engine -> the frequencies it runs (default: all)
    figures: ClassVar[str] = "damper_analysis.studies.figures.forced"

    def planned_runs(self, engines: Iterable[str]) -> list[Run]:
        """Every run of both sweeps on these engines (runs, then resonance_runs)."""
        use = list(engines)
        return [
            Run({"case": c, "engine": e, "seed": s}, self.base, self.case_overrides(c, s))
            for c, e, s in [*self.runs(use), *self.resonance_runs(use)]
        ]

    @property
    def resonance_cases(self) -> dict[str, ResonanceCase]:
        return self.resonance.cases if self.resonance else {}

    @property
    def all_cases(self) -> list[str]:
        """Every case name: the prescribed-motion cases and the resonance sweep's."""
        return [*self.cases, *self.resonance_cases]

    def _resonance_overrides(self, name: str, seed: int, start: tuple[float, float]) -> dict:
        res, c = required(self.resonance, "resonance"), self.resonance_cases[name]
        drive = {
            "container.excitation": {
                "kind": "force",
                "amplitude": res.force,
                "frequency": c.frequency,
                "initial_displacement": start[0],
                "initial_velocity": start[1],
            },
            "numerics.duration": (res.cycles + 1.0 / res.rows_per_cycle) / c.frequency,
            "numerics.output_interval": 1.0 / (c.frequency * res.rows_per_cycle),
        }
        layers = [self.overrides, res.overrides, drive]
        if not c.fill:
            # the one floating sphere at the box's centre at the release
            lz = float(self._box_scene.container.inner_size[2])
            layers += [res.empty, {"particles.positions": [[start[0], 0.0, lz / 2]]}]
        return compose(*layers, {SEED_KEY: int(seed)})

    @cached_property
    def _box_scene(self) -> Scene:
        """The resonance sweep's box with its fill (study and sweep overrides), driven at the
        first frequency: what its box's M, k, C and height are read from (loaded once: every
        resonance scene, row and table reads it)."""
        res = required(self.resonance, "resonance")
        first = next(iter(res.cases.values())).frequency
        drive = {"container.excitation.amplitude": res.force, "container.excitation.frequency": first}
        return case_scene(self.base, compose(self.overrides, res.overrides, drive))

    def steady_start(self, name: str) -> tuple[float, float]:
        """(X(0), V(0)) of the empty box's steady orbit at the case's frequency."""
        res, c = required(self.resonance, "resonance"), self.resonance_cases[name]
        box = self._box_scene.container
        k, m = required(box.stiffness, "resonance.overrides container.stiffness"), required(box.mass, "container.mass")
        damper = box.damper or 0.0
        w = 2 * math.pi * c.frequency
        amp, phi = steady_amplitude(res.force, k, m, damper, w), steady_phase(k, m, damper, w)
        return -amp * math.sin(phi), amp * w * math.cos(phi)

    def case_overrides(self, name: str, seed: int) -> dict:
        """The study's overrides, then the drive of case `name` and the seed."""
        if name in self.resonance_cases:
            return self._resonance_overrides(name, seed, self.steady_start(name))
        c = self.cases[name]
        drive = {
            "container.excitation.amplitude": c.amplitude,
            "container.excitation.frequency": c.frequency,
            "numerics.duration": (self.cycles + 1.0 / self.rows_per_cycle) / c.frequency,
            "numerics.output_interval": 1.0 / (c.frequency * self.rows_per_cycle),
        }
        return compose(self.overrides, drive, {SEED_KEY: int(seed)})

    def scene(self, name: str, seed: int) -> Scene:
        """The validated scene of one case at one seed."""
        return case_scene(self.base, self.case_overrides(name, seed))

    def runs(self, engines: list[str] | None = None) -> list[tuple[str, str, int]]:
        """(case, engine, seed) of every prescribed-motion run: each engine on its first
        engine_seeds seeds (plan.Matrix), at its engine_frequencies (all when not given)."""
        use = [e for e in self.matrix.engines if engines is None or e in engines]
        return [
            (c, e, s)
            for c, case in self.cases.items()
            for e in use
            if case.frequency in self.engine_frequencies.get(e, [case.frequency])
            for s in self.matrix.seeds_of(e)
        ]

    def resonance_runs(self, engines: list[str] | None = None) -> list[tuple[str, str, int]]:
        """(case, engine, seed) of every run of the resonance sweep (its own engines and
        seeds; the empty box, not chaotic, on each engine's first seed only)."""
        res = self.resonance
        if res is None:
            return []
        use = [e for e in res.matrix.engines if engines is None or e in engines]
        out = []
        for name, c in res.cases.items():
            for e in use:
                seeds = res.matrix.seeds_of(e) if c.fill else res.matrix.seeds[:1]
                out += [(name, e, s) for s in seeds]
        return out

    def natural_frequencies(self) -> dict[str, float]:
        """Hz: of the box alone, sqrt(k / M) / (2 pi), and with its fill moving rigidly with it,
        sqrt(k / (M + m_fill)) / (2 pi) (the resonance sweep's box; see the module docstring)."""
        sc = self._box_scene
        k, m = required(sc.container.stiffness, "container.stiffness"), required(sc.container.mass, "container.mass")
        return {"box": natural_frequency(k, m), "with_fill": natural_frequency(k, m + sc.particles.total_mass)}

    def resonance_box(self) -> dict[str, float]:
        """The swept box: mass M (kg), stiffness k (N/m), damper C (N s/m; 0 when off), F0 (N)."""
        c = self._box_scene.container
        return {
            "mass": required(c.mass, "container.mass"),
            "stiffness": required(c.stiffness, "container.stiffness"),
            "damper": c.damper or 0.0,
            "force": required(self.resonance, "resonance").force,
        }


# -- the file's model -------------------------------------------------------------------------

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
Values = Annotated[list[Positive], Field(min_length=1)]


def _engine(name: str) -> str:
    if name not in ENGINES:
        raise ValueError(f"{name!r} is not an engine; allowed: {', '.join(ENGINES)}")
    return name


Engine = Annotated[str, AfterValidator(_engine)]


class SeedsSpec(Spec):
    """A block's seeds x engines: `engines` (default every engine), `seeds` (default [1]),
    `engine_seeds` (an engine on its first n seeds only)."""

    engines: list[Engine] | None = None
    seeds: list[Annotated[int, Field(ge=0)]] = Field(default_factory=lambda: [1], min_length=1)
    engine_seeds: dict[Engine, Annotated[int, Field(ge=1)]] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _seeded_engines_run(self) -> SeedsSpec:
        bad = sorted(set(self.engine_seeds) - set(self.matrix.engines))
        if bad:
            raise ValueError(f"engine_seeds names {bad}, not among the block's engines {list(self.matrix.engines)}")
        return self

    @property
    def matrix(self) -> Matrix:
        return Matrix(tuple(self.engines or ENGINES), tuple(self.seeds), dict(self.engine_seeds))


class ResonanceSpec(SeedsSpec):
    """The `resonance:` block (the module docstring)."""

    force: Positive
    frequencies: Values
    cycles: Annotated[int, Field(ge=4)] = 16
    rows_per_cycle: Annotated[int, Field(ge=8)] = 50
    overrides: dict = Field(default_factory=dict)
    empty: dict


class ForcedSpec(SeedsSpec):
    """config/studies/forced.yaml (its header says what each key is)."""

    base_scene: str
    description: str = ""
    assumptions: dict[str, str] = Field(default_factory=dict)
    overrides: dict = Field(default_factory=dict)
    frequencies: Values
    gamma: Values
    cycles: Annotated[int, Field(ge=2)] = 8
    rows_per_cycle: Annotated[int, Field(ge=8)] = 100
    resonance: ResonanceSpec | None = None
    engine_frequencies: dict[str, Values] = Field(default_factory=dict)  # engine -> some of `frequencies`

    @model_validator(mode="after")
    def _engine_frequencies_are_the_study_s(self) -> ForcedSpec:
        for engine, fs in self.engine_frequencies.items():
            if engine not in self.matrix.engines:
                raise ValueError(
                    f"engine_frequencies names {engine!r}, not an engine of the study {list(self.matrix.engines)}"
                )
            bad = [f for f in fs if f not in self.frequencies]
            if bad:
                raise ValueError(
                    f"engine_frequencies.{engine} holds {bad}, not among the study's frequencies {self.frequencies}"
                )
        return self


def _resonance(spec: ResonanceSpec) -> Resonance:
    cases = {c.name: c for f in spec.frequencies for c in (ResonanceCase(f, True), ResonanceCase(f, False))}
    return Resonance(
        force=spec.force,
        cases=cases,
        matrix=spec.matrix,
        overrides=dict(spec.overrides),
        empty=dict(spec.empty),
        cycles=spec.cycles,
        rows_per_cycle=spec.rows_per_cycle,
    )


def load_study(path: str | Path) -> ForcedStudy:
    """A forced study file, validated (ForcedSpec through the strict loader); a StudyError
    naming the field for bad input, a bad override refused when its first scene is made."""
    path = Path(path)
    spec = load_spec(path, ForcedSpec, "forced study")
    base = path.parent / spec.base_scene
    if not base.is_file():
        raise ForcedStudyError(f"forced study {path}: base_scene {spec.base_scene!r} is not a file")
    cases = {c.name: c for f in spec.frequencies for c in (ForcedCase(f, g) for g in spec.gamma)}
    matrix = spec.matrix
    study = ForcedStudy(
        path=path,
        base=base,
        cases=cases,
        matrix=matrix,
        overrides=dict(spec.overrides),
        cycles=spec.cycles,
        rows_per_cycle=spec.rows_per_cycle,
        resonance=_resonance(spec.resonance) if spec.resonance else None,
        engine_frequencies={e: list(fs) for e, fs in spec.engine_frequencies.items()},
    )
    study.scene(next(iter(cases)), matrix.seeds[0])  # a bad override is refused here, naming the field
    for name in list(study.resonance_cases)[:2]:  # the first frequency, with and without the fill
        study.scene(name, matrix.seeds[0])
    return study


def run_row(study: ForcedStudy, case: str, engine: str, seed: int, metrics: dict) -> dict:
    """One row of the runs table: the drive, the run and its forced metrics (NaN if none)."""
    c = study.cases[case]
    forced = metrics.get("forced") or {}
    return {
        "case": case,
        "engine": engine,
        "seed": seed,
        "frequency": c.frequency,
        "gamma": c.gamma,
        "amplitude": c.amplitude,
        **{k: forced.get(k, math.nan) for k in FORCED_METRICS},
        "loss_factor_tallies": metrics.get("loss_factor", math.nan),
        "fit_residual": forced.get("fit_residual", math.nan),
        "cycles": forced.get("cycles", 0),
    }


def runs_table(study: ForcedStudy, row: Callable[..., dict], metrics: list[str], runs: list) -> pd.DataFrame:
    """One row per run, `row(study, case, engine, seed, metrics)` (`run_row` or
    `resonance_row`) of each run's metrics file: metrics[k] is the file of runs[k] =
    (case, engine, seed)."""
    return pd.DataFrame(
        [
            row(study, case, engine, int(seed), read_metrics(Path(path).parent))
            for path, (case, engine, seed) in zip(metrics, runs, strict=True)
        ]
    )


def _seed_stats(runs: pd.DataFrame, keys: list[str], metrics: list[str]) -> tuple[Any, pd.DataFrame]:
    """(the runs grouped by `keys`, one row per group: `seeds` and each metric's seed mean
    `<m>_mean` and standard deviation `<m>_std`, 0 for a single seed)."""
    grouped = runs.groupby(keys, sort=False)
    out = grouped.size().rename("seeds").reset_index()
    for m in metrics:
        out[f"{m}_mean"] = grouped[m].mean().to_numpy()
        out[f"{m}_std"] = grouped[m].std(ddof=1).fillna(0.0).to_numpy() if len(runs) else np.array([])
    return grouped, out


def summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Seed mean and standard deviation of every forced metric per case and engine."""
    keys = ["case", "engine", "frequency", "gamma"]
    _, out = _seed_stats(runs, keys, [*FORCED_METRICS, "loss_factor_tallies"])
    return out.sort_values(["engine", "frequency", "gamma"]).reset_index(drop=True)


def resonance_row(study: ForcedStudy, case: str, engine: str, seed: int, metrics: dict) -> dict:
    """One row of the resonance runs table: the drive, the steady amplitude and phase (NaN
    if the run has none) and the empty box's closed form at the frequency."""
    res, c = required(study.resonance, "resonance"), study.resonance_cases[case]
    steady = metrics.get("steady") or {}
    x0, v0 = study.steady_start(case)
    w = 2 * math.pi * c.frequency
    return {
        "case": case,
        "engine": engine,
        "seed": seed,
        "frequency": c.frequency,
        "fill": "with" if c.fill else "without",
        "force": res.force,
        "amplitude": steady.get("amplitude", math.nan),
        "phase": steady.get("phase", math.nan),
        "fit_residual": steady.get("fit_residual", math.nan),
        "cycles": steady.get("cycles", 0),
        "closed_form_empty": math.hypot(x0, v0 / w),
        "balance_residual_max": metrics.get("balance_residual_max", math.nan),
    }


def resonance_summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Seed mean and standard deviation of the steady amplitude and phase per frequency,
    fill and engine."""
    keys = ["engine", "fill", "frequency"]
    grouped, out = _seed_stats(runs, keys, ["amplitude", "phase"])
    out["closed_form_empty"] = grouped["closed_form_empty"].first().to_numpy()
    return out.sort_values(keys).reset_index(drop=True)


def amplitude_reduction_table(
    summary: pd.DataFrame, natural: dict[str, float], box: dict[str, float] | None = None
) -> pd.DataFrame:
    """Per engine: the resonant peak of the swept steady amplitude with and without the
    fill (the largest seed mean over the frequencies, and where), and the fill's reduction
    of it, 1 - X_with / X_without (results.forced.amplitude_reduction), with its standard
    error over the filled peak's seeds; the natural frequencies and the box (`box_mass`,
    `box_stiffness`, `box_damper`, `box_force`, from ForcedStudy.resonance_box) beside them."""
    rows = []
    for engine, d in summary.groupby("engine", sort=False):
        with_, without = d[d["fill"] == "with"], d[d["fill"] == "without"]
        if with_.empty or without.empty:
            continue
        pw = with_.iloc[int(np.argmax(with_["amplitude_mean"].to_numpy()))]
        pe = without.iloc[int(np.argmax(without["amplitude_mean"].to_numpy()))]
        n = int(pw["seeds"])
        rows.append(
            {
                "engine": engine,
                "peak_with": pw["amplitude_mean"],
                "peak_with_frequency": pw["frequency"],
                "peak_with_seeds": n,
                "peak_with_se": pw["amplitude_std"] / math.sqrt(n) if n > 1 else math.nan,
                "peak_without": pe["amplitude_mean"],
                "peak_without_frequency": pe["frequency"],
                "reduction": amplitude_reduction(pw["amplitude_mean"], pe["amplitude_mean"]),
                "reduction_se": pw["amplitude_std"] / math.sqrt(n) / pe["amplitude_mean"] if n > 1 else math.nan,
                "natural_frequency_box": natural["box"],
                "natural_frequency_with_fill": natural["with_fill"],
                **{f"box_{k}": v for k, v in (box or {}).items()},
            }
        )
    return pd.DataFrame(rows)
