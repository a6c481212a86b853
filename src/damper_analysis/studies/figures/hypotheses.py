"""The hypothesis study's figures (studies/hypotheses): each set's scores, and the two
regimes of the baseline set's envelopes."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from damper_analysis.model.scene import required
from damper_analysis.results.metrics import peaks
from damper_analysis.studies.figures.common import save

if TYPE_CHECKING:
    from damper_analysis.studies.hypotheses import HypothesisStudy


def hypotheses_plot(hs: HypothesisStudy, scores: pd.DataFrame, runs: pd.DataFrame, out: str | Path) -> None:
    """What reproduces the paper: a sets x studies map of Kendall tau (headline measure of
    each set, reference engine; the number is p(paper's order) over seed resamples), and
    per study each set's decay times relative to its fit case (mean and 2 standard errors
    over seeds) against the paper's (dashed)."""
    from damper_analysis.studies.hypotheses import MEASURES
    from damper_analysis.studies.hypotheses.scores import seed_table

    sets = list(hs.sets)
    studies = list(dict.fromkeys(study_name for s in hs.sets.values() for study_name in s.studies))
    fig, axes = plt.subplots(1, 1 + len(studies), figsize=(4 + 4.2 * len(studies), 0.38 * len(sets) + 3.2))
    ax = axes[0]
    grid = np.full((len(sets), len(studies)), np.nan)
    for i, name in enumerate(sets):
        for j, study_name in enumerate(studies):
            r = scores[
                (scores["set"] == name)
                & (scores["study"] == study_name)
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
        study_name: list(
            next(
                s.studies[study_name] for s in hs.sets.values() if study_name in s.studies and s.studies[study_name].fit
            ).cases
        )
        for study_name in studies
    }
    for ax, study_name in zip(axes[1:], studies):
        for i, name in enumerate(sets):
            s = hs.set(name)
            if study_name not in s.studies:
                continue
            study = s.studies[study_name]
            col = MEASURES[s.measure]
            g = runs[(runs["set"] == name) & (runs["study"] == study_name) & (runs["engine"] == hs.engine)]
            if g.empty or study.fit not in set(g["case"]):
                continue
            t = seed_table(g, col)
            ref = t.loc[study.fit].mean()
            drawn = [c for c in study.cases if c in t.index]
            for k, case in enumerate(drawn):
                v = t.loc[case].to_numpy(dtype=float) / ref
                m, se = np.nanmean(v), np.nanstd(v, ddof=1) / math.sqrt(max(np.isfinite(v).sum(), 1))
                # a case of a sweep (ceramic_e50_mu10) in its template case's colour
                base = next(
                    (j for j, c in enumerate(paper_names[study_name]) if case == c or case.startswith(c + "_")), k
                )
                dy = 0.6 * (k / max(len(drawn) - 1, 1) - 0.5) if len(drawn) > 4 else 0.08 * (k - 1)
                ax.errorbar(m, i + dy, xerr=2 * se, fmt="o", ms=3, color=f"C{base % 10}")
        paper_cases = list(
            hs.set(hs.baseline or sets[0])
            .studies.get(study_name, next(s.studies[study_name] for s in hs.sets.values() if study_name in s.studies))
            .cases.values()
        )
        fit = next(s.studies[study_name].fit for s in hs.sets.values() if study_name in s.studies)
        p_fit = required(
            next(c.paper_simulated for c in paper_cases if c.name == fit), f"{study_name}/{fit} paper.simulated"
        )
        for k, c in enumerate(paper_cases):
            paper = required(c.paper_simulated, f"{study_name}/{c.name} paper.simulated")
            ax.axvline(paper / p_fit, color=f"C{k % 10}", ls="--", lw=0.9, label=f"{c.label} (paper)")
        ax.set_yticks(range(len(sets)), sets, fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel("decay time / fit case's (headline measure)", fontsize=8)
        ax.set_title(study_name, fontsize=9)
        # below the axes: inside it would hide the last rows' points (the ceramic sweep's)
        ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
        ax.tick_params(labelsize=7)
    fig.suptitle("What reproduces the paper: each set's trends against the paper's (dashed)", fontsize=9)
    fig.tight_layout()
    save(fig, out)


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
            keys = sorted(s for (study_name, c, s) in traces if study_name == study and c == case)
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
    save(fig, out)
