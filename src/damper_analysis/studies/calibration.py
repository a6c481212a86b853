"""Calibration of ONE assumed parameter so that one case matches a target decay time.

The paper omits the spring, the amplitude, the contact coefficients and the damper C, so
the project assumes them (each marked in the scenes) and fits exactly one, per study, on
one case (the study's `fit` case) to the paper's simulated decay time; every other case
of the study is then a prediction. The fit uses the fast reference solver and the mean
decay time over a few packing seeds.

The search is a 1-D bracketing root search of g(p) = T(p) - T_target on [lo, hi]: the
Illinois variant of regula falsi (Dowell & Jarratt 1971), which keeps a sign change
inside the bracket at every step (so it cannot wander off, unlike the secant method) and
falls back to bisection when an end has no finite value (a run that never decayed counts
as T = +inf). It stops at |g| <= tolerance * T_target or after max_evaluations. If the
target is not bracketed the result says so (`bracketed: false`) and keeps the better end:
then the fitted case does NOT match the paper and the report must say it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import yaml

from damper_analysis.model.yamlio import load_mapping
from damper_analysis.studies.tables import StudyError, case_scene, compose


@dataclass
class Evaluation:
    value: float
    decay_times: list[float]
    mean: float  # +inf when any seed did not decay within the run

    @property
    def finite(self) -> bool:
        return math.isfinite(self.mean)


@dataclass
class SearchResult:
    value: float
    achieved: float
    target: float
    bracketed: bool
    converged: bool
    history: list[Evaluation] = field(default_factory=list)


def bracketing_search(
    f: Callable[[float], Evaluation], lo: float, hi: float, target: float, tolerance: float, max_evaluations: int
) -> SearchResult:
    """Root of f(p).mean - target on [lo, hi] by Illinois regula falsi (see module doc)."""
    history: list[Evaluation] = []

    def g(p: float) -> float:
        ev = f(p)
        history.append(ev)
        return ev.mean - target

    def done(gv: float) -> bool:
        return math.isfinite(gv) and abs(gv) <= tolerance * target

    a, b = float(lo), float(hi)
    ga, gb = g(a), g(b)
    if done(ga) or done(gb) or ga * gb > 0 or (math.isinf(ga) and math.isinf(gb)):
        return _result(history, target, tolerance, bracketed=ga * gb <= 0 and not (math.isinf(ga) and math.isinf(gb)))
    side = None
    while len(history) < max_evaluations:
        if math.isfinite(ga) and math.isfinite(gb):
            c = b - gb * (b - a) / (gb - ga)
        else:
            c = 0.5 * (a + b)
        gc = g(c)
        if done(gc):
            break
        if (gc > 0) == (ga > 0):
            a, ga = c, gc
            if side == "a":
                gb *= 0.5  # b kept twice: Illinois halving keeps the bracket shrinking from both ends
            side = "a"
        else:
            b, gb = c, gc
            if side == "b":
                ga *= 0.5
            side = "b"
    return _result(history, target, tolerance, bracketed=True)


def _result(history: list[Evaluation], target: float, tolerance: float, bracketed: bool) -> SearchResult:
    best = min(history, key=lambda ev: abs(ev.mean - target) if ev.finite else math.inf)
    converged = best.finite and abs(best.mean - target) <= tolerance * target
    return SearchResult(best.value, best.mean, target, bracketed, converged, history)


def evaluate_case(
    base: Path,
    overrides: dict,
    parameter: str,
    value: float,
    seeds: list[int],
    engine: str,
    workdir: Path,
    threshold: float | None,
    tag: str,
    measure: str | None = None,
) -> Evaluation:
    """Mean decay time (the headline `measure`) of one case at one parameter value over
    seeds (one run per seed)."""
    from damper_analysis.runner import run_scene

    times = []
    for seed in seeds:
        scene = case_scene(base, compose(overrides, {"particles.seed": int(seed), parameter: value}))
        _, m = run_scene(scene, engine, workdir / f"{tag}_seed{seed}", threshold=threshold, measure=measure)
        t = float(m["decay_time"])
        # A time beyond the end of the run (a fit's tail read past its data) is not seen
        # decaying in the run: slower than the run, as a crossing that never happened.
        times.append(math.inf if t > float(m["duration"]) else t)
    finite = [t for t in times if math.isfinite(t)]
    mean = sum(finite) / len(finite) if len(finite) == len(times) else math.inf
    return Evaluation(float(value), times, mean)


def capped_duration(base: str | Path, overrides: dict, longest: float) -> dict:
    """The overrides with the run cut at `longest` seconds if the case runs longer. A run
    that has not decayed by then counts as slower than the target (T = +inf), which is all
    the bracketing needs; a run that decays is identical to the full-length one up to its
    decay time (same step, same start), so its decay time is the same."""

    duration = case_scene(base, overrides).numerics.duration
    return compose(overrides, {"numerics.duration": longest}) if longest < duration else overrides


def calibrate(
    base: str | Path,
    overrides: dict,
    *,
    case: str,
    parameter: str,
    bracket: tuple[float, float],
    seeds: list[int],
    target: float,
    tolerance: float,
    max_evaluations: int,
    engine: str,
    workdir: str | Path,
    threshold: float | None = None,
    duration_factor: float | None = None,
    measure: str | None = None,
    log: Callable[[str], object] = print,
) -> dict:
    """Fit `parameter` on one case; returns the calibration record (see write_calibration)."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    overrides = capped_duration(base, overrides, duration_factor * target) if duration_factor else overrides
    count = iter(range(10_000))

    def f(p: float) -> Evaluation:
        ev = evaluate_case(
            Path(base), overrides, parameter, p, seeds, engine, workdir, threshold, f"eval{next(count):02d}", measure
        )
        log(
            f"{parameter} = {p:.6g}: decay times {[f'{t:.4g}' for t in ev.decay_times]} s, mean {ev.mean:.4g} s (target {target:g} s)"
        )
        return ev

    res = bracketing_search(f, bracket[0], bracket[1], target, tolerance, max_evaluations)
    best = next(ev for ev in res.history if ev.value == res.value)
    se = standard_error(best.decay_times)
    return {
        "parameter": parameter,
        "value": res.value,
        "case": case,
        "target_decay_time": target,
        "achieved_decay_time": res.achieved,
        "relative_error": (res.achieved - target) / target if math.isfinite(res.achieved) else math.inf,
        "achieved_standard_error": se,
        "bracketed": res.bracketed,
        "converged": res.converged,
        # The fit cannot be sharper than the seed noise of its own mean: a miss smaller
        # than two standard errors is a match as far as these seeds can tell.
        "within_seed_noise": bool(math.isfinite(res.achieved) and abs(res.achieved - target) <= 2 * se),
        "engine": engine,
        "seeds": list(seeds),
        "bracket": list(bracket),
        "tolerance": tolerance,
        "threshold": threshold,
        "measure": measure,
        "duration_factor": duration_factor,
        "evaluations": [asdict(ev) for ev in res.history],
        "note": (
            "fitted: the other cases of the study are predictions"
            if res.converged
            else "NOT converged: the fit case misses the target by more than the tolerance"
            + (
                " (but by less than 2 standard errors of its seed mean)"
                if math.isfinite(res.achieved) and abs(res.achieved - target) <= 2 * se
                else ""
            )
        ),
    }


def standard_error(values: list[float]) -> float:
    """Standard error of the mean of the seeds' values (NaN with fewer than two finite)."""
    v = [x for x in values if math.isfinite(x)]
    if len(v) < 2:
        return math.nan
    m = sum(v) / len(v)
    return math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))


def write_calibration(path: str | Path, record: dict) -> None:
    path = Path(path)
    tmp = path.with_suffix(".part")
    tmp.write_text(yaml.safe_dump(_plain(record), sort_keys=False))
    tmp.replace(path)


def read_calibration_record(path: str | Path) -> dict:
    return load_mapping(path, "calibration file", StudyError)


def _plain(x: Any) -> Any:
    """YAML-safe values (inf as the string '.inf' is fine for safe_dump; numpy scalars are not)."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if hasattr(x, "item"):
        return x.item()
    return x
