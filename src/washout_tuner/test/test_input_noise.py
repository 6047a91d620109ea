"""variants --input-noise and --speed-noise: the noise the cueing is sent, and the criteria
against the vehicle's own acceleration."""
import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.odometry_rate import VelocityRate
from motion_cueing.params import WashoutParams
from motion_cueing.standstill import speed_series
from washout_tuner import scenarios as sc
from washout_tuner.chain import Weights
from washout_tuner.input_noise import with_noise, with_speed_noise
from washout_tuner.reporting import scenario_report
from washout_tuner.variants import Feed, TIER


def test_the_noise_is_white_of_its_rms_on_x_and_y_only_and_repeats():
    u = np.zeros((40_000, 6))
    noisy = with_noise(u, 0.3, 'braking')
    assert np.std(noisy[:, 0]) == pytest.approx(0.3, rel=0.02)
    assert np.std(noisy[:, 1]) == pytest.approx(0.3, rel=0.02)
    assert np.all(noisy[:, 2:] == 0.0)
    # white: no correlation from one sample to the next (|r| within 4/√N)
    assert abs(np.corrcoef(noisy[:-1, 0], noisy[1:, 0])[0, 1]) < 0.02
    np.testing.assert_array_equal(noisy, with_noise(u, 0.3, 'braking'))
    assert not np.array_equal(noisy, with_noise(u, 0.3, 'step'))
    assert np.all(u == 0.0)                       # the series itself is left alone


@pytest.mark.parametrize('sigma', [-0.1, float('nan'), float('inf')])
def test_a_noise_out_of_range_is_refused(sigma):
    with pytest.raises(ValueError, match='--input-noise'):
        with_noise(np.zeros((3, 6)), sigma, 'x')


def test_the_criteria_compare_with_the_vehicle_s_acceleration_not_the_noisy_one():
    """The classical filter sent a noisy step: its driver's view is against the clean
    step (its peak 1 m/s², not the noise's), its RMS error taken against it."""
    series = sc.SCENARIOS['step']()
    scen = Feed(input_noise=0.5).scenario('step', series)
    assert scen.clean is series[1]
    assert np.abs(scen.u[:, 0] - series[1][:, 0]).max() > 1.0
    r, s = scenario_report(WashoutParams(), scen, Hexapod(truck_cab_hexapod()), TIER,
                           Weights(), reference=WashoutParams())
    x = r['axes']['x']
    assert x['vehicle_peak'] == pytest.approx(np.abs(series[1][:, 0]).max())
    rms = float(np.sqrt(np.mean((s['a_out'][:, 0] - series[1][:, 0]) ** 2)))
    assert x['vehicle_rms_error'] == pytest.approx(rms, rel=1e-6)


def test_a_clean_speed_differenced_is_the_acceleration_half_a_sample_late():
    """No noise, backward differences of the trapezoids' speed: (u_k + u_(k−1))/2 on x
    and y from the second sample, the other axes as they were."""
    t, u = sc.SCENARIOS['lane_change']()
    sent, noise, _ = with_speed_noise(t, u, 0.0, 'lane_change', VelocityRate(window=0.0))
    np.testing.assert_allclose(sent[1:, :2], 0.5 * (u[1:, :2] + u[:-1, :2]), atol=1e-9)
    np.testing.assert_array_equal(sent[:, 2:], u[:, 2:])
    assert np.all(noise == 0.0)


def test_a_noisy_speed_differenced_is_blue_noise_of_root_two_sigma_over_t():
    """White noise σ on the speed, differenced: RMS √2·σ/T, neighbours correlated by −1/2
    (the difference of independent samples), the velocity noise returned as put on."""
    t = np.arange(20_000) * 0.01
    u = np.zeros((t.size, 6))
    sent, noise, _ = with_speed_noise(t, u, 0.01, 'x', VelocityRate(window=0.0))
    assert np.std(noise) == pytest.approx(0.01, rel=0.02)
    np.testing.assert_allclose(sent[1:, :2], np.diff(noise, axis=0) / 0.01, atol=1e-9)
    assert np.std(sent[1:, 0]) == pytest.approx(np.sqrt(2.0), rel=0.02)
    assert np.corrcoef(sent[1:-1, 0], sent[2:, 0])[0, 1] == pytest.approx(-0.5, abs=0.02)
    tracked = with_speed_noise(t, u, 0.01, 'x', VelocityRate()).sent
    assert np.std(tracked[1000:, 0]) < 0.25 * np.sqrt(2.0)


def test_a_noisy_speed_is_what_the_stop_is_forecast_from():
    """Feed(speed_noise): the forecast's speed is the braking's clean speed plus the same
    noise that was differenced; the criteria against the clean series."""
    series = sc.SCENARIOS['braking']()
    scen = Feed(from_speed=True, speed_noise=0.01).scenario('braking', series)
    assert scen.clean is series[1]
    noise = with_speed_noise(series[0], series[1], 0.01, 'braking',
                             VelocityRate(window=0.0)).noise
    v = speed_series(series[0], series[1][:, 0], sc.initial_speed(series))
    np.testing.assert_allclose(scen.forecast.speed(scen.t, scen.u), v + noise[:, 0])


def test_a_speed_noise_out_of_range_is_refused():
    with pytest.raises(ValueError, match='--speed-noise'):
        with_speed_noise(np.arange(3.0), np.zeros((3, 6)), -0.01, 'x', VelocityRate())


def test_the_road_ahead_is_the_clean_series_whatever_the_noise_sent():
    """--forecast-from-road with noise: the road's curves the forecast is made of are the
    scene's (the clean lateral), while the acceleration sent is noisy."""
    series = sc.SCENARIOS['accelerate_and_corner']()
    assert sc.follows_road(series)
    scen = Feed(from_road=True, input_noise=0.3).scenario('accelerate_and_corner', series)
    np.testing.assert_array_equal(scen.forecast.road_lateral, series[1][:, 1])
    assert np.abs(scen.u[:, 1] - series[1][:, 1]).max() > 0.5


def test_judged_smoothed_the_criteria_compare_with_the_noisy_speed_s_smoothed_rate():
    """--judge-smoothed: the vehicle acceleration the cue is judged against is the smoothed
    rate of the noisy velocity (as evaluate makes it of a noisy Odometry bag), within
    0.15 m/s² RMS of the braking's own on x and far from the 1.41 m/s² the noise
    differenced would give, with its std on x and y and none on the other axes."""
    series = sc.SCENARIOS['braking']()
    scen = Feed(speed_noise=0.01, judge_smoothed=True).scenario('braking', series)
    assert scen.clean is not series[1]
    err = scen.clean[:, :2] - series[1][:, :2]
    assert np.sqrt(np.mean(err ** 2)) < 0.15
    np.testing.assert_array_equal(scen.clean[:, 2:], series[1][:, 2:])
    assert (scen.clean_std[:, :2] > 0.0).all() and not scen.clean_std[:, 2:].any()
    assert Feed(speed_noise=0.01).scenario('braking', series).clean_std is None


def test_judge_smoothed_without_a_speed_noise_is_refused(capsys):
    from pathlib import Path
    from washout_tuner.variants import main
    washout = Path(__file__).parents[2] / 'motion_cueing' / 'config' / 'washout.yaml'
    assert main([str(washout), '--judge-smoothed']) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and 'needs --speed-noise' in err[0]
