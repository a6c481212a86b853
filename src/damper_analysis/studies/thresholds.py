"""Threshold sensitivity: each study's order and Kendall tau when its decay time is read at
other thresholds (metrics.yaml `sensitivity_thresholds`), from the same traces.

The paper's "time for the amplitude to decay to zero" names no threshold. A threshold in
the active phase (20 %) reads how fast the bed takes energy out; one deep in the tail (1 %)
adds the tail's time, set by the damper C on the whole mass. Where a study's order changes
with the threshold, the order is a property of the reading, not of the particles.

For each study x engine x measure (the crossing, the fit's time) x threshold: the cases
ordered by their mean over seeds, the paper's order, tau, and whether every neighbour
pair of the order is resolved (more than 2 standard errors of the paired seed differences
apart). Censoring: a case with a seed that never reached the threshold in the run has no
mean, so no order is read where any case did not decay (`not_decayed` names them; order,
tau and matches_paper are empty); the fit's time below its fitted peaks is an
extrapolation (`extrapolated`: the share of runs whose value is one).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

from damper_analysis.studies.aggregate import threshold_column
from damper_analysis.studies.crosscheck import kendall_tau

MEASURES = ("crossing_time", "fit_decay_time")
Z = 2.0


def case_means(runs: pd.DataFrame, column: str) -> dict:
    """{case: (mean, [values by seed])}; mean inf if a seed is not finite."""
    out = {}
    for case, g in runs.groupby("case", sort=False):
        v = g.sort_values("seed")[column].to_numpy(dtype=float)
        out[case] = (
            float(v.mean()) if np.all(np.isfinite(v)) else math.inf,
            v,
            g.sort_values("seed")["seed"].to_numpy(),
        )
    return out


def paired_resolved(a: tuple, b: tuple, z: float = Z) -> bool:
    """Whether case b's mean exceeds case a's by more than z standard errors of the
    seed-by-seed differences (seeds shared across the cases of a study)."""
    (ma, va, sa), (mb, vb, sb) = a, b
    if not (math.isfinite(ma) and math.isfinite(mb)):
        return False
    common = sorted(set(sa) & set(sb))
    if len(common) < 2:
        return False
    da = dict(zip(sa, va))
    db = dict(zip(sb, vb))
    d = np.array([db[s] - da[s] for s in common])
    se = d.std(ddof=1) / math.sqrt(len(d))
    return bool(d.mean() > z * se)


def threshold_orders(runs: pd.DataFrame, info: dict, thresholds: list[float]) -> pd.DataFrame:
    """One row per study x engine x measure x threshold (see the module docstring)."""
    rows = []
    for (study, engine), g in runs.groupby(["study", "engine"], sort=False):
        cases = info[study]["cases"]
        if any(cases[c]["paper_simulated"] is None for c in g["case"].unique()):
            continue
        paper = sorted(g["case"].unique(), key=lambda c: cases[c]["paper_simulated"])
        for measure in MEASURES:
            for q in thresholds:
                col = threshold_column(measure, q)
                if col not in g:
                    continue
                means = case_means(g, col)
                missing = [c for c in paper if not math.isfinite(means[c][0])]
                order = sorted(means, key=lambda c: means[c][0])
                flag = threshold_column("fit_decay_extrapolated", q)
                extrapolated = (
                    float(g[flag].astype(float).mean()) if measure == "fit_decay_time" and flag in g else math.nan
                )
                rows.append(
                    {
                        "study": study,
                        "engine": engine,
                        "measure": measure,
                        "threshold": q,
                        "order": None if missing else " < ".join(order),
                        "paper_order": " < ".join(paper),
                        "kendall_tau": math.nan if missing else kendall_tau(order, paper),
                        "matches_paper": None if missing else order == paper,
                        "resolved": not missing
                        and all(paired_resolved(means[a], means[b]) for a, b in itertools.pairwise(order)),
                        "n_seeds": int(g["seed"].nunique()),
                        "all_decayed": not missing,
                        "not_decayed": " ".join(missing) or None,
                        "extrapolated": extrapolated,
                        **{f"mean_{c}": means[c][0] for c in paper},
                    }
                )
    return pd.DataFrame(rows)
