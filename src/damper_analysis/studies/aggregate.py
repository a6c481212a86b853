"""From runs to tables: one row per run (metrics flattened), then mean and spread over the
packing seeds per study x case x engine.

Dissipation is grouped as the paper discusses it (section 2, eq. 5-7):
- collision = normal viscous damping (e_diss_normal), the paper's impact loss
  1/2 m* (1 - e^2) |dv|^2;
- friction = tangential damping + Coulomb slip + rolling (e_diss_tangential +
  e_diss_friction + e_diss_rolling), the paper's mu |F_n * slip|;
- particle-particle vs particle-wall (e_diss_pp, e_diss_pw), and the box damper C.
Each as a fraction of the total dissipation; NaN where the engine does not report it
(a trace column that is absent stays absent, never zero).
"""

from __future__ import annotations

import html
import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from damper_analysis.model.scene import Scene, load_scene
from damper_analysis.results.metrics import Metrics, names
from damper_analysis.results.trace import MECHANISMS
from damper_analysis.studies.tables import dotted_get

# the dissipation mechanisms of a trace (results/trace.py MECHANISMS) and its pp/pw split
MECHANISM_KEYS = [c.removeprefix("e_diss_") for c in (*MECHANISMS, "e_diss_pp", "e_diss_pw")]
# The envelope's measures (results/envelope.py) kept per run beside the headline decay_time,
# and the locked-bed references: the record's groups (results/metrics.py Metrics).
ENVELOPE_KEYS = names("decay", "reference")
# Measures whose spread over seeds is tabulated per case (mean, std).
SPREAD_KEYS = ["crossing_time", "fit_decay_time", "knee_time", "knee_amplitude", "tail_rate", "e_diss_3periods"]
FRACTIONS = ["collision", "friction", "damper", "contact", "pp", "pw"]


def dissipation_fractions(metrics: Metrics) -> dict:
    """Fractions of the total dissipation by group (NaN where not reported). `contact` is
    everything but the damper (known even when an engine does not split it); pp and pw are
    fractions of the contact dissipation."""
    d = metrics.get("dissipation") or {}
    total = metrics.get("e_diss_total")
    nan = math.nan
    if not total or not math.isfinite(total) or total <= 0:
        return {f"frac_{k}": nan for k in FRACTIONS}
    friction_parts = [d[k] for k in ("tangential", "friction", "rolling") if k in d]
    damper = d.get("damper", 0.0)
    contact = total - damper
    split = d.get("pp", nan) + d.get("pw", nan)
    return {
        "frac_collision": d["normal"] / total if "normal" in d else nan,
        "frac_friction": sum(friction_parts) / total if friction_parts else nan,
        "frac_damper": damper / total,
        "frac_contact": contact / total,
        "frac_pp": d["pp"] / split if "pp" in d and split > 0 else nan,
        "frac_pw": d["pw"] / split if "pw" in d and split > 0 else nan,
    }


def cost(metrics: Metrics, meta: dict) -> dict:
    """Wall-clock of a run (startup and compilation included) and the engine's cost per
    time step: the engine's own figure if its sidecar gives one (`us_per_step`, also under
    `solver_info`), else wall-clock over all steps (settling included)."""
    solver_info = meta.get("solver_info")
    info = solver_info if isinstance(solver_info, dict) else {}
    steps = (metrics.get("steps") or 0) + (meta.get("settle_steps") or info.get("settle_steps") or 0)
    wall = metrics.get("wall_seconds")
    own = meta.get("us_per_step", info.get("us_per_step"))
    if own is None and steps and wall is not None:
        own = 1e6 * wall / steps
    return {"total_steps": steps, "us_per_step": math.nan if own is None else float(own)}


def run_row(
    metrics: Metrics, scene: Scene | None = None, *, parameter: str | None = None, meta: dict | None = None, **keys: Any
) -> dict:
    """One run as a flat row: the identifying keys, scalar metrics, dissipation by
    mechanism (J) and by group (fractions), cost, and the scene's fill."""
    row = dict(keys)
    values: dict[str, Any] = dict(metrics)
    for k in (*names("run"), *ENVELOPE_KEYS):  # the record's numbers, NaN where absent
        v = values.get(k)
        row[k] = math.nan if v is None else v
    for k in ("decay_measure", *names("flags")):
        row[k] = values.get(k)
    sens = metrics.get("sensitivity") or {}
    for i, q in enumerate(sens.get("thresholds", [])):
        for key in ("crossing_time", "fit_decay_time"):
            v = sens[key][i]
            row[threshold_column(key, q)] = math.nan if v is None else v
        if "fit_decay_extrapolated" in sens:
            row[threshold_column("fit_decay_extrapolated", q)] = bool(sens["fit_decay_extrapolated"][i])
    fit = metrics.get("envelope_fit") or {}
    row["envelope_fit_rms"] = fit.get("rms", math.nan)
    row["envelope_fit_peaks"] = fit.get("n_peaks", 0)
    row["decayed"] = bool(math.isfinite(row["decay_time"]))
    d = metrics.get("dissipation") or {}
    for k in MECHANISM_KEYS:
        row[f"diss_{k}"] = d.get(k, math.nan)
    row.update(dissipation_fractions(metrics))
    row.update(cost(metrics, meta or {}))
    if scene is not None:
        row["n_particles"] = scene.particles.count
        row["fill_mass"] = scene.particles.total_mass
        row["mass_ratio"] = scene.mass_ratio
        if parameter:
            row["parameter"] = parameter
            row["parameter_value"] = dotted_get(scene.model_dump(mode="json"), parameter)
    return row


def threshold_column(measure: str, threshold: float) -> str:
    """The runs-table column of a decay measure read at another threshold: crossing_time_q20
    is the crossing of 20 % of the initial amplitude."""
    return f"{measure}_q{round(100 * threshold):02d}"


def metrics_table(rows: list[dict]) -> pd.DataFrame:
    return pd.DataFrame(rows)


def seed_stats(runs: pd.DataFrame) -> pd.DataFrame:
    """Mean and spread over seeds per study x case x engine.

    decay_time_mean is over the seeds that decayed within the run; n_decayed says how many
    did (a case whose seeds did not all decay is censored: its true mean is larger)."""
    keys = ["study", "case", "engine"]
    out = []
    for (study, case, engine), g in runs.groupby(keys, sort=False):
        t = g["decay_time"].to_numpy(dtype=float)
        ok = t[np.isfinite(t)]
        row = {"study": study, "case": case, "engine": engine, "n_seeds": len(g), "n_decayed": len(ok)}
        row["decay_time_mean"] = float(ok.mean()) if len(ok) else math.nan
        row["decay_time_std"] = float(ok.std(ddof=1)) if len(ok) > 1 else math.nan
        row["decay_time_min"] = float(ok.min()) if len(ok) else math.nan
        row["decay_time_max"] = float(ok.max()) if len(ok) else math.nan
        for key in SPREAD_KEYS:
            if key in g:
                v = g[key].to_numpy(dtype=float)
                v = v[np.isfinite(v)]
                row[f"{key}_mean"] = float(v.mean()) if len(v) else math.nan
                row[f"{key}_std"] = float(v.std(ddof=1)) if len(v) > 1 else math.nan
        for col in [
            "e_diss_total",
            *[f"frac_{k}" for k in FRACTIONS],
            "wall_seconds",
            "us_per_step",
            "n_particles",
            "mass_ratio",
            "parameter_value",
            "dt",
            "steps",
            "duration",
        ]:
            if col in g:
                row[col if col != "wall_seconds" else "wall_seconds_mean"] = float(g[col].mean())
        row["balance_residual_max"] = float(g["balance_residual_max"].max())
        if "parameter" in g:
            row["parameter"] = g["parameter"].iloc[0]
        out.append(row)
    return pd.DataFrame(out)


def study_runs(
    study: str,
    runs: list[tuple[str, str, int]],
    run_dirs: list[str],
    scene_files: list[str],
    threshold: float | None = None,
    parameter: str | None = None,
    measure: str | None = None,
) -> tuple[pd.DataFrame, list[dict]]:
    """Metrics of the runs (case, engine, seed) of one study, recomputed from the traces at
    `threshold` with `measure` as the headline decay time; `run_dirs` and `scene_files`
    hold each run's directory and resolved scene, in the order of `runs`."""
    from damper_analysis.results.trace import read_trace
    from damper_analysis.runner import case_metrics

    rows, full, scenes = [], [], {}
    for (case, engine, seed), run_dir, scene_file in zip(runs, run_dirs, scene_files, strict=True):
        if scene_file not in scenes:
            scenes[scene_file] = load_scene(scene_file)
        scene = scenes[scene_file]
        trace = read_trace(Path(run_dir))
        m = case_metrics(scene, trace, threshold, measure)
        keys = {"study": study, "case": case, "engine": engine, "seed": seed}
        rows.append(run_row(m, scene, parameter=parameter, meta=trace.meta, **keys))
        full.append({**keys, "metrics": m})
    return pd.DataFrame(rows), full


def annotate(cases: pd.DataFrame, info: dict) -> pd.DataFrame:
    """Add the study table's labels, paper values and roles (fitted / predicted)."""

    def get(row: pd.Series, key: str) -> Any:
        return info[row["study"]]["cases"][row["case"]][key]

    cases = cases.copy()
    for key in ("label", "role", "paper_simulated", "paper_measured"):
        cases[key] = [get(r, key) for _, r in cases.iterrows()]
    return cases


def summary_table(cases: pd.DataFrame, agreement: pd.DataFrame, trend: pd.DataFrame) -> pd.DataFrame:
    """results/summary.csv: one row per study x case x engine, with the paper's values, the
    seed statistics, the agreement with the reference (studies/crosscheck.py: per measure
    its verdict, relative difference, interval and margin; the case's verdict) and the
    study's trend per engine."""
    from damper_analysis.studies.crosscheck import case_verdicts

    keys = ["study", "case", "engine"]
    out = cases.copy()
    if len(agreement):
        verdicts = case_verdicts(agreement)
        for measure, g in agreement.groupby("measure", sort=False):
            cols = ["relative_difference", "interval", "margin", "seeds_to_settle"]
            verdicts = verdicts.merge(
                g[keys + cols].rename(columns={c: f"{measure}_{c}" for c in cols}), on=keys, how="left"
            )
        out = out.merge(verdicts, on=keys, how="left")
    if len(trend):
        out = out.merge(
            trend[["study", "engine", "trend_matches_paper", "kendall_tau", "order", "paper_order"]],
            on=["study", "engine"],
            how="left",
        )
    out["relative_to_paper_simulated"] = out["decay_time_mean"] / out["paper_simulated"] - 1.0
    first = [
        "study",
        "case",
        "label",
        "role",
        "engine",
        "n_seeds",
        "n_decayed",
        "decay_time_mean",
        "decay_time_std",
        "decay_time_min",
        "decay_time_max",
        "paper_simulated",
        "paper_measured",
        "relative_to_paper_simulated",
    ]
    return out[[c for c in first if c in out] + [c for c in out.columns if c not in first]]


def table2(summary: pd.DataFrame, info: dict, engines: list[str], reference: str) -> pd.DataFrame:
    """The paper's Table 2 side by side with each engine's mean and spread over seeds,
    whether it agrees with the `reference` engine's, and whether the study's rank order
    matches the paper's (per engine)."""
    rows = []
    for study, s in info.items():
        for case, c in s["cases"].items():
            row = {
                "study": study,
                "case": c["label"],
                "role": c["role"],
                "paper_simulated": c["paper_simulated"],
                "paper_measured": c["paper_measured"],
            }
            for e in engines:
                sel = summary[(summary["study"] == study) & (summary["case"] == case) & (summary["engine"] == e)]
                if not len(sel):
                    continue
                r = sel.iloc[0]
                row[f"{e}_mean"] = r["decay_time_mean"]
                row[f"{e}_std"] = r["decay_time_std"]
                row[f"{e}_decayed"] = f"{int(r['n_decayed'])}/{int(r['n_seeds'])}"
                if e != reference and isinstance(r.get("verdict"), str):
                    row[f"{e}_verdict"] = r["verdict"]
                if "trend_matches_paper" in r:
                    row[f"{e}_trend_matches"] = r["trend_matches_paper"]
            rows.append(row)
    return pd.DataFrame(rows)


def table2_html(t2: pd.DataFrame, engines: list[str]) -> str:
    """Table 2 as a small HTML page (mean and seed standard deviation (decayed seeds), trend
    per study); every text from the study files (study, case names) escaped."""

    def fmt(m: object, s: object) -> str:
        if not isinstance(m, float) or not math.isfinite(m):
            return "not decayed"
        return f"{m:.2f} (sd {s:.2f})" if isinstance(s, float) and math.isfinite(s) else f"{m:.2f}"

    head = ["study", "case", "role", "paper simulated (s)", "paper measured (s)"]
    head += [f"{e} (s)" for e in engines] + [f"{e} trend = paper" for e in engines]
    lines = [
        "<html><head><meta charset='utf-8'><style>td,th{padding:2px 8px;border-bottom:1px solid #ccc}"
        "table{border-collapse:collapse;font-family:sans-serif;font-size:13px}</style></head><body>",
        "<p>Decay time to the threshold: mean over the packing seeds that decayed (sd: their "
        "standard deviation; n decayed/n seeds). Trend: the study's rank order of cases equals "
        "the paper's. The engines' agreement with the reference (an interval and a verdict per "
        "measure) is in agreement.csv.</p>",
        "<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in head) + "</tr>",
    ]
    for _, r in t2.iterrows():
        cells = [html.escape(str(r[k])) for k in ("study", "case", "role")]
        cells += [_num(r["paper_simulated"]), _num(r["paper_measured"])]
        for e in engines:
            cells.append(f"{fmt(r.get(f'{e}_mean'), r.get(f'{e}_std'))} ({r.get(f'{e}_decayed', '-')})")
        for e in engines:
            v = r.get(f"{e}_trend_matches")
            cells.append("yes" if v is True else "no" if v is False else "-")
        lines.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    lines.append("</table></body></html>")
    return "\n".join(lines) + "\n"


def _num(v: object) -> str:
    return f"{v:.2f}" if isinstance(v, (int, float)) and math.isfinite(v) else "-"
