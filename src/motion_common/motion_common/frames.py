"""The project's one rotation convention, and the specific force a rotated body feels.

Frames follow REP 103 (x forward, y left, z up).  An attitude is (roll, pitch, yaw) in rad
with R = Rz(yaw)·Ry(pitch)·Rx(roll): R turns a vector from the body (cab, upper frame)
into the lower (world) frame.  Quaternions are (x, y, z, w), as geometry_msgs stores
them.  Every function but rpy_from_matrix takes leading batch dimensions (...).
"""
from __future__ import annotations

import math

import numpy as np

from .constants import G


def rotation_matrix(rpy: np.ndarray) -> np.ndarray:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll), (..., 3, 3) for rpy (..., 3) in rad."""
    r, p, y = rpy[..., 0], rpy[..., 1], rpy[..., 2]
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    m = np.empty(rpy.shape[:-1] + (3, 3))
    m[..., 0, 0] = cy * cp
    m[..., 0, 1] = cy * sp * sr - sy * cr
    m[..., 0, 2] = cy * sp * cr + sy * sr
    m[..., 1, 0] = sy * cp
    m[..., 1, 1] = sy * sp * sr + cy * cr
    m[..., 1, 2] = sy * sp * cr - cy * sr
    m[..., 2, 0] = -sp
    m[..., 2, 1] = cp * sr
    m[..., 2, 2] = cp * cr
    return m


def euler_rate_matrix(rpy: np.ndarray) -> np.ndarray:
    """E (..., 3, 3) with ω (lower frame) = E · d(rpy)/dt for R = Rz·Ry·Rx."""
    p, y = rpy[..., 1], rpy[..., 2]
    cp, sp, cy, sy = np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    e = np.zeros(rpy.shape[:-1] + (3, 3))
    e[..., 0, 0] = cy * cp
    e[..., 1, 0] = sy * cp
    e[..., 2, 0] = -sp
    e[..., 0, 1] = -sy
    e[..., 1, 1] = cy
    e[..., 2, 2] = 1.0
    return e


def quaternion_from_rpy(rpy: np.ndarray) -> np.ndarray:
    """Quaternions (..., 4) as (x, y, z, w) of R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    rpy = np.asarray(rpy, dtype=float)
    h = 0.5 * rpy
    cr, sr = np.cos(h[..., 0]), np.sin(h[..., 0])
    cp, sp = np.cos(h[..., 1]), np.sin(h[..., 1])
    cy, sy = np.cos(h[..., 2]), np.sin(h[..., 2])
    return np.stack([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy], axis=-1)


def rpy_from_quaternion(q: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) of quaternions (..., 4) as (x, y, z, w); normalised first."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def matrix_from_quaternion(q: np.ndarray) -> np.ndarray:
    """R (..., 3, 3) of unit quaternions (..., 4) as (x, y, z, w) (not normalised here)."""
    q = np.asarray(q, dtype=float)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    m = np.empty(q.shape[:-1] + (3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - w * z)
    m[..., 0, 2] = 2 * (x * z + w * y)
    m[..., 1, 0] = 2 * (x * y + w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - w * x)
    m[..., 2, 0] = 2 * (x * z - w * y)
    m[..., 2, 1] = 2 * (y * z + w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def rpy_from_matrix(r: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) (3,) of one rotation matrix (3, 3), R = Rz·Ry·Rx.

    One matrix, with the C library's atan2 and asin: the hydraulic tier calls it once per
    state, and numpy's vectorised arctan2 differs from libm's in the last bit for about one
    angle in five (measured), which would change that tier's numbers.
    """
    return np.array([math.atan2(r[2, 1], r[2, 2]), math.asin(max(-1.0, min(1.0, -r[2, 0]))),
                     math.atan2(r[1, 0], r[0, 0])])


def specific_force(rpy: np.ndarray, accel_world: np.ndarray) -> np.ndarray:
    """What an accelerometer on the body reads, in the body frame, minus (0, 0, g).

    a_out = Rᵀ(p̈ + g e_z) − g e_z for the body's acceleration p̈ (..., 3) in the lower
    frame (m/s²) and its attitude rpy (..., 3): the topic contract's a_out, so that a body
    at rest reads zero and one at rest tilted back by θ (pitch −θ) reads +g·sin θ forward.
    """
    g = np.array([0.0, 0.0, G])
    r = rotation_matrix(rpy)
    return np.einsum('...ji,...j->...i', r, accel_world + g) - g
