"""variants --input-noise: the noise the cueing is sent, and the criteria against the
vehicle's own acceleration."""
import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.params import WashoutParams
from washout_tuner import scenarios as sc
from washout_tuner.chain import Weights
from washout_tuner.input_noise import with_noise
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


def test_the_road_ahead_is_the_clean_series_whatever_the_noise_sent():
    """--forecast-from-road with noise: the road's curves the forecast is made of are the
    scene's (the clean lateral), while the acceleration sent is noisy."""
    series = sc.SCENARIOS['accelerate_and_corner']()
    assert sc.follows_road(series)
    scen = Feed(from_road=True, input_noise=0.3).scenario('accelerate_and_corner', series)
    np.testing.assert_array_equal(scen.forecast.road_lateral, series[1][:, 1])
    assert np.abs(scen.u[:, 1] - series[1][:, 1]).max() > 0.5
