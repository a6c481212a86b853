"""Metrics computed from a standard trace only, so every engine is judged by the same code.

- decay measures of a free decay (damper_analysis.results.envelope): the threshold
  crossing of the peak envelope (`crossing_time`: the envelope falls below `threshold` x
  the initial amplitude for good, interpolated between peaks; NaN if not within the run),
  the two-regime envelope fit (knee, active and tail rates) and the time its model takes
  to the threshold (`fit_decay_time`). `decay_time` is the headline one of these, named
  by `decay_measure`. The default threshold, the default measure and why are in
  config/metrics.yaml.
- logarithmic decrement per cycle between successive half-cycle peaks,
  delta = 2 ln(A_i / A_i+1), and the equivalent viscous damping ratio
  zeta = delta / sqrt(4 pi^2 + delta^2) (e.g. Inman, Engineering Vibration, 1.8), each at
  the mean amplitude of the two peaks: damping versus amplitude.
- dissipated energy by mechanism (the e_diss_* columns the trace has), and the dissipation
  after the first 3 periods (period from the zero crossings of box_x).
- the energy-balance residual max |E_mech + E_diss - W_in - E_mech(0)| over the run,
  relative to the initial energy plus work input.
- harmonic forcing: energy dissipated per cycle over the last whole cycles (from the
  dissipation tallies), and the loss factor eta = W_cycle / (2 pi E_ref) with E_ref =
  1/2 m_fill (2 pi f A)^2, the kinetic energy of the fill moving rigidly with the box
  (results.forced.loss_factor, its convention cited there); with the f_particles column,
  `forced`: the effective mass and damping of F_p = -m_eff X'' - c_eff X' fitted over whole
  cycles, the work per cycle from the force and its loss factor (results.forced).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, TypedDict, cast, get_type_hints

import numpy as np
import pandas as pd
import yaml

from damper_analysis.model.files import write_text
from damper_analysis.model.packaged import config_path
from damper_analysis.results.envelope import crossing_time, envelope_metrics, half_cycle_peaks
from damper_analysis.results.forced import Drive, forced_response, loss_factor, steady_response, steady_skip
from damper_analysis.results.trace import MECHANISMS, Trace

METRICS_FILE = "metrics.json"
CONFIG = config_path("metrics.yaml")


# --- the record: every metric once, with its unit -----------------------------------------


@dataclass(frozen=True)
class Quantity:
    """What one metrics.json key holds: its unit (SI; "1" a ratio, "" not a number), its
    meaning, its group, and whether the command line shows it (`brief`).

    Groups: about (what ran), run (the run's scalars, a row of every runs table), decay
    (the free decay's envelope measures, results/envelope.py), flags (the envelope's
    qualifiers), reference (the locked-bed references), structured (nested records),
    series (per half cycle), input (work put in), forced (harmonic drive), driven
    (force-driven box)."""

    unit: str
    doc: str
    group: str
    brief: bool = False


class Metrics(TypedDict, total=False):
    """metrics.json of one run (compute_metrics): every key, its type, unit and meaning,
    declared once. A group a run has no part in is absent (a driven box has no decay)."""

    engine: Annotated[str | None, Quantity("", "the engine that wrote the trace", "about", brief=True)]
    scene: Annotated[str | None, Quantity("", "the scene's name", "about", brief=True)]
    scene_hash: Annotated[str | None, Quantity("", "the scene's digest", "about")]
    table_sha256: Annotated[str | None, Quantity("", "sha256 of the trace.csv these were read from", "about")]
    decay_measure: Annotated[str, Quantity("", "which decay measure decay_time is (DECAY_MEASURES)", "about")]
    decay_time: Annotated[float, Quantity("s", "the headline decay measure (decay_measure)", "run", brief=True)]
    threshold: Annotated[float, Quantity("1", "decay threshold, a fraction of the initial amplitude", "run", True)]
    initial_amplitude: Annotated[float, Quantity("m", "|box_x| at the release", "run", brief=True)]
    period: Annotated[float, Quantity("s", "mean period from the zero crossings of box_x", "run", brief=True)]
    duration: Annotated[float, Quantity("s", "the trace's last time", "run")]
    energy_initial: Annotated[float, Quantity("J", "stored energy at the release", "run", brief=True)]
    energy_final: Annotated[float, Quantity("J", "stored energy at the end", "run")]
    e_diss_total: Annotated[float, Quantity("J", "all dissipation by the end", "run", brief=True)]
    e_diss_3periods: Annotated[float, Quantity("J", "all dissipation after 3 periods", "run")]
    balance_residual_max: Annotated[
        float, Quantity("1", "max |E_mech + E_diss - W_in - E_mech(0)| over E(0) + W_in", "run", brief=True)
    ]
    max_overlap_ratio: Annotated[float, Quantity("1", "largest overlap over the radius", "run", brief=True)]
    wall_seconds: Annotated[float, Quantity("s", "wall-clock of the engine run", "run", brief=True)]
    steps: Annotated[int, Quantity("1", "time steps from the release", "run", brief=True)]
    dt: Annotated[float, Quantity("s", "the time step", "run", brief=True)]
    crossing_time: Annotated[float, Quantity("s", "the peak envelope's threshold crossing", "decay")]
    fit_decay_time: Annotated[float, Quantity("s", "the two-regime fit's time to the threshold", "decay")]
    knee_time: Annotated[float, Quantity("s", "end of the fill-dominated phase (dissipation knee)", "decay")]
    knee_amplitude: Annotated[float, Quantity("m", "the envelope's amplitude at knee_time", "decay")]
    fit_knee_time: Annotated[float, Quantity("s", "the envelope model's own knee", "decay")]
    fit_knee_amplitude: Annotated[float, Quantity("m", "the envelope model's amplitude at its knee", "decay")]
    active_duration: Annotated[float, Quantity("s", "the fit's active phase", "decay")]
    friction_rate: Annotated[float, Quantity("m/s", "the fit's linear (friction) decay rate r", "decay")]
    active_rate: Annotated[float, Quantity("1/s", "the fit's active-phase rate lambda_a", "decay")]
    tail_rate: Annotated[float, Quantity("1/s", "the fit's tail rate lambda_t", "decay")]
    active_fraction: Annotated[float, Quantity("1", "knee_time / fit_decay_time", "decay")]
    knee_reference_amplitude: Annotated[float, Quantity("m", "mu g / omega^2 of the locked bed", "reference")]
    tail_rate_damper: Annotated[float, Quantity("1/s", "C / (2 (M + m)): the damper's tail alone", "reference")]
    dominant_regime: Annotated[str | None, Quantity("", "'active' if active_fraction > 0.5 else 'tail'", "flags")]
    fit_decay_extrapolated: Annotated[bool, Quantity("", "fit_decay_time beyond the last fitted peak", "flags")]
    fit_window_censored: Annotated[bool, Quantity("", "the run ended before the fit's window", "flags")]
    knee_identified: Annotated[bool, Quantity("", "whether the dissipation knee was found", "flags")]
    knee_note: Annotated[str | None, Quantity("", "why the knee was not identified", "flags")]
    envelope_fit: Annotated[dict, Quantity("", "the whole envelope fit (results/envelope.py)", "structured")]
    sensitivity: Annotated[dict, Quantity("s", "crossing and fit times at the sensitivity thresholds", "structured")]
    dissipation: Annotated[dict, Quantity("J", "dissipation by mechanism by the end", "structured")]
    amplitude: Annotated[list, Quantity("m", "mean amplitude of each pair of half-cycle peaks", "series")]
    log_decrement: Annotated[list, Quantity("1", "log decrement per cycle, 2 ln(A_i / A_i+1)", "series")]
    damping_ratio: Annotated[list, Quantity("1", "equivalent viscous damping ratio per cycle", "series")]
    work_input: Annotated[float, Quantity("J", "work put in by the end", "input")]
    energy_per_cycle: Annotated[float, Quantity("J", "dissipation per cycle, last whole cycles", "forced")]
    loss_factor: Annotated[float, Quantity("1", "energy_per_cycle / (2 pi E_ref)", "forced")]
    forced: Annotated[dict | None, Quantity("", "m_eff, c_eff fit of f_particles (results/forced.py)", "forced")]
    steady: Annotated[dict | None, Quantity("", "steady amplitude and phase (results/forced.py)", "driven")]


QUANTITIES: dict[str, Quantity] = {
    name: hint.__metadata__[0] for name, hint in get_type_hints(Metrics, include_extras=True).items()
}


def names(*groups: str) -> list[str]:
    """The metrics of these groups, in the record's order."""
    return [name for name, q in QUANTITIES.items() if q.group in groups]


def as_metrics(values: dict[str, Any]) -> Metrics:
    """The computed values as the record; a key the record does not declare is a defect
    (a metric is added to `Metrics`, with its unit, before anything computes it)."""
    unknown = sorted(set(values) - set(QUANTITIES))
    if unknown:
        raise KeyError(f"metrics {unknown} are not declared in results/metrics.py Metrics")
    return cast(Metrics, values)


def unit(name: str) -> str:
    """The unit of a metric (Quantity.unit); KeyError for a name the record does not have."""
    return QUANTITIES[name].unit


# The decay measures `decay_time` can be (metrics.yaml `decay_measure`): the key each reads.
DECAY_MEASURES = {"crossing": "crossing_time", "fit": "fit_decay_time", "knee": "knee_time"}


def default_threshold() -> float:
    return float(yaml.safe_load(CONFIG.read_text())["decay_threshold"])


def default_measure() -> str:
    return str(yaml.safe_load(CONFIG.read_text())["decay_measure"])


def sensitivity_thresholds() -> tuple[float, ...]:
    """The thresholds every free decay is also read at (metrics.yaml)."""
    return tuple(float(q) for q in yaml.safe_load(CONFIG.read_text())["sensitivity_thresholds"])


def check_measure(measure: str) -> str:
    if measure not in DECAY_MEASURES:
        raise ValueError(f"decay measure {measure!r} unknown; allowed: {', '.join(DECAY_MEASURES)}")
    return measure


def peaks(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Times and heights of the half-cycle peaks (envelope.half_cycle_peaks: the release,
    then a crest fitted over the middle of each complete half cycle)."""
    return half_cycle_peaks(t, x)


def decay_time(t: np.ndarray, x: np.ndarray, threshold: float) -> float:
    """The threshold crossing of the peak envelope (envelope.crossing_time)."""
    return crossing_time(t, x, threshold)


def decrement_vs_amplitude(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(amplitude, log decrement per cycle, equivalent damping ratio) between half-cycle peaks."""
    _, ap = peaks(t, x)
    ap = ap[ap > 0]
    if len(ap) < 2:
        return np.array([]), np.array([]), np.array([])
    delta = 2 * np.log(ap[:-1] / ap[1:])
    zeta = delta / np.sqrt(4 * math.pi**2 + delta**2)
    return 0.5 * (ap[:-1] + ap[1:]), delta, zeta


def period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean period from the zero crossings of x (NaN with fewer than two crossings)."""
    s = np.signbit(x)
    cross = np.flatnonzero(s[1:] != s[:-1])
    if len(cross) < 2:
        return math.nan
    # interpolated crossing times
    tc = t[cross] - x[cross] * (t[cross + 1] - t[cross]) / (x[cross + 1] - x[cross])
    return float(2 * np.mean(np.diff(tc)))


def compute_metrics(
    trace: Trace,
    threshold: float | None = None,
    *,
    fill_mass: float | None = None,
    forcing: dict | None = None,
    measure: str | None = None,
    references: dict | None = None,
    driving: dict | None = None,
) -> Metrics:
    """All metrics of one trace, as plain JSON-able values. `decay_time` is the headline
    decay measure named by `measure` (DECAY_MEASURES; default metrics.yaml), the others
    stay beside it under their own keys. `references` (from the scene: the knee amplitude
    mu g / omega^2 and the tail rate of the damper alone) are copied in. `driving`
    ({force, frequency}: a force-driven box) adds its steady response (`steady`: amplitude
    and phase over the second half of the whole cycles, results.forced.steady_response)."""
    threshold = default_threshold() if threshold is None else threshold
    measure = check_measure(default_measure() if measure is None else measure)
    tab = trace.table
    t, x = tab["t"].to_numpy(), tab["box_x"].to_numpy()
    e_mech = trace.mechanical_energy()
    e0 = float(e_mech[0])
    work = float(tab["e_input"].iloc[-1]) if trace.has("e_input") else 0.0
    scale = max(e0 + work, 1e-300)
    residual = trace.balance_residual()
    amp, delta, zeta = decrement_vs_amplitude(t, x)
    T = period(t, x)
    # a free decay's envelope; a driven box has none (its amplitude is prescribed)
    envelope = (
        envelope_metrics(
            t,
            x,
            threshold,
            sensitivity_thresholds(),
            e_damper=tab["e_diss_damper"].to_numpy() if trace.has("e_diss_damper") else None,
            e_total=tab["e_diss_total"].to_numpy() if trace.has("e_diss_total") else None,
        )
        if forcing is None and driving is None
        else {}
    )
    out: dict[str, Any] = {
        "engine": trace.meta.get("engine"),
        "scene": trace.meta.get("scene"),
        "scene_hash": trace.meta.get("scene_hash"),
        "table_sha256": trace.meta.get("table_sha256"),  # the table these were read from
        "duration": float(t[-1]),
        "threshold": threshold,
        "initial_amplitude": float(abs(x[0])),
        "decay_measure": measure,
        **envelope,
        **(references or {}),
        "decay_time": envelope.get(DECAY_MEASURES[measure], math.nan) if envelope else decay_time(t, x, threshold),
        "period": T,
        "energy_initial": e0,
        "energy_final": float(e_mech[-1]),
        "work_input": work,
        "e_diss_total": float(tab["e_diss_total"].iloc[-1]) if trace.has("e_diss_total") else math.nan,
        "dissipation": {
            c.removeprefix("e_diss_"): float(tab[c].iloc[-1])
            for c in [*MECHANISMS, "e_diss_pp", "e_diss_pw"]
            if trace.has(c)
        },
        "e_diss_3periods": _value_at(t, tab["e_diss_total"].to_numpy(), 3 * T)
        if trace.has("e_diss_total") and math.isfinite(T)
        else math.nan,
        "balance_residual_max": float(np.max(np.abs(residual)) / scale),
        "max_overlap_ratio": float(tab["max_overlap_ratio"].max()) if trace.has("max_overlap_ratio") else math.nan,
        "amplitude": amp.tolist(),
        "log_decrement": delta.tolist(),
        "damping_ratio": zeta.tolist(),
        "wall_seconds": trace.meta.get("wall_seconds"),
        "steps": trace.meta.get("steps"),
        "dt": trace.meta.get("dt"),
    }
    if forcing is not None and trace.has("e_input"):
        out.update(_forced(t, tab, forcing, fill_mass))
    if driving is not None:
        f = driving["frequency"]
        steady = steady_response(t, x, f, steady_skip(float(t[-1]), f))
        out["steady"] = steady.as_dict() if steady is not None else None
    return as_metrics(out)


def _value_at(t: np.ndarray, y: np.ndarray, when: float) -> float:
    return float(np.interp(when, t, y)) if when <= t[-1] else math.nan


def _forced(t: np.ndarray, tab: pd.DataFrame, forcing: dict, fill_mass: float | None) -> dict:
    drive = Drive(forcing["frequency"], forcing["amplitude"], fill_mass or math.nan)
    T = 1.0 / drive.frequency
    n = int(t[-1] // T)
    out: dict = {"energy_per_cycle": math.nan, "loss_factor": math.nan}
    if n >= 2:
        # last whole cycles, skipping the first (transient) one
        t_end, t_start = n * T, T
        d = tab["e_diss_total"].to_numpy()
        w = (_value_at(t, d, t_end) - _value_at(t, d, t_start)) / (n - 1)
        out = {"energy_per_cycle": w, "loss_factor": loss_factor(w, drive)}
    if "f_particles" in tab:
        fit = forced_response(t, tab["box_v"].to_numpy(), tab["f_particles"].to_numpy(), drive)
        out["forced"] = fit.as_dict() if fit is not None else None
    return out


def write_metrics(outdir: Path, metrics: Metrics) -> Path:
    path = Path(outdir) / METRICS_FILE
    tmp = path.with_suffix(".part")
    write_text(tmp, json.dumps(metrics, indent=2, sort_keys=True, allow_nan=True))
    tmp.replace(path)
    return path


def read_metrics(outdir: Path) -> Metrics:
    """The metrics a run wrote; TraceError naming the file if absent or unreadable."""
    from damper_analysis.results.trace import TraceError

    path = Path(outdir) / METRICS_FILE
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise TraceError(f"{path}: missing (no metrics for this run: run `damper metrics {outdir}`)") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise TraceError(f"{path}: not readable JSON ({err})") from None
    if not isinstance(data, dict):
        raise TraceError(f"{path}: not a metrics file (a JSON object is expected)")
    return cast(Metrics, data)
