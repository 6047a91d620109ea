"""The forecast a vehicle model makes from its speed (standstill.py), against the physics
it stands for: a braking held at a_x from the speed v ends at rest v/|a_x| ahead, so the
forecast's area over its reach is −v when the stop lies within it."""
import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.mpc import MpcCueing, run_mpc
from motion_cueing.mpc_params import MpcParams
from motion_cueing.standstill import (BRAKING, RELEASE, speed_series, standstill_forecast,
                                      standstill_forecasts)


def _area(tau: np.ndarray, x: np.ndarray) -> float:
    return float(np.sum(0.5 * (x[1:] + x[:-1]) * np.diff(tau)))


@pytest.mark.parametrize('a_x, v', [(-3.0, 4.5), (-6.0, 1.2), (-0.5, 0.06), (-2.0, 0.1)])
def test_a_braking_whose_stop_lies_within_reach_brings_the_vehicle_to_rest(a_x, v):
    tau, u = standstill_forecast(a_x, v, 2.0)
    assert tau[0] == 0.0 and tau[-1] == pytest.approx(2.0) and np.all(np.diff(tau) > 0)
    assert _area(tau, u[:, 0]) == pytest.approx(-v, rel=1e-12)   # Δv = −v: at rest
    stop = v / -a_x
    assert u[0, 0] == a_x
    assert np.interp(stop + 0.5 * RELEASE + 1e-9, tau, u[:, 0]) == 0.0    # then at rest
    if stop > 0.5 * RELEASE:       # held until the release begins
        assert np.interp(stop - 0.5 * RELEASE, tau, u[:, 0]) == pytest.approx(a_x)
    assert np.all(np.isnan(u[:, 1:]))                    # only x is forecast


def test_a_stop_beyond_the_reach_is_not_known_and_one_at_its_edge_is_clipped():
    tau, u = standstill_forecast(-2.0, 10.0, 2.0)          # stop 5 s ahead
    assert np.all(np.isnan(u))                             # the driver may release first
    tau, u = standstill_forecast(-2.0, 4.0, 2.0)           # stop at 2 s: ramp cut at 2 s
    assert u[-1, 0] == pytest.approx(-1.0)                 # halfway down its ramp
    assert np.interp(2.0 - 0.5 * RELEASE, tau, u[:, 0]) == pytest.approx(-2.0)


@pytest.mark.parametrize('a_x', [-3.0, -0.1, 0.0, 0.2])
def test_at_rest_and_not_pulling_away_the_vehicle_stays_at_rest(a_x):
    tau, u = standstill_forecast(a_x, 0.01, 2.0)
    assert u[0, 0] == a_x and tau[-1] == pytest.approx(2.0)
    assert np.interp(0.5 * RELEASE, tau, u[:, 0]) == 0.0 and np.all(u[tau >= 0.1, 0] == 0.0)


@pytest.mark.parametrize('a_x, v', [(0.0, 10.0), (-BRAKING + 1e-6, 10.0), (1.5, 5.0),
                                    (BRAKING + 1e-6, 0.0), (-3.0, np.nan), (np.nan, 3.0),
                                    (-1.0, -2.0), (1.0, -2.0)])      # reversing
def test_moving_without_braking_or_pulling_away_nothing_is_known_ahead(a_x, v):
    tau, u = standstill_forecast(a_x, v, 2.0)
    assert tau.size >= 2 and np.all(np.diff(tau) > 0) and np.all(np.isnan(u))


def test_a_reach_that_is_not_a_positive_number_is_refused():
    for reach in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(ValueError):
            standstill_forecast(-3.0, 5.0, reach)


def test_the_speed_series_integrates_the_surge_and_stops_at_rest():
    t = np.linspace(0.0, 4.0, 401)
    v = speed_series(t, np.full(t.size, -2.0), 5.0)
    np.testing.assert_allclose(v, np.maximum(5.0 - 2.0 * t, 0.0), atol=1e-12)


def test_fed_its_stop_the_mpc_plans_as_fed_the_braking_s_own_future_from_its_onset():
    """A braking to rest: from its onset on, the forecast from its speed is the series'
    own next seconds (their release as the forecast's), so the plans lie near those fed the
    series' future from the onset on (nothing known before it) and far from those fed
    nothing; fed nothing is planned as without a preview, to rounding."""
    hx = Hexapod(truck_cab_hexapod())
    t = np.arange(0, 801) * 0.01
    u = np.zeros((t.size, 6))
    on, v0, decel = 1.0, 6.0, 3.0
    stop = on + v0 / decel                        # released over RELEASE about the stop
    u[:, 0] = np.where(t >= on, -decel * np.clip((stop + 0.5 * RELEASE - t) / RELEASE, 0, 1),
                       0.0)
    p = MpcParams.defaults().with_values({'prediction_preview': 2.0})
    speed = speed_series(t, u[:, 0], v0)
    nan = np.full((2, 6), np.nan)

    def future_from_onset(k: int) -> tuple[np.ndarray, np.ndarray]:
        if t[k] < on or k == t.size - 1:
            return t[k] + np.array([0.0, 2.1]), nan
        ahead = slice(k, min(k + 211, t.size))
        return t[ahead], u[ahead]

    fed = run_mpc(p, t, u, hx, forecasts=standstill_forecasts(t, u, speed, 2.1))
    known = run_mpc(p, t, u, hx, forecasts=future_from_onset)
    m = MpcCueing(p, hx)
    nothing = []
    for k in range(t.size):
        m.use_forecast(t[k] + np.array([0.0, 2.1]), nan)
        nothing.append(m.step(0.0 if k == 0 else 0.01, u[k]).position)
    live = run_mpc(p.with_values({'prediction_preview': 0.0}), t, u, hx)
    np.testing.assert_allclose(np.array(nothing), live.position, atol=1e-9)
    assert m.forecast_declined > 0 and m.forecast_misses == 0
    far = np.abs(live.position[:, 0] - known.position[:, 0]).max()
    assert far > 0.05
    assert np.abs(fed.position[:, 0] - known.position[:, 0]).max() < 0.02 * far   # 0.9 %


def test_the_sender_takes_the_speed_at_the_driver_s_head():
    """vehicle_input's core: the head 0.4 m left of the sensor, yawing at 0.5 rad/s to the
    left, moves forward at v_x − ω_z·r_y = 1.2 − 0.2 = 1.0 m/s: braking at 2 m/s² it
    stops 0.5 s ahead (the forecast's area −1.0, not −1.2)."""
    from motion_cueing.vehicle_input_node import VehicleInput
    core = VehicleInput('odometry', np.array([0.0, 0.4, 0.0]), stop_reach=2.0)
    tau, u = core.stop_forecast(np.r_[-2.0, np.zeros(5)], np.array([1.2, 0.0, 0.0]),
                                np.array([0.0, 0.0, 0.5]))
    assert _area(tau, u[:, 0]) == pytest.approx(-1.0, rel=1e-12)
    with pytest.raises(ValueError, match='source:=odometry'):
        VehicleInput('imu', np.zeros(3), stop_reach=2.0)


@pytest.mark.parametrize('a_x, v', [(-6.0, 13.2), (-6.0, 13.2 - 1e-12), (-6.0, 13.2 + 1e-9)])
def test_points_stay_apart_once_added_to_a_stamp(a_x, v):
    """At 6 m/s² from 13.2 m/s the release begins 2.1 − 4e-16 s ahead, one rounding short
    of the 2.1 s reach: the two points merged once added to the sample's time, 2.74 s (found
    with the speed 1.25 times the true one: the offline run refused the forecast and
    stopped)."""
    tau, _ = standstill_forecast(a_x, v, 2.1)
    for now in (0.0, 2.74, 1e4):
        assert np.all(np.diff(now + tau) > 0.0)
