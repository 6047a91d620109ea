"""Perception thresholds (the paper's Table 1) and false-cue detection.

A signal is *perceived* when its magnitude is strictly above the threshold: exactly at the
threshold it is not.  Per axis, comparing perceived vehicle motion v with perceived
platform motion p, a *false cue* is
- ``reversed``: both perceived, with opposite signs;
- ``spurious``: the platform's is perceived, the vehicle's is not;
- ``missing``: the vehicle's is perceived, the platform's is not.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from motion_common.constants import (ANGULAR_ACCELERATION_THRESHOLD as ANGULAR_ACCELERATION,
                                     ANGULAR_VELOCITY_THRESHOLD as ANGULAR_VELOCITY,
                                     TRANSLATIONAL_ACCELERATION_THRESHOLD as
                                     TRANSLATIONAL_ACCELERATION)


@dataclass(frozen=True)
class Thresholds:
    angular_acceleration: float = ANGULAR_ACCELERATION
    angular_velocity: float = ANGULAR_VELOCITY
    translational_acceleration: float = TRANSLATIONAL_ACCELERATION

    def validate(self) -> None:
        for name in ('angular_acceleration', 'angular_velocity', 'translational_acceleration'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f'threshold {name} must be positive, got {v!r}')


def above(signal: np.ndarray, threshold: float) -> np.ndarray:
    """True where |signal| > threshold (strictly)."""
    return np.abs(np.asarray(signal, dtype=float)) > threshold


FALSE_CUE_KINDS = ('reversed', 'spurious', 'missing')


def false_cues(vehicle: np.ndarray, platform: np.ndarray, threshold: float
               ) -> dict[str, np.ndarray]:
    """Boolean masks (same shape as the inputs) of each kind of false cue."""
    v = np.asarray(vehicle, dtype=float)
    p = np.asarray(platform, dtype=float)
    pv, pp = above(v, threshold), above(p, threshold)
    return {'reversed': pv & pp & (np.sign(v) != np.sign(p)),
            'spurious': pp & ~pv,
            'missing': pv & ~pp}
