"""The forced-response study (config/studies/forced.yaml, target `forced`): a fill in a box
driven by a prescribed X = A sin(2 pi f t) at several frequencies f and dimensionless
accelerations Gamma = A omega^2 / g, each on several engines and packing seeds; from every
run the fill's effective mass and damping, energy per cycle and loss factor
(results.forced), and their seed mean and spread per case and engine.

A case is named from its values, `f{f}_G{Gamma}` (e.g. f10_G0p5): the amplitude is
A = Gamma g / omega^2, the run lasts `cycles` periods plus one output row (the fit takes
the whole cycles after the first) at `rows_per_cycle` rows per period.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from damper_analysis import GRAVITY
from damper_analysis.model.scene import Scene
from damper_analysis.model.yamlio import load_mapping
from damper_analysis.studies.tables import SEED_KEY, case_scene, compose, value_label

ENGINES = ("reference", "liggghts", "yade")
KEYS = {
    "base_scene", "description", "assumptions", "engines", "seeds", "engine_seeds", "overrides",
    "frequencies", "gamma", "cycles", "rows_per_cycle",
}  # fmt: skip
FORCED_METRICS = ("effective_mass", "effective_damping", "effective_mass_ratio", "energy_per_cycle", "loss_factor")


class ForcedStudyError(ValueError):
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
class ForcedStudy:
    path: Path
    base: Path
    cases: dict[str, ForcedCase]
    engines: tuple[str, ...]
    seeds: tuple[int, ...]
    engine_seeds: dict = field(default_factory=dict)
    overrides: dict = field(default_factory=dict)
    cycles: int = 8
    rows_per_cycle: int = 100

    def case_overrides(self, name: str, seed: int) -> dict:
        """The study's overrides, then the drive of case `name` and the seed."""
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
        """(case, engine, seed) of every run: each engine on its first engine_seeds seeds."""
        use = [e for e in self.engines if engines is None or e in engines]
        return [
            (c, e, s) for c in self.cases for e in use for s in self.seeds[: self.engine_seeds.get(e, len(self.seeds))]
        ]


def _numbers(raw: dict, key: str, path: Path) -> list[float]:
    values = raw.get(key)
    if not isinstance(values, list) or not values:
        raise ForcedStudyError(f"forced study {path}: `{key}` must be a non-empty list of numbers (got {values!r})")
    out = []
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ForcedStudyError(f"forced study {path}: `{key}` holds {v!r}; allowed: finite numbers > 0")
        out.append(float(v))
    return out


def load_study(path: str | Path) -> ForcedStudy:
    """Read a forced study file; ForcedStudyError naming the field for bad input."""
    path = Path(path)
    raw = load_mapping(path, "forced study", ForcedStudyError)
    unknown = sorted(set(raw) - KEYS)
    if unknown:
        raise ForcedStudyError(f"forced study {path}: unknown keys {unknown}; allowed: {sorted(KEYS)}")
    base = path.parent / str(raw.get("base_scene", ""))
    if not base.is_file():
        raise ForcedStudyError(f"forced study {path}: base_scene {raw.get('base_scene')!r} is not a file")
    engines = tuple(raw.get("engines") or ENGINES)
    bad = [e for e in engines if e not in ENGINES]
    if bad:
        raise ForcedStudyError(f"forced study {path}: engines {bad} unknown; allowed: {list(ENGINES)}")
    seeds = tuple(int(s) for s in raw.get("seeds") or [1])
    cases = {}
    for f in _numbers(raw, "frequencies", path):
        for g in _numbers(raw, "gamma", path):
            c = ForcedCase(f, g)
            cases[c.name] = c
    for key, default, least in (("cycles", 8, 2), ("rows_per_cycle", 100, 8)):
        v = raw.get(key, default)
        if isinstance(v, bool) or not isinstance(v, int) or v < least:
            raise ForcedStudyError(f"forced study {path}: `{key}` = {v!r}; allowed: an integer >= {least}")
    study = ForcedStudy(
        path=path,
        base=base,
        cases=cases,
        engines=engines,
        seeds=seeds,
        engine_seeds=dict(raw.get("engine_seeds") or {}),
        overrides=dict(raw.get("overrides") or {}),
        cycles=int(raw.get("cycles", 8)),
        rows_per_cycle=int(raw.get("rows_per_cycle", 100)),
    )
    study.scene(next(iter(cases)), seeds[0])  # a bad override is refused here, naming the field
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


def summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Seed mean and standard deviation of every forced metric per case and engine."""
    keys = ["case", "engine", "frequency", "gamma"]
    grouped = runs.groupby(keys, sort=False)
    out = grouped.size().rename("seeds").reset_index()
    for m in [*FORCED_METRICS, "loss_factor_tallies"]:
        out[f"{m}_mean"] = grouped[m].mean().to_numpy()
        out[f"{m}_std"] = grouped[m].std(ddof=1).fillna(0.0).to_numpy() if len(runs) else np.array([])
    return out.sort_values(["engine", "frequency", "gamma"]).reset_index(drop=True)
