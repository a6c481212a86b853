"""A measured rig trace beside a simulation (`damper metrics RUN --measured FILE`).

The file is a CSV whose header states each column's unit in brackets: a time column
`t [s]` (or `[ms]`) and one of a displacement `x [m]` (`[mm]`, `[um]`) or an
acceleration `a [m/s^2]` (`[g]`, 9.80665 m/s^2), e.g.

    t [s],x [mm]
    0.000,5.00
    0.001,4.93

The same metrics as a simulation's are computed from it (results.metrics on a trace of
t and box_x). An acceleration is read as the displacement -a / omega^2 of the oscillation
at its mean period (from the zero crossings): the peak ratios, and so the decrement,
damping ratio and decay times, are those of the acceleration itself; only the amplitude
axis assumes one dominant frequency.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from damper_analysis.results.trace import Trace

STANDARD_GRAVITY = 9.80665  # m/s^2, the unit g (CGPM 1901)
UNITS = {
    "t": {"s": 1.0, "ms": 1e-3},
    "x": {"m": 1.0, "mm": 1e-3, "um": 1e-6},
    "a": {"m/s^2": 1.0, "m/s2": 1.0, "g": STANDARD_GRAVITY},
}
# The sampling a rig trace may have: 1 GHz to one sample in 1,000 s; beyond, the
# numbers (a 1e-300 s time scale) break the envelope fit, not just the physics.
MIN_SAMPLE_S, MAX_SAMPLE_S = 1e-9, 1e3
HEADER = re.compile(r"^\s*(\w+)\s*\[\s*([^\]]+?)\s*\]\s*$")


class MeasuredError(ValueError):
    """A measured file that cannot be read; the message names the file, column and what is allowed."""


@dataclass(frozen=True)
class Measured:
    """A measured trace in SI: times (s), displacement (m) and what it was read from."""

    path: Path
    t: np.ndarray
    x: np.ndarray
    quantity: str  # "displacement" or "acceleration"

    def trace(self) -> Trace:
        meta = {"engine": "measured", "scene": self.path.name, "source": str(self.path), "quantity": self.quantity}
        return Trace(pd.DataFrame({"t": self.t, "box_x": self.x}), meta)


def _columns(path: Path, table: pd.DataFrame) -> dict[str, tuple[str, float]]:
    found: dict[str, tuple[str, float]] = {}
    for col in table.columns:
        m = HEADER.match(str(col))
        if not m or m.group(1) not in UNITS:
            raise MeasuredError(
                f"{path}: column {col!r} is not 'name [unit]' with name t, x or a "
                f"(units: t {list(UNITS['t'])}, x {list(UNITS['x'])}, a {list(UNITS['a'])})"
            )
        name, unit = m.group(1), m.group(2)
        if unit not in UNITS[name]:
            raise MeasuredError(
                f"{path}: column {col!r}: unit {unit!r} unknown for {name}; allowed: {list(UNITS[name])}"
            )
        found[name] = (str(col), UNITS[name][unit])
    if "t" not in found or len(found) != 2:
        raise MeasuredError(f"{path}: needs a time column t [s] and exactly one of x [m] or a [m/s^2]")
    return found


def read_measured(path: str | Path) -> Measured:
    """A measured CSV as SI arrays (MeasuredError naming the file and column if it cannot be used)."""
    path = Path(path)
    try:
        table = pd.read_csv(path)
    except (OSError, UnicodeDecodeError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        raise MeasuredError(f"{path}: not a readable CSV ({str(err).strip().splitlines()[0]})") from None
    cols = _columns(path, table)
    values = {}
    for name, (col, scale) in cols.items():
        v = pd.to_numeric(table[col], errors="coerce").to_numpy(dtype=float)
        if not np.isfinite(v).all():
            row = int(np.argmax(~np.isfinite(v)))
            raise MeasuredError(
                f"{path}: column {col!r} row {row + 1} is {table[col].iloc[row]!r}, not a finite number"
            )
        values[name] = v * scale
    t = values["t"]
    if len(t) < 16 or np.any(np.diff(t) <= 0):
        raise MeasuredError(f"{path}: t must increase strictly over at least 16 rows (got {len(t)} rows)")
    step = float(np.median(np.diff(t)))
    if not MIN_SAMPLE_S <= step <= MAX_SAMPLE_S:
        raise MeasuredError(
            f"{path}: t advances {step:.3g} s a row; a rig samples every {MIN_SAMPLE_S:g} to {MAX_SAMPLE_S:g} s "
            "(is the unit in the header right?)"
        )
    t = t - t[0]
    if "x" in values:
        return Measured(path, t, values["x"], "displacement")
    a = values["a"] - np.mean(values["a"])  # an accelerometer's offset (gravity, bias) is not motion
    from damper_analysis.results.metrics import period

    T = period(t, a)
    if not math.isfinite(T):
        raise MeasuredError(f"{path}: the acceleration does not cross zero twice; no period to convert it with")
    return Measured(path, t, -a / (2 * math.pi / T) ** 2, "acceleration")
