"""The simulated accelerometer and gyro at the driver's head.

For a cab whose upper frame has the pose q = (t, rpy) relative to neutral (see
hexapod_kinematics.kinematics), the head point p_h (upper frame) is at
X_h = n + t + c + R (p_h − c) in the lower frame.  What an accelerometer fixed to the head
reads, expressed in the cab frame and offset as the topic contract asks, is

    a_out = Rᵀ (Ẍ_h + g e_z) − g e_z,

so a cab at rest tilted back by θ (pitch −θ, REP 103) reads +g·sin θ forward.  The gyro
reads the body angular velocity ω_b = Rᵀ E(rpy) d(rpy)/dt.  Offline the derivatives are
central differences (second order, no delay; the acceleration from each sample and its
two neighbours); ``HeadSensor`` gives the same causally for a stream, from the last
three samples, one sample late (the acceleration and the rate centred on the middle one,
in its attitude).
"""
from __future__ import annotations

import numpy as np

from motion_common.frames import euler_rate_matrix, rotation_matrix
from motion_common.frames import specific_force as _specific_force


def head_positions(pose: np.ndarray, head_minus_cor: np.ndarray) -> np.ndarray:
    """X_h − n − c (..., 3): the head's displacement from its neutral place (m)."""
    r = rotation_matrix(pose[..., 3:])
    return pose[..., :3] + np.einsum('...ij,j->...i', r, head_minus_cor) - head_minus_cor


def body_rates(pose: np.ndarray, pose_rate: np.ndarray) -> np.ndarray:
    """ω_b (..., 3) = Rᵀ E(rpy) d(rpy)/dt."""
    r = rotation_matrix(pose[..., 3:])
    w = np.einsum('...ij,...j->...i', euler_rate_matrix(pose[..., 3:]), pose_rate[..., 3:])
    return np.einsum('...ji,...j->...i', r, w)


def specific_force(pose: np.ndarray, head_accel_world: np.ndarray) -> np.ndarray:
    """a_out (..., 3) from the head's acceleration in the lower frame (m/s²)."""
    return _specific_force(pose[..., 3:], head_accel_world)


def second_difference(x: np.ndarray, t: np.ndarray) -> np.ndarray:
    """d²x/dt² (..., T, k) along axis −2 from each sample and its two neighbours (the
    three-point stencil, for uneven steps too; the ends take their neighbour's): the
    stencil the live HeadSensor uses one sample late.  (np.gradient twice spans four
    steps and passes a 9 Hz jolt at 90 % of the three-point's 97 %: live and offline J
    differed by 80 % on road_bumps; on the smooth bags the stencil moved J by 0.001-
    0.004 %: their live/offline gap of 0.1-0.65 % was the live sensor turning the
    reading by the newest attitude, HeadSensor.)"""
    h = np.diff(t)
    slope = np.diff(x, axis=-2) / h[:, None]
    acc = np.empty_like(x)
    acc[..., 1:-1, :] = 2.0 * np.diff(slope, axis=-2) / (h[1:] + h[:-1])[:, None]
    acc[..., 0, :], acc[..., -1, :] = acc[..., 1, :], acc[..., -2, :]
    return acc


def head_signals_series(t: np.ndarray, pose: np.ndarray, head_minus_cor: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(a_out, ω_b, ω̇_b) along a pose series (..., T, 6) sampled at t (T,)."""
    x = head_positions(pose, head_minus_cor)
    acc = second_difference(x, t)
    rate = np.gradient(pose, t, axis=-2)
    w = body_rates(pose, rate)
    return specific_force(pose, acc), w, np.gradient(w, t, axis=-2)


class HeadSensor:
    """Causal head accelerometer and gyro for a stream of poses at a fixed step: what it
    returns after the pose of step k describes step k − 1, as the offline series does
    (the acceleration from k − 2, k − 1, k; the rate centred on k − 1; both in the frame
    of the cab's attitude at k − 1; ω̇ the backward difference of that rate)."""

    def __init__(self, head_minus_cor: np.ndarray, dt: float) -> None:
        self.offset = np.asarray(head_minus_cor, dtype=float)
        self.dt = dt
        self._x: list[np.ndarray] = []
        self._pose: list[np.ndarray] = []
        self._w_prev: np.ndarray | None = None

    def update(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(a_out, ω_b, ω̇_b) after the pose of the newest step (of the step before it,
        once there are three)."""
        pose = np.asarray(pose, dtype=float)
        self._x = (self._x + [head_positions(pose, self.offset)])[-3:]
        self._pose = (self._pose + [pose])[-3:]
        dt = self.dt
        if len(self._x) == 3:
            acc = (self._x[2] - 2 * self._x[1] + self._x[0]) / (dt * dt)
            at = self._pose[1]                 # the attitude the acceleration belongs to
            rate = (self._pose[2] - self._pose[0]) / (2 * dt)
        else:
            acc, at = np.zeros(3), self._pose[-1]
            rate = (self._pose[-1] - self._pose[0]) / dt if len(self._pose) == 2 \
                else np.zeros(6)
        w = body_rates(at, rate)
        dw = np.zeros(3) if self._w_prev is None else (w - self._w_prev) / dt
        self._w_prev = w
        return specific_force(at, acc), w, dw
