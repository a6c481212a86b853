"""The report's figures (matplotlib, PNG). Each function takes tables the pipeline wrote
and a path; none computes physics beyond the metrics module's peak envelope."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, cast

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from damper_analysis.model.scene import required
from damper_analysis.results.metrics import peaks

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from damper_analysis.studies.hypotheses import HypothesisStudy

PAPER_SIM, PAPER_MEAS = "black", "0.55"


def _color(engine: str) -> str:
    """Each registered engine its Tableau colour, in engines.ENGINES order (reference
    blue, LIGGGHTS orange, YADE green); any other purple."""
    from matplotlib.colors import TABLEAU_COLORS

    from damper_analysis.engines import ENGINES

    names = list(ENGINES)
    return list(TABLEAU_COLORS)[names.index(engine)] if engine in names else "tab:purple"


def _save(fig: Figure, out: str | Path) -> None:
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)


def envelope(t: np.ndarray, x: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """The peak envelope of |x| (half-cycle peaks, linearly interpolated) on a time grid;
    NaN beyond the last peak."""
    tp, ap = peaks(t, x)
    if len(tp) < 2:
        return np.full_like(grid, np.nan)
    return np.interp(grid, tp, ap, right=np.nan)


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
                ax.plot(t, 1e3 * x, lw=0.4, color=_color(engine), alpha=0.45)
                envs.append(envelope(t, x, grid))
            band = np.array(envs)  # seeds x grid
            with np.errstate(all="ignore"):
                mean = np.nanmean(band, axis=0)
            ax.fill_between(
                grid,
                1e3 * np.nanmin(band, axis=0),
                1e3 * np.nanmax(band, axis=0),
                color=_color(engine),
                alpha=0.25,
                lw=0,
            )
            ax.plot(grid, 1e3 * mean, color=_color(engine), lw=1.6)
            sel = runs[(runs["study"] == study) & (runs["case"] == case) & (runs["engine"] == engine)]
            if len(sel):
                thr = float(sel["threshold"].iloc[0]) * float(sel["initial_amplitude"].iloc[0])
                ax.axhspan(-1e3 * thr, 1e3 * thr, color="0.85", lw=0, zorder=0)
                td = sel["decay_time"].to_numpy(dtype=float)
                if np.isfinite(td).any():
                    ax.axvline(np.nanmean(td), color=_color(engine), ls=":", lw=1.2)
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
    _save(fig, out)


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
                ax.errorbar(x, m, yerr=[[lo], [hi]], fmt="o", color=_color(engine), ms=4, capsize=2)
    ax.plot([], [], "s", color=PAPER_SIM, label="paper, simulated")
    ax.plot([], [], "^", color=PAPER_MEAS, label="paper, measured")
    for engine in engines:
        ax.plot([], [], "o", color=_color(engine), label=f"{engine} (mean, min-max over seeds)")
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
    _save(fig, out)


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
    _save(fig, out)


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
                    ax.plot([x, x], [lo, hi], color=_color(engine), lw=2)
                m = marker.get(r["verdict"], "o")
                face = _color(engine) if r["verdict"] in marker else "white"
                ax.plot(x, d, m, color=_color(engine), mfc=face, ms=5)
        ax.axhline(0, color=_color(reference), lw=1)
        ax.set_xticks(ticks, labels, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(f"{measure} vs {reference} (%)", fontsize=8)
        ax.set_title(f"{measure}: 90 % t-CI of the difference; shaded: the margin +-{margin:g} %", fontsize=9)
    for engine in others:
        axes[0].plot([], [], "o", color=_color(engine), label=f"{engine} (o agrees, x differs, open inconclusive)")
    if others:
        axes[0].legend(fontsize=7)
    fig.tight_layout()
    _save(fig, out)


def cost_plot(runs: pd.DataFrame, engines: list[str], out: str | Path) -> None:
    """Wall-clock cost per time step against the number of spheres, per engine."""
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for engine in engines:
        sel = runs[runs["engine"] == engine]
        ax.plot(sel["n_particles"], sel["us_per_step"], "o", color=_color(engine), label=engine, ms=4, alpha=0.7)
    ax.set_yscale("log")
    ax.set_xlabel("number of spheres")
    ax.set_ylabel("wall-clock per step (us)")
    ax.legend(fontsize=8)
    ax.set_title("Cost of one time step (settling included)", fontsize=9)
    _save(fig, out)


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
    _save(fig, out)


def verification_plot(table: pd.DataFrame, engines: list[str], out: str | Path) -> None:
    """Single drop: achieved restitution against the scene's, per engine."""
    fig, ax = plt.subplots(figsize=(4, 3.5))
    lo, hi = table["target"].min() - 0.05, min(1.0, table["target"].max() + 0.05)
    ax.plot([lo, hi], [lo, hi], color="0.6", lw=1)
    for k, engine in enumerate(engines):
        sel = table[table["engine"] == engine]
        ax.plot(sel["target"] + (k - 1) * 0.004, sel["achieved"], "o", color=_color(engine), label=engine, ms=5)
    ax.set_xlabel("scene restitution")
    ax.set_ylabel("achieved restitution")
    ax.legend(fontsize=8)
    ax.set_title("Single drop on the floor", fontsize=9)
    _save(fig, out)


def accuracy_plot(table: pd.DataFrame, out: str | Path, *, paper_case: tuple[str, str], targets: list[float]) -> None:
    """Error against wall-clock per engine, one panel per metric: every setting with its
    two-standard-error bar, the Pareto front as a line, the noise floor (seed spread of
    the converged setting) as a dashed line, the accuracy targets as dotted lines, and
    the paper's dt = 1e-6 s ringed. Errors are |relative error| in %, clipped at 0.01 %."""
    from damper_analysis.studies.accuracy import METRICS, Z

    titles = {"decay_time": "decay time", "e_diss_3periods": "energy dissipated in 3 periods"}
    fig, axes = plt.subplots(1, len(METRICS), figsize=(11, 4.2), sharey=True)
    lo = 1e-2
    for ax, m in zip(axes, METRICS):
        for engine, g in table.groupby("engine", sort=False):
            c = _color(cast(str, engine))  # groupby keys are typed as any scalar
            g = g[~g["converged"]]
            y = np.maximum(100 * g[f"{m}_error"].abs().to_numpy(), lo)
            yerr = 100 * Z * g[f"{m}_error_se"].to_numpy()
            ax.errorbar(
                g["seconds"],
                y,
                yerr=[np.minimum(yerr, y - lo * 0.999), yerr],
                fmt="o",
                color=c,
                ms=4,
                capsize=2,
                alpha=0.8,
                label=engine,
            )
            soft = g["study"] != paper_case[0]
            ax.plot(g["seconds"][soft], y[soft.to_numpy()], "s", mfc="none", mec=c, ms=9)
            paper = g[(g["study"] == paper_case[0]) & (g["case"] == paper_case[1])]
            if len(paper):
                ax.plot(
                    paper["seconds"],
                    np.maximum(100 * paper[f"{m}_error"].abs(), lo),
                    "o",
                    mfc="none",
                    mec="k",
                    ms=13,
                    mew=1.5,
                )
            # This panel's Pareto front: each setting whose bound on this metric
            # (|error| + 2 se) is below that of every cheaper one.
            bound = 100 * (g[f"{m}_error"].abs() + Z * g[f"{m}_error_se"])
            best, xs, ys = math.inf, [], []
            for k in np.argsort(g["seconds"].to_numpy()):
                if bound.iloc[k] < best:
                    best = bound.iloc[k]
                    xs.append(g["seconds"].iloc[k])
                    ys.append(max(best, lo))
            ax.step(xs, ys, where="post", color=c, lw=1, alpha=0.6)
            floor = table.loc[table["engine"] == engine, f"{m}_noise_floor"].iloc[0]
            if math.isfinite(floor):
                ax.axhline(100 * floor, color=c, ls="--", lw=0.8, alpha=0.7)
        for t in targets:
            ax.axhline(100 * t, color="0.3", ls=":", lw=0.8)
            ax.text(
                ax.get_xlim()[0] if False else 0.99,
                100 * t,
                f"{t:.0%}",
                transform=ax.get_yaxis_transform(),
                ha="right",
                va="bottom",
                fontsize=7,
                color="0.3",
            )
        if not any(np.isfinite(line.get_ydata()).any() for line in ax.get_lines() if len(line.get_ydata())):
            ax.text(0.5, 0.5, "no finite errors (did the runs decay?)", transform=ax.transAxes, ha="center")
            continue
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("CPU time per run (s)")
        ax.set_title(f"error of the {titles.get(m, m)}", fontsize=9)
    axes[0].set_ylabel("|error| vs the converged setting (%)")
    axes[0].plot([], [], "s", mfc="none", mec="0.3", ms=9, label="softened E")
    axes[0].plot([], [], "o", mfc="none", mec="k", ms=13, label="paper: dt = 1e-6 s")
    axes[0].plot([], [], "--", color="0.3", lw=0.8, label="noise floor (seed spread)")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.suptitle(
        "What accuracy costs: bars are 2 standard errors over seeds; the steps are each engine's Pareto front "
        "of the bound |error| + 2 se",
        fontsize=9,
    )
    _save(fig, out)


def hypotheses_plot(hs: HypothesisStudy, scores: pd.DataFrame, runs: pd.DataFrame, out: str | Path) -> None:
    """What reproduces the paper: a sets x studies map of Kendall tau (headline measure of
    each set, reference engine; the number is p(paper's order) over seed resamples), and
    per study each set's decay times relative to its fit case (mean and 2 standard errors
    over seeds) against the paper's (dashed)."""
    from damper_analysis.studies.hypotheses import MEASURES

    sets = list(hs.sets)
    studies = list(dict.fromkeys(st for s in hs.sets.values() for st in s.studies))
    fig, axes = plt.subplots(1, 1 + len(studies), figsize=(4 + 4.2 * len(studies), 0.38 * len(sets) + 3.2))
    ax = axes[0]
    grid = np.full((len(sets), len(studies)), np.nan)
    for i, name in enumerate(sets):
        for j, st in enumerate(studies):
            r = scores[
                (scores["set"] == name)
                & (scores["study"] == st)
                & (scores["engine"] == hs.engine)
                & (scores["measure"] == hs.set(name).measure)
            ]
            if len(r):
                grid[i, j] = r["kendall_tau"].iloc[0]
                ax.text(j, i, f"{r['p_order'].iloc[0]:.2f}", ha="center", va="center", fontsize=7)
    im = ax.imshow(grid, cmap="RdYlGn", vmin=-1, vmax=1, aspect="auto")
    ax.set_xticks(range(len(studies)), studies, fontsize=8)
    ax.set_yticks(range(len(sets)), sets, fontsize=8)
    ax.set_title("Kendall tau vs the paper (text: p(paper's order))", fontsize=8)
    fig.colorbar(im, ax=ax, fraction=0.05)
    paper_names = {
        st: list(next(s.studies[st] for s in hs.sets.values() if st in s.studies and s.studies[st].fit).cases)
        for st in studies
    }
    for ax, st in zip(axes[1:], studies):
        for i, name in enumerate(sets):
            s = hs.set(name)
            if st not in s.studies:
                continue
            study = s.studies[st]
            col = MEASURES[s.measure]
            g = runs[(runs["set"] == name) & (runs["study"] == st) & (runs["engine"] == hs.engine)]
            if g.empty or study.fit not in set(g["case"]):
                continue
            t = g.pivot_table(index="case", columns="seed", values=col, aggfunc="first")
            ref = t.loc[study.fit].mean()
            drawn = [c for c in study.cases if c in t.index]
            for k, case in enumerate(drawn):
                v = t.loc[case].to_numpy(dtype=float) / ref
                m, se = np.nanmean(v), np.nanstd(v, ddof=1) / math.sqrt(max(np.isfinite(v).sum(), 1))
                # a case of a sweep (ceramic_e50_mu10) in its template case's colour
                base = next((j for j, c in enumerate(paper_names[st]) if case == c or case.startswith(c + "_")), k)
                dy = 0.6 * (k / max(len(drawn) - 1, 1) - 0.5) if len(drawn) > 4 else 0.08 * (k - 1)
                ax.errorbar(m, i + dy, xerr=2 * se, fmt="o", ms=3, color=f"C{base % 10}")
        paper_cases = list(
            hs.set(hs.baseline or sets[0])
            .studies.get(st, next(s.studies[st] for s in hs.sets.values() if st in s.studies))
            .cases.values()
        )
        fit = next(s.studies[st].fit for s in hs.sets.values() if st in s.studies)
        p_fit = required(next(c.paper_simulated for c in paper_cases if c.name == fit), f"{st}/{fit} paper.simulated")
        for k, c in enumerate(paper_cases):
            paper = required(c.paper_simulated, f"{st}/{c.name} paper.simulated")
            ax.axvline(paper / p_fit, color=f"C{k % 10}", ls="--", lw=0.9, label=f"{c.label} (paper)")
        ax.set_yticks(range(len(sets)), sets, fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel("decay time / fit case's (headline measure)", fontsize=8)
        ax.set_title(st, fontsize=9)
        # below the axes: inside it would hide the last rows' points (the ceramic sweep's)
        ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
        ax.tick_params(labelsize=7)
    fig.suptitle("What reproduces the paper: each set's trends against the paper's (dashed)", fontsize=9)
    fig.tight_layout()
    _save(fig, out)


def envelopes_plot(traces: dict, runs: pd.DataFrame, info: dict, thresholds: list[float], out: str | Path) -> None:
    """The two regimes of every case (one panel per study): the half-cycle peaks of each
    seed (dots, log scale), the two-regime fit of each seed (lines), the knee of each fit
    (crosses), the locked-bed knee mu g / omega^2 (dashed) and the thresholds (dotted).

    traces: {(study, case, seed): DataFrame with t, box_x}; runs: one row per run with the
    envelope's columns (knee_time, knee_amplitude, knee_reference_amplitude)."""
    from damper_analysis.results.envelope import fit_envelope

    studies = list(info)
    fig, axes = plt.subplots(1, len(studies), figsize=(5.2 * len(studies), 4), squeeze=False)
    for ax, study in zip(axes[0], studies):
        for k, case in enumerate(info[study]["cases"]):
            color = f"C{k % 10}"
            keys = sorted(s for (st, c, s) in traces if st == study and c == case)
            for j, seed in enumerate(keys):
                tab = traces[(study, case, seed)]
                t, x = tab["t"].to_numpy(), tab["box_x"].to_numpy()
                tp, ap = peaks(t, x)
                a0 = ap[0] if len(ap) else 1.0
                ax.semilogy(tp, ap / a0, ".", ms=2, color=color, alpha=0.5)
                fit = fit_envelope(t, x)
                if fit.converged:
                    grid = np.linspace(0, t[-1], 400)
                    ax.semilogy(
                        grid,
                        fit.amplitude(grid) / a0,
                        "-",
                        lw=0.7,
                        color=color,
                        label=info[study]["cases"][case]["label"] if j == 0 else None,
                    )
                    ax.semilogy(fit.knee_time, fit.knee_amplitude / a0, "x", color=color, ms=6)
            ref = runs[(runs["study"] == study) & (runs["case"] == case)]["knee_reference_amplitude"]
            a_init = runs[(runs["study"] == study) & (runs["case"] == case)]["initial_amplitude"]
            if len(ref) and math.isfinite(float(ref.mean())):
                ax.axhline(float(ref.mean()) / float(a_init.mean()), color=color, ls="--", lw=0.8)
        for q in thresholds:
            ax.axhline(q, color="0.5", ls=":", lw=0.7)
        ax.set_ylim(min(thresholds) / 3, 1.2)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("half-cycle peak / initial amplitude")
        ax.set_title(f"{info[study]['title']}", fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(
        "Two regimes: peaks (dots), two-regime fits (lines), knees (x); dashed: mu g / omega^2 of the locked bed; "
        "dotted: the thresholds",
        fontsize=9,
    )
    fig.tight_layout()
    _save(fig, out)


def forced_plot(summary: pd.DataFrame, out: str | Path) -> None:
    """c_eff, m_eff / m_fill and the loss factor versus Gamma (results/summary/forced.csv):
    one line per engine and frequency (marker per frequency), seed mean with std bars."""
    panels = [
        ("effective_damping", "c_eff (N s/m)"),
        ("effective_mass_ratio", "m_eff / m_fill"),
        ("loss_factor", "loss factor W / (2 pi U)"),
    ]
    markers = ["o", "s", "^", "D", "v"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    freqs = sorted(summary["frequency"].unique())
    for ax, (col, label) in zip(axes, panels):
        for engine, by_engine in summary.groupby("engine", sort=False):
            for k, f in enumerate(freqs):
                d = by_engine[by_engine["frequency"] == f].sort_values("gamma")
                ax.errorbar(
                    d["gamma"], d[f"{col}_mean"], yerr=d[f"{col}_std"], color=_color(str(engine)),
                    marker=markers[k % len(markers)], ms=4, lw=1, capsize=2, label=f"{engine}, {f:g} Hz",
                )  # fmt: skip
        ax.set_xscale("log")
        ax.set_xlabel("Gamma = A omega^2 / g")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].axhline(2 / 7, color="0.5", ls=":", lw=1)  # lone spheres rolling: 2m/7 each
    axes[0].legend(fontsize=7)
    fig.suptitle("Forced response of the fill (F_p = -m_eff X'' - c_eff X', whole cycles)")
    _save(fig, out)


def frequency_response_plot(summary: pd.DataFrame, reduction: pd.DataFrame, out: str | Path) -> None:
    """The force-driven box's steady amplitude versus frequency, with particles (filled
    markers) and without (open), per engine, seed mean with std bars
    (results/summary/forced_resonance.csv); the empty box's closed form (line, from the
    box columns of the reduction table) and the natural frequencies of the box alone and with its
    fill locked (dotted, results/summary/forced_amplitude_reduction.csv)."""
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for (engine, fill), d in summary.groupby(["engine", "fill"], sort=False):
        d = d.sort_values("frequency")
        with_fill = fill == "with"
        ax.errorbar(
            d["frequency"], 1e3 * d["amplitude_mean"], yerr=1e3 * d["amplitude_std"], color=_color(str(engine)),
            marker="o" if with_fill else "s", mfc=_color(str(engine)) if with_fill else "none", ms=5, lw=1,
            capsize=2, ls="-" if with_fill else "--", label=f"{engine}, {'with' if with_fill else 'without'} particles",
        )  # fmt: skip
    if not reduction.empty and "box_mass" in reduction:
        from damper_analysis.model.derived import steady_amplitude

        b = reduction.iloc[0]
        fs = np.linspace(summary["frequency"].min(), summary["frequency"].max(), 400)
        xs = [
            steady_amplitude(b["box_force"], b["box_stiffness"], b["box_mass"], b["box_damper"], 2 * np.pi * f)
            for f in fs
        ]
        ax.plot(fs, 1e3 * np.asarray(xs), color="0.3", lw=0.8, label="empty box, closed form")
    if not reduction.empty:
        r = reduction.iloc[0]
        for f, text in ((r["natural_frequency_box"], "box alone"), (r["natural_frequency_with_fill"], "fill locked")):
            ax.axvline(f, color="0.5", ls=":", lw=1)
            ax.text(f, ax.get_ylim()[1] * 0.97, f" {text}\n {f:.2f} Hz", fontsize=7, va="top", color="0.4")
        notes = ", ".join(f"{e}: {100 * v:.0f} %" for e, v in zip(reduction["engine"], reduction["reduction"]))
        ax.set_title(f"Frequency response with and without particles (peak reduction {notes})", fontsize=9)
    ax.set_xlabel("drive frequency (Hz)")
    ax.set_ylabel("steady amplitude X (mm)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    _save(fig, out)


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
                    amp, m.get(key) or [], ".", ms=3, alpha=0.6, color=_color(engine),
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
    _save(fig, out)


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
    _save(fig, out)


def measured_plot(run: pd.DataFrame, measured: pd.DataFrame, title: str, out: str | Path) -> None:
    """A run's box displacement with a measured rig trace over it, each with its peak envelope."""
    fig, ax = plt.subplots(figsize=(8, 4))
    for table, label, color in ((run, "simulation", "tab:blue"), (measured, "measured", "black")):
        t, x = table["t"].to_numpy(), table["box_x"].to_numpy()
        ax.plot(t, 1e3 * x, lw=0.8, color=color, alpha=0.7, label=label)
        tp, ap = peaks(t, x)
        ax.plot(tp, 1e3 * ap, "--", lw=1, color=color, label=f"{label}: peak envelope")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("box displacement (mm)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    _save(fig, out)
