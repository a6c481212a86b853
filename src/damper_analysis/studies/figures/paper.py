"""The figures of the paper's studies (Table 2 and its decay curves, dissipation,
agreement, cost, calibration, damping versus amplitude, energy budget): each takes tables
the pipeline wrote and a path; none computes physics beyond the metrics' peak envelope."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from damper_analysis.studies.figures.common import PAPER_MEAS, PAPER_SIM, engine_color, envelope, save

if TYPE_CHECKING:
    pass


def decay_grid(
    traces: dict, info: dict, study: str, engines: list[str], seeds: list[int], runs: pd.DataFrame, out: str | Path
) -> None:
    """Box displacement against time like the paper's figures 3-5: one panel per case
    (columns) and engine (rows); thin lines are the seeds, the thick line the mean peak
    envelope and the band its min-max over seeds. Dashed: the paper's simulated decay time;
    dotted: this engine's mean decay time; grey band: the decay threshold.

    traces: {(case, engine, seed): DataFrame with t, box_x}."""
    cases = list(info[study]["cases"])
    fig, axes = plt.subplots(
        len(engines),
        len(cases),
        figsize=(3.2 * len(cases), 2.3 * len(engines)),
        sharex=True,
        sharey=True,
        squeeze=False,
    )
    for i, engine in enumerate(engines):
        for j, case in enumerate(cases):
            ax = axes[i][j]
            c = info[study]["cases"][case]
            tabs = [traces[(case, engine, s)] for s in seeds if (case, engine, s) in traces]
            if not tabs:
                continue
            t_end = min(tab["t"].iloc[-1] for tab in tabs)
            grid = np.linspace(0.0, t_end, 600)
            envs: list[np.ndarray] = []
            for tab in tabs:
                t, x = tab["t"].to_numpy(), tab["box_x"].to_numpy()
                ax.plot(t, 1e3 * x, lw=0.4, color=engine_color(engine), alpha=0.45)
                envs.append(envelope(t, x, grid))
            band = np.array(envs)  # seeds x grid
            with np.errstate(all="ignore"):
                mean = np.nanmean(band, axis=0)
            ax.fill_between(
                grid,
                1e3 * np.nanmin(band, axis=0),
                1e3 * np.nanmax(band, axis=0),
                color=engine_color(engine),
                alpha=0.25,
                lw=0,
            )
            ax.plot(grid, 1e3 * mean, color=engine_color(engine), lw=1.6)
            sel = runs[(runs["study"] == study) & (runs["case"] == case) & (runs["engine"] == engine)]
            if len(sel):
                thr = float(sel["threshold"].iloc[0]) * float(sel["initial_amplitude"].iloc[0])
                ax.axhspan(-1e3 * thr, 1e3 * thr, color="0.85", lw=0, zorder=0)
                td = sel["decay_time"].to_numpy(dtype=float)
                if np.isfinite(td).any():
                    ax.axvline(np.nanmean(td), color=engine_color(engine), ls=":", lw=1.2)
            if c.get("paper_simulated"):
                ax.axvline(c["paper_simulated"], color=PAPER_SIM, ls="--", lw=1.0)
            if i == 0:
                role = " (fitted)" if c.get("role") == "fitted" else ""
                ax.set_title(f"{c['label']}{role}", fontsize=9)
            if j == 0:
                ax.set_ylabel(f"{engine}\nbox x (mm)", fontsize=8)
            if i == len(engines) - 1:
                ax.set_xlabel("t (s)", fontsize=8)
            ax.tick_params(labelsize=7)
    fig.suptitle(
        f"{info[study]['title']}: box displacement, seeds (thin), mean envelope (thick); "
        "paper decay time dashed, engine's dotted",
        fontsize=9,
    )
    fig.tight_layout()
    save(fig, out)


def _case_positions(summary: pd.DataFrame, info: dict) -> tuple[dict[tuple[str, str], float], list[float], list[str]]:
    """x positions of every study's cases, grouped by study with a gap."""
    pos: dict[tuple[str, str], float] = {}
    ticks: list[float] = []
    labels: list[str] = []
    x = 0.0
    for study in info:
        for case in info[study]["cases"]:
            pos[(study, case)] = x
            ticks.append(x)
            c = info[study]["cases"][case]
            labels.append(f"{c['label']}{' *' if c.get('role') == 'fitted' else ''}")
            x += 1.0
        x += 0.8
    return pos, ticks, labels


def table2_plot(summary: pd.DataFrame, info: dict, engines: list[str], out: str | Path) -> None:
    """Table 2 side by side: the paper's simulated and measured decay times, and each
    engine's mean with the min-max over seeds (* = the fitted case)."""
    pos, ticks, labels = _case_positions(summary, info)
    fig, ax = plt.subplots(figsize=(max(7, 0.75 * len(ticks) + 2), 4))
    for (study, case), x in pos.items():
        c = info[study]["cases"][case]
        if c.get("paper_simulated"):
            ax.plot(x - 0.3, c["paper_simulated"], "s", color=PAPER_SIM, ms=5)
        if c.get("paper_measured"):
            ax.plot(x - 0.3, c["paper_measured"], "^", color=PAPER_MEAS, ms=5)
    width = 0.5 / max(len(engines), 1)
    for k, engine in enumerate(engines):
        sel = summary[summary["engine"] == engine]
        for _, r in sel.iterrows():
            x = pos[(r["study"], r["case"])] - 0.1 + k * width
            m = r["decay_time_mean"]
            if math.isfinite(m):
                lo, hi = m - r["decay_time_min"], r["decay_time_max"] - m
                ax.errorbar(x, m, yerr=[[lo], [hi]], fmt="o", color=engine_color(engine), ms=4, capsize=2)
    ax.plot([], [], "s", color=PAPER_SIM, label="paper, simulated")
    ax.plot([], [], "^", color=PAPER_MEAS, label="paper, measured")
    for engine in engines:
        ax.plot([], [], "o", color=engine_color(engine), label=f"{engine} (mean, min-max over seeds)")
    ax.set_xticks(ticks, labels, rotation=30, ha="right", fontsize=8)
    x0 = 0.0
    for study in info:
        n = len(info[study]["cases"])
        ax.text(x0 + (n - 1) / 2, 1.02, study, transform=ax.get_xaxis_transform(), ha="center", fontsize=9)
        x0 += n + 0.8
    ax.set_ylabel("decay time (s)")
    ax.set_ylim(bottom=0)
    # beside the axes, not on them: inside, it covered the resin points (the longest times)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax.set_title("Table 2 side by side (* fitted case; the others are predictions)", fontsize=9, pad=16)
    save(fig, out)


def dissipation_plot(summary: pd.DataFrame, info: dict, engines: list[str], out: str | Path) -> None:
    """Where the energy goes: fractions of the total dissipation by collision (normal
    damping), friction (tangential damping, slip, rolling) and the box damper; and by
    particle-particle vs particle-wall contacts, per case and engine (blank: not reported)."""
    rows = [(s, c, e) for s in info for c in info[s]["cases"] for e in engines]
    idx = summary.set_index(["study", "case", "engine"])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 0.22 * len(rows) + 1.5), sharey=True)
    y = np.arange(len(rows))[::-1]
    groups1 = [
        ("frac_collision", "collision (normal)", "tab:red"),
        ("frac_friction", "friction (tangential)", "tab:olive"),
        ("frac_unsplit", "contact, not split by the engine", "tab:brown"),
        ("frac_damper", "box damper C", "tab:gray"),
    ]
    groups2 = [("frac_pp", "particle-particle", "tab:purple"), ("frac_pw", "particle-wall", "tab:cyan")]

    def value(r, col):
        if r not in idx.index:
            return np.nan
        row = idx.loc[r]
        if col == "frac_unsplit":  # the contact dissipation an engine reports only as a whole
            known = np.nan_to_num(row.get("frac_collision", np.nan)) + np.nan_to_num(row.get("frac_friction", np.nan))
            return max(row.get("frac_contact", np.nan) - known, 0.0)
        return row.get(col, np.nan)

    for ax, groups in ((a1, groups1), (a2, groups2)):
        left = np.zeros(len(rows))
        for col, label, color in groups:
            v = np.nan_to_num(np.array([value(r, col) for r in rows], dtype=float))
            ax.barh(y, v, left=left, color=color, label=label, height=0.8)
            left += v
        ax.set_xlim(0, 1.0)
        ax.set_xlabel("fraction of dissipated energy")
        ax.legend(fontsize=7, loc="lower right")
    a1.set_yticks(y, [f"{s}/{info[s]['cases'][c]['label']} {e}" for s, c, e in rows], fontsize=7)
    a1.set_title("by mechanism", fontsize=9)
    a2.set_title("contact dissipation by contact type", fontsize=9)
    fig.tight_layout()
    save(fig, out)


def agreement_plot(agreement: pd.DataFrame, info: dict, engines: list[str], reference: str, out: str | Path) -> None:
    """Each engine's difference from the reference on every case, one panel per measure of
    the agreement table (studies/crosscheck.py): the 90 % t-CI as a bar, the margin +-delta
    shaded; o = agrees (the CI inside the margin), x = differs, open = inconclusive."""
    pos, ticks, labels = _case_positions(agreement, info)
    measures = list(dict.fromkeys(agreement["measure"])) if len(agreement) else []
    fig, axes = plt.subplots(
        len(measures) or 1, 1, figsize=(max(7, 0.75 * len(ticks) + 2), 3.2 * max(len(measures), 1))
    )
    axes = np.atleast_1d(axes)
    others = [e for e in engines if e != reference]
    marker = {"agrees": "o", "differs": "x"}
    for ax, measure in zip(axes, measures):
        sel_m = agreement[agreement["measure"] == measure]
        margin = 100 * float(sel_m["margin"].iloc[0])
        ax.axhspan(-margin, margin, color="0.85", zorder=0)
        for k, engine in enumerate(others):
            for _, r in sel_m[sel_m["engine"] == engine].iterrows():
                x = pos[(r["study"], r["case"])] + (k - (len(others) - 1) / 2) * 0.25
                d, lo, hi = (100 * r[c] for c in ("relative_difference", "ci90_low", "ci90_high"))
                if not math.isfinite(d):
                    continue
                if math.isfinite(lo) and math.isfinite(hi):
                    ax.plot([x, x], [lo, hi], color=engine_color(engine), lw=2)
                m = marker.get(r["verdict"], "o")
                face = engine_color(engine) if r["verdict"] in marker else "white"
                ax.plot(x, d, m, color=engine_color(engine), mfc=face, ms=5)
        ax.axhline(0, color=engine_color(reference), lw=1)
        ax.set_xticks(ticks, labels, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(f"{measure} vs {reference} (%)", fontsize=8)
        ax.set_title(f"{measure}: 90 % t-CI of the difference; shaded: the margin +-{margin:g} %", fontsize=9)
    for engine in others:
        axes[0].plot(
            [], [], "o", color=engine_color(engine), label=f"{engine} (o agrees, x differs, open inconclusive)"
        )
    if others:
        axes[0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, out)


def cost_plot(runs: pd.DataFrame, engines: list[str], out: str | Path) -> None:
    """Wall-clock cost per time step against the number of spheres, per engine."""
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for engine in engines:
        sel = runs[runs["engine"] == engine]
        ax.plot(sel["n_particles"], sel["us_per_step"], "o", color=engine_color(engine), label=engine, ms=4, alpha=0.7)
    ax.set_yscale("log")
    ax.set_xlabel("number of spheres")
    ax.set_ylabel("wall-clock per step (us)")
    ax.legend(fontsize=8)
    ax.set_title("Cost of one time step (settling included)", fontsize=9)
    save(fig, out)


def calibration_plot(records: dict, out: str | Path) -> None:
    """Each study's calibration: mean decay time of the fit case at every trial value."""
    n = max(len(records), 1)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n, 3), squeeze=False)
    for ax, (study, rec) in zip(axes[0], records.items()):
        ev = sorted(rec["evaluations"], key=lambda e: e["value"])
        xs = [e["value"] for e in ev]
        ys = [e["mean"] if math.isfinite(e["mean"]) else np.nan for e in ev]
        ax.plot(xs, ys, "o-", color="tab:blue", ms=4)
        for e in ev:
            ax.plot([e["value"]] * len(e["decay_times"]), e["decay_times"], ".", color="0.6", ms=3)
        ax.axhline(rec["target_decay_time"], color=PAPER_SIM, ls="--", lw=1)
        ax.axvline(rec["value"], color="tab:red", ls=":", lw=1)
        status = "" if rec.get("converged") else " (NOT converged)"
        ax.set_title(f"{study}: {rec['case']}{status}", fontsize=9)
        ax.set_xlabel(rec["parameter"], fontsize=8)
        ax.set_ylabel("decay time (s)", fontsize=8)
    fig.tight_layout()
    save(fig, out)


def damping_plot(metrics: dict, info: dict, study: str, engines: list[str], out: str | Path) -> None:
    """Equivalent damping ratio and log decrement per cycle versus amplitude (the metrics'
    `amplitude`, `damping_ratio`, `log_decrement`, between successive half-cycle peaks),
    one column per case, every engine and seed (the scatter of the seeds is their spread).
    `metrics` maps (case, engine, seed) to a run's metrics.json."""
    cases = list(info[study]["cases"])
    fig, axes = plt.subplots(2, len(cases), figsize=(3.6 * len(cases), 6), sharex=True, sharey="row", squeeze=False)
    for col, case in enumerate(cases):
        for (c, engine, seed), m in metrics.items():
            if c != case or engine not in engines:
                continue
            amp = 1e3 * np.asarray(m.get("amplitude") or [])
            first = seed == min(s for cc, e, s in metrics if cc == case and e == engine)
            for row, key in enumerate(("damping_ratio", "log_decrement")):
                axes[row, col].plot(
                    amp, m.get(key) or [], ".", ms=3, alpha=0.6, color=engine_color(engine),
                    label=engine if first and row == 0 else None,
                )  # fmt: skip
        axes[0, col].set_title(f"{info[study]['cases'][case]['label']}", fontsize=9)
        axes[1, col].set_xlabel("amplitude (mm)")
        for ax in axes[:, col]:
            ax.set_xscale("log")
            ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("damping ratio zeta")
    axes[1, 0].set_ylabel("log decrement per cycle")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{info[study]['title']}: damping versus amplitude (every seed)")
    save(fig, out)


def energy_budget_plot(trace: pd.DataFrame, title: str, out: str | Path) -> None:
    """A run's energy over time: the stored energies stacked, the dissipation by mechanism
    stacked above them, the work input as a line (and E(0) + input, which the stack meets
    when the balance closes)."""
    from damper_analysis.results.trace import MECHANISMS, STORED

    t = trace["t"].to_numpy()
    stored = [c for c in STORED if c in trace]
    mechanisms = [c for c in MECHANISMS if c in trace]
    if not mechanisms and "e_diss_total" in trace:
        mechanisms = ["e_diss_total"]  # LIGGGHTS: the total only (closed by the balance)
    # a tally that goes negative (LIGGGHTS' history-spring rest, e_diss_history) cannot be a
    # layer of the stack: drawn as a line of its own
    signed = [c for c in mechanisms if trace[c].min() < 0]
    mechanisms = [c for c in mechanisms if c not in signed]
    layers = [trace[c].to_numpy() for c in stored] + [trace[c].to_numpy() for c in mechanisms]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.stackplot(t, *layers, labels=[c.removeprefix("e_") for c in stored + mechanisms], alpha=0.8)
    for c in signed:
        ax.plot(t, trace[c].to_numpy(), lw=1, label=f"{c.removeprefix('e_')} (line: can be negative)")
    e0 = sum(float(trace[c].iloc[0]) for c in stored)
    w = trace["e_input"].to_numpy() if "e_input" in trace else np.zeros(len(t))
    if "e_input" in trace:
        ax.plot(t, w, "k--", lw=1, label="work input")
    ax.plot(t, e0 + w, "k:", lw=1, label="E(0) + input")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("energy (J)")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(title)
    ax.grid(alpha=0.3)
    save(fig, out)
