"""Sensor signals to the chain's input, against rigid-body kinematics worked by hand."""
import math

import numpy as np
import pytest

from motion_common.constants import G
from motion_common.frames import quaternion_from_rpy
from motion_common.vehicle import (Differentiator, accel_from_imu, accel_from_odometry,
                                   at_head)


def test_an_imu_at_rest_tilted_reads_only_gravity_which_is_removed():
    """At rest the accelerometer reads f = Rᵀ(0, 0, g); removing it leaves zero."""
    rpy = np.array([0.1, -0.2, 0.7])
    c, s = math.cos, math.sin
    f = G * np.array([-s(rpy[1]), c(rpy[1]) * s(rpy[0]), c(rpy[1]) * c(rpy[0])])
    np.testing.assert_allclose(accel_from_imu(f, quaternion_from_rpy(rpy)), 0.0, atol=1e-12)
    np.testing.assert_allclose(accel_from_imu([1.0, 0, G], None), [1.0, 0, 0], atol=1e-15)


def test_odometry_on_a_circle_gives_the_centripetal_acceleration():
    """Driving at v forward while turning at ω: constant body velocity, a = ω × v = v ω to
    the left (y), the centripetal acceleration v²/R with R = v/ω."""
    a = accel_from_odometry([10.0, 0, 0], [0, 0, 0.2], [0, 0, 0])
    np.testing.assert_allclose(a, [0, 10.0 * 0.2, 0], atol=1e-15)


def test_a_head_off_the_axis_of_a_spinning_body_feels_centripetal_and_tangential_terms():
    r = np.array([0.0, 1.5, 0.0])                       # head 1.5 m left of the sensor
    a = at_head(np.zeros(3), [0, 0, 2.0], [0, 0, 0.5], r)
    np.testing.assert_allclose(a, [-0.5 * 1.5, -(2.0 ** 2) * 1.5, 0.0], atol=1e-12)
    np.testing.assert_array_equal(at_head([1.0, 2, 3], [0, 0, 1], [0, 0, 1], np.zeros(3)),
                                  [1.0, 2, 3])


def test_the_streaming_derivative_is_a_backward_difference():
    d = Differentiator()
    np.testing.assert_array_equal(d(0.0, [1.0]), [0.0])
    assert d(0.1, [1.5])[0] == pytest.approx(5.0)
    np.testing.assert_array_equal(d(0.1, [9.0]), [0.0])   # no time elapsed: no rate
