"""The hard cases of config/studies/stability.yaml and the checks every run of them must pass.

A run is stable when it has no NaN, no particle left the box, the largest overlap stays
below a stated fraction of the radius, the stored energy never exceeds the initial energy
plus the work put in (by more than the balance tolerance), and the energy-balance residual
stays within tolerance. The tests (tests/stability) run the shortened `ci` variant; the
pipeline's stability target runs the full cases. `per_engine` holds what differs on one
engine: its tolerances where its tallies are not exact, a shorter `ci` on a slow engine.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import yaml

from .materials import REPO_ROOT
from .scene import Scene, deep_merge, load_scene
from .trace import Trace

STUDY = REPO_ROOT / "config" / "studies" / "stability.yaml"
ENGINES = ("reference", "liggghts", "yade")
PER_ENGINE_KEYS = ("max_overlap_ratio", "balance_tolerance", "ci")


@dataclass(frozen=True)
class StabilityCase:
    name: str
    why: str
    scene_path: Path
    overrides: dict
    ci_overrides: dict
    max_overlap_ratio: float
    balance_tolerance: float
    engines: tuple[str, ...] = field(default=ENGINES)
    per_engine: dict = field(default_factory=dict)

    def scene(self, ci: bool = True, engine: str | None = None) -> Scene:
        """The case's scene: full, or the `ci` variant (with the engine's own `ci` over it)."""
        extra = self.overrides
        if ci:
            extra = deep_merge(extra, self.ci_overrides)
            extra = deep_merge(extra, self.per_engine.get(engine, {}).get("ci", {}))
        return load_scene(self.scene_path, extra)

    def for_engine(self, engine: str) -> "StabilityCase":
        """The case with the engine's tolerances (its `per_engine` entry) in place."""
        own = {k: v for k, v in self.per_engine.get(engine, {}).items() if k != "ci"}
        return replace(self, **own)


def _per_engine(name: str, defaults: dict, case: dict) -> dict:
    """The case's per-engine entries over the defaults' (merged key by key), checked."""
    out = deep_merge(defaults, case)
    for engine, entry in out.items():
        if engine not in ENGINES:
            raise ValueError(f"stability case {name}: per_engine names engine {engine!r}; allowed: {list(ENGINES)}")
        unknown = set(entry) - set(PER_ENGINE_KEYS)
        if unknown:
            raise ValueError(f"stability case {name}: per_engine.{engine} has {sorted(unknown)}; "
                             f"allowed: {list(PER_ENGINE_KEYS)}")
    return out


def load_cases(path: Path = STUDY) -> list[StabilityCase]:
    raw = yaml.safe_load(Path(path).read_text())
    d = raw["defaults"]
    out = []
    for name, c in raw["cases"].items():
        out.append(StabilityCase(
            name=name,
            why=c["why"],
            scene_path=REPO_ROOT / c.get("scene", raw["base_scene"]),
            overrides=c.get("overrides", {}),
            ci_overrides=c.get("ci", d["ci"]),
            max_overlap_ratio=c.get("max_overlap_ratio", d["max_overlap_ratio"]),
            balance_tolerance=c.get("balance_tolerance", d["balance_tolerance"]),
            engines=tuple(c.get("engines", ENGINES)),
            per_engine=_per_engine(name, d.get("per_engine", {}), c.get("per_engine", {})),
        ))
    return out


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
    escaped = trace.meta.get("escaped", trace.meta.get("solver_info", {}).get("escaped", 0))
    if escaped:
        bad.append(f"{escaped} particles left the container")
    if trace.has("max_overlap_ratio"):
        worst = float(np.nanmax(tab["max_overlap_ratio"]))
        if worst > case.max_overlap_ratio:
            bad.append(f"max overlap {worst:.3g} of the radius exceeds {case.max_overlap_ratio}")
    e = trace.mechanical_energy()
    work = tab["e_input"].to_numpy() if trace.has("e_input") else np.zeros(len(tab))
    scale = e[0] + work[-1]
    excess = float(np.max(e - e[0] - work)) / scale
    if excess > case.balance_tolerance:
        bad.append(f"stored energy exceeds E0 + work input by {excess:.3g} of it (tolerance {case.balance_tolerance})")
    if balance:
        residual = float(np.max(np.abs(trace.balance_residual()))) / scale
        if residual > case.balance_tolerance:
            bad.append(f"energy-balance residual {residual:.3g} exceeds {case.balance_tolerance}")
    return bad
