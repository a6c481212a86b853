"""How far two runs of one released bed are apart, and where they part.

Two numerical settings of one engine (time step, contact softening) started from the same
bed at rest (studies/accuracy_deterministic.py makes it) follow the same trajectory up to
their discretisation error, until the bed's chaos has amplified that error to the size of
the motion itself. Compared row by row (the rows must fall at the same times: the settings'
steps divide the output interval exactly), with A0 the release amplitude |x(0)| and E0
the mechanical energy at the release:

    box(t)    = max over rows t' <= t of |x_a(t') - x_b(t')| / A0
    energy(t) = max over rows t' <= t of |D_a(t') - D_b(t')| / E0,   D = e_diss_total

(running maxima: the signed differences cross zero, their envelopes do not). Two settings
*part* at the first row where box(t) exceeds a criterion (`parting_time`); how long the
difference still tells the step is studies/accuracy_deterministic.py's question. SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from damper_analysis.results.trace import Trace

# Rows of two runs are the same output time when their times differ by less than this
# fraction of the output interval: rows of steps that divide the interval exactly fall at
# the same nominal times, and an engine whose clock sums its steps (YADE's O.time) reports
# them with a rounding of ~1e-16 per step, never a millionth of an interval.
SAME_TIME = 1e-6


class DivergenceError(ValueError):
    """Two traces that cannot be compared row by row; the message says why."""


@dataclass(frozen=True)
class Difference:
    """Running maxima of the differences of two runs (see the module docstring), per row."""

    t: np.ndarray
    box: np.ndarray
    energy: np.ndarray
    amplitude: float  # A0, m
    energy0: float  # E0, J

    def _row(self, when: float) -> int:
        """The last row at or before `when`."""
        i = int(np.searchsorted(self.t, when * (1 + 1e-12), side="right")) - 1
        if i < 0:
            raise DivergenceError(f"no row at or before t = {when} s (the first is at {self.t[0]} s)")
        return i

    def box_at(self, when: float) -> float:
        return float(self.box[self._row(when)])

    def energy_at(self, when: float) -> float:
        return float(self.energy[self._row(when)])

    def parting_time(self, criterion: float) -> float:
        """The first time the box displacements differ by more than `criterion` x A0
        (NaN if they never do within the runs)."""
        over = np.flatnonzero(self.box > criterion)
        return float(self.t[over[0]]) if len(over) else math.nan


def difference(a: Trace, b: Trace) -> Difference:
    """The row-by-row difference of run `a` from run `b` (b's release sets A0 and E0)."""
    ta, tb = a.table["t"].to_numpy(float), b.table["t"].to_numpy(float)
    if len(ta) != len(tb):
        raise DivergenceError(
            f"the runs have {len(ta)} and {len(tb)} rows; compare runs of one duration and output interval"
        )
    spacing = float(np.min(np.diff(tb))) if len(tb) > 1 else 1.0
    off = np.flatnonzero(np.abs(ta - tb) > SAME_TIME * spacing)
    if len(off):
        i = int(off[0])
        raise DivergenceError(
            f"row {i} is at t = {ta[i]!r} s in one run and {tb[i]!r} s in the other: the rows must fall at "
            "the same times (a step that divides the output interval exactly)"
        )
    for column in ("box_x", "e_diss_total"):
        if not (a.has(column) and b.has(column)):
            raise DivergenceError(f"a trace lacks the column {column!r}")
    xa, xb = a.table["box_x"].to_numpy(float), b.table["box_x"].to_numpy(float)
    amplitude = abs(float(xb[0]))
    energy0 = float(b.mechanical_energy()[0])
    if not (amplitude > 0 and energy0 > 0):
        raise DivergenceError(f"run b starts with A0 = {amplitude} m and E0 = {energy0} J; both must be > 0")
    da, db = a.table["e_diss_total"].to_numpy(float), b.table["e_diss_total"].to_numpy(float)
    return Difference(
        t=tb,
        box=np.maximum.accumulate(np.abs(xa - xb)) / amplitude,
        energy=np.maximum.accumulate(np.abs(da - db)) / energy0,
        amplitude=amplitude,
        energy0=energy0,
    )
