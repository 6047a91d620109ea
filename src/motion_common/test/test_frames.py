"""The rotation convention against its definition, and the specific force against physics."""
import math

import numpy as np
import pytest

from motion_common.constants import G
from motion_common.frames import (euler_rate_matrix, matrix_from_quaternion,
                                  quaternion_from_rpy, rotation_matrix, rpy_from_matrix,
                                  rpy_from_quaternion, specific_force)

RNG = np.random.default_rng(7)
RPY = RNG.uniform([-1.2, -1.2, -3.0], [1.2, 1.2, 3.0], size=(50, 3))


def _axis(i: int, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    m = np.eye(3)
    j, k = [(1, 2), (2, 0), (0, 1)][i]
    m[j, j], m[j, k], m[k, j], m[k, k] = c, -s, s, c
    return m


def test_rotation_matrix_is_rz_ry_rx():
    for r, p, y in RPY[:10]:
        want = _axis(2, y) @ _axis(1, p) @ _axis(0, r)
        np.testing.assert_allclose(rotation_matrix(np.array([r, p, y])), want, atol=1e-14)


def test_quaternion_matrix_and_angles_agree():
    q = quaternion_from_rpy(RPY)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-14)
    np.testing.assert_allclose(matrix_from_quaternion(q), rotation_matrix(RPY), atol=1e-14)
    np.testing.assert_allclose(rpy_from_quaternion(3.0 * q), RPY, atol=1e-12)
    for rpy in RPY[:10]:
        np.testing.assert_allclose(rpy_from_matrix(rotation_matrix(rpy)), rpy, atol=1e-12)


def test_euler_rate_matrix_gives_the_angular_velocity_of_the_rotation():
    """ω (lower frame) from skew(ω) = Ṙ Rᵀ, Ṙ by central differences."""
    h = 1e-6
    for rpy in RPY[:10]:
        rate = RNG.normal(size=3)
        r = rotation_matrix(rpy)
        rdot = (rotation_matrix(rpy + h * rate) - rotation_matrix(rpy - h * rate)) / (2 * h)
        w = rdot @ r.T
        np.testing.assert_allclose(euler_rate_matrix(rpy) @ rate,
                                   [w[2, 1], w[0, 2], w[1, 0]], atol=1e-7)


@pytest.mark.parametrize('theta', [0.05, 0.2])
def test_a_cab_at_rest_tilted_back_feels_g_sin_theta_forward(theta):
    """At rest an accelerometer reads the reaction to gravity: tilted back by θ (pitch −θ,
    REP 103) the forward axis reads +g·sin θ and the vertical g·cos θ − g."""
    f = specific_force(np.array([0.0, -theta, 0.0]), np.zeros(3))
    np.testing.assert_allclose(f, [G * math.sin(theta), 0.0, G * math.cos(theta) - G],
                               atol=1e-12)
    roll = specific_force(np.array([theta, 0.0, 0.0]), np.zeros(3))
    assert roll[1] == pytest.approx(G * math.sin(theta))     # rolled right: felt to the left


def test_a_level_cab_feels_its_own_acceleration():
    a = np.array([1.5, -0.7, 0.3])
    np.testing.assert_allclose(specific_force(np.zeros(3), a), a, atol=1e-14)
