"""The ensemble half of the accuracy study: each measure's error at every setting from all
runs of an engine (the pooled regression of results/regression.py), the accuracy each
setting is shown to hold, and the cheapest setting per target.

Per engine and measure the runs (setting x packing seed) are fitted by

    y / m0 = seed level + a (f^p - f0^p) + b_s

(f the step as a fraction of the critical step, s the stiffness scale, p the order of the
step's error from the deterministic comparison), so the error of every setting, a (f^p -
f0^p) + b_s against the converged one, is estimated from every run. A setting *holds* a
target T (a relative error) when that error is shown inside +-T: its 90 % interval lies
inside (the two one-sided tests at 5 %, as the engines' agreement is judged,
studies/crosscheck.py); it *exceeds* T when its 95 % interval lies wholly beyond T;
otherwise it is *unresolved* at T on these seeds (statistics.equivalence). `bound` is the
accuracy a setting is shown to hold, the larger end of its 90 % interval in magnitude, and
a setting is on the Pareto front when its bound is below that of every cheaper setting
(studies/accuracy.py `pareto_front`). Beside the pooled interval each setting keeps its
own, from its seeds alone (paired seed by seed with the converged setting), which the
pooled model must not contradict; the lack-of-fit F-test says whether it does at all.

The recommendation per engine, measure and target: the cheapest setting that holds T,
resolved; if none does, the cheapest whose estimate lies within T, marked not resolved,
with the seeds per setting that would resolve it (the interval's half-width scales as
1/sqrt(seeds) for this design). Its CPU time per run, and the price of each target: its
CPU per run over the next looser target's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from damper_analysis.results.regression import ORDER_BOUNDS, PooledFit, pooled_fit
from damper_analysis.results.statistics import (
    Interval,
    equivalence,
    paired_interval,
    seeds_for_half_width,
    t_quantile,
)
from damper_analysis.studies.accuracy import pareto_front
from damper_analysis.studies.tables import Study

# The measures whose error is judged, with what a reader calls them.
MEASURES = {
    "e_diss_3periods": "energy dissipated in 3 periods",
    "decay_time": "decay time (5 % crossing)",
    "fit_decay_time": "decay time (two-regime fit)",
    "active_rate": "envelope rate, active phase",
    "tail_rate": "envelope rate, tail",
}
FALLBACK_ORDER = 1.0  # the step's order where neither the comparison nor the runs give it
NARROW, WIDE = 0.90, 0.95  # the TOST's interval (alpha 5 %) and the reported one


def settings_of(studies: Mapping[str, Study]) -> dict[str, dict[str, float]]:
    """{study/case: {fraction, stiffness_scale}} of every accuracy case: its step as a
    fraction of its own critical step (eq. 8; the paper's dt = 1e-6 s is one too), and its
    contact softening (1: stiff)."""
    from damper_analysis.model.derived import stable_derived
    from damper_analysis.model.softening import KEY as SOFTENING
    from damper_analysis.studies.tables import case_overrides, case_scene, compose

    out = {}
    for sname, study in studies.items():
        for cname, case in study.cases.items():
            overrides = case_overrides(case, 1)
            d = stable_derived(case_scene(study.base, overrides))
            out[f"{sname}/{cname}"] = {
                "fraction": d.timestep / d.critical_step,
                "stiffness_scale": float(compose(overrides).get(SOFTENING, 1.0)),
            }
    return out


def _fit_runs(runs: pd.DataFrame, measure: str) -> pd.DataFrame:
    """The runs with a finite value of the measure."""
    return runs[np.isfinite(runs[measure].to_numpy(float))]


def pooled_errors(
    runs: pd.DataFrame,
    measure: str,
    converged: tuple[str, str],
    order: float | None,
    targets: Sequence[float],
) -> tuple[pd.DataFrame, PooledFit | None]:
    """One engine's settings for one measure: the pooled error with its intervals, each
    target's verdict, the bound, the setting's own paired interval, its CPU per run.

    `runs`: one row per run with study, case, seed, fraction, stiffness_scale, seconds
    (CPU per run) and the measure; a setting's CPU per run is its runs' median."""
    ok = _fit_runs(runs, measure)
    conv = ok[(ok["study"] == converged[0]) & (ok["case"] == converged[1])]
    if len(conv) < 2 or ok["seed"].nunique() < 2:
        return pd.DataFrame(), None
    f0 = float(conv["fraction"].iloc[0])
    args = (
        ok[measure].to_numpy(float),
        ok["fraction"].to_numpy(float),
        ok["stiffness_scale"].to_numpy(float),
        ok["seed"].to_numpy(),
    )
    fit = pooled_fit(*args, converged=f0, order=order)
    if order is None and min(abs(fit.order - b) for b in ORDER_BOUNDS) < 1e-3 * fit.order:
        # The order fitted to the ensemble ran to a bound: the runs do not identify it (the
        # step's error is below their noise), and at p = 8 the model would call every step
        # below the converged one's exact. Take first order, an explicit scheme's with the
        # contacts' onset inside a step (the comparison measures 0.5-0.83 on the reference,
        # docs/results/accuracy/README.md).
        fit = pooled_fit(*args, converged=f0, order=FALLBACK_ORDER)
    conv_by_seed = conv.set_index("seed")[measure]
    rows = []
    for (study, case), g in runs.groupby(["study", "case"], sort=False):
        f, s = float(g["fraction"].iloc[0]), float(g["stiffness_scale"].iloc[0])
        finite = _fit_runs(g, measure)
        wide, narrow = fit.error(f, s, WIDE), fit.error(f, s, NARROW)
        row = {
            "study": study,
            "case": case,
            "measure": measure,
            "fraction": f,
            "stiffness_scale": s,
            "converged": (study, case) == tuple(converged),
            "runs": len(g),
            "censored": len(g) - len(finite),
            # the median: the first runs of a fresh checkout also compile the solver's kernels
            "seconds": float(g["seconds"].median()),
            "error": wide.estimate,
            "low": wide.low,
            "high": wide.high,
            "low90": narrow.low,
            "high90": narrow.high,
            "interval": wide.format(digits=2, unit="%", scale=100),
            "interval_kind": f"{WIDE:.0%} {wide.kind}".replace("%", " %"),  # low, high: that interval
            "n": wide.n,  # the runs the regression fitted
            "bound": max(abs(narrow.low), abs(narrow.high)),
        }
        own = finite.set_index("seed")[measure]
        common = own.index.intersection(conv_by_seed.index)
        if len(common) >= 2 and not row["converged"]:
            iv = paired_interval(own[common].to_numpy(float) / fit.m0, conv_by_seed[common].to_numpy(float) / fit.m0)
            row["own_error"], row["own_interval"] = iv.estimate, iv.format(digits=2, unit="%", scale=100)
        else:
            row["own_error"], row["own_interval"] = math.nan, ""
        for t in targets:
            row[f"verdict_{t:g}"] = "holds" if row["converged"] else _verdict(narrow, wide, t)
        rows.append(row)
    table = pd.DataFrame(rows)
    spread = conv[measure].to_numpy(float)
    table["noise_floor"] = float(spread.std(ddof=1) / spread.mean())
    table["order"] = fit.order
    table["lack_of_fit_p"] = fit.lack_of_fit_p
    table["seeds"] = fit.seeds
    return table, fit


def _verdict(narrow: Interval, wide: Interval, target: float) -> str:
    return {"equivalent": "holds", "different": "exceeds", "inconclusive": "unresolved"}[
        equivalence(narrow, wide, target)
    ]


def recommend(table: pd.DataFrame, targets: Sequence[float]) -> list[dict]:
    """Per target (loosest first: the price of each is read against the looser one) the
    cheapest setting that holds it, else the cheapest whose estimate is within it, not
    resolved (see the module docstring). `table`: one engine and measure's rows."""
    out: list[dict] = []
    by_cost = table.sort_values("seconds")
    previous = None
    for t in sorted(targets, reverse=True):
        holds = by_cost[by_cost[f"verdict_{t:g}"] == "holds"]
        if len(holds):
            r, resolved = holds.iloc[0], True
        else:
            within = by_cost[by_cost["error"].abs() < t]
            if not len(within):
                out.append(
                    {"target": t, "setting": None, "resolved": False, "why": "no setting's estimate is within it"}
                )
                continue
            r, resolved = within.iloc[0], False
        rec = {
            "target": t,
            "setting": f"{r['study']}/{r['case']}",
            "fraction": float(r["fraction"]),
            "stiffness_scale": float(r["stiffness_scale"]),
            "seconds": float(r["seconds"]),
            "error": float(r["error"]),
            "interval": r["interval"],
            "bound": float(r["bound"]),
            "resolved": resolved,
            "converged": bool(r["converged"]),  # nothing cheaper holds it: the yardstick itself
            "price": float(r["seconds"] / previous["seconds"]) if previous else math.nan,
        }
        if not resolved:
            rec["seeds_to_resolve"] = seeds_to_resolve(r.to_dict(), t)
        if rec["converged"]:
            # only the yardstick holds it: the cheapest setting whose estimate lies within
            # the target, and the seeds per setting that would show it
            within = by_cost[(~by_cost["converged"]) & (by_cost["error"].abs() < t)]
            if len(within):
                w = within.iloc[0]
                rec["cheapest_within"] = {
                    "setting": f"{w['study']}/{w['case']}",
                    "seconds": float(w["seconds"]),
                    "interval": w["interval"],
                    "bound": float(w["bound"]),
                    "seeds_to_resolve": seeds_to_resolve(w.to_dict(), t),
                }
        out.append(rec)
        previous = rec
    return out


def seeds_to_resolve(row: Mapping, target: float) -> int:
    """Seeds per setting (of this design) whose 90 % interval of the error, at its
    estimate, would lie inside +-target: the half-width scales as 1/sqrt(seeds), so the
    per-seed spread is half-width x sqrt(seeds) / t (statistics.seeds_for_half_width)."""
    room = target - abs(float(row["error"]))
    if room <= 0:
        return -1  # the estimate is at or beyond the target: no seed count resolves it inside
    half = (float(row["high90"]) - float(row["low90"])) / 2
    n = int(row["seeds"])
    sd = half * math.sqrt(n) / t_quantile(NARROW, max(n - 1, 1))
    return seeds_for_half_width(sd, room, level=NARROW)


def front(table: pd.DataFrame) -> pd.DataFrame:
    """The Pareto front of one engine and measure (cost against the bound)."""
    t = table.assign(engine="_")
    return pareto_front(t, error="bound").drop(columns="engine")


def study_tables(
    runs: pd.DataFrame,
    converged: tuple[str, str],
    orders: Mapping[str, float | None],
    targets: Sequence[float],
    measures: Sequence[str] = tuple(MEASURES),
) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """Every engine and measure: the settings table (pooled errors, verdicts, the front),
    the recommendations (one row per engine, measure and target) and each fit's summary."""
    tables, recs, fits = [], [], {}
    for engine, eruns in runs.groupby("engine", sort=False):
        for m in measures:
            if m not in eruns:
                continue
            t, fit = pooled_errors(eruns, m, converged, orders.get(str(engine)), targets)
            if fit is None:
                continue
            on = {(r.study, r.case) for r in front(t).itertuples()}
            t.insert(0, "engine", engine)
            t["on_front"] = [(r.study, r.case) in on for r in t.itertuples()]
            tables.append(t)
            for rec in recommend(t, targets):
                recs.append({"engine": engine, "measure": m, **rec})
            given = orders.get(str(engine))
            fits[f"{engine}/{m}"] = {
                "order": fit.order,
                "order_from": "the deterministic comparison"
                if given is not None
                else f"fitted: {fit.order_interval.format(digits=2)}"
                if fit.order_interval is not None
                else "assumed first order (the order fitted to the runs ran to its bound: not identified)",
                "a": fit.a.format(digits=4),
                "softening": {f"{s:g}": iv.format(digits=4) for s, iv in fit.b.items()},
                "runs": fit.n,
                "seeds": fit.seeds,
                "residual_sd": fit.residual_sd,
                "lack_of_fit_p": fit.lack_of_fit_p,
            }
    settings = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()
    return settings, pd.DataFrame(recs), fits


HEADLINE = ("e_diss_3periods", "decay_time")  # the measures one setting for every engine must hold


def recommended_record(
    recs: pd.DataFrame,
    settings: pd.DataFrame,
    *,
    converged: Sequence[str],
    targets: Sequence[float],
    orders: dict,
    runs: dict,
    fits: dict,
) -> dict:
    """recommended.yaml: the converged setting, the targets, the step orders used, what ran
    (`runs`, per engine), the fits, per engine and measure the recommendations (`recs`
    rows), and the one setting for every engine (common_setting)."""
    return {
        "converged": list(converged),
        "targets": list(targets),
        "orders": orders,
        "runs": runs,
        "fits": fits,
        "recommended": {
            str(e): {
                str(m): g.drop(columns=["engine", "measure"]).to_dict(orient="records")
                for m, g in ge.groupby("measure", sort=False)
            }
            for e, ge in recs.groupby("engine", sort=False)
        },
        "all_engines": common_setting(recs, settings, list(targets)),
    }


def common_setting(recs: pd.DataFrame, settings: pd.DataFrame, targets: Sequence[float]) -> dict:
    """Per target, the one setting that holds it on every engine for the HEADLINE measures
    (the pipeline runs every engine at one setting), the cheapest by the engines' summed
    CPU per run; else None with the reason."""
    out: dict[str, dict] = {}
    engines = list(dict.fromkeys(settings["engine"]))
    head = settings[settings["measure"].isin(HEADLINE)]
    for t in targets:
        column = f"verdict_{t:g}"

        def everywhere(g: pd.DataFrame, column: str = column) -> bool:
            return (
                g["engine"].nunique() == len(engines)
                and len(g) == len(engines) * len(HEADLINE)
                and bool((g[column] == "holds").all())
            )

        ok = head.groupby(["study", "case"]).filter(everywhere)
        if not len(ok):
            out[f"{t:g}"] = {
                "setting": None,
                "why": "no setting run on every engine holds it on all of " + ", ".join(HEADLINE),
            }
            continue
        cost = ok.drop_duplicates(["study", "case", "engine"]).groupby(["study", "case"])["seconds"].sum().sort_values()
        (study, case), secs = cost.index[0], float(cost.iloc[0])
        out[f"{t:g}"] = {"setting": f"{study}/{case}", "seconds_all_engines": secs}
    return out


def summary_markdown(
    recs: pd.DataFrame, common: Mapping[str, dict], labels: Mapping[str, str], measures: Sequence[str] = HEADLINE
) -> str:
    """The one-screen answer: per engine and target, for each measure the cheapest setting
    that holds it, its CPU per run and whether that is resolved; then the one setting for
    every engine."""
    head = "| engine | target | " + " | ".join(f"{MEASURES.get(m, m)}: setting, CPU per run" for m in measures) + " |"
    lines = [head, "|" + "---|" * (2 + len(measures))]
    for engine in dict.fromkeys(recs["engine"]):
        for t in sorted(set(recs["target"])):
            cells = []
            for m in measures:
                r = recs[(recs["engine"] == engine) & (recs["measure"] == m) & (recs["target"] == t)]
                if not len(r) or not isinstance(r["setting"].iloc[0], str):
                    cells.append("none")
                    continue
                x = r.iloc[0]
                name = labels.get(x["setting"], x["setting"])
                if x.get("converged"):
                    cell = f"only the converged {name}, {x['seconds']:.3g} s"
                    w = x.get("cheapest_within")
                    if isinstance(w, dict):
                        n = w["seeds_to_resolve"]
                        cell += (
                            f" (cheapest estimate within: {labels.get(w['setting'], w['setting'])}, "
                            f"{w['seconds']:.3g} s, not resolved: ~{n} seeds per setting would show it)"
                        )
                    cells.append(cell)
                    continue
                mark = "resolved" if x["resolved"] else "**not resolved**"
                cells.append(f"{name}, {x['seconds']:.3g} s, {mark}")
            lines.append(f"| {engine} | {t:.0%} | " + " | ".join(cells) + " |")
    every = []
    for t, c in common.items():
        name = labels.get(c["setting"], c["setting"]) if c.get("setting") else "none"
        cost = f" ({c['seconds_all_engines']:.3g} s per run, the engines summed)" if c.get("setting") else ""
        every.append(f"{float(t):.0%}: {name}{cost}")
    lines.append("")
    lines.append("One setting for every engine, holding both measures: " + "; ".join(every) + ".")
    return "\n".join(lines) + "\n"
