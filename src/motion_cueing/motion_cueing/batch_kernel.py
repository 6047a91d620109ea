"""Compiled time loop of the batch washout (numba), for the tuner's inner loop.

The per-sample numpy kernel in washout.py costs about 100 µs per step whatever the number
of candidates, almost all of it numpy call overhead on tiny arrays; for the paper-sized
tuning job (50 candidates × 56 generations × 6000 samples) that alone would exceed the
60-s goal.  This module runs the same arithmetic as ``washout._Kernel`` as a scalar loop
over candidates and samples compiled by numba.  It is a second, independent
implementation of the filter: the tests check that it gives the step API's numbers to
1e-9.  Without numba, ``washout.run_batch`` falls back to the numpy kernel.

The arrays travel in named tuples (numba compiles them as records): StepMatrices and
CandidateLimits here, and the outputs in washout.WashoutOutput, written in place; so no
call depends on the order of two dozen positional arrays.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from motion_common.constants import G

try:
    import numba
except ImportError:  # pragma: no cover - numba is in requirements; the fallback is slower
    numba = None


class StepMatrices(NamedTuple):
    """FOH matrices per distinct step j (hs[j] s) and candidate c.

    wash_* (J, N, 6, 3, 3) and (J, N, 6, 3): the six washout channels (a_fh, x, ẋ);
    lowpass_* (J, N, 2): the tilt low-pass (one state); tilt_* (J, N, 2, 2, 2) and
    (J, N, 2, 2): the tilt second-order filters (x → pitch, y → roll).
    """

    hs: np.ndarray
    wash_phi: np.ndarray
    wash_g0: np.ndarray
    wash_g1: np.ndarray
    lowpass_phi: np.ndarray
    lowpass_g0: np.ndarray
    lowpass_g1: np.ndarray
    tilt_phi: np.ndarray
    tilt_g0: np.ndarray
    tilt_g1: np.ndarray


class CandidateLimits(NamedTuple):
    """Per candidate: omega_w, gain (N, 6) of eq. 5; tilt rate, angle_max, sin_max (N,)."""

    omega_w: np.ndarray
    gain: np.ndarray
    rate: np.ndarray
    angle_max: np.ndarray
    sin_max: np.ndarray


def _advance_washout(m, j, c, uk, u_prev, h, wash, new, lp):
    """The six washout channels and the two tilt low-passes over step j."""
    for ch in range(6):
        s = (uk[ch] - u_prev[ch]) / h
        for i in range(3):
            acc = 0.0
            for k in range(3):
                acc += m.wash_phi[j, c, ch, i, k] * wash[ch, k]
            new[i] = acc + m.wash_g0[j, c, ch, i] * u_prev[ch] + m.wash_g1[j, c, ch, i] * s
        for i in range(3):
            wash[ch, i] = new[i]
    for ch in range(2):
        s = (uk[ch] - u_prev[ch]) / h
        lp[ch] = m.lowpass_phi[j, c, ch] * lp[ch] + m.lowpass_g0[j, c, ch] * u_prev[ch] \
            + m.lowpass_g1[j, c, ch] * s


def _advance_tilt(m, lim, j, c, h, lp, tf, tout, cmd_prev):
    """The tilt filters from the asin commands, rate-limited and clipped (pitch first:
    roll's command depends on the rate-limited pitch cue)."""
    step = lim.rate[c] * h
    for ch in range(2):
        if ch == 0:
            arg = lp[0] / G
        else:
            arg = lp[1] / (G * math.cos(tout[0]))
        arg = min(max(arg, -lim.sin_max[c]), lim.sin_max[c])
        cmd = math.asin(arg)
        s = (cmd - cmd_prev[ch]) / h
        a0 = m.tilt_phi[j, c, ch, 0, 0] * tf[ch, 0] + m.tilt_phi[j, c, ch, 0, 1] * tf[ch, 1] \
            + m.tilt_g0[j, c, ch, 0] * cmd_prev[ch] + m.tilt_g1[j, c, ch, 0] * s
        a1 = m.tilt_phi[j, c, ch, 1, 0] * tf[ch, 0] + m.tilt_phi[j, c, ch, 1, 1] * tf[ch, 1] \
            + m.tilt_g0[j, c, ch, 1] * cmd_prev[ch] + m.tilt_g1[j, c, ch, 1] * s
        tf[ch, 0] = a0
        tf[ch, 1] = a1
        if lim.rate[c] > 0.0:
            o = tout[ch] + min(max(a0 - tout[ch], -step), step)
        else:
            o = a0
        tout[ch] = min(max(o, -lim.angle_max[c]), lim.angle_max[c])
        cmd_prev[ch] = cmd


def _write(lim, out, c, k, wash, u_prev, tout, rate_roll, rate_pitch):
    """Sample k of candidate c: the platform motion of the current state."""
    for ch in range(6):
        a = -lim.omega_w[c, ch] ** 2 * wash[ch, 1] - 2.0 * lim.omega_w[c, ch] * wash[ch, 2] \
            + lim.gain[c, ch] * (u_prev[ch] - wash[ch, 0])
        if ch < 3:
            out.position[c, k, ch] = wash[ch, 1]
            out.velocity[c, k, ch] = wash[ch, 2]
            out.accel[c, k, ch] = a
        else:
            out.rpy[c, k, ch - 3] = wash[ch, 1]
            out.rpy_rate[c, k, ch - 3] = wash[ch, 2]
    out.rpy[c, k, 0] += tout[1]
    out.rpy[c, k, 1] -= tout[0]
    out.rpy_rate[c, k, 0] += rate_roll
    out.rpy_rate[c, k, 1] += rate_pitch
    out.tilt[c, k, 0] = tout[1]
    out.tilt[c, k, 1] = -tout[0]


def _kernel(u, hidx, m, lim, out):
    """u (T, N, 6) scaled input; hidx (T,) index into m.hs of the step ending at sample k;
    m: StepMatrices; lim: CandidateLimits; out: washout.WashoutOutput (N, T, ·), whose
    translation and rpy fields are written in place."""
    n_t, n_c = u.shape[0], u.shape[1]
    for c in range(n_c):
        wash = np.zeros((6, 3))
        new = np.zeros(3)
        lp = np.zeros(2)
        tf = np.zeros((2, 2))
        tout = np.zeros(2)
        cmd_prev = np.zeros(2)
        u_prev = u[0, c].copy()
        for k in range(n_t):
            rate_roll = 0.0
            rate_pitch = 0.0
            if k > 0:
                j = hidx[k]
                h = m.hs[j]
                uk = u[k, c]
                _advance_washout(m, j, c, uk, u_prev, h, wash, new, lp)
                prev_out = tout.copy()
                _advance_tilt(m, lim, j, c, h, lp, tf, tout, cmd_prev)
                for ch in range(6):
                    u_prev[ch] = uk[ch]
                rate_roll = (tout[1] - prev_out[1]) / h
                rate_pitch = -(tout[0] - prev_out[0]) / h
            _write(lim, out, c, k, wash, u_prev, tout, rate_roll, rate_pitch)


if numba is not None:
    _jit = numba.njit(cache=True, fastmath=False)
    _advance_washout = _jit(_advance_washout)
    _advance_tilt = _jit(_advance_tilt)
    _write = _jit(_write)
    compiled = _jit(_kernel)
else:  # pragma: no cover
    compiled = None
