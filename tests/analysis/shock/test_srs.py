"""The shock response spectrum against the closed-form half-sine shock spectrum."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize
import scipy.signal

from vibiso.analysis.shock.srs import (
    default_srs_frequencies,
    ramp_invariant_filters,
    shock_response_spectrum,
)
from vibiso.errors import AnalysisError, CoarseRecordWarning, ModelError
from vibiso.model.pulses import Pulse, Record

T = 0.011  # an 11 ms half-sine, as MIL-S-901's and MIL-STD-810's classic pulse
PEAK = 15 * 9.81
RATE = 100e3  # 909 samples per period at fn T = 10: the sampled peak is low by < 1e-4
FNT = np.geomspace(0.1, 10.0, 37)  # fn T, residual and primary regimes; avoids fn T = 0.5


def _half_sine(rate: float = RATE) -> Record:
    t = np.arange(round(T * rate) + 1) / rate
    return Record(times_s=t, acceleration=PEAK * np.sin(np.pi * t / T))


def _undamped_half_sine_maximax(fn_t: float) -> float:
    """Maximax absolute acceleration / peak of an undamped SDOF under a half-sine base pulse.

    With rho = (pi / T) / wn = 1 / (2 fn T), the response during the pulse is
    a / A = (sin(W t) - rho sin(wn t)) / (1 - rho^2), W = pi / T.  Its stationary
    points are at t = 2 pi n / (wn + W), value sin(2 pi n rho / (1 + rho)) / (1 - rho),
    and t = 2 pi m / (wn - W), value sin(2 pi m rho / (1 - rho)) / (1 + rho), where
    they fall within the pulse (only for rho < 1).  After the pulse the free vibration
    has the amplitude 2 rho |cos(pi / (2 rho))| / |1 - rho^2| (the residual spectrum),
    from z(T) and z'(T).  Undamped, the absolute acceleration is -wn^2 z, so the
    relative-displacement spectrum is this over wn^2.
    """
    rho = 1.0 / (2.0 * fn_t)
    values = [2 * rho * abs(math.cos(math.pi / (2 * rho))) / abs(1 - rho**2)]
    if rho < 1:
        n = 1
        while 2 * n * rho / (1 + rho) <= 1:
            values.append(math.sin(2 * math.pi * n * rho / (1 + rho)) / (1 - rho))
            n += 1
        m = 1
        while 2 * m * rho / (1 - rho) <= 1:
            values.append(math.sin(2 * math.pi * m * rho / (1 - rho)) / (1 + rho))
            m += 1
    return max(values)


def _damped_half_sine_maximax(fn: float, q: float) -> tuple[float, float]:
    """(max |a|, max |z|) of a damped SDOF under the half-sine, from its exact time response.

    During the pulse z = Im(Z exp(i W t)) + exp(-zeta wn t) (c1 cos wd t + c2 sin wd t),
    Z = -A / (wn^2 - W^2 + 2 i zeta wn W), with c1, c2 from z(0) = z'(0) = 0; after it
    the free vibration from z(T), z'(T); a = -(2 zeta wn z' + wn^2 z) throughout.  The
    extremes are located on a dense grid of the closed form and refined by a bounded
    scalar search on it.
    """
    wn, w, zeta = 2 * math.pi * fn, math.pi / T, 1 / (2 * q)
    wd = wn * math.sqrt(1 - zeta**2)
    amp = -PEAK / (wn**2 - w**2 + 2j * zeta * wn * w)
    c1 = -amp.imag
    c2 = (zeta * wn * c1 - w * amp.real) / wd

    def forced(t):
        decay = np.exp(-zeta * wn * t)
        z = (amp * np.exp(1j * w * t)).imag + decay * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
        v = (1j * w * amp * np.exp(1j * w * t)).imag + decay * (
            (-zeta * wn * c1 + wd * c2) * np.cos(wd * t)
            + (-zeta * wn * c2 - wd * c1) * np.sin(wd * t))
        return z, v

    z_end, v_end = forced(T)
    b1, b2 = z_end, (v_end + zeta * wn * z_end) / wd

    def state(t):
        t = np.asarray(t, dtype=float)
        tau = np.clip(t - T, 0.0, None)
        decay = np.exp(-zeta * wn * tau)
        zf = decay * (b1 * np.cos(wd * tau) + b2 * np.sin(wd * tau))
        vf = decay * ((-zeta * wn * b1 + wd * b2) * np.cos(wd * tau)
                      + (-zeta * wn * b2 - wd * b1) * np.sin(wd * tau))
        zp, vp = forced(np.minimum(t, T))
        return np.where(t <= T, zp, zf), np.where(t <= T, vp, vf)

    def acceleration(t):
        z, v = state(t)
        return -(2 * zeta * wn * v + wn**2 * z)

    grid = np.linspace(0.0, T + 1.0 / fn, 20001)
    step = grid[1] - grid[0]
    peaks = []
    for f in (acceleration, lambda t: state(t)[0]):
        k = int(np.argmax(np.abs(f(grid))))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
        best = scipy.optimize.minimize_scalar(lambda t, f=f: -abs(float(f(t))), bounds=(lo, hi),
                                              method="bounded",
                                              options={"xatol": 1e-6 * step})
        peaks.append(max(-best.fun, float(np.abs(f(grid)).max())))
    return peaks[0], peaks[1]


def test_undamped_srs_of_a_half_sine_is_the_closed_form_shock_spectrum():
    result = shock_response_spectrum(_half_sine(), FNT / T, q=math.inf)
    expected = PEAK * np.array([_undamped_half_sine_maximax(x) for x in FNT])
    wn = 2 * np.pi * FNT / T
    np.testing.assert_allclose(result.acceleration, expected, rtol=5e-3)
    np.testing.assert_allclose(result.relative_displacement, expected / wn**2, rtol=5e-3)
    np.testing.assert_allclose(result.pseudo_velocity, expected / wn, rtol=5e-3)
    # well inside the 0.5 % the issue asks for, at this sample rate
    assert np.abs(result.acceleration / expected - 1).max() < 2e-4
    # the closed form's landmarks: 2 fn T / ... peaks at 1.77 A near fn T = 0.8 (primary),
    # and the residual regime's low-frequency slope 4 fn T A (velocity change 2 A T / pi)
    assert _undamped_half_sine_maximax(0.8) == pytest.approx(1.768, abs=2e-3)
    assert _undamped_half_sine_maximax(0.01) == pytest.approx(4 * 0.01, rel=1e-3)


def test_damped_srs_of_a_half_sine_is_the_exact_time_response_peak():
    q = 10.0
    fn_t = np.array([0.1, 0.3, 0.5, 0.8, 1.5, 4.0, 10.0])
    result = shock_response_spectrum(_half_sine(), fn_t / T, q=q)
    expected = np.array([_damped_half_sine_maximax(x / T, q) for x in fn_t])
    np.testing.assert_allclose(result.acceleration, expected[:, 0], rtol=5e-3)
    np.testing.assert_allclose(result.relative_displacement, expected[:, 1], rtol=5e-3)
    assert np.abs(result.acceleration / expected[:, 0] - 1).max() < 5e-4
    assert result.method == "ramp-invariant filter"
    assert result.q == q


def _closed_form_ramp_invariant(r2, r1, wn, zeta, dt):
    """Ramp-invariant H(z) of a second-order H(s) with H(0) = r2, H'(0) = r1, derived by
    hand: H(z) = (z-1)^2/(T z) Z{ramp response}, partial fractions of H(s)/s^2."""
    wd = wn * math.sqrt(1 - zeta**2)
    e = math.exp(-zeta * wn * dt)
    c, s = e * math.cos(wd * dt), e * math.sin(wd * dt)
    c2 = -(zeta * wn * r1 + r2) / wd
    qq = c2 * s + r1 * c
    return np.array([r2 + (r1 * (1 - 2 * c) + qq) / dt,
                     -2 * c * r2 + (r1 * (e**2 + 2 * c - 1) - 2 * qq) / dt,
                     r2 * e**2 + (qq - r1 * e**2) / dt])


@pytest.mark.parametrize(("fn", "dt"), [(3.0, 1e-3), (100.0, 1e-3), (50.0, 1e-4)])
def test_filters_are_the_ramp_invariant_transforms(fn, dt):
    q = 10.0
    zeta, wn = 1 / (2 * q), 2 * np.pi * fn
    acc, disp, den = ramp_invariant_filters([fn], q, dt)
    # scipy's first-order hold is the ramp-invariant (triangle-hold) transform
    num, den_ref, _ = scipy.signal.cont2discrete(([2 * zeta * wn, wn**2],
                                                  [1, 2 * zeta * wn, wn**2]), dt, method="foh")
    np.testing.assert_allclose(den[0], den_ref / den_ref[0], rtol=1e-12)
    np.testing.assert_allclose(acc[0], np.ravel(num) / den_ref[0], rtol=1e-8, atol=1e-14)
    np.testing.assert_allclose(acc[0], _closed_form_ramp_invariant(1.0, 0.0, wn, zeta, dt),
                               rtol=1e-9)
    np.testing.assert_allclose(
        disp[0], _closed_form_ramp_invariant(-1 / wn**2, 2 * zeta / wn**3, wn, zeta, dt),
        rtol=1e-6)


def test_displacement_filter_keeps_its_static_gain_far_below_the_sample_rate():
    """Invariance of the ramp implies exact steady state: b(1) / a(1) = -1 / wn^2."""
    for fn, dt in ((1.0, 1e-5), (10.0, 1e-5), (1.0, 1e-4)):
        _, disp, den = ramp_invariant_filters([fn], 10.0, dt)
        wn = 2 * np.pi * fn
        assert disp[0].sum() / den[0].sum() == pytest.approx(-1 / wn**2, rel=1e-6)


def test_default_grid_is_twelfth_octave_up_to_a_tenth_of_the_sample_rate():
    f = default_srs_frequencies(RATE)
    assert len(f) == 121
    np.testing.assert_allclose(f[1:] / f[:-1], 2 ** (1 / 12))
    assert f[-1] <= RATE / 10 < f[-1] * 2 ** (1 / 12)
    assert np.any(np.isclose(f, 1000.0))
    result = shock_response_spectrum(_half_sine())  # no warning on the default grid
    np.testing.assert_array_equal(result.frequencies_hz, f)


def test_residual_needs_the_appended_zeros():
    """Without the residual response a low-frequency SRS misses its peak."""
    fn = 0.2 / T  # residual regime: the peak comes after the pulse
    full = shock_response_spectrum(_half_sine(), [fn], q=math.inf)
    cut = shock_response_spectrum(_half_sine(), [fn], q=math.inf, residual_s=0.0)
    assert full.residual_s[0] == pytest.approx(1 / fn, rel=1e-3)
    assert full.acceleration[0] == pytest.approx(PEAK * _undamped_half_sine_maximax(0.2),
                                                 rel=1e-3)
    assert cut.acceleration[0] < 0.7 * full.acceleration[0]


def test_coarse_record_warns():
    with pytest.warns(CoarseRecordWarning, match=r"2000 Hz, 4 samples per period of the "
                      r"highest SRS frequency 500 Hz"):
        shock_response_spectrum(_half_sine(rate=2000.0), [50.0, 500.0])
    # a pulse is sampled finely enough for the grid asked of it
    fine = shock_response_spectrum(Pulse("half-sine", 15.0, T), [50.0, 5000.0])
    assert fine.sample_rate_hz >= 50 * 5000.0


def test_a_pulse_is_sampled_for_its_spectrum():
    """A Pulse's default grid reaches fn T = 10 and matches the closed form there."""
    result = shock_response_spectrum(Pulse("half-sine", 15.0, T), q=math.inf)
    fn_t = result.frequencies_hz * T
    assert fn_t.max() <= 10.0 < fn_t.max() * 2 ** (1 / 12)
    assert len(fn_t) == 121 and result.source == "half-sine 15 g 11 ms"
    expected = PEAK * np.array([_undamped_half_sine_maximax(x) for x in fn_t])
    np.testing.assert_allclose(result.acceleration, expected, rtol=5e-3)


def test_bad_records_are_refused():
    uneven = Record(times_s=[0.0, 0.1, 0.3], acceleration=[0.0, 1.0, 0.0])
    with pytest.raises(AnalysisError, match=r"uniform sampling; the time steps range from "
                       r"0\.1 to 0\.2 s \(resample it with record\.sample"):
        shock_response_spectrum(uneven, [10.0])
    with pytest.raises(AnalysisError, match=r"expected a Record or a Pulse, got str"):
        shock_response_spectrum("record.csv", [10.0])
    with pytest.raises(AnalysisError, match=r"time_step_s goes with a Pulse"):
        shock_response_spectrum(_half_sine(), [10.0], time_step_s=1e-4)
    # the Record itself refuses non-monotone and empty time (the shock helper's type)
    with pytest.raises(ModelError, match=r"time must increase"):
        Record(times_s=[0.0, 0.1, 0.05], acceleration=[0.0, 1.0, 0.0])


def test_bad_options_are_refused():
    record = _half_sine()
    with pytest.raises(AnalysisError, match=r"q must be a number > 0\.5"):
        shock_response_spectrum(record, [10.0], q=0.4)
    with pytest.raises(AnalysisError, match=r"frequencies_hz must be .* > 0 Hz"):
        shock_response_spectrum(record, [0.0, 10.0])
    with pytest.raises(AnalysisError, match=r"residual_s must be a duration >= 0 s"):
        shock_response_spectrum(record, [10.0], residual_s=-1.0)


def test_filters_match_scipy_lsim_on_a_random_record():
    """scipy.signal.lsim integrates the state-space model exactly for an input linear
    between samples: the same responses as the ramp-invariant filters, by a second method."""
    rng = np.random.default_rng(7)
    dt, n = 1e-4, 4000
    t = np.arange(n) * dt
    u = rng.standard_normal(n) * 50.0
    u[0] = 0.0  # the filters take the record as rising from 0 one step before its start
    for fn, q in ((40.0, 10.0), (900.0, 25.0)):
        wn, zeta = 2 * np.pi * fn, 1 / (2 * q)
        acc, disp, den = ramp_invariant_filters([fn], q, dt)
        system = scipy.signal.lti([[0, 1], [-wn**2, -2 * zeta * wn]], [[0], [-1]],
                                  [[1, 0], [-wn**2, -2 * zeta * wn]], [[0], [0]])
        _, y, _ = scipy.signal.lsim(system, u, t, interp=True)
        z, a = y[:, 0], y[:, 1]  # a = u + z'' = -(2 zeta wn z' + wn^2 z)
        np.testing.assert_allclose(scipy.signal.lfilter(disp[0], den[0], u), z,
                                   atol=1e-8 * np.abs(z).max())
        np.testing.assert_allclose(scipy.signal.lfilter(acc[0], den[0], u), a,
                                   atol=1e-8 * np.abs(a).max())


def test_srs_is_linear_and_ignores_leading_zeros():
    rng = np.random.default_rng(3)
    t = np.arange(3000) / 20e3
    u = rng.standard_normal(3000) * np.exp(-t / 0.03)
    f = [20.0, 150.0, 1000.0]
    base = shock_response_spectrum(Record(times_s=t, acceleration=u), f)
    scaled = shock_response_spectrum(Record(times_s=t, acceleration=-3.0 * u), f)
    np.testing.assert_allclose(scaled.acceleration, 3.0 * base.acceleration, rtol=1e-12)
    np.testing.assert_allclose(scaled.relative_displacement, 3.0 * base.relative_displacement,
                               rtol=1e-12)
    later = np.arange(3500) / 20e3
    shifted = shock_response_spectrum(
        Record(times_s=later, acceleration=np.r_[np.zeros(500), u]), f)
    np.testing.assert_allclose(shifted.acceleration, base.acceleration, rtol=1e-12)
