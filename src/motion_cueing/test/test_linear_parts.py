"""Each linear part of the washout against the closed form of its step response."""
import numpy as np
import pytest

from motion_common.lti import foh_discretise
from motion_cueing.linear_parts import critically_damped, first_order_lowpass, washout_channel
from motion_cueing.params import WashoutParams
from motion_cueing.washout import run_batch


def simulate(a, b, t, u=1.0):
    """Unit step applied at t = 0 (held since t = 0⁻), state at rest."""
    x = np.zeros(a.shape[-1])
    out = [x]
    for k in range(1, t.size):
        m = foh_discretise(a, b, t[k] - t[k - 1])
        x = m.advance(x, np.asarray(u), np.asarray(u))
        out.append(x)
    return np.array(out)


@pytest.mark.parametrize('dt', [0.001, 0.01, 0.02])
def test_first_order_lowpass_step(dt):
    w = 1.7
    t = np.arange(0, 5, dt)
    y = simulate(*first_order_lowpass(w), t)[:, 0]
    np.testing.assert_allclose(y, 1 - np.exp(-w * t), atol=1e-12)


@pytest.mark.parametrize('dt', [0.001, 0.013, 0.02])
def test_critically_damped_step(dt):
    w, gain = 2.3, 0.8
    t = np.arange(0, 6, dt)
    y = simulate(*critically_damped(w, gain), t)
    np.testing.assert_allclose(y[:, 0], gain * (1 - (1 + w * t) * np.exp(-w * t)), atol=1e-12)
    np.testing.assert_allclose(y[:, 1], gain * w * w * t * np.exp(-w * t), atol=1e-12)


def washout_step_closed_form(t, wh, w, k):
    """x(t) for X(s) = K / ((s+ω)² (s+ω_h)) · (unit step), by partial fractions."""
    a = 1.0 / (w - wh) ** 2
    c = 1.0 / (wh - w)
    x = k * (a * np.exp(-wh * t) - a * np.exp(-w * t) + c * t * np.exp(-w * t))
    # ẍ from the ODE's right-hand side: K·(1 − a_fh) − ω² x − 2ω ẋ, with ẋ:
    xd = k * (-a * wh * np.exp(-wh * t) + a * w * np.exp(-w * t)
              + c * (1 - w * t) * np.exp(-w * t))
    xdd = k * (a * wh * wh * np.exp(-wh * t) - a * w * w * np.exp(-w * t)
               + c * (w * w * t - 2 * w) * np.exp(-w * t))
    return x, xd, xdd


@pytest.mark.parametrize('dt', [0.001, 0.01, 0.02])
def test_washout_channel_step(dt):
    wh, w, k = 1.2, 2.5, 0.9
    t = np.arange(0, 10, dt)
    s = simulate(*washout_channel(wh, w, k), t)
    x, xd, _ = washout_step_closed_form(t, wh, w, k)
    np.testing.assert_allclose(s[:, 0], 1 - np.exp(-wh * t), atol=1e-12)
    np.testing.assert_allclose(s[:, 1], x, atol=1e-12)
    np.testing.assert_allclose(s[:, 2], xd, atol=1e-12)


def test_washout_channel_equal_frequencies():
    """ω_h = ω: X(s) = K/(s+ω)³, x = K t² e^{-ωt} / 2."""
    w, k = 2.0, 1.0
    t = np.arange(0, 8, 0.01)
    s = simulate(*washout_channel(w, w, k), t)
    np.testing.assert_allclose(s[:, 1], k * t * t * np.exp(-w * t) / 2, atol=1e-12)


@pytest.mark.parametrize('axis', [0, 1, 2])
def test_filter_translation_matches_closed_form(axis):
    """The whole filter's translation (and platform acceleration) on each axis."""
    p = WashoutParams()
    t = np.arange(0, 10, 0.005)
    u = np.zeros((t.size, 6))
    u[:, axis] = 0.5
    out = run_batch(p, t, u)
    a = p.a_max[axis] * np.tanh(0.5 / p.a_max[axis])
    x, _, xdd = washout_step_closed_form(t, p.omega_hp[axis], p.omega_washout[axis],
                                         p.onset_gain[axis])
    np.testing.assert_allclose(out.position[:, axis], a * x, atol=1e-12)
    np.testing.assert_allclose(out.accel[:, axis], a * xdd, atol=1e-11)
    # Onset: the platform's acceleration right after the step is K·a (unit onset gain).
    assert out.accel[0, axis] == pytest.approx(p.onset_gain[axis] * a, rel=1e-12)


def test_filter_on_a_grid_equals_the_exact_filter():
    """The supervisor's grid-discretised filter steps like the expm one on jittered dt."""
    from motion_cueing.washout import WashoutFilter
    rng = np.random.default_rng(3)
    exact, grid = WashoutFilter(), WashoutFilter(quantum=1e-5)
    for k in range(400):
        u = np.array([2 * np.sin(0.01 * k), np.cos(0.013 * k), 0.1, 0.0, 0.05, 0.0])
        dt = round(rng.uniform(0.0015, 0.0025) / 1e-5) * 1e-5
        a, b = exact.step(dt, u), grid.step(dt, u)
        np.testing.assert_allclose(b.position, a.position, rtol=1e-9, atol=1e-13)
        np.testing.assert_allclose(b.rpy, a.rpy, rtol=1e-9, atol=1e-13)
