"""Engine agreement as equivalence within a margin stated before the runs, and trend checks.

DEM packings are chaotic: two engines started from the same packing part ways after a few
hundred collisions, and so do two seeds on one engine. So the cross-check asks, per case and
measure, whether the ensemble of an engine's runs is shown to be the reference's within a
margin delta (config `crosscheck.margins`, a fraction of the reference's mean, stated with
why before the runs), by the two one-sided tests (Schuirmann 1987; results/statistics.py):

- **agrees** when the 90 % t-CI of engine - reference lies inside +-delta (TOST at 5 %);
- **differs** when the 95 % t-CI excludes 0 and lies wholly beyond +-delta;
- **inconclusive** otherwise, with `seeds_to_settle`: the seeds (pairs) the measured
  difference and spread say would settle it either way with 80 % probability.

More seeds make agreement easier to show when it is true, never harder, unlike a tolerance
of z standard errors. Seeds are paired where the design pairs them (every engine runs the
same seeds, whose packing is generated once, so seed k is one packing on every engine):
the interval is the paired one over the seeds both sides ran (`n` pairs), and
`pairing_gain` (Welch's half-width / the paired one) says whether the pairing helped; with
fewer than 2 common seeds but 2 on each side the sides are compared unpaired (Welch).
The relative scale divides by the reference's mean over the same seeds: the margin's own
uncertainty is delta x its relative standard error (e.g. 5 % x 2 % on 30 seeds of 10 %
spread), negligible against the interval.

Censored and missing sides are named, never averaged: a run that did not decay has no
decay time (a censored seed: its time is beyond the run), so a decay time with a censored
seed on either side is inconclusive with the count in `note` (lengthen the run); a measure
absent on both sides (a run shorter than 3 periods has no energy in 3 periods) is
"not judged"; absent on one side only, inconclusive with the side named.

The trend of a study is the rank order of its cases by mean decay time; it matches the
paper when it equals the order of the paper's simulated values (Kendall's tau = 1), and it
is resolved when every neighbour pair differs by Welch's t-test at 5 % after Holm's
correction over the study's neighbour pairs.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

from damper_analysis.model.scene import Scene, required
from damper_analysis.results import statistics as st
from damper_analysis.results.trace import Trace

# What an engine's agreement with the reference is judged on (docs/results/agreement/): the energy
# dissipated in the first 3 periods and the decay time. The energy reads the dynamics before
# the packings' chaos parts the runs (its seed spread is 0.3-2 % over 3 seeds, the decay
# time's 2-50 %), so it resolves a difference of law that the decay time's seed noise hides.
ENERGY = "e_diss_3periods"
MEASURES = (ENERGY, "decay_time")
ALPHA = 0.05  # the TOST's level: 90 % intervals for equivalence, 95 % for a difference
POWER = 0.8  # of the seeds_to_settle plan
N_MAX = 100_000  # seeds_to_settle beyond this: not settled by any practical ensemble
VERDICT = {"equivalent": "agrees", "different": "differs", "inconclusive": "inconclusive"}


def _side(runs: pd.DataFrame, measure: str) -> pd.Series:
    """One engine's values of `measure` per seed (index: seed)."""
    return runs.set_index("seed")[measure].astype(float)


def judge(
    engine: pd.Series, reference: pd.Series, margin: float, censored: tuple[int, int] = (0, 0), alpha: float = ALPHA
) -> dict:
    """The verdict on one case and measure: `engine` and `reference` are the per-seed values
    (index: seed; NaN where a run has none), `margin` the relative delta, `censored` the
    counts of censored seeds (engine, reference). Returns the agreement table's columns."""
    out: dict = {
        "margin": margin,
        "n": 0,
        "interval_kind": "",
        "reference_mean": math.nan,
        "engine_mean": math.nan,
        "difference": math.nan,
        "relative_difference": math.nan,
        "ci90_low": math.nan,
        "ci90_high": math.nan,
        "ci95_low": math.nan,
        "ci95_high": math.nan,
        "tost_p": math.nan,
        "pairing_gain": math.nan,
        "seeds_to_settle": math.nan,
        "verdict": "inconclusive",
        "interval": "",
        "note": "",
    }
    fe, fr = engine[np.isfinite(engine)], reference[np.isfinite(reference)]
    if censored != (0, 0):
        out["note"] = (
            f"censored: {censored[0]} of {len(engine)} seeds on the engine, {censored[1]} of {len(reference)} "
            "on the reference did not decay within the run (the mean is not defined; lengthen the run)"
        )
        return out
    if fe.empty and fr.empty:
        out["verdict"], out["note"] = "not judged", "no value on either side (e.g. runs shorter than 3 periods)"
        return out
    if fe.empty or fr.empty:
        out["note"] = (
            f"no value on the {'engine' if fe.empty else 'reference'} (the other side has {max(len(fe), len(fr))})"
        )
        return out
    common = fe.index.intersection(fr.index)
    if len(common) >= 2:
        e, r = fe.loc[common].to_numpy(), fr.loc[common].to_numpy()
        scale = float(r.mean())
        narrow, wide = st.paired_interval(e, r, 1 - 2 * alpha), st.paired_interval(e, r, 1 - alpha)
        sd = float(np.std(e - r, ddof=1))
        if len(common) >= 3:
            out["pairing_gain"] = st.pairing(e, r, 1 - 2 * alpha).gain
    elif len(fe) >= 2 and len(fr) >= 2:
        e, r = fe.to_numpy(), fr.to_numpy()
        scale = float(r.mean())
        narrow, wide = st.welch_interval(e, r, 1 - 2 * alpha), st.welch_interval(e, r, 1 - alpha)
        sd = math.sqrt(float(np.var(e, ddof=1)) + float(np.var(r, ddof=1)))
    else:
        e, r = fe.to_numpy(), fr.to_numpy()
        out["reference_mean"], out["engine_mean"] = float(r.mean()), float(e.mean())
        out["difference"] = out["engine_mean"] - out["reference_mean"]
        out["relative_difference"] = out["difference"] / out["reference_mean"] if out["reference_mean"] else math.nan
        out["n"] = f"{len(fe)} + {len(fr)}"
        out["note"] = f"{len(fe)} seed(s) on the engine, {len(fr)} on the reference: an interval needs 2 on each side"
        return out
    if scale == 0:
        out["note"] = "the reference's mean is 0: no relative margin"
        return out
    narrow, wide = narrow.scaled(1 / scale), wide.scaled(1 / scale)
    out.update(
        n=narrow.n_text(),
        interval_kind=narrow.kind,
        reference_mean=scale,
        engine_mean=float(e.mean()),
        difference=float(e.mean() - r.mean()),
        relative_difference=narrow.estimate,
        ci90_low=narrow.low,
        ci90_high=narrow.high,
        ci95_low=wide.low,
        ci95_high=wide.high,
        tost_p=st.tost(narrow, margin).p,
        verdict=VERDICT[st.equivalence(narrow, wide, margin)],
        interval=narrow.format(2, unit="%", scale=100),
    )
    if out["verdict"] == "inconclusive":
        need = st.seeds_to_settle(narrow.estimate, sd / scale, margin, alpha, POWER, N_MAX)
        out["seeds_to_settle"] = need
        out["note"] = (
            f"settled by ~{need} seeds"
            if need <= N_MAX
            else f"not settled by {N_MAX} seeds (the difference sits on the margin)"
        ) + f" (measured difference {100 * narrow.estimate:+.2f} %, spread {100 * sd / scale:.2f} % per seed)"
    return out


def engine_agreement(
    runs: pd.DataFrame,
    reference: str,
    margins: dict[str, float],
    known: dict[str, dict[str, str]] | None = None,
    alpha: float = ALPHA,
) -> pd.DataFrame:
    """One row per study x case x engine (other than the reference) x measure of `margins`
    (measure -> relative margin): `judge` on the runs (one row per run, columns study, case,
    engine, seed, the measures, and `decayed` for the decay time).

    `known` (config `crosscheck.known_differences`: engine -> "study/case" -> text) names
    the measured cause of a difference found earlier; column `known_cause` carries it on
    the rows that do not agree, so the report says why (and an agreeing row says nothing)."""
    known = known or {}
    ref_runs = runs[runs["engine"] == reference]
    rows = []
    for (study, case, engine), g in runs.groupby(["study", "case", "engine"], sort=False):
        if engine == reference:
            continue
        rr = ref_runs[(ref_runs["study"] == study) & (ref_runs["case"] == case)]
        if rr.empty:
            raise ValueError(
                f"no {reference} result for {study}/{case}: the cross-check needs the reference on every case"
            )
        for measure, margin in margins.items():
            if measure not in runs:
                raise ValueError(f"crosscheck.margins names {measure!r}, which the runs table does not have")
            censored = (0, 0)
            if measure == "decay_time":
                censored = (int((~g["decayed"].astype(bool)).sum()), int((~rr["decayed"].astype(bool)).sum()))
            row = {"study": study, "case": case, "engine": engine, "measure": measure}
            row.update(judge(_side(g, measure), _side(rr, measure), margin, censored, alpha))
            row["known_cause"] = (
                "" if row["verdict"] == "agrees" else known.get(str(engine), {}).get(f"{study}/{case}", "")
            )
            rows.append(row)
    return pd.DataFrame(rows)


def case_verdicts(agreement: pd.DataFrame) -> pd.DataFrame:
    """The agreement table one row per study x case x engine: each measure's verdict
    (`<measure>_verdict`) and the case's, `verdict`: differs if a measure differs, agrees if
    every judged measure agrees, else inconclusive."""
    keys = ["study", "case", "engine"]
    if agreement.empty:
        return pd.DataFrame(columns=[*keys, "verdict"])
    wide = agreement.pivot_table(index=keys, columns="measure", values="verdict", aggfunc="first", sort=False)
    wide.columns = [f"{m}_verdict" for m in wide.columns]

    def overall(verdicts: pd.Series) -> str:
        judged = [v for v in verdicts if v != "not judged"]
        if "differs" in judged:
            return "differs"
        return "agrees" if judged and all(v == "agrees" for v in judged) else "inconclusive"

    wide["verdict"] = agreement.groupby(keys, sort=False)["verdict"].agg(overall)
    cause = agreement.groupby(keys, sort=False)["known_cause"].agg(lambda c: next((x for x in c if x), ""))
    wide["known_cause"] = cause
    return wide.reset_index()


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


def _order_resolved(g: pd.DataFrame, order: list[str], alpha: float = ALPHA) -> bool:
    """Whether each neighbour pair of the engine's order differs by Welch's t-test at level
    alpha after Holm's correction over the study's neighbour pairs (so the order is not a
    coin toss of the seeds). A case with a censored seed or fewer than 2 seeds cannot be."""

    def cell(case: str, column: str) -> float:
        return float(g[column].loc[case])  # via the column: g.loc[case, column] is typed as any scalar

    p = []
    for a, b in itertools.pairwise(order):
        if any(cell(c, "n_decayed") < max(cell(c, "n_seeds"), 2) for c in (a, b)):
            return False
        iv = st.welch_from_summary(
            cell(b, "decay_time_mean"),
            cell(b, "decay_time_std"),
            int(cell(b, "n_decayed")),
            cell(a, "decay_time_mean"),
            cell(a, "decay_time_std"),
            int(cell(a, "n_decayed")),
        )
        if iv.estimate <= 0:
            return False
        p.append(st.p_value(iv))
    return bool(np.all(st.holm(p) <= alpha))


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
