"""The accuracy study's figures: what each setting's error costs (the ensemble), and where
the runs of one bed part (the deterministic comparison). Matplotlib, PNG; the tables are
studies/accuracy_pooled.py's and studies/accuracy_deterministic.py's."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from damper_analysis.studies.accuracy_pooled import MEASURES
from damper_analysis.studies.figures.common import engine_color, save

FLOOR = 1e-3  # % : |errors| below are drawn at it (a log axis has no zero)
TARGET_STYLE: dict = {"color": "0.25", "ls": ":", "lw": 1.0}
SHORT = {"e_diss_3periods": "energy in 3 periods", "decay_time": "decay time", "fit_decay_time": "fit's decay time"}


def _label_of(labels: Mapping[str, str], study: str, case: str) -> str:
    return labels.get(f"{study}/{case}", case)


def accuracy_figure(
    settings: pd.DataFrame,
    recs: pd.DataFrame,
    out: str | Path,
    *,
    measures: Sequence[str],
    labels: Mapping[str, str],
    targets: Sequence[float],
    paper_case: tuple[str, str] | None = None,
    default_case: tuple[str, str] | None = None,
    unmeasured: Sequence[str] = (),
) -> None:
    """The accuracy each setting is shown to hold against its CPU per run, log axes, one
    panel per engine (rows) and measure (columns). A setting's marker is its bound (the
    larger end, in magnitude, of its error's 90 % interval: below a target line it holds
    that target), labelled with the setting; a thin line joins it to its estimate's
    magnitude (a dash). The targets dotted, the noise floor (one run's seed spread) dashed,
    the Pareto front a step line, the cheapest setting that holds each target starred, the
    paper's dt ringed and the default boxed; the panel's title names the setting per target
    and its cost. Above the panels, one line per engine answers the tightest target: the
    setting that holds it on each measure and its CPU per run (the figure is read at a
    report's width, so the answer does not hide in the panels' small print), and a line
    for each of the `unmeasured` engines without runs here."""
    engines = list(dict.fromkeys(settings["engine"]))
    if not measures:  # the config judges none of this figure's measures: say so
        fig, ax = plt.subplots(figsize=(5.6, 2.0))
        ax.text(0.5, 0.5, "no measure of this figure in accuracy.measures", ha="center", transform=ax.transAxes)
        ax.set_axis_off()
        save(fig, out)
        return
    fig, axes = plt.subplots(
        len(engines), len(measures), figsize=(5.6 * len(measures), 4.6 * len(engines)), squeeze=False
    )
    for i, engine in enumerate(engines):
        for j, m in enumerate(measures):
            ax = axes[i][j]
            g = settings[(settings["engine"] == engine) & (settings["measure"] == m)]
            if not len(g[~g["converged"]]):
                ax.text(0.5, 0.5, f"{engine}: no runs of {m}", ha="center", transform=ax.transAxes)
                ax.set_axis_off()
                continue
            r = recs[(recs["engine"] == engine) & (recs["measure"] == m)]
            lines = _panel(ax, g, r, engine, labels, targets, paper_case, default_case)
            ax.set_title(f"{engine}: {MEASURES.get(m, m)}\n" + "\n".join(lines), fontsize=9, loc="left")
            if i == len(engines) - 1:
                ax.set_xlabel("CPU time per run (s)")
            if j == 0:
                ax.set_ylabel("error shown to hold (%): |90 % CI| bound")
    handles = [
        plt.Line2D([], [], ls="", marker="*", ms=12, color="gold", mec="k", label="cheapest that holds the target"),
        plt.Line2D([], [], ls="", marker="o", ms=5, color="0.3", label="bound (90 % regression t-CI)"),
        plt.Line2D([], [], ls="", marker="_", ms=8, color="0.3", label="|estimate|"),
        plt.Line2D([], [], ls="", marker="o", ms=12, mfc="none", mec="k", label="paper: dt = 1e-6 s"),
        plt.Line2D([], [], ls="", marker="s", ms=12, mfc="none", mec="tab:red", label="default setting"),
        plt.Line2D([], [], ls="--", color="0.4", label="noise floor: one run's seed spread"),
        plt.Line2D([], [], ls="-", color="0.4", label="Pareto front"),
        plt.Line2D([], [], color="0.25", ls=":", lw=1.0, label="targets"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, frameon=False)
    head = headline(recs, engines, measures, labels, min(targets))
    head += [f"{min(targets):.0%} on {e}:  not measured (no ensemble runs)" for e in unmeasured if e not in engines]
    fig.suptitle(
        "The cheapest setting that holds the tightest target (error against the engine's converged setting):\n"
        + "\n".join(head),
        fontsize=12,
        x=0.01,
        y=1.0,
        ha="left",
        va="top",
        linespacing=1.5,
    )
    fig.tight_layout(rect=(0, 0.06 / len(engines), 1, 1))  # tight_layout leaves the suptitle its room
    save(fig, out)


def headline(
    recs: pd.DataFrame, engines: Sequence[str], measures: Sequence[str], labels: Mapping[str, str], target: float
) -> list[str]:
    """Per engine one line: for each measure the cheapest setting that holds `target`
    (resolved) and its CPU per run, or that none cheaper than the converged one does and
    which is within it by estimate."""
    lines: list[str] = []
    if not len(recs) or "setting" not in recs:
        return lines
    for engine in engines:
        cells = []
        for m in measures:
            r = recs[(recs["engine"] == engine) & (recs["measure"] == m) & (recs["target"] == target)]
            name = SHORT.get(m, MEASURES.get(m, m))
            if not len(r) or not isinstance(r["setting"].iloc[0], str):
                cells.append(f"{name}: none")
                continue
            x = r.iloc[0]
            setting = _label_of(labels, *str(x["setting"]).split("/"))
            if x.get("converged"):
                cells.append(f"{name}: only the converged {setting} at {x['seconds']:.2g} s/run")
            elif x["resolved"]:
                cells.append(f"{name}: {setting} at {x['seconds']:.2g} s/run")
            else:
                cells.append(f"{name}: {setting} at {x['seconds']:.2g} s/run, NOT resolved")
        lines.append(f"{target:.0%} on {engine}:  " + "   |   ".join(cells))
    return lines


def _panel(
    ax: Axes,
    g: pd.DataFrame,
    recs: pd.DataFrame,
    engine: str,
    labels: Mapping[str, str],
    targets: Sequence[float],
    paper_case: tuple[str, str] | None,
    default_case: tuple[str, str] | None,
) -> list[str]:
    """One engine and measure (see accuracy_figure); returns the title's lines per target."""
    c = engine_color(engine)
    conv = g[g["converged"]]
    g = g[~g["converged"]]
    x = g["seconds"].to_numpy(float)
    bound = np.maximum(100 * g["bound"].to_numpy(float), FLOOR)
    est = np.maximum(100 * g["error"].abs().to_numpy(float), FLOOR)
    ax.vlines(x, est, bound, color=c, lw=0.8, alpha=0.7)
    ax.plot(x, est, ls="", marker="_", ms=8, color=c)
    ax.plot(x, bound, ls="", marker="o", ms=5, color=c, zorder=3)
    records = g.to_dict("records")
    below, previous = False, None
    for i in np.argsort(x):  # neighbours closer than 25 % in cost: their labels alternate above and below
        below = (not below) if previous is not None and x[i] < 1.25 * x[previous] else False
        previous = i
        r = records[i]
        ax.annotate(
            _label_of(labels, str(r["study"]), str(r["case"])),
            (x[i], bound[i]),
            xytext=(4, -10 if below else 3),
            textcoords="offset points",
            fontsize=7.5,
            color="0.15",
            zorder=4,
        )
    fr = g[g["on_front"]].sort_values("seconds")
    if len(fr):
        ax.step(fr["seconds"], np.maximum(100 * fr["bound"], FLOOR), where="post", color=c, lw=1, alpha=0.6)
    floor = float(g["noise_floor"].iloc[0])
    if math.isfinite(floor):
        ax.axhline(100 * floor, color=c, ls="--", lw=0.9, alpha=0.8)
    for t in targets:
        ax.axhline(100 * t, **TARGET_STYLE)
        ax.text(1.0, 100 * t, f" {t:.0%}", transform=ax.get_yaxis_transform(), va="center", fontsize=7)
    for key, marker, edge in ((paper_case, "o", "k"), (default_case, "s", "tab:red")):
        if key is None:
            continue
        sel = g[(g["study"] == key[0]) & (g["case"] == key[1])]
        if len(sel):
            ax.plot(
                sel["seconds"],
                np.maximum(100 * sel["bound"], FLOOR),
                ls="",
                marker=marker,
                ms=12,
                mfc="none",
                mec=edge,
                mew=1.3,
            )
    lines = []
    starred: dict[tuple[float, float], list[str]] = {}
    for r in recs.sort_values("target").to_dict("records"):
        if not isinstance(r["setting"], str):
            lines.append(f"holds {r['target']:.0%}: none")
            continue
        study, case = r["setting"].split("/")
        name = _label_of(labels, study, case)
        if len(conv) and (study, case) == (conv["study"].iloc[0], conv["case"].iloc[0]):
            lines.append(f"holds {r['target']:.0%}: only the converged {name} ({r['seconds']:.3g} s/run)")
            continue
        sel = g[(g["study"] == study) & (g["case"] == case)]
        if len(sel):
            ax.plot(
                sel["seconds"],
                np.maximum(100 * sel["bound"], FLOOR),
                ls="",
                marker="*",
                ms=14,
                mec="k",
                mfc="gold" if r["resolved"] else "none",
                zorder=5,
            )
            starred.setdefault(
                (float(sel["seconds"].iloc[0]), float(max(FLOOR, 100 * sel["bound"].iloc[0]))), []
            ).append(f"{r['target']:.0%}")
        mark = "resolved" if r["resolved"] else "NOT resolved (estimate within)"
        lines.append(f"holds {r['target']:.0%}: {name}, {r['seconds']:.3g} s/run, {mark}")
    for (sx, sy), held in starred.items():  # the stars say which targets they hold
        ax.annotate(
            " ".join(sorted(held, key=lambda v: float(v[:-1]))),
            (sx, sy),
            xytext=(-7, 6),
            textcoords="offset points",
            ha="right",
            fontsize=8,
            fontweight="bold",
            zorder=6,
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    low = min(float(np.nanmin(est)), 100 * min(targets), floor * 100 if math.isfinite(floor) else math.inf)
    ax.set_ylim(max(FLOOR, low / 3), max(100 * max(targets) * 4, float(np.nanmax(bound)) * 2))
    ax.xaxis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 3.0, 5.0)))
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.tick_params(labelsize=7)
    return lines


def deterministic_figure(
    tables: Mapping[str, pd.DataFrame],
    curves: Mapping[str, Mapping[str, tuple]],
    summaries: Mapping[str, dict],
    out: str | Path,
    *,
    labels: Mapping[str, str],
) -> None:
    """Per engine (columns), one bed: top, each setting's box difference from the finest
    step against time (log-log), the parting criterion dashed and the step horizon
    dotted; bottom, the box error at each tabulated time against the step fraction (the
    stiff steps joined, softened settings hollow) with the order fitted at the earliest."""
    engines = list(tables)
    fig, axes = plt.subplots(2, len(engines), figsize=(5.0 * len(engines), 8.2), squeeze=False)
    for j, engine in enumerate(engines):
        table, summ = tables[engine], summaries[engine]
        ax = axes[0][j]
        cmap = plt.get_cmap("viridis")
        stiff = table[(table["stiffness_scale"] == 1.0) & (table["variant"] == "") & (~table["finest"])]
        fmax = float(stiff["fraction"].max()) if len(stiff) else 1.0
        for name, (t, box) in curves[engine].items():
            r = table[table["setting"] == name].iloc[0]
            soft = r["stiffness_scale"] != 1.0
            color = (
                "tab:red"
                if soft
                else cmap(
                    0.9
                    * math.log(r["fraction"] / summ["finest_fraction"])
                    / max(math.log(fmax / summ["finest_fraction"]), 1e-9)
                )
            )
            ok = (t > 0) & (box > 0)
            ax.plot(
                t[ok],
                box[ok],
                color=color,
                lw=1.0,
                ls="--" if soft else "-",
                label=_label_of(labels, *name.split("/")) if "/" in name else name,
            )
        ax.axhline(summ["parting"], color="k", ls="--", lw=0.8)
        ax.text(
            ax.get_xlim()[0] if False else 1.1e-4,
            summ["parting"] * 1.2,
            f"runs part: {summ['parting']:g} A0",
            fontsize=7,
        )
        if summ["horizon"] > 0:
            ax.axvline(summ["horizon"], color="0.3", ls=":", lw=1.0)
            ax.text(
                summ["horizon"],
                1e-11,
                f" step horizon {1e3 * summ['horizon']:.2g} ms",
                fontsize=7,
                rotation=90,
                va="bottom",
            )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(1e-12, 1e-1)
        ax.set_xlabel("time after release (s)")
        ax.set_ylabel("max |x - x_finest| / A0 so far")
        ax.set_title(f"{engine}: one bed, every setting vs step {summ['finest_fraction']:g}", fontsize=9, loc="left")
        ax.legend(fontsize=6, ncol=2, loc="lower right")
        ax = axes[1][j]
        times = sorted(summ["orders"], key=float)
        for k, when in enumerate(times):
            col = f"box_error@{when}"
            s = stiff.sort_values("fraction")
            color = plt.get_cmap("plasma")(0.8 * k / max(len(times) - 1, 1))
            ax.plot(s["fraction"], s[col], "o-", color=color, ms=4, label=f"t = {1e3 * float(when):g} ms")
            soft = table[(table["stiffness_scale"] != 1.0) & (table["variant"] == "")]
            ax.plot(soft["fraction"], soft[col], "s", mfc="none", mec=color, ms=6)
            o = summ["orders"][when].get("box")
            if o and k == 0:
                f = np.geomspace(s["fraction"].min(), s["fraction"].max(), 50)
                ax.plot(f, o["a"] * (f ** o["p"] - summ["finest_fraction"] ** o["p"]), color=color, lw=0.8, ls=":")
                ax.text(
                    0.03,
                    0.95,
                    f"order at {1e3 * float(when):g} ms: p = {o['interval']}",
                    transform=ax.transAxes,
                    fontsize=7,
                    va="top",
                )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("step / critical step (squares: softened E)")
        ax.set_ylabel("box error / A0")
        ax.legend(fontsize=7, loc="lower right")
    fig.suptitle(
        "Deterministic error: the same bed at every setting; the difference grows by chaos until the runs "
        "part, whatever the step",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    save(fig, out)
