"""The single-contact verification's figure: achieved against asked restitution."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import pandas as pd

from damper_analysis.studies.figures.common import engine_color, save

if TYPE_CHECKING:
    pass


def verification_plot(table: pd.DataFrame, engines: list[str], out: str | Path) -> None:
    """Single drop: achieved restitution against the scene's, per engine."""
    fig, ax = plt.subplots(figsize=(4, 3.5))
    lo, hi = table["target"].min() - 0.05, min(1.0, table["target"].max() + 0.05)
    ax.plot([lo, hi], [lo, hi], color="0.6", lw=1)
    for k, engine in enumerate(engines):
        sel = table[table["engine"] == engine]
        ax.plot(sel["target"] + (k - 1) * 0.004, sel["achieved"], "o", color=engine_color(engine), label=engine, ms=5)
    ax.set_xlabel("scene restitution")
    ax.set_ylabel("achieved restitution")
    ax.legend(fontsize=8)
    ax.set_title("Single drop on the floor", fontsize=9)
    save(fig, out)
