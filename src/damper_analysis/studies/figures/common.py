"""What every study's figures share: the backend (Agg, PNG files), each engine's colour,
the paper's styles, saving, and the peak envelope drawn over a decay."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from damper_analysis.results.metrics import peaks

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PAPER_SIM, PAPER_MEAS = "black", "0.55"


def engine_color(engine: str) -> str:
    """Each registered engine its Tableau colour, in engines.ENGINES order (reference
    blue, LIGGGHTS orange, YADE green); any other purple."""
    from matplotlib.colors import TABLEAU_COLORS

    from damper_analysis.engines import ENGINES

    names = list(ENGINES)
    return list(TABLEAU_COLORS)[names.index(engine)] if engine in names else "tab:purple"


def save(fig: Figure, out: str | Path) -> None:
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
