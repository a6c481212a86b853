"""The hard cases of config/studies/stability.yaml and the checks every run of them must pass.

A run is stable when it has no NaN, no particle left the box, the largest overlap stays
below a stated fraction of the radius, the stored energy never exceeds the initial energy
plus the work put in (by more than the balance tolerance), and the energy-balance residual
stays within tolerance. The tests (tests/stability) run the shortened `ci` variant; the
pipeline's stability target runs the full cases. `per_engine` holds what differs on one
engine: its tolerances where its tallies are not exact, a shorter `ci` on a slow engine.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Annotated, ClassVar

import numpy as np
from pydantic import Field, model_validator

from damper_analysis.engines import ENGINES, get_engine
from damper_analysis.model.names import Name
from damper_analysis.model.packaged import config_path
from damper_analysis.model.scene import Scene, deep_merge, load_scene
from damper_analysis.results.trace import Trace
from damper_analysis.studies.protocol import Run, Spec, StudyProtocol, load_spec

STUDY = config_path("studies", "stability.yaml")


@dataclass(frozen=True)
class StabilityCase:
    name: str
    why: str
    scene_path: Path
    overrides: dict
    ci_overrides: dict
    max_overlap_ratio: float
    balance_tolerance: float
    # the stored energy's largest excess over E0 + work input, bounded on its own: an engine
    # whose tallies earn it a loose balance bound must still not create energy
    gain_tolerance: float
    engines: tuple[str, ...] = field(default=tuple(ENGINES))
    per_engine: dict = field(default_factory=dict)

    def scene(self, ci: bool = True, engine: str | None = None) -> Scene:
        """The case's scene: full, or the `ci` variant (with the engine's own `ci` over it)."""
        extra = self.overrides
        if ci:
            extra = deep_merge(extra, self.ci_overrides)
            extra = deep_merge(extra, self.per_engine.get(engine, {}).get("ci", {}))
        return load_scene(self.scene_path, extra)

    def for_engine(self, engine: str) -> StabilityCase:
        """The case with the engine's tolerances (its `per_engine` entry) in place."""
        own = {k: v for k, v in self.per_engine.get(engine, {}).items() if k != "ci"}
        return replace(self, **own)


Ratio = Annotated[float, Field(gt=0)]


class PerEngine(Spec):
    """What differs on one engine: its tolerances, its `ci` over the case's."""

    max_overlap_ratio: Ratio | None = None
    balance_tolerance: Ratio | None = None
    gain_tolerance: Ratio | None = None
    ci: dict | None = None


class Defaults(Spec):
    max_overlap_ratio: Ratio
    balance_tolerance: Ratio
    gain_tolerance: Ratio
    ci: dict
    per_engine: dict[str, PerEngine] = Field(default_factory=dict)


class CaseSpec(Spec):
    why: str
    scene: str | None = None  # relative to the study file; default base_scene
    overrides: dict = Field(default_factory=dict)
    ci: dict | None = None
    max_overlap_ratio: Ratio | None = None
    balance_tolerance: Ratio | None = None
    gain_tolerance: Ratio | None = None
    engines: list[str] | None = None
    per_engine: dict[str, PerEngine] = Field(default_factory=dict)


class StabilitySpec(Spec):
    """config/studies/stability.yaml (its header says what each key is)."""

    base_scene: str
    defaults: Defaults
    cases: dict[Name, CaseSpec]  # a case's name becomes a folder (model/names.py)

    @model_validator(mode="after")
    def _known_engines(self) -> StabilitySpec:
        blocks = [("defaults", self.defaults.per_engine)]
        for name, c in self.cases.items():
            blocks.append((f"cases.{name}", c.per_engine))
            for e in c.engines or []:
                if e not in ENGINES:
                    raise ValueError(f"cases.{name}.engines: {e!r} is not an engine; allowed: {', '.join(ENGINES)}")
        for where, per in blocks:
            for e in per:
                if e not in ENGINES:
                    raise ValueError(f"{where}.per_engine: {e!r} is not an engine; allowed: {', '.join(ENGINES)}")
        return self


def _per_engine(defaults: dict[str, PerEngine], case: dict[str, PerEngine]) -> dict:
    """The case's per-engine entries over the defaults' (merged key by key)."""
    return deep_merge(
        {e: p.model_dump(exclude_none=True) for e, p in defaults.items()},
        {e: p.model_dump(exclude_none=True) for e, p in case.items()},
    )


@dataclass(frozen=True)
class StabilityStudy(StudyProtocol):
    """The hard cases as a study (studies/protocol.py): each case on each engine it lists."""

    path: Path
    study: StabilitySpec
    cases: tuple[StabilityCase, ...]
    figures: ClassVar[str] = ""  # a table only (workflow/scripts/stability_table.py)

    def planned_runs(self, engines: Iterable[str]) -> list[Run]:
        """Each case's full scene on the engines it lists that are among `engines`."""
        return [
            Run({"case": c.name, "engine": e}, c.scene_path, c.overrides)
            for c, e in ((c, e) for c in self.cases for e in engines if e in c.engines)
        ]


def load_study(path: str | Path = STUDY) -> StabilityStudy:
    """The stability study file, validated (StabilitySpec through the strict loader)."""
    path = Path(path)
    spec = load_spec(path, StabilitySpec, "stability study")
    d = spec.defaults
    cases = tuple(
        StabilityCase(
            name=name,
            why=c.why,
            scene_path=path.parent / (c.scene or spec.base_scene),
            overrides=c.overrides,
            ci_overrides=c.ci if c.ci is not None else d.ci,
            max_overlap_ratio=c.max_overlap_ratio if c.max_overlap_ratio is not None else d.max_overlap_ratio,
            balance_tolerance=c.balance_tolerance if c.balance_tolerance is not None else d.balance_tolerance,
            gain_tolerance=c.gain_tolerance if c.gain_tolerance is not None else d.gain_tolerance,
            engines=tuple(c.engines) if c.engines is not None else tuple(ENGINES),
            per_engine=_per_engine(d.per_engine, c.per_engine),
        )
        for name, c in spec.cases.items()
    )
    return StabilityStudy(path, spec, cases)


def load_cases(path: str | Path = STUDY) -> list[StabilityCase]:
    """The hard cases of a stability study file (load_study)."""
    return list(load_study(path).cases)


def balance_checked(engine: str) -> bool:
    """Whether an engine's energy-balance residual is a check: it tallies every dissipation
    mechanism itself (Capabilities.tallies_dissipation). An engine whose contact
    dissipation is closed from the balance (LIGGGHTS reports none) has a residual that is
    zero or the box's own coupling balance, and proves nothing."""
    return get_engine(engine).capabilities.tallies_dissipation


def _scale(trace: Trace) -> float:
    """E0 + final work input, J (the checks' unit)."""
    return float(trace.mechanical_energy()[0] + trace.work_input()[-1])


def energy_excess(trace: Trace) -> float:
    """Largest excess of the stored energy over E0 + work input so far, / (E0 + work input)."""
    return float(np.max(trace.energy_excess())) / _scale(trace)


def relative_residual(trace: Trace) -> float:
    """Largest |energy-balance residual|, / (E0 + work input)."""
    return float(np.max(np.abs(trace.balance_residual()))) / _scale(trace)


def max_overlap(trace: Trace) -> float:
    """Largest overlap / radius of the run (NaN if the trace has no max_overlap_ratio)."""
    return float(np.nanmax(trace.table["max_overlap_ratio"])) if trace.has("max_overlap_ratio") else float("nan")


def escaped(trace: Trace) -> int:
    return int(trace.meta.get("escaped", trace.meta.get("solver_info", {}).get("escaped", 0)))


def violations(trace: Trace, case: StabilityCase, *, balance: bool = True) -> list[str]:
    """What is wrong with a run of a hard case (empty when it is stable).

    `balance=False` for an engine whose dissipation is closed from the balance itself
    (LIGGGHTS reports no wall dissipation), where a residual would prove nothing."""
    tab = trace.table
    bad = []
    values = tab.to_numpy(dtype=float)
    if not np.all(np.isfinite(values)):
        cols = [c for c in tab.columns if not np.all(np.isfinite(tab[c].to_numpy(dtype=float)))]
        bad.append(f"non-finite values in {cols}")
    if escaped(trace):
        bad.append(f"{escaped(trace)} particles left the container")
    worst = max_overlap(trace)
    if not trace.has("max_overlap_ratio"):
        # NaN > limit is False: an absent column would pass the overlap check silently
        bad.append(
            "no max_overlap_ratio column: the overlap cannot be checked (LIGGGHTS, YADE: run option max_overlap)"
        )
    elif not worst <= case.max_overlap_ratio:
        bad.append(f"max overlap {worst:.3g} of the radius exceeds {case.max_overlap_ratio}")
    excess = energy_excess(trace)
    if excess > case.gain_tolerance:
        bad.append(f"stored energy exceeds E0 + work input by {excess:.3g} of it (tolerance {case.gain_tolerance})")
    if balance:
        residual = relative_residual(trace)
        if residual > case.balance_tolerance:
            bad.append(f"energy-balance residual {residual:.3g} exceeds {case.balance_tolerance}")
    return bad


def summary_row(trace: Trace, case: StabilityCase, engine: str) -> dict:
    """One row of the stability table: the checks of a run on an engine (with that
    engine's tolerances) and what they measured."""
    own = case.for_engine(engine)
    bad = violations(trace, own, balance=balance_checked(engine))
    return {
        "case": case.name,
        "engine": engine,
        "stable": not bad,
        "violations": "; ".join(bad),
        "max_overlap_ratio": max_overlap(trace),
        "max_overlap_limit": own.max_overlap_ratio,
        "energy_excess": energy_excess(trace),
        "balance_residual": relative_residual(trace),
        "balance_checked": balance_checked(engine),
        "tolerance": own.balance_tolerance,
        "gain_tolerance": own.gain_tolerance,
        "escaped": escaped(trace),
        "steps": trace.meta.get("steps"),
        "wall_seconds": trace.meta.get("wall_seconds"),
    }
