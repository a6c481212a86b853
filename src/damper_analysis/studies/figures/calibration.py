"""Figures of a joint calibration (studies/joint_calibration.py): the posterior as a corner
plot (the `corner` package, Foreman-Mackey 2016) and each target's posterior predictive
interval beside its observed value."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from damper_analysis.studies.figures.common import plt, save


def corner_figure(
    draws: np.ndarray,
    names: Sequence[str],
    path: str | Path,
    *,
    bounds: Sequence[tuple[float, float]] | None = None,
    truths: Sequence[float] | None = None,
    title: str = "",
    level: float = 0.9,
) -> Path:
    """The posterior's one- and two-dimensional marginals, the central `level` interval
    dashed on each histogram, the axes spanning the prior bounds (so a flat marginal reads as
    'the targets say nothing of it'), and `truths` (a recovery test) as lines."""
    import corner

    q = [(1 - level) / 2, 0.5, (1 + level) / 2]
    draws = np.asarray(draws)
    if draws.shape[1] == 1:  # one unknown: its histogram (corner's truth lines need two)
        fig, ax = plt.subplots(figsize=(4.2, 3.2))
        ax.hist(draws[:, 0], bins=40, range=bounds[0] if bounds else None, color="0.35", histtype="step")
        for v in np.quantile(draws[:, 0], q):
            ax.axvline(v, color="0.35", ls="--", lw=1)
        if truths is not None:
            ax.axvline(truths[0], color="#4682b4", lw=2)
        ax.set_xlabel(names[0])
        ax.set_yticks([])
        truth = ", truth solid" if truths is not None else ""
        ax.set_title(f"{title or names[0]}\n{100 * level:g} % credible interval dashed{truth}", fontsize=9)
        save(fig, path)
        return Path(path)
    fig = corner.corner(
        draws,
        labels=[n.replace("container.damper", "C") for n in names],
        range=list(bounds) if bounds else None,
        quantiles=q,
        show_titles=True,
        title_fmt=".3g",
        truths=list(truths) if truths is not None else None,
        plot_datapoints=False,
        fill_contours=True,
        levels=(0.5, 0.9),
        label_kwargs={"fontsize": 9},
        title_kwargs={"fontsize": 8},
    )
    if title:
        fig.suptitle(title, fontsize=10, y=1.02)
    save(fig, path)
    return Path(path)


def predictive_figure(panels: dict[str, list[dict]], path: str | Path, *, unit: str = "s", title: str = "") -> Path:
    """Per panel (e.g. a column of Table 2), per target: its posterior predictive interval
    (bar, median dot) and its observed value (cross); leave-one-out intervals beside them in
    another colour when the rows carry them (`loo_low`, `loo_high`)."""
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 0.42 * max(map(len, panels.values())) + 1.6))
    axes = np.atleast_1d(axes)
    for ax, (name, rows) in zip(axes, panels.items()):
        ys = np.arange(len(rows))[::-1]
        for y, r in zip(ys, rows):
            ax.plot([r["low"], r["high"]], [y + 0.12] * 2, color="C0", lw=3, solid_capstyle="butt")
            ax.plot(r["median"], y + 0.12, "o", color="C0", ms=4)
            if r.get("loo_low") is not None and math.isfinite(r["loo_low"]):
                ax.plot([r["loo_low"], r["loo_high"]], [y - 0.12] * 2, color="C1", lw=3, solid_capstyle="butt")
            if r.get("observed") is not None and math.isfinite(r["observed"]):
                ax.plot(r["observed"], y, "kx", ms=7, mew=2)
        ax.set_yticks(
            ys, [r["target"] + (" (predicted)" if r.get("role") == "predicted" else "") for r in rows], fontsize=8
        )
        ax.set_xlabel(f"value ({unit})")
        ax.set_title(name, fontsize=10)
        ax.grid(axis="x", alpha=0.3)
    handles = [
        plt.Line2D([], [], color="C0", lw=3, label="posterior predictive (all fitted)"),
        plt.Line2D([], [], color="C1", lw=3, label="leave-one-out predictive"),
        plt.Line2D([], [], color="k", marker="x", lw=0, mew=2, label="observed"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, bbox_to_anchor=(0.5, -0.02))
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    save(fig, path)
    return Path(path)
