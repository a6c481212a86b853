"""Replication of verdicts: a verdict is established only when a second sample of packing
seeds, disjoint from the first, gives the same resolved verdict.

The hypothesis study (studies/hypotheses/) judges each stated test by seed-paired
t-tests, Holm-corrected across the set's comparisons; run again on other seeds (config
`hypotheses.seeds`) it gives a second verdicts table, and `replication` sets the two side
by side: *established* (supported twice, or refuted twice), *flipped* (supported on one
sample, refuted on the other: not reproducible), *not replicated* (resolved on one sample
only: not reproducible either), or *not resolved on either*. A verdict the first sample
could not score ("not run", "not scored") is carried as it is.
"""

from __future__ import annotations

import pandas as pd

RESOLVED = ("supported", "refuted")
KEYS = ["set", "engine", "measure", "test"]


def replicates(first: str, second: str) -> str:
    """Whether a verdict on a first seed sample replicates on a second, disjoint one."""
    if first in RESOLVED and first == second:
        return "established"
    if {first, second} == set(RESOLVED):
        return "flipped"
    if first in RESOLVED or second in RESOLVED:
        return "not replicated"
    if first == second == "not resolved":
        return "not resolved on either"
    return f"{first} / {second}"


def replication(first: pd.DataFrame, second: pd.DataFrame, keys: list[str] | None = None) -> pd.DataFrame:
    """One row per `keys` present in both verdict tables (column verdict): the verdict on
    each sample and `replication` (see `replicates`)."""
    keys = [k for k in (keys or KEYS) if k in first and k in second]
    merged = first[[*keys, "verdict"]].merge(second[[*keys, "verdict"]], on=keys, suffixes=("_first", "_second"))
    merged["replication"] = [replicates(a, b) for a, b in zip(merged["verdict_first"], merged["verdict_second"])]
    return merged
