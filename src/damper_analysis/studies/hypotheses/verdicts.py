"""The hypothesis study's verdicts: each set's tests, stated in the study file before the
runs, applied to its runs (one engine, one measure at a time)."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import cast

import numpy as np
import pandas as pd

from damper_analysis.model.scene import required
from damper_analysis.studies.hypotheses.scores import seed_table
from damper_analysis.studies.hypotheses.spec import MEASURES, HypothesisSet, HypothesisStudy, Test
from damper_analysis.studies.tables import Study

# -- verdicts ---------------------------------------------------------------------------------------
#
# A comparison "T_a < T_b" is the paired t-test of the seed-paired differences T_a - T_b
# (results.statistics.paired_interval, 95 % paired t-CI); its p-values are Holm-corrected
# across the family of every comparison of one set on one engine and one measure, and a
# comparison is resolved when its corrected p is below ALPHA. A study whose calibration did
# not converge (not even within 2 standard errors of its seed mean) is not scored: its
# trend tests read cases at a C that does not reproduce the fit case. The tests are applied
# on the set's own measure and on the headline measure (the crossing), side by side.

ALPHA = 0.05
HEADLINE = "crossing"


@dataclass
class Comparison:
    a: str
    b: str
    estimate: float = math.nan
    interval: str = "no paired values"
    p: float = math.nan
    p_holm: float = math.nan

    @property
    def state(self) -> str:
        if not math.isfinite(self.p_holm) or self.p_holm >= ALPHA:
            return "not resolved"
        return "supported" if self.estimate < 0 else "refuted"

    def text(self) -> str:
        if not math.isfinite(self.p):
            return f"T({self.a}) - T({self.b}): {self.interval}"
        return f"T({self.a}) - T({self.b}) = {self.interval}, Holm p {self.p_holm:.2g}"


def paired_difference(runs: pd.DataFrame, col: str, a: str, b: str) -> tuple[float, float, int]:
    """(mean of T_a - T_b over the seeds both have, its standard error, n)."""
    t = seed_table(runs, col)
    if a not in t.index or b not in t.index:
        return math.nan, math.nan, 0
    d = (t.loc[a] - t.loc[b]).to_numpy(dtype=float)
    d = d[np.isfinite(d)]
    if len(d) < 2:
        return (float(d.mean()) if len(d) else math.nan), math.nan, len(d)
    return float(d.mean()), float(d.std(ddof=1) / math.sqrt(len(d))), len(d)


def compare(runs: pd.DataFrame, col: str, a: str, b: str) -> Comparison:
    """The paired t-test of T_a - T_b over the seeds both cases have (uncorrected p)."""
    from damper_analysis.results.statistics import p_value, paired_interval

    t = seed_table(runs, col)
    c = Comparison(a, b)
    if a not in t.index or b not in t.index:
        return c
    pair = pd.concat([t.loc[a], t.loc[b]], axis=1).dropna()
    if len(pair) < 2:
        c.interval = f"{len(pair)} seeds with both values (a case that did not decay has none)"
        return c
    iv = paired_interval(pair.iloc[:, 0].to_numpy(dtype=float), pair.iloc[:, 1].to_numpy(dtype=float))
    c.estimate, c.interval, c.p = iv.estimate, iv.format(3, "s"), p_value(iv)
    return c


def _comparisons(test: Test, g: pd.DataFrame, st: Study, col: str) -> list[Comparison]:
    if test.kind == "order":
        cases = [c for c in st.cases if c in set(g["case"])]
        paper = sorted(cases, key=lambda c: required(st.cases[c].paper_simulated, f"{st.name}/{c} paper.simulated"))
        return [compare(g, col, a, b) for a, b in itertools.pairwise(paper)]
    if test.kind == "faster":
        return [compare(g, col, *test.cases)]
    if test.kind == "any_faster":
        prefix, b = test.cases
        return [compare(g, col, c, b) for c in st.cases if c.startswith(prefix + "_")]
    return []


def _judge(test: Test, comps: list[Comparison]) -> tuple[str, str]:
    states = [c.state for c in comps]
    if test.kind == "order":
        verdict = (
            "refuted"
            if "refuted" in states
            else ("supported" if states and all(v == "supported" for v in states) else "not resolved")
        )
        return verdict, "; ".join(c.text() for c in comps)
    if test.kind == "faster":
        return states[0], comps[0].text()
    if not comps:
        return "not run", f"no {test.cases[0]}_* case"
    best = min(comps, key=lambda c: c.estimate if math.isfinite(c.estimate) else math.inf)
    if "supported" in states:
        return "supported", f"best {best.text()}"
    if all(v == "refuted" for v in states):
        return "refuted", f"all {len(comps)} slower; closest {best.text()}"
    return "not resolved", f"closest {best.text()}"


def calibration_ok(rec: dict | None) -> bool:
    """Whether a study's C reproduces its fit case: converged, or within 2 standard errors
    of its seed mean (no record: nothing was fitted, e.g. a set that takes another's C)."""
    return rec is None or bool(rec.get("converged") or rec.get("within_seed_noise"))


def _calibrated(rec: dict | None) -> tuple[str, str]:
    if rec is None:
        return "not run", "no calibration"
    text = f"C = {rec['value']:.4g} N s/m: {rec['achieved_decay_time']:.3f} s for {rec['target_decay_time']:g} s"
    if calibration_ok(rec):
        return "supported", text
    return ("refuted" if not rec.get("bracketed") else "not resolved"), text + " (" + rec.get("note", "") + ")"


def set_verdicts(s: HypothesisSet, g: pd.DataFrame, calibration: dict, measure: str) -> list[tuple[Test, str, str]]:
    """(test, verdict, evidence) of every test of a set on one engine's runs, read at
    `measure` (a test naming its own measure keeps it), Holm-corrected over the set's
    comparisons (see above)."""
    planned: list[tuple[Test, list[Comparison] | None]] = []
    for test in s.tests:
        if test.study not in s.studies or g[g["study"] == test.study].empty:
            planned.append((test, None))
            continue
        col = MEASURES[test.measure or measure]
        planned.append((test, _comparisons(test, g[g["study"] == test.study], s.studies[test.study], col)))
    family = [c for _, comps in planned if comps for c in comps]
    from damper_analysis.results.statistics import holm

    for c, adj in zip(family, holm([c.p for c in family]), strict=True):
        c.p_holm = float(adj)
    out = []
    for test, comps in planned:
        rec = calibration.get(test.study)
        if comps is None:
            out.append((test, "not run", f"{test.study} is not run by this set"))
        elif test.kind == "calibrated":
            out.append((test, *_calibrated(rec)))
        elif not calibration_ok(rec):
            assert rec is not None
            out.append(
                (
                    test,
                    "not scored",
                    f"the calibration did not converge (C = {rec['value']:.4g} N s/m gives "
                    f"{rec['achieved_decay_time']:.3f} s for {rec['target_decay_time']:g} s); read anyway: "
                    + _judge(test, comps)[1],
                )
            )
        else:
            out.append((test, *_judge(test, comps)))
    return out


def overall(states: list[str]) -> str:
    """A set's verdict: refuted if any test is, supported if all are, else not resolved."""
    if "refuted" in states:
        return "refuted"
    return "supported" if states and all(v == "supported" for v in states) else "not resolved"


def verdicts(hs: HypothesisStudy, runs: pd.DataFrame, calibrations: dict) -> pd.DataFrame:
    """One row per set x engine x measure x test, and one 'overall' row per set x engine x
    measure, on the set's own measure and on the headline measure (HEADLINE)."""
    rows = []
    for (name, engine), g in runs.groupby(["set", "engine"], sort=False):
        s = hs.set(cast(str, name))  # groupby keys are typed Hashable
        for measure in dict.fromkeys((s.measure, HEADLINE)):
            judged = set_verdicts(s, g, calibrations.get(s.calibration_owner(), {}), measure)
            base = {"set": name, "engine": engine, "measure": measure, "own_measure": measure == s.measure}
            for test, v, text in judged:
                rows.append({**base, "test": test.describe(), "verdict": v, "evidence": text})
            if judged:
                rows.append(
                    {**base, "test": "overall", "verdict": overall([v for _, v, _ in judged]), "evidence": s.hypothesis}
                )
    return pd.DataFrame(rows)
