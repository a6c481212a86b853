"""The accuracy study's figure: error against cost of every numerical setting."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, cast

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
import pandas as pd

from damper_analysis.studies.figures.common import engine_color, save

if TYPE_CHECKING:
    pass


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
            c = engine_color(cast(str, engine))  # groupby keys are typed as any scalar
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
    save(fig, out)
