"""From what a vehicle model's sensors give to the chain's input: the linear acceleration
at the driver's head, gravity excluded (m/s², cab frame), and the angular acceleration
(rad/s²).  One implementation for the offline bag readers (washout_tuner.bags) and the
live ``vehicle_input`` node (motion_cueing); batched over leading dimensions.

- An accelerometer (sensor_msgs/Imu) reads the specific force f; the topic contract wants
  a = f − Rᵀ(0, 0, g) with R the sensor's orientation (a level one when unknown).
- Odometry (nav_msgs/Odometry) gives the body-frame velocity v and angular velocity ω; the
  body's acceleration in its own frame is dv/dt + ω × v (the transport term).
- The sensor is rarely at the driver's head: a point r away on the same rigid body
  accelerates by a + α × r + ω × (ω × r) (body frame, r from the sensor to the head, m).
Derivatives: central differences offline (no delay), backward differences live
(``Differentiator``: half a sample late, the price of causality).
"""
from __future__ import annotations

import numpy as np

from .constants import G
from .frames import matrix_from_quaternion

GRAVITY = np.array([0.0, 0.0, G])


def accel_from_imu(specific_force: np.ndarray, orientation: np.ndarray | None
                   ) -> np.ndarray:
    """a (..., 3) from the accelerometer's f (..., 3) and the orientation (..., 4) as
    (x, y, z, w) of the sensor in a z-up world (None: level, only g is removed from z)."""
    f = np.asarray(specific_force, dtype=float)
    if orientation is None:
        return f - GRAVITY
    q = np.asarray(orientation, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    r = matrix_from_quaternion(q)
    return f - np.einsum('...ji,j->...i', r, GRAVITY)       # Rᵀ g


def accel_from_odometry(velocity: np.ndarray, angular_velocity: np.ndarray,
                        velocity_rate: np.ndarray) -> np.ndarray:
    """The body's acceleration in its frame: dv/dt + ω × v (all (..., 3), body frame)."""
    return np.asarray(velocity_rate, float) + np.cross(angular_velocity, velocity)


def at_head(accel: np.ndarray, angular_velocity: np.ndarray, angular_accel: np.ndarray,
            offset: np.ndarray) -> np.ndarray:
    """The acceleration (..., 3) of the point ``offset`` (3,) m from the sensor on the
    same rigid body: a + α × r + ω × (ω × r), body frame."""
    r = np.asarray(offset, dtype=float)
    if not np.any(r):
        return np.asarray(accel, dtype=float)
    w = np.asarray(angular_velocity, dtype=float)
    return (np.asarray(accel, dtype=float) + np.cross(angular_accel, r)
            + np.cross(w, np.cross(w, r)))


def forward_speed_at(velocity: np.ndarray, angular_velocity: np.ndarray,
                     offset: np.ndarray) -> np.ndarray:
    """The forward speed (m/s, (...,)) of the point ``offset`` (3,) m from a sensor moving
    at ``velocity`` and ``angular_velocity`` (..., 3), body frame: (v + ω × r)_x.  What a
    braking's stop is forecast from (motion_cueing.standstill)."""
    return (np.asarray(velocity, float)
            + np.cross(np.asarray(angular_velocity, float), np.asarray(offset, float)))[..., 0]


def series_rate(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """dx/dt of a series x (T, ...) at times t (T,): central differences (offline)."""
    return np.gradient(x, t, axis=0)


class Differentiator:
    """dx/dt of a stream by backward differences; zero for the first sample."""

    def __init__(self) -> None:
        self._last: tuple[float, np.ndarray] | None = None

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        x = np.array(x, dtype=float)    # a copy: a caller may fill the same array again
        out = np.zeros_like(x) if self._last is None or t <= self._last[0] else \
            (x - self._last[1]) / (t - self._last[0])
        self._last = (t, x)
        return out

    def reset(self) -> None:
        self._last = None
