"""Perceived specific force and angular velocity, offline (series) and streaming (samples).

Both forms solve each transfer function exactly for an input linear between samples (the
series form with scipy's ``lsim(interp=True)``, the streaming form with its own first-order
hold on the true state, so that the step may change from sample to sample; the
discretisation is cached per step size).  Input per sample: linear acceleration a (m/s², cab frame,
``a`` or ``a_out`` of the topic contract: specific force minus (0, 0, g), which is linear so
the constant offset passes the unit-DC-gain otolith unchanged) and angular acceleration
α (rad/s²).  Output: perceived a (m/s²) and perceived angular velocity (rad/s).
"""
from __future__ import annotations

import numpy as np
from scipy.signal import lsim, tf2ss

from motion_common.lti import FohMatrices, StepCache, foh_discretise

from motion_common.vestibular import REID_NAHON, VestibularParams


def _systems(params: VestibularParams):
    """Six continuous state-space systems: otolith x, y, z; canal roll, pitch, yaw (from α)."""
    tfs = [o.tf() for o in params.otolith] + [c.tf_acceleration() for c in params.canal]
    return [tf2ss(num, den) for num, den in tfs]


def perceive_series(t: np.ndarray, accel: np.ndarray, angular_accel: np.ndarray,
                    params: VestibularParams = REID_NAHON) -> tuple[np.ndarray, np.ndarray]:
    """Perceived (a (T, 3), ω (T, 3)) for series sampled at times t (T,), from rest.
    An input that is zero throughout is perceived as zero without solving (from rest a
    linear system stays there): most series have no rotation, or no translation."""
    t = np.asarray(t, dtype=float)
    u = np.concatenate([np.asarray(accel, float), np.asarray(angular_accel, float)], axis=1)
    out = np.zeros_like(u)
    t0 = t - t[0]
    for i, (a, b, c, d) in enumerate(_systems(params)):
        if np.any(u[:, i]):
            _, y, _ = lsim((a, b, c, d), u[:, i], t0, interp=True)
            out[:, i] = y
    return out[:, :3], out[:, 3:]


class StreamingPerception:
    """Per-sample perception of one signal source (vehicle or platform), from rest."""

    def __init__(self, params: VestibularParams = REID_NAHON, cache_size: int = 64) -> None:
        self.params = params
        self._cont = _systems(params)
        self._x = [np.zeros(a.shape[0]) for a, *_ in self._cont]
        self._u_prev: np.ndarray | None = None
        self._cache: StepCache[list[FohMatrices]] = StepCache(self._discretise, cache_size)

    def _discretise(self, dt: float) -> list[FohMatrices]:
        """Each system's x⁺ = Φx + Γ0 u_k + Γ1 (u_{k+1} − u_k)/dt for the step dt."""
        return [foh_discretise(a, b[:, 0], dt) for a, b, _, _ in self._cont]

    def restart(self, accel: np.ndarray, angular_accel: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """Take the input without elapsed time (the first sample, or the first of a new
        time base): the state is kept, the input becomes the start of the next step."""
        self._u_prev = None
        return self.step(0.0, accel, angular_accel)

    def step(self, dt: float, accel: np.ndarray, angular_accel: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
        """Advance by dt (s) to the new input; the first call only sets the input."""
        u = np.concatenate([np.asarray(accel, float), np.asarray(angular_accel, float)])
        if self._u_prev is not None:
            if not np.isfinite(dt) or dt <= 0.0:
                raise ValueError(f'dt must be positive and finite, got {dt!r}')
            for i, m in enumerate(self._cache.get(float(dt))):
                self._x[i] = m.phi @ self._x[i] + m.gamma0 * self._u_prev[i] \
                    + m.gamma1 * (u[i] - self._u_prev[i]) / dt
        self._u_prev = u
        y = np.array([c[0] @ x + d[0, 0] * u[i]
                      for i, ((_, _, c, d), x) in enumerate(zip(self._cont, self._x))])
        return y[:3], y[3:]
