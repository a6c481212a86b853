"""A run's decay beside a rig's measured trace (damper metrics --measured --plot)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import pandas as pd

from damper_analysis.results.metrics import peaks
from damper_analysis.studies.figures.common import save

if TYPE_CHECKING:
    pass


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
    save(fig, out)
