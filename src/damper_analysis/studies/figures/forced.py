"""The forced study's figures (studies/forced.py): c_eff, m_eff / m_fill and the loss
factor against Gamma, and the frequency response with and without the fill."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from damper_analysis.studies.figures.common import engine_color, save

if TYPE_CHECKING:
    pass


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
                    d["gamma"], d[f"{col}_mean"], yerr=d[f"{col}_std"], color=engine_color(str(engine)),
                    marker=markers[k % len(markers)], ms=4, lw=1, capsize=2, label=f"{engine}, {f:g} Hz",
                )  # fmt: skip
        ax.set_xscale("log")
        ax.set_xlabel("Gamma = A omega^2 / g")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[1].axhline(2 / 7, color="0.5", ls=":", lw=1)  # lone spheres rolling: 2m/7 each
    axes[0].legend(fontsize=7)
    fig.suptitle("Forced response of the fill (F_p = -m_eff X'' - c_eff X', whole cycles)")
    save(fig, out)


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
            d["frequency"], 1e3 * d["amplitude_mean"], yerr=1e3 * d["amplitude_std"], color=engine_color(str(engine)),
            marker="o" if with_fill else "s", mfc=engine_color(str(engine)) if with_fill else "none", ms=5, lw=1,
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
    save(fig, out)
