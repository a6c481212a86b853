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
must lie inside T. When even the finest comparison cannot resolve T with these seeds, the
recommendation says so rather than pretending.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

METRICS = ("decay_time", "e_diss_3periods")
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


def setting_table(runs: pd.DataFrame, converged: tuple[str, str], reference: str = "reference",
                  z: float = Z) -> pd.DataFrame:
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
            row = {"study": study, "case": case, "engine": engine, "n_seeds": len(g),
                   "seconds": float(g["bench_seconds"].mean()), "steps": float(g["total_steps"].mean()),
                   "wall_seconds": float(g["bench_wall"].mean()) if "bench_wall" in g else math.nan,
                   "dt": float(g["dt"].mean()),
                   "balance_residual_max": float(g["balance_residual_max"].max()),
                   "converged": (study, case) == tuple(converged)}
            for m in METRICS:
                err, se, n = paired_error(g[m], conv[m]) if len(conv) else (math.nan, math.nan, 0)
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
    for m in METRICS:
        table[f"{m}_noise_floor"] = table["engine"].map(floor[f"{m}_spread"]) if len(floor) else math.nan
    return table


def error_bound(row: pd.Series, z: float = Z) -> float:
    """The worst metric's |error| + z standard errors (the converged setting: 0)."""
    if row["converged"]:
        return 0.0
    bounds = [abs(row[f"{m}_error"]) + z * row[f"{m}_error_se"] for m in METRICS]
    return max(bounds) if all(math.isfinite(b) for b in bounds) else math.inf


def pareto_front(table: pd.DataFrame, error: str = "bound") -> pd.DataFrame:
    """Per engine, the settings no other setting beats in both cost and error: sorted by
    seconds, each with a smaller error than every cheaper one."""
    t = table.copy()
    if error == "bound":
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
    """Per engine and accuracy target: the cheapest setting whose error bound is within
    the target, or, when none is, why not (the resolution these seeds give)."""
    t = table.copy()
    t["bound"] = t.apply(lambda r: error_bound(r, z), axis=1)
    out: dict = {}
    for engine, g in t.groupby("engine", sort=False):
        g = g.sort_values("seconds")
        out[engine] = {}
        for target in targets:
            ok = g[(g["bound"] <= target) & ~g["converged"]]
            key = f"{target:g}"
            if len(ok):
                r = ok.iloc[0]
                out[engine][key] = {"study": r["study"], "case": r["case"], "seconds": float(r["seconds"]),
                                    "error_bound": float(r["bound"]), "resolved": True}
            else:
                conv = g[g["converged"]].iloc[0] if g["converged"].any() else None
                best = g[~g["converged"]].sort_values("bound").iloc[0] if (~g["converged"]).any() else None
                out[engine][key] = {
                    "study": None if conv is None else conv["study"],
                    "case": None if conv is None else conv["case"],
                    "seconds": None if conv is None else float(conv["seconds"]),
                    "error_bound": None if best is None else float(best["bound"]),
                    "resolved": False,
                    "why": (f"no coarser setting is shown to be within {target:.0%}: the best bound is "
                            f"{best['bound']:.1%} (|error| + {z:g} standard errors over "
                            f"{int(best['n_seeds'])} seeds); only the converged setting itself is certain")
                    if best is not None else "only the converged setting was run",
                }
    return out
