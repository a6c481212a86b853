"""The report's figures answer at a glance: nothing of the data is hidden behind a legend."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import LineCollection

from damper_analysis.model.packaged import config_path
from damper_analysis.studies import tables
from damper_analysis.studies.figures import paper as plots


@pytest.fixture
def captured(monkeypatch):
    """The figure a plot function made, drawn, instead of written to a file."""
    figures = []

    def keep(fig, out):
        fig.canvas.draw()
        figures.append(fig)

    monkeypatch.setattr(plots, "save", keep)
    return figures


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
