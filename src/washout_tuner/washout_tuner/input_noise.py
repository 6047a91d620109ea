"""Noise on a manoeuvre's vehicle acceleration (``variants --input-noise``): what a sensor or
a vehicle model's vibration adds to what the cueing is sent, while the driver's criteria
still compare with the vehicle's own acceleration (Scenario.clean).

White and Gaussian, on x and y only (the axes the MPC's live prediction reads through
``input.noise``; the heave's low band is a low pass already), seeded by the manoeuvre's
name, so that every MPC and the classical filter meet the same noise and a run repeats to
the bit.
"""
from __future__ import annotations

import zlib

import numpy as np


def check_sigma(sigma: float) -> float:
    """``sigma`` if it is an RMS (finite, 0 or more), else the one-line refusal."""
    if not np.isfinite(sigma) or sigma < 0.0:
        raise ValueError(f'--input-noise {sigma}: an RMS of 0 m/s² or more')
    return sigma


def with_noise(u: np.ndarray, sigma: float, name: str) -> np.ndarray:
    """A copy of ``u`` (T, ≥2) with white noise of RMS ``sigma`` (m/s²) on its x and y."""
    check_sigma(sigma)
    noisy = np.array(u, dtype=float)
    if sigma > 0.0:
        rng = np.random.default_rng(zlib.crc32(name.encode('utf-8')))
        noisy[:, :2] += sigma * rng.standard_normal((noisy.shape[0], 2))
    return noisy
