"""An odometry's acceleration through its velocity's noise (odometry_rate.VelocityRate)
against backward differences, the α-β filter's variance reduction and the noise put on."""
import math

import numpy as np
import pytest

from motion_cueing.input_tracker import gains
from motion_cueing.odometry_rate import (EARLY_SAMPLES, NOISE_ON, START_SAMPLES, VARIABILITY,
                                         VelocityRate)
from motion_cueing.vehicle_input_node import VehicleInput

DT = 0.01


def _velocity(duration: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """(t, v (T, 3) m/s): a braking of 2 m/s² from 20 m/s for 4 s (its onset a 0.5 s
    ramp of jerk), then held; on y a 0.5 Hz swing of 1 m/s² (v_y its integral); on z a
    bump's heave."""
    t = np.arange(0.0, duration, DT)
    a_x = -2.0 * np.clip((t - 2.0) / 0.5, 0.0, 1.0) * (t < 6.0)
    v_x = 20.0 + np.concatenate([[0.0], np.cumsum(0.5 * (a_x[1:] + a_x[:-1]) * DT)])
    v_y = -1.0 / math.pi * np.cos(math.pi * t)
    v_z = 0.05 * np.exp(-((t - 10.0) / 0.05) ** 2)
    return t, np.column_stack([v_x, v_y, v_z])


def _rates(rate: VelocityRate, t: np.ndarray, v: np.ndarray) -> np.ndarray:
    return np.array([rate(float(tk), vk) for tk, vk in zip(t, v)])


def test_a_clean_velocity_is_differenced_as_it_comes():
    """The estimate stays below NOISE_ON, so every rate is the backward difference."""
    t, v = _velocity()
    rate = VelocityRate()
    out = _rates(rate, t, v)
    expected = np.vstack([np.zeros((1, 3)), np.diff(v, axis=0) / np.diff(t)[:, None]])
    np.testing.assert_array_equal(out, expected)
    assert rate.estimate is not None and rate.estimate < 0.1 * NOISE_ON
    assert rate.noise == 0.0


def test_a_steady_jerk_is_no_noise():
    """A drive whose acceleration ramps at ±3 m/s³ (random_linear's kind): its velocity's
    second differences are 3·10⁻⁴ m/s, which an estimate made of them would take for
    1.8·10⁻⁴ m/s of noise; the third differences are the knees' only."""
    t = np.arange(0.0, 20.0, DT)
    a = 3.0 * np.abs(((t + 1.0) % 4.0) - 2.0) - 3.0        # a triangle of ±3 m/s³ ramps
    v = np.column_stack([10.0 + np.cumsum(a) * DT, np.cumsum(0.5 * a) * DT, np.zeros(t.size)])
    rate = VelocityRate()
    _rates(rate, t, v)
    assert rate.estimate < 1e-3 * NOISE_ON and rate.noise == 0.0


@pytest.mark.parametrize('sigma', [0.002, 0.01])
def test_noise_is_estimated_and_the_acceleration_tracked(sigma):
    """White noise of RMS σ on v_x and v_y: estimated within 10 %; the rate's noise, where
    the acceleration is steady, is the α-β filter's (its rate's variance reduction
    2β²/(α(4 − 2α − β)) times (σ/T)², Kalata 1984) within 15 %, not the √2·σ/T of the
    backward differences; v_z, clean, differenced as it comes."""
    t, v = _velocity(40.0)
    noisy = v.copy()
    noisy[:, :2] += sigma * np.random.default_rng(5).standard_normal((t.size, 2))
    rate = VelocityRate()
    out = _rates(rate, t, noisy)
    assert rate.estimate == pytest.approx(sigma, rel=0.10)
    steady = (t > 12.0)                    # x held at 0 from 6 s, the filter settled
    alpha, beta = gains(rate.noise, VARIABILITY, DT)
    expected = rate.noise / DT * math.sqrt(2 * beta * beta / (alpha * (4 - 2 * alpha - beta)))
    assert np.std(out[steady, 0]) == pytest.approx(expected, rel=0.15)
    assert np.std(out[steady, 0]) < 0.5 * math.sqrt(2.0) * sigma / DT
    assert np.mean(out[steady, 0]) == pytest.approx(0.0, abs=3 * expected / math.sqrt(200))
    np.testing.assert_allclose(out[1:, 2], np.diff(v[:, 2]) / DT, atol=1e-9)


def test_the_braking_is_followed_within_a_tenth_of_a_second():
    """1 cm/s of noise: the tracked surge reaches 90 % of the braking's 2 m/s² within
    0.15 s of where the vehicle's does (2.4 s), and holds it within its noise."""
    t, v = _velocity()
    noisy = v.copy()
    noisy[:, :2] += 0.01 * np.random.default_rng(8).standard_normal((t.size, 2))
    out = _rates(VelocityRate(), t, noisy)
    # the first sample after 2.4 s below −1.8 m/s² in a 5-sample mean
    smooth = np.convolve(out[:, 0], np.ones(5) / 5, mode='same')
    reached = t[np.argmax((t > 2.0) & (smooth < -1.8))]
    assert 2.4 <= reached <= 2.55
    held = (t > 3.5) & (t < 5.5)
    assert np.mean(out[held, 0]) == pytest.approx(-2.0, abs=0.05)


def test_a_noisy_stream_is_tracked_from_its_first_tenth_of_a_second():
    """1 cm/s of noise from the first sample, the vehicle braking steadily at 2 m/s²: the
    early look finds the noise at the 12th sample, before the window's first estimate
    (0.5 s), and the tracker starts from the line through the samples so far, whose slope
    errs by σ/T·√(12/(n³ − n)) (least squares, n samples; 0.08 m/s² at n = 12), where one
    backward difference errs by √2·σ/T (1.41 m/s²)."""
    t = np.arange(0.0, 1.0, DT)
    sigma, n = 0.01, EARLY_SAMPLES
    slope_std = sigma / DT * math.sqrt(12.0 / (n ** 3 - n))
    worst = []
    for seed in range(20):
        v = np.column_stack([20.0 - 2.0 * t, np.zeros(t.size), np.zeros(t.size)])
        v[:, :2] += sigma * np.random.default_rng(seed).standard_normal((t.size, 2))
        rate = VelocityRate()
        out = _rates(rate, t[:n], v[:n])
        assert rate.noise > 10 * NOISE_ON and rate.estimate is None     # on, early
        assert abs(out[-1, 0] + 2.0) < 4.0 * slope_std                   # the line's slope
        assert abs(out[-1, 1]) < 4.0 * slope_std
        rest = _rates(rate, t[n:], v[n:])
        worst.append(np.abs(rest[:, 0] + 2.0).max())
    # from there on the tracker's own noise (0.6 m/s² peaks at 1 cm/s), never a difference's
    assert max(worst) < 1.2 and START_SAMPLES >= EARLY_SAMPLES


def test_a_told_noise_is_tracked_from_the_start():
    """window 0: the told noise from the second sample, no estimate."""
    t, v = _velocity(3.0)
    noisy = v + 0.01 * np.random.default_rng(2).standard_normal(v.shape) * [1, 1, 0]
    rate = VelocityRate(noise=0.01, window=0.0)
    out = _rates(rate, t, noisy)
    assert rate.estimate is None and rate.noise == 0.01
    assert np.std(out[20:150, 0]) < 0.4        # backward differences: 1.41 m/s²


def test_reset_starts_again():
    t, v = _velocity(3.0)
    noisy = v + 0.01 * np.random.default_rng(3).standard_normal(v.shape) * [1, 1, 0]
    rate = VelocityRate()
    _rates(rate, t, noisy)
    assert rate.noise > 0.0
    rate.reset()
    assert rate.estimate is None and rate.noise == 0.0
    assert np.all(rate(0.0, v[0]) == 0.0)


@pytest.mark.parametrize('kwargs', [{'noise': -0.1}, {'noise': float('nan')},
                                    {'window': -1.0}, {'variability': 0.0},
                                    {'variability': float('inf')}])
def test_nonsense_is_refused(kwargs):
    with pytest.raises(ValueError):
        VelocityRate(**kwargs)


def test_vehicle_input_tracks_an_odometry_and_refuses_a_noise_on_an_imu():
    t, v = _velocity(10.0)
    noisy = v + 0.01 * np.random.default_rng(4).standard_normal(v.shape) * [1, 1, 0]
    core = VehicleInput('odometry', np.zeros(3))
    u = np.array([core.convert(int(round(tk * 1e9)), tk, vk, np.zeros(3), None)[0]
                  for tk, vk in zip(t, noisy)])
    assert np.std(u[700:, 0]) < 0.3                 # held at 0 from 6 s
    assert np.isfinite(u).all()
    with pytest.raises(ValueError, match='source:=odometry'):
        VehicleInput('imu', np.zeros(3), velocity_rate=VelocityRate(noise=0.01))


def test_vehicle_input_does_not_depend_on_the_clocks_epoch():
    """Physics is invariant under a shift of time: the same noisy drive stamped from 0 and
    from a wall clock's epoch (1.77·10⁹ s, where a float second's ulp is 2.4·10⁻⁷ s) gives
    the same acceleration to the bit, and so does a new time base after a silence against
    a core that starts there."""
    t, v = _velocity(6.0)
    noisy = v + 0.01 * np.random.default_rng(5).standard_normal(v.shape) * [1, 1, 0]
    stamps = np.round(t * 1e9).astype(np.int64)

    def sent(core: VehicleInput, offset_ns: int, part: slice = slice(None),
             wall: float = 0.0) -> np.ndarray:
        return np.array([core.convert(int(s) + offset_ns, wall + s * 1e-9, vk, np.zeros(3),
                                      None)[0]
                         for s, vk in zip(stamps[part], noisy[part])])

    from_zero = sent(VehicleInput('odometry', np.zeros(3)), 0)
    epoch = 1_770_000_000 * 10**9
    assert np.array_equal(from_zero, sent(VehicleInput('odometry', np.zeros(3)), epoch))
    core = VehicleInput('odometry', np.zeros(3))
    sent(core, epoch + 10**12)                       # a drive 1000 s later, then silence
    again = sent(core, epoch, slice(0, 300), wall=60.0)   # earlier, after 54 s: a new base
    assert np.array_equal(again, from_zero[:300])
