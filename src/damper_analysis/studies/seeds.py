"""Seeds chosen by the question: each case's packing seeds from the interval its question
needs and the spread a pilot ensemble measured (results/statistics.py does the counting).

The pipeline's `seeds` is either a list (every case runs those seeds) or a plan:

    seeds:
      pilot: docs/results/agreement/runs.csv   # an earlier ensemble's runs table
      question: equivalence                    # or half_width
      measures: {e_diss_3periods: 0.015, decay_time: 0.05}
      engines: [reference, liggghts]           # equivalence: the pair compared
      first: 101                               # seeds first, first + 1, ... (not the pilot's)
      min: 6
      max: 16
      reach: 2                                 # a measure needing > reach x max is out of reach

- `equivalence`: the seeds whose two one-sided tests (alpha, 90 % intervals) show the
  engines' paired difference inside +-margin (the measure's value, relative to the first
  engine's mean) with probability `power` when the true difference is 0, at the spread of
  the pilot's per-seed differences (`statistics.seeds_for_equivalence`);
- `half_width`: the seeds whose `level` t-interval of one engine's mean is no wider than
  +-half_width (relative) at the pilot's spread (`statistics.seeds_for_half_width`).

A case takes the largest count over the measures within reach, within [min, max] (the cap is
the budget); a measure that would need more than `reach` x max seeds is out of reach and
does not set the count (seeds spent on it would not settle it). The plan table says what
each question would have needed. The pilot's seeds are not reused:
a verdict comes from seeds that did not choose their own number, so its error rate is the
test's (a fixed n given the pilot). A pilot of few seeds gives a rough spread (2 degrees of
freedom on 3 seeds: the true spread may well be twice the measured), which is why the plan
says the spread it used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from damper_analysis.results import statistics as st

QUESTIONS = ("equivalence", "half_width")


@dataclass(frozen=True)
class SeedPlan:
    """A seed plan of the pipeline config (see the module docstring)."""

    pilot: str
    measures: dict[str, float]
    question: str = "equivalence"
    engines: tuple[str, ...] = ("reference",)
    first: int = 1
    min: int = 3
    max: int = 24
    reach: float = 2.0
    power: float = 0.8
    alpha: float = 0.05
    level: float = 0.95
    extra: dict = field(default_factory=dict)

    @classmethod
    def from_config(cls, spec: dict) -> SeedPlan:
        question = spec.get("question", "equivalence")
        if question not in QUESTIONS:
            raise ValueError(f"seeds.question {question!r}: one of {QUESTIONS}")
        engines = tuple(spec.get("engines") or ("reference",))
        if question == "equivalence" and len(engines) != 2:
            raise ValueError(f"seeds.engines {list(engines)}: an equivalence plan compares two engines")
        lo, hi = int(spec.get("min", 3)), int(spec.get("max", 24))
        if not 2 <= lo <= hi:
            raise ValueError(f"seeds.min {lo} and seeds.max {hi}: need 2 <= min <= max")
        return cls(
            pilot=str(spec["pilot"]),
            measures={str(k): float(v) for k, v in spec["measures"].items()},
            question=question,
            engines=engines,
            first=int(spec.get("first", 1)),
            min=lo,
            max=hi,
            reach=float(spec.get("reach", 2.0)),
            power=float(spec.get("power", 0.8)),
            alpha=float(spec.get("alpha", 0.05)),
            level=float(spec.get("level", 0.95)),
        )

    def seeds(self, n: int) -> list[int]:
        return list(range(self.first, self.first + n))


def _spread(pilot: pd.DataFrame, plan: SeedPlan, study: str, case: str, measure: str) -> tuple[float, int]:
    """The relative spread the question needs (sd of per-seed paired differences over the
    first engine's mean, or of one engine's values over its mean) and its pilot seeds."""
    rows = pilot[(pilot["study"] == study) & (pilot["case"] == case)]
    if measure not in rows:
        raise ValueError(f"seed plan: the pilot has no column {measure!r}")
    by = rows.pivot_table(index="seed", columns="engine", values=measure, aggfunc="first")
    if plan.question == "half_width":
        (engine,) = plan.engines[:1]
        v = by[engine].dropna() if engine in by else pd.Series(dtype=float)
        return (float(v.std(ddof=1) / abs(v.mean())), len(v)) if len(v) > 1 else (math.nan, len(v))
    a, b = plan.engines
    if a not in by or b not in by:
        return math.nan, 0
    pair = by[[a, b]].dropna()
    if len(pair) < 2:
        return math.nan, len(pair)
    d = (pair[b] - pair[a]) / pair[a].mean()
    return float(d.std(ddof=1)), len(pair)


def plan_table(plan: SeedPlan, pilot: pd.DataFrame, cases: list[tuple[str, str]]) -> pd.DataFrame:
    """One row per study x case x measure: the pilot's spread and seeds, the seeds the
    question needs, and the case's planned count (the largest, within [min, max])."""
    rows = []
    for study, case in cases:
        for measure, target in plan.measures.items():
            sd, n_pilot = _spread(pilot, plan, study, case, measure)
            if not math.isfinite(sd):
                need = plan.max  # no pilot spread: the budget's cap
            elif plan.question == "equivalence":
                need = st.seeds_for_equivalence(sd, target, 0.0, plan.alpha, plan.power, n_max=100_000)
            else:
                need = st.seeds_for_half_width(sd, target, plan.level, n_max=100_000)
            rows.append(
                {
                    "study": study,
                    "case": case,
                    "measure": measure,
                    "question": plan.question,
                    "target": target,
                    "pilot_spread": sd,
                    "pilot_n": n_pilot,
                    "needed": need,
                }
            )
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    out["in_reach"] = out["needed"] <= plan.reach * plan.max
    wanted = out["needed"].where(out["in_reach"], plan.min)
    case_n = wanted.groupby([out["study"], out["case"]], sort=False).transform("max")
    out["planned"] = np.clip(case_n, plan.min, plan.max).astype(int)
    out["capped"] = out["needed"] > out["planned"]
    return out


def planned_seeds(
    plan: SeedPlan, pilot: pd.DataFrame, cases: list[tuple[str, str]]
) -> dict[tuple[str, str], list[int]]:
    """(study, case) -> the seeds it runs under `plan`."""
    table = plan_table(plan, pilot, cases)
    counts = table.groupby(["study", "case"], sort=False)["planned"].first()
    return {(s, c): plan.seeds(int(counts[(s, c)])) for s, c in cases}
