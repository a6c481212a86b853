"""The two-regime envelope fit against envelopes whose parameters are known.

Synthetic free decays: each half cycle of a 9 Hz carrier is scaled so that its peak lies
on a prescribed two-regime envelope (active dA/dt = -(r + lambda_a A) above the knee,
dA/dt = -lambda_t A below), then measurement noise and an impact ripple are added. The
fit must recover the knee, r and both rates within 1 % (issue 11). A Coulomb-damped
oscillator checks r's physical meaning: r = 2 F omega / (pi k).
"""

import math

import numpy as np
import pytest

from damper_analysis.results.envelope import (
    active_amplitude,
    active_time,
    crossing_time,
    dissipation_knee,
    envelope_metrics,
    fit_envelope,
    half_cycle_peaks,
)

OMEGA = 2 * math.pi * 9.0
A0 = 0.005


def two_regime(t, a0, r, lam_a, a_k, lam_t):
    """The exact envelope: active law down to a_k, then the exponential tail."""
    t_k = active_time(a0, a_k, r, lam_a)
    act = active_amplitude(t, a0, r, lam_a)
    return np.where(t < t_k, act, a_k * np.exp(-lam_t * (t - t_k))), t_k


def synthetic_decay(params, duration=3.0, dt=2e-4, noise=0.002, ripple=0.004, seed=0):
    """x(t): the carrier cos(omega t) with each half cycle scaled to the envelope at its
    peak (so peaks lie on the envelope exactly), plus Gaussian noise of `noise` x the
    local amplitude and, above the knee, an impact ripple: 180-420 Hz bursts of
    `ripple` x the local amplitude with random phase per half cycle. The release x(0) is
    exact (it is set, not measured)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, dt)
    half = np.round(OMEGA * t / math.pi)  # index of the nearest peak
    t_peak = half * math.pi / OMEGA
    env, t_k = two_regime(t_peak, *params)
    x = env * np.cos(OMEGA * t)
    freq = rng.uniform(180, 420, size=int(half.max()) + 1)[half.astype(int)]
    phase = rng.uniform(0, 2 * math.pi, size=int(half.max()) + 1)[half.astype(int)]
    x += np.where(t_peak < t_k, ripple * env * np.sin(2 * math.pi * freq * t + phase), 0.0)
    x += noise * env * rng.standard_normal(len(t))
    x[0] = params[0]  # the release displacement is set, not measured
    return t, x, t_k


# (A0, r, lambda_a, A_k, lambda_t): like the size study's (fast active phase to ~1 mm,
# then C's tail) and like the number study's (a long active phase to a low knee).
CASES = {
    "size-like": (A0, 4.5e-3, 4.0, 1.0e-3, 0.9),
    "number-like": (A0, 1.5e-3, 3.0, 0.3e-3, 1.3),
}


@pytest.mark.parametrize("name", CASES)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fit_recovers_knee_and_rates_with_noise_and_ripple(name, seed):
    params = CASES[name]
    t, x, t_k = synthetic_decay(params, seed=seed)
    fit = fit_envelope(t, x)
    _, r, lam_a, a_k, lam_t = params
    assert fit.converged
    # Tolerance 1 % (issue 11). Measured: knee and lambda_t within 0.05 %, r and lambda_a
    # within 0.5 % (only 5 peaks above the size-like knee: r and lambda_a are told apart by
    # the curvature of the active phase alone, so they are the least determined).
    assert fit.knee_amplitude == pytest.approx(a_k, rel=0.01)
    assert fit.knee_time == pytest.approx(t_k, rel=0.01)
    assert fit.friction_rate == pytest.approx(r, rel=0.01)
    assert fit.active_rate == pytest.approx(lam_a, rel=0.01)
    assert fit.tail_rate == pytest.approx(lam_t, rel=0.01)


def test_fit_decay_time_and_regime_follow_from_the_fit():
    params = CASES["size-like"]
    t, x, t_k = synthetic_decay(params, seed=3)
    m = envelope_metrics(t, x, 0.05)
    a0, _, _, a_k, lam_t = params
    exact = t_k + math.log(a_k / (0.05 * a0)) / lam_t  # 0.25 mm lies in the tail
    assert m["fit_decay_time"] == pytest.approx(exact, rel=0.01)
    assert m["fit_knee_time"] == pytest.approx(t_k, rel=0.01)
    # the fit window ends at the first peak below 5 % and EXTRA_PEAKS more, not at the end of the run
    assert m["envelope_fit"]["amplitude_last"] < 0.05 * a0 and m["envelope_fit"]["t_last"] < 0.8 * t[-1]
    assert not m["fit_window_censored"] and not m["fit_decay_extrapolated"]
    # the regime split is the dissipation knee, which needs the energy tallies this trace lacks
    assert not m["knee_identified"] and "no box damper" in m["knee_note"] and m["dominant_regime"] is None
    # above the knee the threshold is reached in the active regime: closed form
    m20 = envelope_metrics(t, x, 0.4)
    assert m20["fit_decay_time"] == pytest.approx(active_time(a0, 0.4 * a0, params[1], params[2]), rel=0.01)


def test_coulomb_oscillator_gives_the_friction_rate_of_its_force():
    """x'' + omega^2 x = -(F/m) sign(x'): each half cycle loses exactly 2F/k, so the
    envelope is linear at r = 2 F omega / (pi k) and has no viscous part; integrated in
    closed form half cycle by half cycle (a shifted cosine about +-F/k)."""
    k, m, F = 400.0, 0.1, 0.004
    omega = math.sqrt(k / m)
    step = F / k
    t = np.arange(0.0, 1.2, 1e-4)
    n = np.floor(omega * t / math.pi).astype(int)
    amp = A0 - 2 * step * n  # peak of half cycle n; motion about the offset +-step
    x = (-1) ** n * (amp - step) * np.cos(omega * t - n * math.pi) + (-1) ** n * step
    assert amp[-1] > 10 * step  # still sliding at the end: one regime only
    fit = fit_envelope(t, x)
    r = 2 * F * omega / (math.pi * k)
    # Tolerance 1 %: the peaks are exact; the fit needs no tail and no viscous term
    # (measured: r within 4e-6, lambda_a ~ 1e-11 /s).
    assert fit.friction_rate == pytest.approx(r, rel=0.01)
    assert fit.active_rate * fit.knee_time < 0.01
    # one regime: the knee of this decay is not determined (it may sit anywhere among the
    # last peaks), but the model follows every peak (the peaks are exact)
    assert fit.rms < 1e-4


def test_crossing_is_interpolated_between_peaks_not_read_at_one():
    """A pure exponential crosses the threshold between peaks; the crossing is exact to
    the log-linear interpolation (exact for an exponential) whatever the phase."""
    lam = 1.5
    t = np.arange(0.0, 3.0, 1e-4)
    x = A0 * np.exp(-lam * t) * np.cos(OMEGA * t)
    for q in (0.2, 0.1, 0.05):
        # the peaks of a damped cosine sit a hair before n pi / omega: 1e-3 s covers it
        assert crossing_time(t, x, q) == pytest.approx(math.log(1 / q) / lam, abs=1e-3)


def test_a_half_cycle_cut_by_the_end_of_the_run_is_not_a_peak():
    t = np.arange(0.0, 1.0 + math.pi / OMEGA * 0.3, 1e-4)  # ends 30 % into a half cycle
    x = A0 * np.exp(-0.5 * t) * np.cos(OMEGA * t)
    tp, _ = half_cycle_peaks(t, x)
    assert tp[-1] < t[-1] - 0.2 * math.pi / OMEGA
    # so a run that ends before its envelope reaches the threshold has not decayed
    assert math.isnan(crossing_time(t, x, 0.5))


def test_fit_window_does_not_depend_on_the_run_s_length():
    """A run cut shorter (a calibration trial) fits the same peaks once it reaches the floor."""
    params = CASES["number-like"]
    t, x, _ = synthetic_decay(params, duration=3.0, seed=4)
    long = envelope_metrics(t, x, 0.05)
    end = long["envelope_fit"]["t_last"] + 0.02
    keep = t <= end + 0.05
    short = envelope_metrics(t[keep], x[keep], 0.05)
    assert short["envelope_fit"]["t_last"] == long["envelope_fit"]["t_last"]
    assert short["fit_decay_time"] == pytest.approx(long["fit_decay_time"], rel=1e-9)
    # cut before the window's end: flagged as censored
    cut = t <= 0.5 * long["fit_decay_time"]
    assert envelope_metrics(t[cut], x[cut], 0.05)["fit_window_censored"]


def test_dissipation_knee_is_where_the_damper_takes_over():
    """Half cycles of a decaying cosine; the fill dissipates twice the damper's share per
    half cycle before half cycle K and half of it after: the knee is at K's start, to the
    window's resolution (one half cycle)."""
    t = np.arange(0.0, 2.0, 1e-4)
    x = A0 * np.exp(-1.0 * t) * np.cos(OMEGA * t)
    half = np.floor(OMEGA * t / math.pi + 0.5)  # half-cycle index (zero crossings at (k + 1/2) pi)
    damper = 1e-6 * half  # 1 uJ per half cycle
    K = 20
    fill = 1e-6 * np.where(half < K, 2.0 * half, 2.0 * K + 0.5 * (half - K))
    knee = dissipation_knee(t, x, damper, damper + fill)
    t_knee = (K - 0.5) * math.pi / OMEGA
    assert knee["knee_identified"]
    assert abs(knee["knee_time"] - t_knee) <= 1.01 * math.pi / OMEGA
    # the damper always ahead, or the fill ahead to the end: not identified, saying why
    assert "from the release" in dissipation_knee(t, x, damper, 1.5 * damper)["knee_note"]
    assert "to the end of the run" in dissipation_knee(t, x, damper, 3.5 * damper)["knee_note"]
