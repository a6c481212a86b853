"""Engine agreement, judged against the spread over packing seeds, and trend checks.

DEM packings are chaotic: two engines started from the same packing part ways after a few
hundred collisions, and so do two seeds on one engine. An engine therefore *agrees* with
the reference on a case when the difference of the seed means is no larger than the seed
spread can explain:

    |mean_E - mean_R| <= max(z * SE, floor * mean_R),  SE = sqrt(s_E^2 / n_E + s_R^2 / n_R)

(s = standard deviation over seeds, n = number of seeds; the standard error of a
difference of two means, e.g. Welch 1947). With one seed on an engine its s is taken as
the reference's. `floor` keeps a relative tolerance when both spreads vanish (a
deterministic verification case). `ratio_to_spread` = |difference| / pooled s says how
many single-run spreads apart the engines are.

The trend of a study is the rank order of its cases by mean decay time; it matches the
paper when it equals the order of the paper's simulated values (Kendall's tau = 1).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

from damper_analysis.model.scene import Scene, required
from damper_analysis.results.trace import Trace


def _spread(std: float, other: float) -> float:
    """A seed standard deviation, falling back to the other engine's when unknown (n = 1)."""
    if math.isfinite(std):
        return std
    return other if math.isfinite(other) else 0.0


def agreement(
    cases: pd.DataFrame, reference: str, z: float = 2.0, floor: float = 0.02, value: str = "decay_time"
) -> pd.DataFrame:
    """One row per study x case x engine: the difference to the reference's mean `value`,
    the tolerance from the seed spread, and whether the engine agrees. The reference's own
    rows have difference 0 and agree by definition."""
    rows = []
    ref = cases[cases["engine"] == reference].set_index(["study", "case"])
    for _, r in cases.iterrows():
        key = (r["study"], r["case"])
        if key not in ref.index:
            raise ValueError(
                f"no {reference} result for {key[0]}/{key[1]}: the cross-check needs the reference on every case"
            )
        rr = ref.loc[key]
        m_e, m_r = r[f"{value}_mean"], rr[f"{value}_mean"]
        s_e, s_r = r[f"{value}_std"], rr[f"{value}_std"]
        # a decay time exists only for the seeds that decayed; any other value for every seed
        count = "n_decayed" if value == "decay_time" else "n_seeds"
        n_e, n_r = r[count], rr[count]
        s_e, s_r = _spread(s_e, s_r), _spread(s_r, s_e)
        se = math.sqrt(s_e**2 / max(n_e, 1) + s_r**2 / max(n_r, 1))
        diff = m_e - m_r
        tol = max(z * se, floor * abs(m_r)) if math.isfinite(m_r) else math.nan
        pooled = math.sqrt(0.5 * (s_e**2 + s_r**2))
        both = math.isfinite(m_e) and math.isfinite(m_r)
        rows.append(
            {
                "study": r["study"],
                "case": r["case"],
                "engine": r["engine"],
                "reference_mean": m_r,
                "reference_std": rr[f"{value}_std"],
                "engine_mean": m_e,
                "engine_std": r[f"{value}_std"],
                "difference": diff if both else math.nan,
                "relative_difference": diff / m_r if both and m_r else math.nan,
                "standard_error": se,
                "tolerance": tol,
                "ratio_to_spread": abs(diff) / pooled
                if both and pooled > 0
                else (0.0 if both and diff == 0 else math.nan),
                # Not decayed in the run on one engine but decayed on the other: no agreement.
                "agrees_with_reference": bool(both and abs(diff) <= tol) or r["engine"] == reference,
                "complete": bool(r["n_decayed"] == r["n_seeds"] and rr["n_decayed"] == rr["n_seeds"]),
            }
        )
    return pd.DataFrame(rows)


# What an engine's agreement with the reference is judged on (issue 12): the decay time and
# the energy dissipated in the first 3 periods. The energy reads the dynamics before the
# packings' chaos parts the runs (its seed spread is 0.3-2 % over 3 seeds, the decay time's
# 2-20 %), so it resolves a difference of law that the decay time's seed noise hides.
ENERGY = "e_diss_3periods"


def engine_agreement(
    cases: pd.DataFrame,
    reference: str,
    z: float = 2.0,
    floor: float = 0.02,
    energy_floor: float = 0.01,
    known: dict[str, dict[str, str]] | None = None,
) -> pd.DataFrame:
    """`agreement` on the decay time, with the energy dissipated in the first 3 periods
    beside it (columns `decay_time_agrees`, `energy_3periods_*`): an engine agrees on a
    case when both agree (the energy's tolerance floor is `energy_floor`). Cases without
    the energy column (or runs shorter than 3 periods) are judged on the decay time alone.

    `known` (config `crosscheck.known_differences`: engine -> "study/case" -> text) names
    the measured cause of a difference found earlier; column `known_cause` carries it on
    the rows that disagree, so the report says why (and an agreeing row says nothing)."""
    out = _judged(cases, reference, z, floor, energy_floor)
    known = known or {}
    out["known_cause"] = [
        "" if ok else known.get(e, {}).get(f"{st}/{c}", "")
        for e, st, c, ok in zip(out["engine"], out["study"], out["case"], out["agrees_with_reference"])
    ]
    return out


def _judged(cases: pd.DataFrame, reference: str, z: float, floor: float, energy_floor: float) -> pd.DataFrame:
    out = agreement(cases, reference, z=z, floor=floor)
    out["decay_time_agrees"] = out["agrees_with_reference"]
    if f"{ENERGY}_mean" not in cases:
        return out
    energy = agreement(cases, reference, z=z, floor=energy_floor, value=ENERGY)
    for col in ("engine_mean", "reference_mean", "relative_difference", "tolerance"):
        out[f"energy_3periods_{col}"] = energy[col].to_numpy()
    # a run shorter than 3 periods has no such energy on either engine: not judged on it
    judged = np.isfinite(energy["engine_mean"].to_numpy()) | np.isfinite(energy["reference_mean"].to_numpy())
    out["energy_3periods_agrees"] = energy["agrees_with_reference"].to_numpy() | ~judged
    out["agrees_with_reference"] = out["decay_time_agrees"] & out["energy_3periods_agrees"]
    return out


def kendall_tau(a: list, b: list) -> float:
    """Kendall's rank correlation of two orderings of the same items (1 = same order)."""
    pos_a = {x: i for i, x in enumerate(a)}
    pos_b = {x: i for i, x in enumerate(b)}
    items = list(a)
    n = len(items)
    if n < 2:
        return math.nan
    s = 0
    for i in range(n):
        for j in range(i + 1, n):
            x, y = items[i], items[j]
            s += np.sign(pos_a[x] - pos_a[y]) * np.sign(pos_b[x] - pos_b[y])
    return float(s / (n * (n - 1) / 2))


def trend(cases: pd.DataFrame, info: dict) -> pd.DataFrame:
    """Per study x engine: the cases ordered by mean decay time, the paper's order, whether
    they match, and Kendall's tau. A case that did not decay on every seed sorts last."""
    rows = []
    for (study, engine), g in cases.groupby(["study", "engine"], sort=False):
        paper = info[study]["cases"]
        if any(paper[c]["paper_simulated"] is None for c in g["case"]):
            continue
        paper_order = sorted(g["case"], key=lambda c: paper[c]["paper_simulated"])
        key = {
            c: (m if n_ok == n else math.inf)
            for c, m, n_ok, n in zip(g["case"], g["decay_time_mean"], g["n_decayed"], g["n_seeds"])
        }
        order = sorted(g["case"], key=lambda c: key[c] if math.isfinite(key[c]) else math.inf)
        tau = kendall_tau(order, paper_order)
        rows.append(
            {
                "study": study,
                "engine": engine,
                "order": " < ".join(order),
                "paper_order": " < ".join(paper_order),
                "trend_matches_paper": order == paper_order,
                "kendall_tau": tau,
                "resolved": _order_resolved(g.set_index("case"), order),
            }
        )
    return pd.DataFrame(rows)


def _order_resolved(g: pd.DataFrame, order: list[str], z: float = 2.0) -> bool:
    """Whether each neighbour pair of the engine's order is separated by more than z
    standard errors (so the order is not a coin toss of the seeds)."""

    def cell(case: str, column: str) -> float:
        return float(g[column].loc[case])  # via the column: g.loc[case, column] is typed as any scalar

    for a, b in itertools.pairwise(order):
        ma, mb = cell(a, "decay_time_mean"), cell(b, "decay_time_mean")
        if not (math.isfinite(ma) and math.isfinite(mb)):
            return False
        sa = cell(a, "decay_time_std") if math.isfinite(cell(a, "decay_time_std")) else 0.0
        sb = cell(b, "decay_time_std") if math.isfinite(cell(b, "decay_time_std")) else 0.0
        se = math.sqrt(sa**2 / max(cell(a, "n_decayed"), 1) + sb**2 / max(cell(b, "n_decayed"), 1))
        if mb - ma <= z * se:
            return False
    return True


def drop_restitution(trace: Trace, scene: Scene) -> float:
    """Achieved restitution of a single sphere dropped from rest on the floor.

    Datum-free energy form: with E = kinetic + rotational + potential energy of the sphere,
    e^2 = 1 - (E_before - E_after) / (m g h), where m g h is the impact kinetic energy from
    the scene (drop height h = z0 - r, no air drag). E_before is taken at release, E_after
    at the end of the run, which must lie in the flight after the first bounce (the scene
    duration is set so; the contact energy e_contact must be zero there)."""
    from damper_analysis import GRAVITY

    tab = trace.table
    needed = ["e_part_kin", "e_part_pot"]
    missing = [c for c in needed if not trace.has(c)]
    if missing:
        raise ValueError(f"drop_restitution needs trace columns {missing}")
    (group,) = scene.particles.groups
    (pos,) = required(group.positions, "particles.positions")
    r = required(group.diameter, "particles.diameter") / 2
    m = group.mean_mass
    h = pos[2] - r
    energy = tab["e_part_kin"] + tab["e_part_pot"] + (tab["e_part_rot"] if trace.has("e_part_rot") else 0.0)
    lost = float(energy.iloc[0] - energy.iloc[-1])
    e2 = 1.0 - lost / (m * GRAVITY * h)
    return math.sqrt(e2) if e2 > 0 else math.nan


def bounces(trace: Trace) -> int:
    """Number of floor contacts in a drop trace: local minima of the potential energy."""
    pe = trace.table["e_part_pot"].to_numpy()
    d = np.diff(pe)
    return int(np.sum((d[:-1] < 0) & (d[1:] >= 0)))
