"""The lateral acceleration a road ahead gives (road_preview.py), against the closed
forms of a truck in its lane: v²/R on a circle, v(τ)²/R while it brakes on one (zero
from its standstill), v²κ falling linearly along a clothoid, and a curve met where
s(τ) = vτ + ½aτ² reaches it."""
import math

import numpy as np
import pytest

from motion_cueing.road_preview import (MAX_CURVATURE, MAX_LATERAL, STEP, STRAIGHT, Road,
                                         merged, road_forecast, road_lateral, road_offset)

TAU = np.linspace(0.0, 2.0, 201)


@pytest.mark.parametrize('v, radius', [(20.0, 150.0), (11.0, -60.0), (6.0, 20.0)])
def test_on_a_circle_at_a_steady_speed_the_lateral_is_v_squared_over_r(v, radius):
    a_y = road_lateral(v, 0.0, np.array([0.0, 500.0]), np.full(2, 1.0 / radius), TAU)
    assert a_y == pytest.approx(np.full(TAU.size, v * v / radius), rel=1e-12)


def test_a_curve_met_faster_than_any_truck_corners_is_forecast_at_one_g_at_most():
    """30 m/s into a 10 m curve (v²/R 90 m/s²) and 149 m/s (2220): no truck corners beyond
    its tyres' grip, so the forecast holds at ±g, and below it is v²/R as before (6 m/s on
    20 m: 1.8 m/s²); mpc_cueing refused a forecast beyond 50 m/s² whole."""
    for v, radius in ((30.0, 10.0), (149.0, -10.0)):
        a_y = road_lateral(v, 0.0, np.array([0.0, 500.0]), np.full(2, 1.0 / radius), TAU)
        assert np.array_equal(a_y, np.full(TAU.size, math.copysign(MAX_LATERAL, radius)))
    assert MAX_LATERAL == pytest.approx(9.80665)


def test_braking_on_a_circle_the_lateral_falls_with_v_squared_and_ends_at_standstill():
    v, a_x, radius = 4.0, -3.0, 100.0                # at rest 4/3 s ahead
    a_y = road_lateral(v, a_x, np.array([0.0, 50.0]), np.full(2, 1.0 / radius), TAU)
    expected = np.maximum(v + a_x * TAU, 0.0) ** 2 / radius
    assert a_y == pytest.approx(expected, rel=1e-12, abs=1e-15)
    assert np.all(a_y[TAU > v / -a_x] == 0.0)


def test_along_a_clothoid_out_of_a_curve_the_lateral_falls_linearly_with_the_distance():
    v, radius, length = 20.0, 150.0, 30.0          # κ from 1/R to 0 over 30 m
    a_y = road_lateral(v, 0.0, np.array([0.0, length, 100.0]),
                       np.array([1.0 / radius, 0.0, 0.0]), TAU)
    expected = v * v / radius * np.clip(1.0 - v * TAU / length, 0.0, 1.0)
    assert a_y == pytest.approx(expected, rel=1e-12, abs=1e-12)


def test_a_curve_ahead_is_met_where_the_distance_covered_braking_reaches_it():
    v, a_x, start, radius = 15.0, -2.0, 20.0, 80.0
    ahead = np.array([0.0, start - 1e-6, start, 200.0])
    a_y = road_lateral(v, a_x, ahead, np.array([0.0, 0.0, 1.0, 1.0]) / radius, TAU)
    met = (-v + math.sqrt(v * v + 2.0 * a_x * start)) / a_x     # vτ + ½aτ² = start
    assert np.all(a_y[TAU < met - 1e-3] == 0.0)
    after = TAU > met + 1e-3
    assert a_y[after] == pytest.approx((v + a_x * TAU[after]) ** 2 / radius, rel=1e-9)


@pytest.mark.parametrize('v, a_x, kappa', [
    (20.0, 0.0, 0.0),                        # a straight road: the driver's, not known
    (20.0, 0.0, 0.9 * STRAIGHT / 400.0),      # a bend below the threshold at this speed
    (0.0, 0.0, 1.0 / 30.0),                  # at rest in a curve: nothing ahead moves
    (math.nan, 0.0, 1.0 / 30.0),
    (20.0, math.inf, 1.0 / 30.0),
])
def test_nothing_is_forecast_on_a_straight_road_at_rest_or_from_bad_input(v, a_x, kappa):
    assert road_lateral(v, a_x, np.array([0.0, 500.0]), np.full(2, kappa), TAU) is None


def test_a_road_that_is_not_finite_or_empty_forecasts_nothing():
    assert road_lateral(20.0, 0.0, np.array([0.0, np.nan]), np.full(2, 0.01), TAU) is None
    assert road_lateral(20.0, 0.0, np.array([0.0, 10.0]), np.array([0.01, np.inf]),
                        TAU) is None
    assert road_lateral(20.0, 0.0, np.array([]), np.array([]), TAU) is None


def test_merged_takes_each_column_from_the_sender_that_gives_it_on_the_union_of_times():
    stop_tau = np.array([0.0, 1.0, 1.2, 2.0])          # a stop forecast of x
    stop = np.full((4, 6), np.nan)
    stop[:, 0] = [-3.0, -3.0, 0.0, 0.0]
    road_tau = np.linspace(0.0, 2.0, 5)                # a road forecast of y
    road = np.full((5, 6), np.nan)
    road[:, 1] = 2.0 * road_tau
    road[:, 0] = 99.0                                 # both give x: the first wins
    tau, u = merged((stop_tau, stop), (road_tau, road))
    assert tau == pytest.approx(np.array([0.0, 0.5, 1.0, 1.2, 1.5, 2.0]))
    assert u[:, 0] == pytest.approx(np.interp(tau, stop_tau, stop[:, 0]))
    assert u[:, 1] == pytest.approx(2.0 * tau)
    assert np.all(np.isnan(u[:, 2:]))                 # given by neither


def _arc_road(straight: float = 30.0, radius: float = 60.0, step: float = 1.0) -> Road:
    """A straight of ``straight`` m along x, then a left arc of ``radius`` over 90°, then
    a straight along y: points every ``step`` m."""
    line = np.stack([np.arange(0.0, straight, step), np.zeros(int(straight / step))], 1)
    phi = np.arange(0.0, math.pi / 2, step / radius)
    arc = np.stack([straight + radius * np.sin(phi), radius * (1 - np.cos(phi))], 1)
    out = np.stack([np.full(40, straight + radius), radius + np.arange(0.0, 40.0)], 1)
    return Road.from_points(np.concatenate([line, arc, out]))


def test_a_polyline_around_a_circle_has_the_circle_s_curvature():
    road = _arc_road()
    s = road.s
    on_arc = (s > 32.0) & (s < 30.0 + 60.0 * math.pi / 2 - 2.0)
    assert road.curvature[on_arc] == pytest.approx(1.0 / 60.0, rel=1e-3)
    assert np.all(np.abs(road.curvature[s < 29.0]) < 1e-12)


def test_the_truck_is_placed_on_the_road_by_its_position_and_heading():
    road = _arc_road()
    assert road.locate(np.array([10.0, 0.3]), 0.0) == pytest.approx(10.0)
    assert road.locate(np.array([10.0, 0.3]), math.pi) is None        # the other way
    assert road.locate(np.array([10.0, 6.0]), 0.0) is None            # off the lane
    assert road.locate(np.array([-1.0, 0.2]), 0.0) == pytest.approx(-1.0)  # just before
    assert road.locate(np.array([-6.0, 0.0]), 0.0) is None            # far before it
    assert road.locate(np.array([90.0, 101.0]), math.pi / 2) is None   # past its end
    assert road.locate(np.array([90.0, 98.0]), math.pi / 2) is not None
    phi = 0.5
    on_arc = np.array([30.0 + 60.0 * math.sin(phi), 60.0 * (1 - math.cos(phi))])
    assert road.locate(on_arc, phi) == pytest.approx(30.0 + 60.0 * phi, abs=0.02)


@pytest.mark.parametrize('v', [12.0, 20.0])
def test_a_road_forecast_gives_v_squared_kappa_where_the_truck_will_be(v):
    road = _arc_road()
    start = 30.0 - v * 1.0                           # the arc 1 s ahead
    tau, u = road_forecast(road, np.array([start, 0.0]), 0.0, v, 0.0, 2.1)
    assert tau[-1] == pytest.approx(2.1) and np.all(np.isnan(u[:, [0, 2, 3, 4, 5]]))
    before, after = tau < 1.0 - 1.5 / v, tau > 1.0 + 1.5 / v
    assert np.all(np.abs(u[before, 1]) < 1e-9)
    assert u[after, 1] == pytest.approx(v * v / 60.0, rel=2e-3)


def test_nothing_is_forecast_with_a_straight_road_ahead_or_off_the_road():
    road = _arc_road()
    for position, heading in (([0.0, 0.0], 0.0), ([10.0, 0.0], math.pi), ([10.0, 9.0], 0.0)):
        tau, u = road_forecast(road, np.array(position), heading, 12.0, 0.0, 2.0)
        assert np.all(np.isnan(u))


@pytest.mark.parametrize('xy', [np.zeros((0, 2)), np.zeros((1, 2)), np.zeros((3, 2)),
                                np.array([[0.0, 0.0], [np.nan, 1.0]]), np.zeros((3, 3))])
def test_a_road_of_fewer_than_two_distinct_finite_points_is_refused(xy):
    with pytest.raises(ValueError):
        Road.from_points(xy)


def _quaternion_about_z(yaw: float) -> np.ndarray:
    return np.array([0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)])


def test_the_sender_adds_the_road_s_y_to_the_stop_s_x_in_the_road_s_frame_only():
    """vehicle_input's core: braking at 3 m/s² from 6 m/s (at rest 2 s ahead) on the arc
    of 60 m: x the stop forecast, y v(τ)²/R falling to 0 at the stop; the odometry in
    another frame than the road's, or a road refused, gives the stop forecast alone."""
    from motion_cueing.vehicle_input_node import VehicleInput
    core = VehicleInput('odometry', np.zeros(3), stop_reach=2.1, road=True)
    assert core.set_road(_arc_road().points, 'odom') is None
    phi = 0.4
    position = np.array([30.0 + 60.0 * math.sin(phi), 60.0 * (1 - math.cos(phi)), 0.0])
    u, v, w = np.r_[-3.0, np.zeros(5)], np.array([6.0, 0.0, 0.0]), np.zeros(3)
    q = _quaternion_about_z(phi)
    tau, fu = core.forecast(u, v, w, position, q, 'odom')
    stop_tau, stop = core.stop_forecast(u, v, w)
    assert fu[:, 0] == pytest.approx(np.interp(tau, stop_tau, stop[:, 0]))
    assert fu[:, 1] == pytest.approx(np.maximum(6.0 - 3.0 * tau, 0.0) ** 2 / 60.0,
                                     rel=2e-3, abs=1e-9)
    for frame in ('map', ''):
        tau_f, fu_f = core.forecast(u, v, w, position, q, frame)
        assert np.array_equal(tau_f, stop_tau) and np.all(np.isnan(fu_f[:, 1]))
    assert 'two distinct points' in core.set_road(np.zeros((3, 2)), 'odom')
    assert np.all(np.isnan(core.forecast(u, v, w, position, q, 'odom')[1][:, 1]))
    with pytest.raises(ValueError, match='stop_forecast_reach > 0'):
        VehicleInput('odometry', np.zeros(3), stop_reach=0.0, road=True)
    with pytest.raises(ValueError, match='road_forecast_reach needs road_topic'):
        VehicleInput('odometry', np.zeros(3), stop_reach=2.1, road_reach=3.1)


def test_the_road_s_forecast_reaches_its_own_reach_and_the_stop_s_its_own():
    """road_forecast_reach 3.1 s beyond stop_forecast_reach 2.1 s, on the 60 m arc at a
    steady 6 m/s: y v²/R as far as 3.1 s; the stop (none: no braking) unchanged."""
    from motion_cueing.vehicle_input_node import VehicleInput
    core = VehicleInput('odometry', np.zeros(3), stop_reach=2.1, road=True, road_reach=3.1)
    assert core.set_road(_arc_road().points, 'odom') is None
    phi = 0.4
    position = np.array([30.0 + 60.0 * math.sin(phi), 60.0 * (1 - math.cos(phi)), 0.0])
    u, v, w = np.zeros(6), np.array([6.0, 0.0, 0.0]), np.zeros(3)
    tau, fu = core.forecast(u, v, w, position, _quaternion_about_z(phi), 'odom')
    assert tau[-1] == pytest.approx(3.1, abs=0.03)
    arc = tau <= 3.1 - 1e-9
    assert fu[arc, 1] == pytest.approx(36.0 / 60.0, rel=2e-3)
    assert np.all(np.isnan(fu[:, 0]))


@pytest.mark.parametrize('ahead_by', [0.2, -0.34, 0.0])
def test_the_driver_s_timing_against_the_road_is_told_from_a_curve_s_entry(ahead_by):
    """A truck at 15 m/s entering a clothoid (κ from 0 to 1/100 over 45 m) ``ahead_by``
    s before the road's centreline does: a_y_i = v²κ(s_i + v·ahead_by) over the last 1.5
    s gives that offset back (to the grid's step); held at the arc's level, or on a
    straight, nothing is told."""
    v = 15.0
    road_s = np.array([0.0, 100.0, 145.0, 400.0])
    road_kappa = np.array([0.0, 0.0, 0.01, 0.01])
    along = np.linspace(95.0, 95.0 + 1.5 * v, 151)            # the last 1.5 s
    lateral = v * v * np.interp(along + v * ahead_by, road_s, road_kappa)
    told = road_offset(along, np.full(along.size, v), lateral, road_s, road_kappa)
    assert told == pytest.approx(ahead_by, abs=STEP / 2 + 1e-12)
    held = along + 100.0                                       # on the arc: 2.25 held
    assert road_offset(held, np.full(held.size, v), np.full(held.size, 2.25), road_s,
                       road_kappa) is None
    assert road_offset(along, np.full(along.size, v), np.where(along > 110, np.nan, 0.5),
                       road_s, road_kappa) is None


def test_a_kink_is_not_a_curve_tighter_than_a_truck_turns():
    """A point 1 m out of place on a straight, 1 m apart: its turning angles (±0.79 rad
    over 1 m) are held to a truck's tightest turn, 1/10 m."""
    xy = np.stack([np.arange(20.0), np.zeros(20)], axis=1)
    xy[10, 1] = 1.0
    road = Road.from_points(xy)
    assert np.abs(road.curvature).max() == pytest.approx(MAX_CURVATURE)
