"""Forced response of a fill from its force on the box (the trace's `f_particles`).

Over whole cycles of the forcing period T the fill's x force on the box is fitted, by
linear least squares, to an equivalent mass and dashpot moving with the box:

    F_p(t) = -m_eff X''(t) - c_eff X'(t)

(the equivalent linearisation a particle damper is characterised by: M. Y. Yang, Development
of master design curves for particle impact dampers, PhD thesis, Penn State 2003, reads
effective mass and damping from the measured force of a shaken enclosure; Friend & Kinra
2000, J. Sound Vib. 233, 93-118, report the loss per cycle against acceleration level).
X' is the trace's box_v and X'' its time derivative (central differences: a relative
error (omega h)^2 / 6 at output interval h, 7e-4 at 100 rows per cycle).

The energy dissipated per cycle is the work the box does on the fill over whole cycles,
W = -(1/n) int F_p X' dt (in steady state the fill's stored energy is periodic, so this
is what the fill dissipates; for a sinusoid W = pi c_eff A^2 omega). The loss factor
follows the energy convention eta = W / (2 pi U) (Lazan 1968, Damping of Materials and
Members in Structural Mechanics; Ungar & Kerwin 1962, JASA 34, 954), with the reference
energy U = 1/2 m_fill (A omega)^2, the kinetic energy of the fill moving rigidly with the
box (a stated reference: the fill stores no elastic energy of its own worth naming). So
eta = c_eff / (m_fill omega) for a sinusoidal drive.

A force-driven box (excitation kind `force`, F = F0 sin(omega t) on the box on its spring)
is read by its steady response instead: X(t) = a sin(omega t) + b cos(omega t) fitted by
least squares over whole cycles after a skipped start transient, amplitude sqrt(a^2 + b^2)
and lag phi = atan2(-b, a) behind the force (`steady_response`); for the empty box the
closed form is model.derived.steady_amplitude / steady_phase. The amplitude reduction of a
fill at a frequency is 1 - X_with / X_without (`amplitude_reduction`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np


@dataclass(frozen=True)
class Drive:
    """The box's harmonic drive: X = A sin(2 pi f t), and the fill's mass (kg)."""

    frequency: float
    amplitude: float
    fill_mass: float

    @property
    def omega(self) -> float:
        return 2 * math.pi * self.frequency

    @property
    def reference_energy(self) -> float:
        """U = 1/2 m_fill (A omega)^2, J: the fill moving rigidly with the box."""
        return 0.5 * self.fill_mass * (self.amplitude * self.omega) ** 2


@dataclass(frozen=True)
class ForcedResponse:
    """The fill's equivalent mass and dashpot over whole cycles, and its losses."""

    effective_mass: float  # kg
    effective_damping: float  # N s/m
    effective_mass_ratio: float  # m_eff / m_fill
    energy_per_cycle: float  # J, work of the box on the fill per cycle
    loss_factor: float  # W / (2 pi U)
    peak_force: float  # N, max |F_p| over the fitted cycles
    fit_residual: float  # rms(F_p - fit) / rms(F_p)
    cycles: int
    t_start: float  # s, the first fitted time

    def as_dict(self) -> dict:
        return asdict(self)


def loss_factor(energy_per_cycle: float, drive: Drive) -> float:
    """eta = W / (2 pi U), U = 1/2 m_fill (A omega)^2 (the convention of this module's doc)."""
    return energy_per_cycle / (2 * math.pi * drive.reference_energy)


def whole_cycles(t: np.ndarray, period: float, skip: int = 1) -> tuple[float, float, int]:
    """(start, end, n) of the whole cycles from `skip` periods on (the first cycles hold
    the release transient); n = 0 if there is none. A last row that falls short of a
    period's end by less than a hundredth of a row interval (the run's steps are whole
    steps of dt) still closes that cycle."""
    h = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    n = int((t[-1] + 0.01 * h) / period) - skip
    return skip * period, (skip + max(n, 0)) * period, max(n, 0)


def _fit_window(t: np.ndarray, period: float, skip: int) -> tuple[float, float, int, np.ndarray] | None:
    """(start, end, n, rows) of the whole cycles after `skip` periods (`whole_cycles`) and
    the mask of the trace rows inside them (a row at either end within 1e-9 of the end
    time counts); None when no whole cycle or fewer than 8 rows are left to fit."""
    t0, t1, n = whole_cycles(t, period, skip)
    rows = (t >= t0 - 1e-9 * t1) & (t <= t1 + 1e-9 * t1)
    if n < 1 or rows.sum() < 8:
        return None
    return t0, t1, n, rows


def _integral(t: np.ndarray, y: np.ndarray, t0: float, t1: float) -> float:
    """Trapezoid of y from t0 to t1 (the ends interpolated)."""
    inside = (t > t0) & (t < t1)
    tt = np.concatenate([[t0], t[inside], [t1]])
    yy = np.concatenate([[np.interp(t0, t, y)], y[inside], [np.interp(t1, t, y)]])
    return float(np.sum(0.5 * (yy[1:] + yy[:-1]) * np.diff(tt)))


def forced_response(
    t: np.ndarray, v: np.ndarray, force: np.ndarray, drive: Drive, skip: int = 1
) -> ForcedResponse | None:
    """The least-squares m_eff, c_eff of F_p = -m_eff X'' - c_eff X' over the whole
    cycles after `skip` periods, with the work per cycle and the loss factor; None when
    the trace holds no whole cycle after the skipped ones."""
    window = _fit_window(t, 1.0 / drive.frequency, skip)
    if window is None:
        return None
    t0, t1, n, rows = window
    a = np.gradient(v, t, edge_order=2)
    tt, vv, aa, ff = t[rows], v[rows], a[rows], force[rows]
    design = np.column_stack([-aa, -vv])
    (m_eff, c_eff), *_ = np.linalg.lstsq(design, ff, rcond=None)
    fit = design @ np.array([m_eff, c_eff])
    rms = float(np.sqrt(np.mean(ff**2)))
    work = -_integral(t, force * v, t0, t1) / n
    return ForcedResponse(
        effective_mass=float(m_eff),
        effective_damping=float(c_eff),
        effective_mass_ratio=float(m_eff / drive.fill_mass) if drive.fill_mass > 0 else math.nan,
        energy_per_cycle=work,
        loss_factor=loss_factor(work, drive) if drive.fill_mass > 0 else math.nan,
        peak_force=float(np.max(np.abs(ff))),
        fit_residual=float(np.sqrt(np.mean((ff - fit) ** 2)) / rms) if rms > 0 else math.nan,
        cycles=n,
        t_start=float(tt[0]),
    )


@dataclass(frozen=True)
class SteadyResponse:
    """The steady harmonic part of a force-driven box's displacement."""

    amplitude: float  # m, sqrt(a^2 + b^2) of X = a sin(omega t) + b cos(omega t) (+ offset)
    phase: float  # rad, lag behind the force F0 sin(omega t), atan2(-b, a)
    fit_residual: float  # rms(X - fit) / rms(X - offset)
    cycles: int
    t_start: float  # s, the first fitted time

    def as_dict(self) -> dict:
        return asdict(self)


def steady_response(t: np.ndarray, x: np.ndarray, frequency: float, skip: int) -> SteadyResponse | None:
    """X = a sin(omega t) + b cos(omega t) + c by least squares over the whole cycles after
    `skip` periods (the start transient: it decays as exp(-zeta omega_n t), so the caller
    skips enough periods for it to fall below its tolerance); None if no whole cycle is left."""
    window = _fit_window(t, 1.0 / frequency, skip)
    if window is None:
        return None
    _, _, n, rows = window
    w = 2 * math.pi * frequency
    tt, xx = t[rows], x[rows]
    design = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones_like(tt)])
    (a, b, c), *_ = np.linalg.lstsq(design, xx, rcond=None)
    rms = float(np.sqrt(np.mean((xx - c) ** 2)))
    return SteadyResponse(
        amplitude=float(math.hypot(a, b)),
        phase=float(math.atan2(-b, a)),
        fit_residual=float(np.sqrt(np.mean((xx - design @ np.array([a, b, c])) ** 2)) / rms) if rms > 0 else math.nan,
        cycles=n,
        t_start=float(tt[0]),
    )


def steady_skip(t_end: float, frequency: float) -> int:
    """The default start transient skipped by the metrics: the first half of the run's
    whole cycles (at least one), the fit taking the second half."""
    n = int(t_end * frequency + 1e-6)
    return max(1, n // 2)


def amplitude_reduction(with_fill: float, without_fill: float) -> float:
    """1 - X_with / X_without: the fill's reduction of the steady amplitude at one frequency."""
    return 1.0 - with_fill / without_fill
