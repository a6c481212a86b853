"""The hypothesis study's scores per set x study x measure: the order of the seed means
against the paper's (Kendall tau, its bootstrap over the packing seeds), rms_log, the
per-case seed statistics, and the headline measure's choice."""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np
import pandas as pd

from damper_analysis.model.scene import required
from damper_analysis.studies.crosscheck import kendall_tau
from damper_analysis.studies.hypotheses.spec import MEASURES, HypothesisStudy
from damper_analysis.studies.tables import Study

# -- scores -----------------------------------------------------------------------------------------


def seed_table(runs: pd.DataFrame, column: str) -> pd.DataFrame:
    """cases x seeds table of one measure, every case and seed of `runs` kept (NaN where a
    run has no value; a pivot_table would drop a case or seed without any, and the case
    that never decayed would vanish from the order instead of censoring it)."""
    cases, seeds = list(dict.fromkeys(runs["case"])), sorted(set(runs["seed"]))
    first = runs.groupby(["case", "seed"], sort=False)[column].first()
    return first.unstack("seed").reindex(index=cases, columns=seeds)


def _order(means: pd.Series) -> list[str]:
    return sorted(means.index, key=lambda c: means[c] if math.isfinite(means[c]) else math.inf)


def score(runs: pd.DataFrame, study: Study, measure: str, resamples: int = 2000, seed: int = 0) -> dict:
    """The scores of one set's study on one engine (module docstring); `runs` has one row
    per run with columns case, seed and the measures' columns."""
    col = MEASURES[measure]
    table = seed_table(runs, col)
    cases = [c for c in study.cases if c in table.index]
    table = table.loc[cases]
    means = table.mean(axis=1, skipna=False)
    paper = {c: required(study.cases[c].paper_simulated, f"{study.name}/{c} paper.simulated") for c in cases}
    paper_order = sorted(cases, key=paper.__getitem__)
    order = _order(means)
    rng = np.random.default_rng(seed)
    values = table.to_numpy(dtype=float)
    n = values.shape[1]
    hits = 0
    taus = []
    for _ in range(resamples):
        pick = rng.integers(0, n, size=n)
        m = pd.Series(values[:, pick].mean(axis=1), index=cases)
        o = _order(m)
        hits += o == paper_order
        taus.append(kendall_tau(o, paper_order))
    fit = study.fit if study.fit in cases else None
    rms = math.nan
    if fit is not None and math.isfinite(means[fit]):
        d = [
            math.log(means[c] / means[fit]) - math.log(paper[c] / paper[fit])
            for c in cases
            if c != fit and math.isfinite(means[c]) and means[c] > 0
        ]
        rms = math.sqrt(sum(x * x for x in d) / len(d)) if d else math.nan
    spread = (table.std(axis=1, ddof=1) / table.mean(axis=1)).to_numpy(dtype=float)
    # censoring: a case with a seed that did not decay has no mean, so no order is read
    # (sorting it last would put a slow case where the listing or the others leave it)
    missing = [c for c in cases if not math.isfinite(means[c])]
    return {
        "measure": measure,
        "order": None if missing else " < ".join(order),
        "paper_order": " < ".join(paper_order),
        "kendall_tau": math.nan if missing else kendall_tau(order, paper_order),
        "tau_bootstrap_mean": math.nan if missing else (float(np.mean(taus)) if taus else math.nan),
        "p_order": math.nan if missing else (hits / resamples if resamples else math.nan),
        "not_decayed": " ".join(missing) or None,
        "rms_log": rms,
        "n_cases": len(cases),
        "n_seeds": n,
        "all_finite": bool(np.all(np.isfinite(values))),
        "spread_median": float(np.nanmedian(spread)) if len(spread) else math.nan,
    }


def case_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Mean, standard deviation and relative spread over seeds of every measure, per
    set x study x case x engine."""
    rows = []
    keys = ["set", "study", "case", "engine"]
    for key, g in runs.groupby(keys, sort=False):
        row: dict[str, Any] = dict(zip(keys, key))
        row["n_seeds"] = len(g)
        for m, col in MEASURES.items():
            v = g[col].to_numpy(dtype=float)
            ok = v[np.isfinite(v)]
            row[f"{m}_mean"] = float(ok.mean()) if len(ok) == len(v) and len(v) else math.nan
            row[f"{m}_std"] = float(ok.std(ddof=1)) if len(ok) > 1 else math.nan
            row[f"{m}_spread"] = row[f"{m}_std"] / row[f"{m}_mean"] if row[f"{m}_mean"] else math.nan
        for col in (
            "knee_amplitude",
            "tail_rate",
            "active_rate",
            "friction_rate",
            "active_fraction",
            "knee_reference_amplitude",
            "tail_rate_damper",
            "parameter_value",
        ):
            if col in g:
                row[col] = float(g[col].mean())
        row["dominant_regime"] = (
            ("active" if row.get("active_fraction", math.nan) > 0.5 else "tail")
            if math.isfinite(row.get("active_fraction", math.nan))
            else None
        )
        rows.append(row)
    return pd.DataFrame(rows)


def scores_table(hs: HypothesisStudy, runs: pd.DataFrame) -> pd.DataFrame:
    """One row per set x study x engine x measure."""
    rows = []
    b = hs.bootstrap
    for (name, study, engine), g in runs.groupby(["set", "study", "engine"], sort=False):
        name, study = cast(str, name), cast(str, study)  # groupby keys are typed Hashable
        st = hs.set(name).studies[study]
        for measure in MEASURES:
            rows.append(
                {
                    "set": name,
                    "study": study,
                    "engine": engine,
                    "headline": measure == hs.set(name).measure,
                    **score(g, st, measure, int(b.get("resamples", 2000)), int(b.get("seed", 0))),
                }
            )
    return pd.DataFrame(rows)


def headline_choice(cases: pd.DataFrame, baseline: str) -> dict:
    """Which measure is the headline, from the baseline set's seed spreads: the fit's time
    if its median relative spread over the cases of every study is at most half the
    crossing's, else the crossing. Returns the spreads per study and the choice."""
    g = cases[(cases["set"] == baseline)]
    per_study = {}
    ok = True
    for study, s in g.groupby("study", sort=False):
        cross = float(np.nanmedian(s["crossing_spread"]))
        fit = float(np.nanmedian(s["fit_spread"]))
        knee = float(np.nanmedian(s["knee_spread"]))
        per_study[study] = {"crossing": cross, "fit": fit, "knee": knee, "ratio_fit_to_crossing": fit / cross}
        ok = ok and fit <= 0.5 * cross
    return {"headline": "fit" if ok and per_study else "crossing", "spreads": per_study}
