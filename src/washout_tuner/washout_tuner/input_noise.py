"""Noise on a manoeuvre's vehicle acceleration (``variants --input-noise``): what a sensor or
a vehicle model's vibration adds to what the cueing is sent, while the driver's criteria
still compare with the vehicle's own acceleration (Scenario.clean).

White and Gaussian, on x and y only (the axes the MPC's live prediction reads through
``input.noise``; the heave's low band is a low pass already), seeded by the manoeuvre's
name, so that every MPC and the classical filter meet the same noise and a run repeats to
the bit.

``variants --speed-noise``: the noise is on an odometry's velocity instead (m/s, white on
its forward and lateral components), and the acceleration sent is what ``vehicle_input``
makes of it with ``source:=odometry`` (motion_cueing.odometry_rate: the velocity's noise
estimated and tracked through, or with ``--speed-differences`` the backward differences,
which turn white noise of RMS σ into blue noise of RMS √2·σ/T on the acceleration: 1 cm/s
at 100 Hz gives 1.41 m/s²).  The speed a braking's stop is forecast from carries the same
noise.
"""
from __future__ import annotations

import zlib
from typing import NamedTuple

import numpy as np

from motion_cueing.odometry_rate import VelocityRate
from motion_cueing.standstill import integrated_speed


def check_sigma(sigma: float, flag: str = '--input-noise', unit: str = 'm/s²') -> float:
    """``sigma`` if it is an RMS (finite, 0 or more), else the one-line refusal."""
    if not np.isfinite(sigma) or sigma < 0.0:
        raise ValueError(f'{flag} {sigma}: an RMS of 0 {unit} or more')
    return sigma


def with_noise(u: np.ndarray, sigma: float, name: str) -> np.ndarray:
    """A copy of ``u`` (T, ≥2) with white noise of RMS ``sigma`` (m/s²) on its x and y."""
    check_sigma(sigma)
    noisy = np.array(u, dtype=float)
    if sigma > 0.0:
        rng = np.random.default_rng(zlib.crc32(name.encode('utf-8')))
        noisy[:, :2] += sigma * rng.standard_normal((noisy.shape[0], 2))
    return noisy


class NoisySpeed(NamedTuple):
    """``sent``: a copy of u (T, ≥2) whose x and y are what vehicle_input makes of the
    noisy velocity; ``noise`` (T, 2) m/s, the velocity's noise, which the speed told
    carries too; ``velocity`` (T, 2) m/s, the noisy velocity itself (from 0)."""
    sent: np.ndarray
    noise: np.ndarray
    velocity: np.ndarray


def with_speed_noise(t: np.ndarray, u: np.ndarray, sigma: float, name: str,
                     rate: VelocityRate) -> NoisySpeed:
    """What ``rate`` (vehicle_input's, a fresh one) makes of the odometry's velocity: u's
    integral over the stamps ``t`` (T,, s, by trapezoids) with white noise of RMS
    ``sigma`` (m/s) on it (NoisySpeed).  Seeded apart from with_noise's noise, so that
    both together are independent."""
    check_sigma(sigma, '--speed-noise', 'm/s')
    t = np.asarray(t, dtype=float)
    sent = np.array(u, dtype=float)
    noise = np.zeros((sent.shape[0], 2))
    if sigma > 0.0:
        rng = np.random.default_rng(zlib.crc32(f'{name} speed'.encode('utf-8')))
        noise = sigma * rng.standard_normal(noise.shape)
    velocity = np.column_stack([integrated_speed(t, sent[:, i], 0.0) for i in (0, 1)]) + noise
    v = np.zeros(3)
    for k in range(t.size):
        v[:2] = velocity[k]
        sent[k, :2] = rate(float(t[k]), v)[:2]
    return NoisySpeed(sent, noise, velocity)
