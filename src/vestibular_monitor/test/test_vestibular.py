"""Vestibular models, thresholds and metrics against closed forms and hand values."""
import math

import numpy as np
import pytest

from vestibular_monitor.metrics import (delay_estimate, fidelity, lagged_pearson, pearson,
                                        rms_error)
from motion_common.vestibular import PARAMETER_SETS, REID_NAHON
from vestibular_monitor.perception import StreamingPerception, perceive_series
from vestibular_monitor.thresholds import (ANGULAR_ACCELERATION, ANGULAR_VELOCITY,
                                           TRANSLATIONAL_ACCELERATION, above, false_cues)


def otolith_step(t, o):
    """Unit step through (τa s+1)/((τL s+1)(τS s+1)): 1 + A e^{-t/τL} + B e^{-t/τS}."""
    a = (o.tau_a - o.tau_l) / (o.tau_l - o.tau_s)
    b = (o.tau_s - o.tau_a) / (o.tau_l - o.tau_s)
    return o.gain * (1 + a * np.exp(-t / o.tau_l) + b * np.exp(-t / o.tau_s))


def canal_alpha_step(t, c):
    """Perceived ω for a step of angular acceleration (ω = t): residues of
    (1/τS)/((s+1/τa)(s+1/τL)(s+1/τS))."""
    poles = np.array([-1 / c.tau_a, -1 / c.tau_l, -1 / c.tau_s])
    y = np.zeros_like(t)
    for i, p in enumerate(poles):
        others = np.delete(poles, i)
        y += np.exp(p * t) / np.prod(p - others)
    return y / c.tau_s


@pytest.mark.parametrize('name', sorted(PARAMETER_SETS))
@pytest.mark.parametrize('dt', [0.002, 0.01, 0.02])
def test_step_responses_match_closed_forms(name, dt):
    params = PARAMETER_SETS[name]
    t = np.arange(0, 60, dt)
    ones = np.ones((t.size, 3))
    a_hat, w_hat = perceive_series(t, ones, ones, params)
    for i in range(3):
        np.testing.assert_allclose(a_hat[:, i], otolith_step(t, params.otolith[i]), atol=1e-6)
        np.testing.assert_allclose(w_hat[:, i], canal_alpha_step(t, params.canal[i]),
                                   atol=1e-6)
    # streaming gives the same (exact first-order hold in both)
    s = StreamingPerception(params)
    rows = [s.step(dt, ones[k], ones[k]) for k in range(t.size)]
    np.testing.assert_allclose(np.array([r[0] for r in rows]), a_hat, atol=1e-9)
    np.testing.assert_allclose(np.array([r[1] for r in rows]), w_hat, atol=1e-9)


def test_dc_gain_and_time_constants():
    o, c = REID_NAHON.otolith[0], REID_NAHON.canal[0]
    t = np.arange(0, 200, 0.01)
    a_hat, w_hat = perceive_series(t, np.ones((t.size, 3)), np.zeros((t.size, 3)))
    assert a_hat[-1, 0] == pytest.approx(1.0, abs=1e-6)               # DC gain 1
    # After the short time constant, the otolith's lead-lag overshoot decays with τL:
    k1, k2 = int(20 / 0.01), int(25 / 0.01)
    ratio = (a_hat[k2, 0] - 1) / (a_hat[k1, 0] - 1)
    assert ratio == pytest.approx(math.exp(-5 / o.tau_l), rel=1e-4)
    # Canal, constant angular acceleration: perceived velocity ≈ ω in the mid band then
    # adapts: the peak is below the true velocity and it decays with τa for long times.
    _, w_hat = perceive_series(t, np.zeros((t.size, 3)), np.ones((t.size, 3)))
    assert w_hat[:, 0].max() < c.tau_l + 1e-9
    assert w_hat[-1, 0] == pytest.approx(c.tau_a * c.tau_l / (c.tau_a - c.tau_l) *
                                         (math.exp(-200 / c.tau_a)), rel=0.02)


def test_streaming_accepts_varying_steps():
    rng = np.random.default_rng(0)
    dts = rng.uniform(0.001, 0.02, 3000)
    s = StreamingPerception()
    out = [s.step(dt, [1.0, 0, 0], [0, 0, 0])[0][0] for dt in dts]
    t = np.cumsum(dts) - dts[0]
    np.testing.assert_allclose(out, otolith_step(t, REID_NAHON.otolith[0]), atol=1e-9)


@pytest.mark.parametrize('thr', [ANGULAR_ACCELERATION, ANGULAR_VELOCITY,
                                 TRANSLATIONAL_ACCELERATION])
def test_detection_at_just_above_and_just_below(thr):
    assert math.isclose(ANGULAR_ACCELERATION, 0.3 * math.pi / 180)
    assert math.isclose(ANGULAR_VELOCITY, 3.0 * math.pi / 180)
    assert TRANSLATIONAL_ACCELERATION == 0.1
    x = np.array([thr, np.nextafter(thr, 1.0), np.nextafter(thr, 0.0), -thr * 1.001])
    np.testing.assert_array_equal(above(x, thr), [False, True, False, True])


def test_false_cues():
    v = np.array([0.5, 0.5, 0.05, 0.5, -0.5])
    p = np.array([0.4, -0.4, 0.3, 0.05, -0.2])
    fc = false_cues(v, p, 0.1)
    np.testing.assert_array_equal(fc['reversed'], [False, True, False, False, False])
    np.testing.assert_array_equal(fc['spurious'], [False, False, True, False, False])
    np.testing.assert_array_equal(fc['missing'], [False, False, False, True, False])


def test_metrics_against_hand_values():
    assert rms_error([1, 2, 3], [1, 2, 5]) == pytest.approx(math.sqrt(4 / 3))
    x = np.arange(10.0)
    assert pearson(x, 2 * x + 1) == pytest.approx(1.0)
    assert pearson(x, -x) == pytest.approx(-1.0)
    dt = 0.01
    t = np.arange(0, 20, dt)
    sig = np.sin(0.7 * t) + 0.5 * np.sin(2.3 * t + 1)
    delayed = np.concatenate([np.zeros(25), sig[:-25]])        # 0.25 s late
    d, peak = delay_estimate(sig, delayed, dt)
    assert d == pytest.approx(0.25, abs=1e-9)
    assert peak == pytest.approx(1.0, abs=1e-12)
    f = fidelity(sig, delayed, dt)
    assert f.correlation < 0.99 and f.peak_correlation == pytest.approx(1.0)
    # sub-sample delay by interpolation: a 0.123 s shift of a smooth signal
    shifted = np.sin(0.7 * (t - 0.123)) + 0.5 * np.sin(2.3 * (t - 0.123) + 1)
    d, _ = delay_estimate(sig, shifted, dt)
    assert d == pytest.approx(0.123, abs=2e-3)


def test_the_lagged_correlation_is_the_pearson_of_each_overlap():
    """All lags at once (cumulative sums and an FFT) against numpy's corrcoef of each
    lag's overlapping windows; a window where a signal is constant gives nan."""
    rng = np.random.default_rng(4)
    x = np.cumsum(rng.normal(size=700)) + 50.0
    y = np.roll(x, 9) * 0.3 + rng.normal(size=700)
    y[:60] = 2.0                                  # constant at the start: lags of -640 and less
    lags = np.array([-645, -640, -100, -9, 0, 9, 37, 300])
    got = lagged_pearson(x, y, lags)
    n = x.size
    for k, g in zip(lags, got):
        a, b = (x[:n - k], y[k:]) if k >= 0 else (x[-k:], y[:n + k])
        expected = np.nan if np.ptp(b) == 0 else np.corrcoef(a, b)[0, 1]
        np.testing.assert_allclose(g, expected, atol=1e-10)


def test_monitor_core_counts_and_metrics():
    from vestibular_monitor.monitor_core import Monitor
    m = Monitor()
    dt_ns = 10_000_000
    for k in range(1500):
        a = np.array([0.5 * math.sin(0.01 * k), 0, 0])
        m.on_vehicle(k * dt_ns, a, np.zeros(3), k * 0.01)
        # the platform reproduces the surge 0.2 s late and reverses the sway
        ap = np.array([0.5 * math.sin(0.01 * (k - 20)), 0.0, 0])
        m.on_platform(k * dt_ns, ap, np.zeros(3), k * 0.01)
    assert m.on_platform(5, [np.nan, 0, 0], [0, 0, 0], 10.0) is not None
    metrics = m.metrics()
    assert metrics['raw.x']['delay'] == pytest.approx(0.2, abs=0.011)
    assert m.crossings['translational_acceleration'] > 0
    assert m.platform.refused == 1


def test_an_absurd_sample_is_refused_and_leaves_the_perception_and_metrics_as_without_it():
    """1e300 m/s² on /vehicle/accel (and 60 rad/s² on the platform's): refused as the
    cueing refuses them, so the perceived signals and the window's metrics are those of
    the streams without them (taken, the otoliths held 1e296 m/s² 2 s later and the
    metrics were inf and NaN)."""
    from motion_common.refusal import RefusalKind
    from vestibular_monitor.monitor_core import Monitor

    def run(glitch: bool) -> Monitor:
        m = Monitor()
        for k in range(300):
            a, alpha = np.array([1.0, 0.0, 0.0]), np.zeros(3)
            if glitch and k == 100:
                assert m.on_vehicle(k * 10**7, [1e300, 0, 0], alpha, k * 0.01).kind \
                    is RefusalKind.TOO_LARGE
            else:
                m.on_vehicle(k * 10**7, a, alpha, k * 0.01)
            if glitch and k == 150:
                assert m.on_platform(k * 10**7, a, [0, 60.0, 0], k * 0.01).kind \
                    is RefusalKind.TOO_LARGE
            else:
                m.on_platform(k * 10**7, 0.5 * a, alpha, k * 0.01)
        return m
    got, want = run(True), run(False)
    assert got.vehicle.refused == 1 and got.platform.refused == 1
    assert np.allclose(got.vehicle.perceived, want.vehicle.perceived, rtol=1e-9)
    assert np.isfinite(got.metrics()['raw.x']['rms_error'])
    assert got.metrics()['raw.x']['rms_error'] == pytest.approx(
        want.metrics()['raw.x']['rms_error'], rel=0.02)
