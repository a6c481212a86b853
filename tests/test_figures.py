"""The report's figures answer at a glance: nothing of the data is hidden behind a legend,
and each figure draws the values of its table (not only a file of some size)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import LineCollection

from damper_analysis.model.packaged import config_path
from damper_analysis.studies import tables
from damper_analysis.studies.figures import forced as forced_figures
from damper_analysis.studies.figures import paper as plots


def drawn_instead_of_saved(monkeypatch, module) -> list:
    """The figures `module`'s plot functions make, drawn, instead of written to a file."""
    figures = []

    def keep(fig, out):
        fig.canvas.draw()
        figures.append(fig)

    monkeypatch.setattr(module, "save", keep)
    return figures


@pytest.fixture
def captured(monkeypatch):
    return drawn_instead_of_saved(monkeypatch, plots)


def data_points_in(ax, box) -> list:
    """Display-space points of the axes' markers and error bars that fall inside `box`."""
    inside = []
    for line in ax.get_lines():
        xy = np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float)
        if len(xy):
            inside += [p for p in ax.transData.transform(xy) if box.contains(*p)]
    for coll in ax.collections:
        if isinstance(coll, LineCollection):
            for seg in coll.get_segments():
                inside += [p for p in ax.transData.transform(seg) if box.contains(*p)]
    return inside


def test_table2_legend_covers_no_point(captured):
    # The report's Table 2 figure had its legend over the resin points (the longest decay
    # times): every marker and error bar must lie outside the legend's box.
    studies = tables.merge_tables([config_path("studies", "paper.yaml")])
    info = {
        name: {
            "title": s.title,
            "cases": {
                c.name: {"label": c.label, "paper_simulated": c.paper_simulated, "paper_measured": c.paper_measured}
                for c in s.cases.values()
            },
        }
        for name, s in studies.items()
    }
    engines = ["reference", "liggghts", "yade"]
    rows = [
        {
            "study": name,
            "case": case,
            "engine": engine,
            "decay_time_mean": m,
            "decay_time_min": 0.9 * m,
            "decay_time_max": 1.1 * m,
        }
        for name, s in info.items()
        for case, c in s["cases"].items()
        for k, engine in enumerate(engines)
        for m in [c["paper_simulated"] * (1.0 + 0.15 * k)]  # above the paper's, as the engines' resin was
    ]
    plots.table2_plot(pd.DataFrame(rows), info, engines, "unused.png")
    (fig,) = captured
    (ax,) = fig.axes
    legend = ax.get_legend()
    assert legend is not None
    assert data_points_in(ax, legend.get_window_extent()) == []


# ----------------------------------------------------------------- the forced study's figures
@pytest.fixture
def drawn(monkeypatch):
    return drawn_instead_of_saved(monkeypatch, forced_figures)


def _forced_summary() -> pd.DataFrame:
    rows = []
    for k, engine in enumerate(("reference", "liggghts")):
        for f in (25.0, 40.0):
            for g in (0.1, 0.5, 2.0):
                row = {"engine": engine, "frequency": f, "gamma": g}
                for j, col in enumerate(("effective_damping", "effective_mass_ratio", "loss_factor")):
                    row[f"{col}_mean"] = (j + 1) * g + 0.01 * f + 0.001 * k  # every point its own value
                    row[f"{col}_std"] = 0.1 * g
                rows.append(row)
    return pd.DataFrame(rows)


def test_forced_figure_draws_each_engine_and_frequency_at_its_values(drawn):
    summary = _forced_summary()
    forced_figures.forced_plot(summary, "unused.png")
    (fig,) = drawn
    axes = fig.axes
    assert len(axes) == 3
    for ax, col in zip(axes, ("effective_damping", "effective_mass_ratio", "loss_factor")):
        assert ax.get_xscale() == "log"
        for (engine, f), d in summary.groupby(["engine", "frequency"]):
            d = d.sort_values("gamma")
            lines = [ln for ln in ax.get_lines() if np.array_equal(ln.get_xdata(), d["gamma"].to_numpy())]
            ys = [np.asarray(ln.get_ydata(), dtype=float) for ln in lines]
            assert any(np.allclose(y, d[f"{col}_mean"].to_numpy(), rtol=0, atol=1e-12) for y in ys), (col, engine, f)
    # lone spheres rolling: the middle panel's 2/7 reference line
    assert any(np.allclose(ln.get_ydata(), 2 / 7) for ln in axes[1].get_lines())
    labels = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert labels == ["reference, 25 Hz", "reference, 40 Hz", "liggghts, 25 Hz", "liggghts, 40 Hz"]


def test_frequency_response_figure_draws_both_fills_the_closed_form_and_the_peaks(drawn):
    from damper_analysis.model.derived import steady_amplitude

    box = {"box_force": 0.06, "box_stiffness": 400.0, "box_mass": 0.1, "box_damper": 0.06}
    freqs = np.array([9.0, 10.0, 11.0])
    rows = [
        {"engine": e, "fill": fill, "frequency": f, "amplitude_mean": 1e-3 * (1 + i + 0.1 * j), "amplitude_std": 1e-5}
        for i, e in enumerate(("reference", "yade"))
        for j, fill in enumerate(("with", "without"))
        for f in freqs
    ]
    summary = pd.DataFrame(rows)
    reduction = pd.DataFrame(
        [
            {"engine": e, "reduction": r, "natural_frequency_box": 10.07, "natural_frequency_with_fill": 9.5, **box}
            for e, r in (("reference", 0.42), ("yade", 0.40))
        ]
    )
    forced_figures.frequency_response_plot(summary, reduction, "unused.png")
    (fig,) = drawn
    (ax,) = fig.axes
    # every engine and fill at its amplitudes in mm
    for (_, _), d in summary.groupby(["engine", "fill"]):
        want = 1e3 * d.sort_values("frequency")["amplitude_mean"].to_numpy()
        assert any(np.allclose(np.asarray(ln.get_ydata(), dtype=float), want) for ln in ax.get_lines())
    # the empty box's closed form over the frequencies, in mm
    (closed,) = [ln for ln in ax.get_lines() if ln.get_label() == "empty box, closed form"]
    x, y = np.asarray(closed.get_xdata()), np.asarray(closed.get_ydata())
    assert x[0] == freqs[0] and x[-1] == freqs[-1]
    expected = 1e3 * steady_amplitude(0.06, 400.0, 0.1, 0.06, 2 * np.pi * x[-1])
    assert y[-1] == pytest.approx(expected, rel=1e-12)
    # the two natural frequencies marked, the peak reductions in the title
    verticals = {float(ln.get_xdata()[0]) for ln in ax.get_lines() if len(set(ln.get_xdata())) == 1}
    assert {10.07, 9.5} <= verticals
    assert "reference: 42 %" in ax.get_title() and "yade: 40 %" in ax.get_title()
