"""What accuracy costs: errors of numerical settings against the converged value, their
seed noise, the cost, the Pareto front and the cheapest setting per accuracy target.

A *setting* is one case of the accuracy study (time-step fraction, contact softening) on
one engine. Its error is measured against the same engine's converged setting (the finest
one) seed by seed: for each packing seed s, d_s = x_s(setting) - x_s(converged), and

    error    = mean_s(d_s) / mean_s(x_s(converged))
    error_se = std_s(d_s) / sqrt(n) / mean_s(x_s(converged))

Pairing removes the part of the seed-to-seed spread that both settings share (same
initial packing); DEM packings are chaotic, so over a long run the pairs decorrelate and
error_se approaches the unpaired value. An error is *resolved* when |error| > z error_se;
the seed-to-seed spread of the converged setting (std/mean) is reported as the noise
floor, the scatter of the physics itself: an accuracy finer than it buys nothing.

A setting *meets* an accuracy T when |error| + z error_se <= T for every metric (decay
time and energy dissipated in the first 3 periods): the bound, not the point estimate,
must lie inside T. The decay time is a threshold crossing of a chaotic envelope, and a
few seeds often cannot resolve it to T; a setting is then *within noise* of T when what
is resolved meets T and what is not is consistent with zero (see `verdict`). The
recommendation says which of the two it is, and why, rather than pretending.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

METRICS = ("decay_time", "e_diss_3periods")
# Tabulated beside them (same paired errors), not judged: the decay measures the headline
# `decay_time` is chosen from (metrics.yaml decay_measure), so the table shows each one's error.
INFO_METRICS = ("crossing_time", "fit_decay_time", "knee_time")
Z = 2.0  # two standard errors: a ~95 % bound from the seeds


def paired_error(x: pd.Series, ref: pd.Series) -> tuple[float, float, int]:
    """(relative error, its standard error, number of seeds) of x against ref, paired by
    the index (the seed); seeds missing or non-finite in either are left out."""
    both = pd.concat([x.rename("x"), ref.rename("r")], axis=1).dropna()
    both = both[np.isfinite(both["x"]) & np.isfinite(both["r"])]
    n = len(both)
    if n == 0:
        return math.nan, math.nan, 0
    scale = float(both["r"].mean())
    d = (both["x"] - both["r"]).to_numpy()
    err = float(d.mean()) / scale
    se = float(d.std(ddof=1)) / math.sqrt(n) / abs(scale) if n > 1 else math.nan
    return err, se, n


def unpaired_error(x: pd.Series, ref: pd.Series) -> tuple[float, float]:
    """(relative error, standard error) of the mean of x against the mean of ref, with
    independent seeds (another engine's packings are not the same trajectories)."""
    x, ref = x[np.isfinite(x)], ref[np.isfinite(ref)]
    if len(x) == 0 or len(ref) == 0:
        return math.nan, math.nan
    scale = float(ref.mean())
    var = sum(float(v.var(ddof=1)) / len(v) for v in (x, ref) if len(v) > 1)
    return (float(x.mean()) - scale) / scale, math.sqrt(var) / abs(scale)


def setting_table(
    runs: pd.DataFrame, converged: tuple[str, str], reference: str = "reference", z: float = Z
) -> pd.DataFrame:
    """One row per study x case x engine: cost and, per metric, the error against the
    engine's converged setting (paired over seeds), its standard error, whether it is
    resolved, and the error against the reference engine's converged value.

    `runs` has one row per run with columns study, case, engine, seed, the METRICS,
    balance_residual_max, total_steps, dt and bench_seconds (the job's cost: CPU time of a
    single-threaded run, its wall-clock on a free core), optionally bench_wall."""
    out = []
    for engine, eruns in runs.groupby("engine", sort=False):
        conv = eruns[(eruns["study"] == converged[0]) & (eruns["case"] == converged[1])].set_index("seed")
        ref_all = runs[(runs["engine"] == reference) & (runs["study"] == converged[0]) & (runs["case"] == converged[1])]
        for (study, case), g in eruns.groupby(["study", "case"], sort=False):
            g = g.set_index("seed")
            row = {
                "study": study,
                "case": case,
                "engine": engine,
                "n_seeds": len(g),
                "seconds": float(g["bench_seconds"].mean()),
                "steps": float(g["total_steps"].mean()),
                "wall_seconds": float(g["bench_wall"].mean()) if "bench_wall" in g else math.nan,
                "dt": float(g["dt"].mean()),
                "balance_residual_max": float(g["balance_residual_max"].max()),
                "converged": (study, case) == tuple(converged),
            }
            for m in (*METRICS, *(k for k in INFO_METRICS if k in g)):
                err, se, _ = paired_error(g[m], conv[m]) if len(conv) else (math.nan, math.nan, 0)
                row[f"{m}_mean"] = float(g[m].mean())
                row[f"{m}_spread"] = float(g[m].std(ddof=1) / g[m].mean()) if len(g) > 1 else math.nan
                row[f"{m}_error"] = err
                row[f"{m}_error_se"] = se
                row[f"{m}_resolved"] = bool(math.isfinite(se) and abs(err) > z * se)
                vr, vr_se = unpaired_error(g[m], ref_all[m]) if len(ref_all) else (math.nan, math.nan)
                row[f"{m}_vs_reference"] = vr
                row[f"{m}_vs_reference_se"] = vr_se
            out.append(row)
    table = pd.DataFrame(out)
    # The noise floor of each engine: the seed spread of its converged setting.
    floor = table[table["converged"]].set_index("engine")
    for m in (*METRICS, *(k for k in INFO_METRICS if f"{k}_spread" in table)):
        table[f"{m}_noise_floor"] = table["engine"].map(floor[f"{m}_spread"]) if len(floor) else math.nan
    return table


def error_bound(row: pd.Series, z: float = Z) -> float:
    """The worst metric's |error| + z standard errors (the converged setting: 0)."""
    if row["converged"]:
        return 0.0
    bounds = [abs(row[f"{m}_error"]) + z * row[f"{m}_error_se"] for m in METRICS]
    return max(bounds) if all(math.isfinite(b) for b in bounds) else math.inf


def verdict(row: pd.Series, target: float, z: float = Z) -> str:
    """Whether a setting is within `target` of the converged value:

    'meets'      every metric's bound |error| + z se is within the target;
    'within noise'  every metric either meets it, or its error is unresolved (|error| <=
                 z se) and no larger than the target, and at least one metric meets it:
                 nothing shows the setting is worse than the target, and what can be
                 resolved is within it;
    'fails'      otherwise (a resolved error, or a bound, beyond the target)."""
    if row["converged"]:
        return "meets"
    states = []
    for m in METRICS:
        err, se = abs(row[f"{m}_error"]), row[f"{m}_error_se"]
        if not (math.isfinite(err) and math.isfinite(se)):
            return "fails"
        if err + z * se <= target:
            states.append("meets")
        elif err <= z * se and err <= target:
            states.append("noise")
        else:
            return "fails"
    return "meets" if all(s == "meets" for s in states) else ("within noise" if "meets" in states else "fails")


def pareto_front(table: pd.DataFrame, error: str = "bound") -> pd.DataFrame:
    """Per engine, the settings no other setting beats in both cost and error: sorted by
    seconds, each with a smaller error than every cheaper one."""
    t = table.copy()
    if error == "bound" and "bound" not in t:
        t["bound"] = t.apply(error_bound, axis=1)
    front = []
    for _, g in t.sort_values("seconds").groupby("engine", sort=False):
        best = math.inf
        for _, row in g.iterrows():
            if row[error] < best:
                best = row[error]
                front.append(row)
    return pd.DataFrame(front)


def recommend(table: pd.DataFrame, targets: list[float], z: float = Z) -> dict:
    """Per engine and accuracy target: the cheapest setting that `meets` the target, else
    the cheapest one `within noise` of it (saying which metric the seeds cannot resolve),
    else the converged setting with the reason. `all_engines`: the one setting that does
    so on every engine at the least total cost (what a config that runs all engines with
    one setting should use)."""
    t = table.copy()
    t["bound"] = t.apply(lambda r: error_bound(r, z), axis=1)
    out: dict = {}
    for target in targets:
        key = f"{target:g}"
        t[f"verdict_{key}"] = t.apply(lambda r, target=target: verdict(r, target, z), axis=1)
    for engine, g in t.groupby("engine", sort=False):
        g = g.sort_values("seconds")
        out[engine] = {}
        for target in targets:
            key = f"{target:g}"
            out[engine][key] = _pick(g, key, target, z)
    common = {}
    for target in targets:
        key = f"{target:g}"
        rank = {"meets": 0, "within noise": 1}
        ok = t[t[f"verdict_{key}"].isin(rank)]
        n_engines = t["engine"].nunique()
        cands = []
        for (study, case), g in ok.groupby(["study", "case"], sort=False):
            if len(g) == n_engines:
                worst = max(rank[v] for v in g[f"verdict_{key}"])
                cands.append((float(g["seconds"].sum()), worst, study, case))
        cands.sort()
        if cands:
            secs, worst, study, case = cands[0]
            common[key] = {
                "study": study,
                "case": case,
                "seconds_all_engines": secs,
                "verdict": "meets" if worst == 0 else "within noise",
            }
        else:
            common[key] = {"study": None, "case": None, "verdict": "none but the converged setting"}
    out["all_engines"] = common
    return out


def _pick(g: pd.DataFrame, key: str, target: float, z: float) -> dict:
    """The recommendation of one engine for one target (see `recommend`)."""
    coarse = g[~g["converged"]]
    for wanted in ("meets", "within noise"):
        ok = coarse[coarse[f"verdict_{key}"] == wanted]
        if len(ok):
            r = ok.iloc[0]
            rec = {
                "study": r["study"],
                "case": r["case"],
                "seconds": float(r["seconds"]),
                "error_bound": float(r["bound"]),
                "verdict": wanted,
                "resolved": wanted == "meets",
            }
            if wanted == "within noise":
                rec["why"] = "; ".join(
                    f"{m} error {r[f'{m}_error']:+.2%} is not resolved (+/- {z * r[f'{m}_error_se']:.2%} over "
                    f"{int(r['n_seeds'])} seeds)"
                    for m in METRICS
                    if abs(r[f"{m}_error"]) + z * r[f"{m}_error_se"] > target
                )
            return rec
    conv = g[g["converged"]].iloc[0] if g["converged"].any() else None
    best = coarse.sort_values("bound").iloc[0] if len(coarse) else None
    return {
        "study": None if conv is None else conv["study"],
        "case": None if conv is None else conv["case"],
        "seconds": None if conv is None else float(conv["seconds"]),
        "error_bound": None if best is None else float(best["bound"]),
        "verdict": "only the converged setting",
        "resolved": False,
        "why": (
            f"no coarser setting is within {target:.0%}: the best bound is {best['bound']:.1%} "
            f"(|error| + {z:g} standard errors over {int(best['n_seeds'])} seeds)"
        )
        if best is not None
        else "only the converged setting was run",
    }


def measure_verdicts(table: pd.DataFrame, targets: list[float], default: tuple[str, str], z: float = Z) -> pd.DataFrame:
    """The verdicts with each decay measure of INFO_METRICS standing in for `decay_time`
    (the energy metric kept): per measure x engine x target, the cheapest setting that
    meets the target or is within noise of it (`recommend`), whether that is resolved, and
    whether the `default` setting (study, case) is on the engine's Pareto front of the
    bound |error| + z se. One row per measure x engine x target."""
    rows = []
    for m in (k for k in INFO_METRICS if f"{k}_error" in table):
        t = table.copy()
        for suffix in ("_error", "_error_se", "_resolved", "_noise_floor", "_mean", "_spread"):
            if f"{m}{suffix}" in t:
                t[f"decay_time{suffix}"] = t[f"{m}{suffix}"]
        rec = recommend(t, targets, z)
        front = pareto_front(t)
        for engine in t["engine"].unique():
            on_front = {(r.study, r.case) for r in front[front["engine"] == engine].itertuples()}
            d = t[(t["engine"] == engine) & (t["study"] == default[0]) & (t["case"] == default[1])]
            for target in targets:
                r = rec[engine][f"{target:g}"]
                rows.append(
                    {
                        "measure": m,
                        "engine": engine,
                        "target": target,
                        "setting": f"{r['study']}/{r['case']}",
                        "verdict": r["verdict"],
                        "resolved": r["resolved"],
                        "default_on_front": default in on_front,
                        "default_error": float(d[f"{m}_error"].iloc[0]) if len(d) else math.nan,
                        "default_error_se": float(d[f"{m}_error_se"].iloc[0]) if len(d) else math.nan,
                        "noise_floor": float(t.loc[t["engine"] == engine, f"{m}_noise_floor"].iloc[0])
                        if f"{m}_noise_floor" in t
                        else math.nan,
                    }
                )
    return pd.DataFrame(rows)
