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
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from damper_analysis.model.packaged import config_path
from damper_analysis.results.envelope import crossing_time, envelope_metrics, half_cycle_peaks
from damper_analysis.results.forced import Drive, forced_response, loss_factor, steady_response, steady_skip
from damper_analysis.results.trace import MECHANISMS, Trace

METRICS_FILE = "metrics.json"
CONFIG = config_path("metrics.yaml")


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
) -> dict:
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
    out = {
        "engine": trace.meta.get("engine"),
        "scene": trace.meta.get("scene"),
        "scene_hash": trace.meta.get("scene_hash"),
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
    return out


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


def write_metrics(outdir: Path, metrics: dict) -> Path:
    path = Path(outdir) / METRICS_FILE
    tmp = path.with_suffix(".part")
    tmp.write_text(json.dumps(metrics, indent=2, sort_keys=True, allow_nan=True))
    tmp.replace(path)
    return path


def read_metrics(outdir: Path) -> dict:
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
    return data
