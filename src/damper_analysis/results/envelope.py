"""The envelope of a free decay, read whole: half-cycle peaks, the threshold crossing, and
a two-regime fit.

A particle damper's free decay has two regimes (docs/results/hypotheses/README.md; docs/design.md "The standard
trace"). While the box acceleration exceeds about mu g (amplitude above ~ mu g / omega^2)
the bed slides and collides: the amplitude falls fast, by a friction-like step per half
cycle plus a part proportional to the amplitude. Below it the bed moves with the box and
the decay is the slow exponential of the box damper C (and what is left of the contacts)
on the whole mass. The model, continuous at the knee (t_k, A_k):

    active, t < t_k:   dA/dt = -(r + lambda_a A)
                       A(t) = A0 exp(-lambda_a t) - r (1 - exp(-lambda_a t)) / lambda_a
                       (lambda_a -> 0: A0 - r t)
    tail,   t > t_k:   dA/dt = -lambda_t A,   A(t) = A_k exp(-lambda_t (t - t_k))

with r, lambda_a, lambda_t >= 0 and t measured from the release. A Coulomb force F on an
oscillator of stiffness k takes 2F/k off the amplitude every half period pi/omega, so a
pure friction decay has r = 2 F omega / (pi k) (e.g. Inman, Engineering Vibration, 2.7);
a viscous ratio zeta gives lambda = zeta omega. The time to fall from A1 to A2 in the
active regime is ln(1 + lambda_a (A1 - A2) / (r + lambda_a A2)) / lambda_a.

The fit is a robust least-squares fit (soft-L1 loss, scipy.optimize.least_squares) of
log A to the half-cycle peaks, from the release down to a floor (the first peak below it
and EXTRA_PEAKS more), started from the best knee of a scan over the peaks. The decay
measures (envelope_metrics) put the floor at the threshold they read: the fit window ends
at an amplitude, not at the end of the run, so a study run and a calibration trial cut
shorter fit the same peaks whenever both reach the floor (a run that ends first is
flagged `fit_window_censored`); a time below the floor is read from the fitted tail and
flagged as an extrapolation.

The knee of the decay measures is one physical event, the same in every case: the end of
the phase in which the fill dissipates more than the box damper (dissipation_knee). The
fit's own knee t_k is a parameter of the envelope model; it is weakly identified where
the active phase is short or nearly exponential (its r ~ 0, lambda_a ~ lambda_t) and is
kept as `fit_knee_time` only.
Residuals are in log amplitude so that the tail, 10-100 x smaller than the release, weighs
as much as the active phase; the soft-L1 scale LOSS_SCALE (5 % in amplitude) lets a peak
kicked up by an impact count less than a quadratic loss would.

A half cycle cut by the end of the run is not a peak (its maximum is wherever the run
stopped); the peaks here are those of complete half cycles.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np

from damper_analysis.model.scene import required

if TYPE_CHECKING:
    from scipy.optimize import OptimizeResult

    from damper_analysis.model.scene import Scene

# Fit range of fit_envelope when called alone: peaks down to this fraction of the initial
# amplitude (the decay measures put the floor at their threshold instead).
FIT_FLOOR = 0.005
# Peaks fitted below the floor (the decay measures'): the threshold is bracketed by data
# and the tail is fitted on more than the one peak that crossed it.
EXTRA_PEAKS = 5
# dissipation_knee compares the fill's and the damper's dissipation over this many half
# cycles at a time (one period and a half cycle's noise of a single impact averaged out).
KNEE_WINDOW = 4
# Soft-L1 loss scale in log amplitude: residuals beyond ~5 % are down-weighted.
LOSS_SCALE = 0.05
# A fit needs this many peaks (5 parameters).
MIN_PEAKS = 6
# Zero crossings with hysteresis: the swing after a sign change must reach this fraction
# of the previous half cycle's peak (a free decay loses at most ~30 % per half cycle).
HYSTERESIS = 0.1


def _half_cycles(x: np.ndarray) -> np.ndarray:
    """Start indices of the half cycles of x, and len(x) last. A sign change counts as a
    zero crossing only if the excursion to the other side that follows it reaches
    HYSTERESIS of the peak of the half cycle it ends (a Schmitt trigger): noise or an
    impact ripple that flicks x across zero near a crossing does not start a half cycle."""
    a = np.abs(x)
    cand = np.flatnonzero(np.signbit(x[1:]) != np.signbit(x[:-1])) + 1
    ends = np.concatenate([cand, [len(x)]])
    starts = [0]
    peak = a[0]
    k = 0
    while k < len(cand):
        c = cand[k]
        # the excursion after c lasts until the next sign change
        swing = a[c : ends[k + 1]].max()
        if swing >= HYSTERESIS * peak:
            starts.append(c)
            peak = swing
            k += 1
        else:
            # a flick: it and the change back are not crossings; the half cycle goes on
            peak = max(peak, a[c : ends[min(k + 2, len(cand))]].max())
            k += 2
    return np.array([*starts, len(x)])


def half_cycle_peaks(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Times and heights of the half-cycle peaks of |x|.

    The first half cycle starts at the release (t = 0): its peak is the initial amplitude
    for a release from a displacement, else the largest |x| in it. Every later, complete half
    cycle (between two zero crossings, interpolated between samples) is read by a
    sinusoid fitted over its middle third in phase (+-60 degrees about its midpoint,
    a cos + b sin at the half cycle's own frequency pi / duration): its peak is
    hypot(a, b) at the fitted crest. This averages the impact ripple and the output
    sampling that a single largest sample would keep. A half cycle cut by the end of the
    run is not a peak (its maximum is wherever the run stopped)."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    a = np.abs(x)
    if len(a) == 0:
        return t[:0], a
    bounds = _half_cycles(x)
    # The release half cycle: a release from a displacement peaks at t = 0 (later samples
    # above |x(0)| by less than 1 % are impact ripple); from a velocity, at its maximum.
    k = int(np.argmax(a[: bounds[1]]))
    if a[k] <= 1.01 * a[0]:
        k = 0
    tp, ap = [t[k]], [a[k]]
    crossings = [_crossing(t, x, c) for c in bounds[1:-1]]
    for i in range(len(crossings) - 1):
        ta, tb = crossings[i], crossings[i + 1]
        lo, hi = bounds[i + 1], bounds[i + 2]
        tc, peak = _crest(t[lo:hi], x[lo:hi], ta, tb)
        tp.append(tc)
        ap.append(peak)
    return np.array(tp), np.array(ap)


def _crossing(t: np.ndarray, x: np.ndarray, c: int) -> float:
    """Zero crossing between samples c - 1 and c, linearly interpolated."""
    x0, x1 = x[c - 1], x[c]
    return float(t[c - 1] + (t[c] - t[c - 1]) * (x0 / (x0 - x1) if x0 != x1 else 0.5))


def _crest(t: np.ndarray, x: np.ndarray, ta: float, tb: float) -> tuple[float, float]:
    """Crest time and height of one half cycle between zero crossings ta and tb (see
    half_cycle_peaks); the largest sample if the middle third holds fewer than 5."""
    omega = math.pi / (tb - ta)
    mid = 0.5 * (ta + tb)
    u = omega * (t - mid)
    win = np.abs(u) <= math.pi / 3
    if np.count_nonzero(win) < 5:
        k = int(np.argmax(np.abs(x)))
        return float(t[k]), float(abs(x[k]))
    design = np.column_stack([np.cos(u[win]), np.sin(u[win])])
    (ca, sb), *_ = np.linalg.lstsq(design, x[win], rcond=None)
    sign = 1.0 if ca >= 0 else -1.0
    return float(mid + math.atan2(sign * sb, sign * ca) / omega), float(math.hypot(ca, sb))


def crossing_time(t: np.ndarray, x: np.ndarray, threshold: float) -> float:
    """Time at which the peak envelope of |x| drops below threshold x |x(0)| for good,
    interpolated between the last peak above and the next one as an exponential (linear
    in log amplitude, exact for a viscous tail); NaN if the run ends before it does.

    A motion that stops crossing zero (an overdamped creep) decays when |x| itself last
    exceeds the limit."""
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    tp, ap = half_cycle_peaks(t, x)
    if len(ap) == 0 or ap[0] == 0:
        return math.nan
    limit = threshold * ap[0]
    above = np.flatnonzero(ap >= limit)
    last = above[-1]
    if last == len(ap) - 1:
        # No complete half cycle after the last peak above: decayed only if the motion
        # after it creeps below the limit (no zero crossing left) and ends there.
        after = np.flatnonzero(t > tp[last])
        if len(after) == 0 or abs(x[-1]) >= limit or np.any(np.signbit(x[after]) != np.signbit(x[after[0]])):
            return math.nan
        return float(t[np.flatnonzero(np.abs(x) >= limit)[-1]])
    t0, t1, a0, a1 = tp[last], tp[last + 1], ap[last], ap[last + 1]
    if a1 <= 0:
        return float(t0 + (a0 - limit) / a0 * (t1 - t0))
    return float(t0 + math.log(a0 / limit) / math.log(a0 / a1) * (t1 - t0))


def _relax(rate: np.ndarray | float, t: np.ndarray | float) -> np.ndarray:
    """(1 - exp(-rate t)) / rate, and its limit t at rate 0."""
    rate = np.asarray(rate, dtype=float)
    t = np.asarray(t, dtype=float)
    small = np.abs(rate * t) < 1e-9
    safe = np.where(small, 1.0, rate)
    return np.where(small, t * (1 - 0.5 * rate * t), -np.expm1(-safe * t) / safe)


def active_amplitude(t: np.ndarray | float, a0: float, r: float, lam: float) -> np.ndarray:
    """A(t) of dA/dt = -(r + lam A), A(0) = a0."""
    return a0 * np.exp(-lam * np.asarray(t, dtype=float)) - r * _relax(lam, t)


def active_time(a1: float, a2: float, r: float, lam: float) -> float:
    """Time to fall from a1 to a2 (< a1) under dA/dt = -(r + lam A); inf if it never does."""
    if a2 >= a1:
        return 0.0
    drive = r + lam * a2
    if drive <= 0:
        return math.inf
    u = lam * (a1 - a2) / drive
    return math.log1p(u) / lam if lam > 0 and u > 1e-12 else (a1 - a2) / drive


@dataclass(frozen=True)
class EnvelopeFit:
    """The two-regime envelope of one free decay (SI: m, s, m/s, 1/s)."""

    amplitude0: float  # the model's A at the release (t = 0)
    friction_rate: float  # r, m/s
    active_rate: float  # lambda_a, 1/s
    knee_time: float  # t_k, s from the release
    tail_rate: float  # lambda_t, 1/s
    knee_amplitude: float  # A_k = A(t_k)
    t_first: float  # fit range: first and last peak used
    t_last: float
    amplitude_last: float  # the last fitted peak
    n_peaks: int
    n_active: int  # fitted peaks before the knee
    rms: float  # rms of the log-amplitude residuals
    converged: bool
    # standard errors from the Gauss-Newton covariance at the optimum, (J^T J)^-1 s^2 with
    # s^2 the residual variance (delta method for A_k); NaN when a rate sits on its bound
    friction_rate_se: float = math.nan
    active_rate_se: float = math.nan
    knee_time_se: float = math.nan
    tail_rate_se: float = math.nan
    knee_amplitude_se: float = math.nan

    @property
    def active_duration(self) -> float:
        """Time from the first fitted peak (the release) to the knee."""
        return self.knee_time - self.t_first

    def amplitude(self, t: np.ndarray | float) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        act = active_amplitude(t, self.amplitude0, self.friction_rate, self.active_rate)
        tail = self.knee_amplitude * np.exp(-self.tail_rate * (t - self.knee_time))
        return np.where(t < self.knee_time, act, tail)

    def time_to(self, amplitude: float) -> float:
        """When the model falls to `amplitude` (inf if its tail never does)."""
        if amplitude >= self.amplitude0:
            return 0.0
        if amplitude >= self.knee_amplitude:
            return active_time(self.amplitude0, amplitude, self.friction_rate, self.active_rate)
        if self.tail_rate <= 0:
            return math.inf
        return self.knee_time + math.log(self.knee_amplitude / amplitude) / self.tail_rate

    def as_dict(self) -> dict:
        return {**asdict(self), "active_duration": self.active_duration}


_NAN = math.nan
NAN_FIT = EnvelopeFit(_NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, 0, 0, _NAN, False)


def _model(p: np.ndarray, t: np.ndarray) -> np.ndarray:
    a0, r, lam_a, t_k, lam_t = p
    a_k = float(active_amplitude(t_k, a0, r, lam_a))
    act = active_amplitude(t, a0, r, lam_a)
    tail = a_k * np.exp(-lam_t * (t - t_k))
    return np.where(t < t_k, act, tail)


def _log_residuals(p: np.ndarray, t: np.ndarray, log_a: np.ndarray, floor: float) -> np.ndarray:
    # a model that dips to zero or below before its knee is clamped at a tiny amplitude,
    # which gives a large residual (the optimiser moves away) instead of a NaN
    return np.log(np.maximum(_model(p, t), floor)) - log_a


def _active_guess(t: np.ndarray, a: np.ndarray) -> tuple[float, float, float]:
    """(A0, r, lambda_a) of the active law fitted to peaks (t, a): for each lambda_a on a
    grid, A is linear in (A0, r); weighted by 1/a (relative residuals), r >= 0."""
    best = (math.inf, float(a[0]), 0.0, 0.0)
    span = max(t[-1] - t[0], 1e-12)
    for lam in [0.0, *np.geomspace(0.05, 50.0, 25) / span]:
        e, phi = np.exp(-lam * t), _relax(lam, t)
        w = 1.0 / a
        design = np.column_stack([e * w, -phi * w])
        coef, *_ = np.linalg.lstsq(design, a * w, rcond=None)
        a0, r = coef
        if r < 0:  # friction cannot push: pure viscous
            r = 0.0
            a0 = float(np.sum(e * a * w * w) / np.sum(e * e * w * w))
        model = a0 * e - r * phi
        if np.any(model <= 0):
            continue
        cost = float(np.sum(np.log(model / a) ** 2))
        if cost < best[0]:
            best = (cost, float(a0), float(r), float(lam))
    return best[1], best[2], best[3]


def _starts(t: np.ndarray, a: np.ndarray, keep: int = 3) -> list[np.ndarray]:
    """Starting points from a scan of the knee over the peaks: for each split (>= 2
    active peaks, >= 2 tail peaks), the active law and an exponential tail fitted apart,
    the knee where they meet; the `keep` splits of least cost, and the two one-regime
    limits (knee at the first or the last peak)."""
    n = len(t)
    log_a = np.log(a)
    cands = []
    for j in range(2, n - 1):
        a0, r, lam_a = _active_guess(t[:j], a[:j])
        slope, icpt = np.polyfit(t[j:], log_a[j:], 1)
        lam_t = max(-slope, 0.0)
        # the knee: where the active law meets the tail line, between the split's peaks
        grid = np.linspace(t[j - 1], t[j], 21)
        gap = np.abs(np.log(np.maximum(active_amplitude(grid, a0, r, lam_a), 1e-300)) - (icpt - lam_t * grid))
        t_k = float(grid[int(np.argmin(gap))])
        p = np.array([a0, r, lam_a, t_k, lam_t])
        cost = float(np.sum(_log_residuals(p, t, log_a, 1e-300) ** 2))
        if math.isfinite(cost):
            cands.append((cost, p))
    cands.sort(key=lambda c: c[0])
    starts = [p for _, p in cands[:keep]]
    a0, r, lam_a = _active_guess(t, a)
    starts.append(np.array([a0, r, lam_a, t[-1], 0.0]))
    slope, icpt = np.polyfit(t, log_a, 1)
    starts.append(np.array([math.exp(icpt), 0.0, 0.0, t[0], max(-slope, 0.0)]))
    return starts


def fit_envelope(t: np.ndarray, x: np.ndarray, *, floor: float = FIT_FLOOR, extra: int = 0) -> EnvelopeFit:
    """The two-regime fit of the half-cycle peaks of a free decay (see the module
    docstring): the peaks from the release down to floor x the initial amplitude, and the
    first `extra` peaks below it; NAN_FIT when fewer than MIN_PEAKS peaks lie in the range."""
    from scipy.optimize import least_squares

    tp, ap = half_cycle_peaks(t, x)
    if len(ap) == 0 or ap[0] <= 0:
        return NAN_FIT
    below = np.flatnonzero(ap < floor * ap[0])
    end = min(below[0] + extra, len(ap)) if len(below) else len(ap)
    tp, ap = tp[:end], ap[:end]
    if len(ap) < MIN_PEAKS:
        return NAN_FIT
    log_a = np.log(ap)
    span = tp[-1] - tp[0]
    lo = np.array([0.5 * ap[0], 0.0, 0.0, tp[0], 0.0])
    hi = np.array([2.0 * ap[0], np.inf, np.inf, tp[-1], np.inf])
    scale = np.array([ap[0], ap[0] / span, 1.0 / span, span, 1.0 / span])
    tiny = 1e-6 * ap[-1]
    best = None
    for p0 in _starts(tp, ap):
        p0 = np.clip(p0, lo, hi)
        res = least_squares(
            _log_residuals,
            p0,
            bounds=(lo, hi),
            x_scale=scale,
            loss="soft_l1",
            f_scale=LOSS_SCALE,
            args=(tp, log_a, tiny),
            xtol=1e-12,
            ftol=1e-12,
            gtol=1e-12,
            max_nfev=2000,
        )
        if best is None or res.cost < best.cost:
            best = res
    assert best is not None  # _starts gives at least one start
    a0, r, lam_a, t_k, lam_t = (float(v) for v in best.x)
    a_k = float(active_amplitude(t_k, a0, r, lam_a))
    resid = _log_residuals(best.x, tp, log_a, tiny)
    se = _standard_errors(best, resid, lo, hi)
    return EnvelopeFit(
        amplitude0=a0,
        friction_rate=r,
        active_rate=lam_a,
        knee_time=t_k,
        tail_rate=lam_t,
        knee_amplitude=a_k,
        t_first=float(tp[0]),
        t_last=float(tp[-1]),
        amplitude_last=float(ap[-1]),
        n_peaks=len(tp),
        n_active=int(np.sum(tp < t_k)),
        rms=float(np.sqrt(np.mean(resid**2))),
        converged=bool(best.success and a_k > 0),
        friction_rate_se=se[1],
        active_rate_se=se[2],
        knee_time_se=se[3],
        tail_rate_se=se[4],
        knee_amplitude_se=se[5],
    )


def _standard_errors(res: OptimizeResult, resid: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> list[float]:
    """Standard errors of (A0, r, lambda_a, t_k, lambda_t, A_k) from the Gauss-Newton
    covariance of the fit; NaN for a parameter on its bound (the covariance does not hold
    there) and for all when the Jacobian is singular."""
    n, m = len(resid), len(res.x)
    if n <= m:
        return [math.nan] * (m + 1)
    jac = res.jac
    s2 = float(np.sum(resid**2)) / (n - m)
    try:
        cov = np.linalg.inv(jac.T @ jac) * s2
    except np.linalg.LinAlgError:
        return [math.nan] * (m + 1)
    at_bound = (res.x <= lo + 1e-12 * np.maximum(1.0, np.abs(lo))) | (res.x >= hi)
    se = [math.nan if at_bound[i] or cov[i, i] < 0 else math.sqrt(cov[i, i]) for i in range(m)]
    # A_k = A(t_k; A0, r, lambda_a): delta method with a numerical gradient
    grad = np.zeros(m)
    for i in range(4):
        h = 1e-6 * max(abs(res.x[i]), 1e-12)
        up, dn = res.x.copy(), res.x.copy()
        up[i] += h
        dn[i] -= h
        grad[i] = (active_amplitude(up[3], *up[:3]) - active_amplitude(dn[3], *dn[:3])) / (2 * h)
    var_k = float(grad @ cov @ grad)
    se.append(math.sqrt(var_k) if var_k >= 0 and not any(at_bound[:4]) else math.nan)
    return se


def dissipation_knee(t: np.ndarray, x: np.ndarray, e_damper: np.ndarray | None, e_total: np.ndarray | None) -> dict:
    """The end of the fill-dominated phase of a free decay, one physical event in every
    case: the start of the first half cycle from which the fill (every contact mechanism:
    e_diss_total - e_diss_damper) dissipates less than the box damper over every later
    window of KNEE_WINDOW half cycles. Before it the bed slides and collides and takes
    most of the energy; after it the box damper does (under Hertz-Mindlin the bed has
    locked to the box). Read from the energy tallies at the zero crossings of x, so it
    does not depend on a fit or on the run's length once the run passes it.

    Returns knee_time (s from the release), knee_amplitude (the peak of that half cycle,
    m), knee_identified and, when it is not, knee_note saying why: no damper in the
    trace, the damper dominating from the release, or the fill dominating to the end of
    the run."""
    out: dict = {"knee_time": math.nan, "knee_amplitude": math.nan, "knee_identified": False, "knee_note": None}
    if e_damper is None or e_total is None:
        out["knee_note"] = "no box damper in the trace: the fill is the only dissipator"
        return out
    t, x = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    bounds = _half_cycles(x)[:-1]  # starts of the half cycles; the last one may be cut
    if len(bounds) < KNEE_WINDOW + 1:
        out["knee_note"] = f"fewer than {KNEE_WINDOW + 1} half cycles in the run"
        return out
    damper = np.asarray(e_damper, dtype=float)[bounds]
    fill = np.asarray(e_total, dtype=float)[bounds] - damper
    w = KNEE_WINDOW
    fill_w, damper_w = fill[w:] - fill[:-w], damper[w:] - damper[:-w]  # window k: half cycles k .. k+w-1
    fill_leads = fill_w >= damper_w
    if not fill_leads.any():
        out["knee_note"] = "the box damper dissipates more than the fill from the release on"
        return out
    k = int(np.flatnonzero(fill_leads)[-1]) + 1  # the first window after the last one the fill leads
    if k >= len(fill_w):
        out["knee_note"] = "the fill dissipates more than the damper to the end of the run"
        return out
    a = np.abs(x)
    i0, i1 = bounds[k], bounds[k + 1]
    out.update(
        knee_time=float(t[i0]),
        knee_amplitude=float(a[i0:i1].max()),
        knee_identified=True,
    )
    return out


def envelope_metrics(
    t: np.ndarray,
    x: np.ndarray,
    threshold: float,
    sensitivity: tuple[float, ...] = (),
    *,
    e_damper: np.ndarray | None = None,
    e_total: np.ndarray | None = None,
) -> dict:
    """The decay measures of one trace, as metrics.json keys (SI units):

    crossing_time       the threshold crossing, interpolated between peaks (crossing_time())
    fit_decay_time      the time the two-regime fit falls to threshold x the initial
                        amplitude; the fit spans the peaks down to the threshold and
                        EXTRA_PEAKS below it (fit_window_censored: the run ended first, so
                        the window is the run's; fit_decay_extrapolated: the time lies
                        beyond the last fitted peak, read from the fitted tail)
    knee_time, knee_amplitude, knee_identified, knee_note: the end of the fill-dominated
                        phase (dissipation_knee; needs the damper's and the total tally)
    fit_knee_time, fit_knee_amplitude: the envelope model's own knee (a fit parameter)
    active_duration, friction_rate (r), active_rate (lambda_a), tail_rate (lambda_t),
    envelope_fit (the whole fit, its range and residual)
    active_fraction     knee_time / fit_decay_time: the share of the decay time spent in
                        the fill-dominated phase; dominant_regime 'active' if > 0.5 else 'tail'
    sensitivity         both times at each of the `sensitivity` thresholds (the same fit;
                        fit_decay_extrapolated per threshold)
    """
    fit = fit_envelope(t, x, floor=threshold, extra=EXTRA_PEAKS)
    _, ap = half_cycle_peaks(t, x)
    below = np.flatnonzero(ap < threshold * ap[0]) if len(ap) and ap[0] > 0 else np.array([], dtype=int)
    censored = not (len(below) and below[0] + EXTRA_PEAKS <= len(ap))
    a_init = float(abs(x[0])) if len(x) else math.nan

    def fitted(q: float) -> float:
        return fit.time_to(q * a_init) if fit.converged else math.nan

    def extrapolated(q: float) -> bool:
        return bool(fit.converged and q * a_init < fit.amplitude_last)

    knee = dissipation_knee(t, x, e_damper, e_total)
    t_fit = fitted(threshold)
    t_k = knee["knee_time"]
    frac = t_k / t_fit if math.isfinite(t_k) and t_fit > 0 and math.isfinite(t_fit) else math.nan
    out = {
        "crossing_time": crossing_time(t, x, threshold),
        "fit_decay_time": t_fit,
        "fit_decay_extrapolated": extrapolated(threshold),
        "fit_window_censored": censored,
        **knee,
        "fit_knee_time": fit.knee_time,
        "fit_knee_amplitude": fit.knee_amplitude,
        "active_duration": fit.active_duration,
        "friction_rate": fit.friction_rate,
        "active_rate": fit.active_rate,
        "tail_rate": fit.tail_rate,
        "active_fraction": frac,
        "dominant_regime": ("active" if frac > 0.5 else "tail") if math.isfinite(frac) else None,
        "envelope_fit": fit.as_dict(),
    }
    if sensitivity:
        out["sensitivity"] = {
            "thresholds": [float(q) for q in sensitivity],
            "crossing_time": [crossing_time(t, x, q) for q in sensitivity],
            "fit_decay_time": [fitted(q) for q in sensitivity],
            "fit_decay_extrapolated": [extrapolated(q) for q in sensitivity],
        }
    return out


def locked_bed_references(scene: Scene) -> dict:
    """What the regimes would be if the bed moved with the box (a free decay only):

    knee_reference_amplitude  mu_pw g (M + m) / k = mu g / omega^2 with omega^2 = k / (M + m):
                              below it the box's peak acceleration is less than mu g, so a
                              bed resting on the floor can no longer slide (NaN without
                              friction or gravity)
    tail_rate_damper          C / (2 (M + m)): the tail rate of the damper C on the whole
                              mass, the locked bed dissipating nothing (NaN without damper)
    """
    from damper_analysis import GRAVITY

    c, fx = scene.container, scene.effects
    if scene.box_motion != "free":
        return {}
    total = required(c.mass, "container.mass") + scene.particles.total_mass
    mu = required(scene.contact.friction, "contact.friction").particle_wall if fx.friction and fx.gravity else math.nan
    return {
        "knee_reference_amplitude": mu * GRAVITY * total / required(c.stiffness, "container.stiffness"),
        "tail_rate_damper": required(c.damper, "container.damper") / (2 * total) if fx.damper else math.nan,
    }
