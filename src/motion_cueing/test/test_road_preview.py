"""The lateral acceleration a road ahead gives (road_preview.py), against the closed
forms of a truck in its lane: v²/R on a circle, v(τ)²/R while it brakes on one (zero
from its standstill), v²κ falling linearly along a clothoid, and a curve met where
s(τ) = vτ + ½aτ² reaches it."""
import math

import numpy as np
import pytest

from motion_cueing.road_preview import STRAIGHT, merged, road_lateral

TAU = np.linspace(0.0, 2.0, 201)


@pytest.mark.parametrize('v, radius', [(20.0, 150.0), (11.0, -60.0), (6.0, 20.0)])
def test_on_a_circle_at_a_steady_speed_the_lateral_is_v_squared_over_r(v, radius):
    a_y = road_lateral(v, 0.0, np.array([0.0, 500.0]), np.full(2, 1.0 / radius), TAU)
    assert a_y == pytest.approx(np.full(TAU.size, v * v / radius), rel=1e-12)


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
