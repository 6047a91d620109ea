"""The washout's linear parts as state-space systems (A, B), batched over candidates.

The first-order filters of eqs. 1 and 4, the critically damped second-order filters of
eqs. 1, 2, 5 and 6 (ζ = 1), and one whole translational channel (eqs. 4 and 5 together).
They are discretised exactly by motion_common.lti.
"""
from __future__ import annotations

import numpy as np


def first_order_lowpass(omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A, B of dy/dt + ω y = ω u (eqs. 1 and 4): state y."""
    omega = np.asarray(omega, dtype=float)
    a = -omega[..., None, None]
    b = omega[..., None]
    return a, b


def critically_damped(omega: np.ndarray, gain: np.ndarray | float = 1.0
                      ) -> tuple[np.ndarray, np.ndarray]:
    """A, B of ÿ + 2ω ẏ + ω² y = gain·ω² u (ζ = 1, eqs. 1, 2, 5, 6): state (y, ẏ)."""
    omega = np.asarray(omega, dtype=float)
    gain = np.broadcast_to(np.asarray(gain, dtype=float), omega.shape)
    a = np.zeros(omega.shape + (2, 2))
    a[..., 0, 1] = 1.0
    a[..., 1, 0] = -omega ** 2
    a[..., 1, 1] = -2.0 * omega
    b = np.zeros(omega.shape + (2,))
    b[..., 1] = gain * omega ** 2
    return a, b


def washout_channel(omega_hp: np.ndarray, omega_washout: np.ndarray,
                    onset_gain: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A, B of one translational (or angular) channel, eqs. 4 and 5 together.

    State (a_fh, x, ẋ):  ȧ_fh = ω_ch (a − a_fh);
    ẍ = −ω_cw² x − 2 ω_cw ẋ + k ω_cw² (a − a_fh).  The right-hand side's coefficient
    k·ω_cw² = K is the onset gain: at high frequency ẍ = K·a, so K = 1 (the paper's
    k = 1/ω_cw², in s²) reproduces the onset one to one.
    """
    omega_hp = np.asarray(omega_hp, dtype=float)
    w = np.asarray(omega_washout, dtype=float)
    kw2 = np.asarray(onset_gain, dtype=float)
    shape = np.broadcast_shapes(omega_hp.shape, w.shape, kw2.shape)
    omega_hp, w, kw2 = (np.broadcast_to(v, shape) for v in (omega_hp, w, kw2))
    a = np.zeros(shape + (3, 3))
    a[..., 0, 0] = -omega_hp
    a[..., 1, 2] = 1.0
    a[..., 2, 0] = -kw2
    a[..., 2, 1] = -w ** 2
    a[..., 2, 2] = -2.0 * w
    b = np.zeros(shape + (3,))
    b[..., 0] = omega_hp
    b[..., 2] = kw2
    return a, b
