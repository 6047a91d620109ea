"""The vehicle's acceleration from a noisy odometry, offline (odometry_smoothing): checked
against the analytical derivative of the velocity the noise was put on."""
import numpy as np
import pytest

from motion_cueing.odometry_rate import VARIABILITY, VelocityRate
from washout_tuner.odometry_smoothing import smoothed_rate, velocity_noise

DT = 0.01
T = np.arange(0.0, 30.0, DT)
OMEGA = 2 * np.pi * 0.3          # rad/s: a lane change's frequency


def _swing(sigma: float, seed: int = 3) -> np.ndarray:
    """(T, 2) m/s: 15 m/s plus a 0.3 Hz swing of 1.5 m/s² on x, the same on y a quarter
    period on, with white noise of RMS ``sigma``."""
    a = 1.5 / OMEGA
    v = np.column_stack([15.0 + a * np.sin(OMEGA * T), a * np.cos(OMEGA * T)])
    return v + sigma * np.random.default_rng(seed).standard_normal(v.shape)


def _true_rate() -> np.ndarray:
    return np.column_stack([1.5 * np.cos(OMEGA * T), -1.5 * np.sin(OMEGA * T)])


@pytest.mark.parametrize('sigma', [0.002, 0.01, 0.03])
def test_the_noise_is_estimated_within_five_percent(sigma):
    assert velocity_noise(_swing(sigma)) == pytest.approx(sigma, rel=0.05)


def test_a_clean_velocity_with_a_steady_jerk_is_no_noise():
    """A velocity whose acceleration ramps at ±3 m/s³ (random_linear's steady jerks): its
    third differences are zero but at the knees, so the estimate is next to nothing."""
    a = 3.0 * np.minimum(T % 4.0, 4.0 - T % 4.0) - 6.0
    v = np.cumsum(a) * DT
    assert velocity_noise(np.column_stack([v, v])) < 1e-7


def test_a_steady_acceleration_without_noise_is_its_rate():
    """v = 10 + 2 t (m/s) exactly: every smoothed rate is 2 m/s², the first sample's too
    (the prior's 0 is outweighed by the samples)."""
    v = (10.0 + 2.0 * T)[:, None]
    np.testing.assert_allclose(smoothed_rate(T, v, 0.01, VARIABILITY).rate, 2.0, atol=1e-6)


def test_the_smoothed_rate_has_no_lag_and_a_tenth_of_the_noise():
    """1 cm/s of noise: the smoothed rate against the swing's derivative has no lag (the
    best-matching shift is 0), an RMS error within 0.1 m/s², under half the causal
    tracker's (which vehicle_input sends, late by its lag) and a seventh of the central
    differences' (0.71 m/s² of noise)."""
    v, truth = _swing(0.01), _true_rate()
    smooth = smoothed_rate(T, v, velocity_noise(v), VARIABILITY).rate
    rate = VelocityRate()
    tracked = np.array([rate(tk, np.array([*vk, 0.0]))[:2] for tk, vk in zip(T, v)])
    central = np.gradient(v, T, axis=0)

    def rms(x):
        return float(np.sqrt(np.mean((x[200:-200] - truth[200:-200]) ** 2)))

    def lag(x):
        shifts = range(-20, 21)
        return shifts[int(np.argmax([np.sum(np.roll(x[:, 0], -s)[200:-200] * truth[200:-200, 0])
                                     for s in shifts]))]
    assert lag(smooth) == 0 and lag(tracked) > 0
    assert rms(smooth) < 0.1
    assert rms(smooth) < 0.5 * rms(tracked)
    assert rms(smooth) < rms(central) / 7


def test_uneven_stamps_are_followed():
    """The stamps jittered by up to 3 ms: the model's step is each one's own, so the rate
    of a steady acceleration is still exact."""
    t = T + 0.003 * np.sin(np.arange(T.size))
    t[0] = 0.0
    v = (5.0 - 1.5 * t)[:, None]
    np.testing.assert_allclose(smoothed_rate(t, v, 0.005, VARIABILITY).rate, -1.5, atol=1e-6)


@pytest.mark.parametrize('noise, variability', [(0.0, 20.0), (0.01, 0.0), (np.nan, 20.0)])
def test_a_model_without_noise_or_variability_is_refused(noise, variability):
    with pytest.raises(ValueError, match='more than 0'):
        smoothed_rate(T[:10], np.zeros((10, 1)), noise, variability)
