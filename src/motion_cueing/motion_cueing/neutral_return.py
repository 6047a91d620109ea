"""A smooth return of the platform to neutral, below the perception thresholds.

Used on loss of input, on invalid input and on request.  Each of the six degrees of freedom
(x, y, z in m; roll, pitch, yaw in rad) is driven back to zero on its own with a velocity
target that respects a braking distance, v* = −sign(p)·min(v_max, √(a_max·|p|), ω·|p|),
tracked with an acceleration bounded by a_max.  Following v* needs a deceleration v·dv*/dp
of a_max/2 on the square-root branch and ω²|p| ≤ a_max on the linear one (the branches
meet at |p| = a_max/ω²), so the profile itself never asks for more than a_max.  The defaults keep the motion below the
paper's Table 1 thresholds: translational acceleration 0.1 m/s², angular velocity 3 °/s
and angular acceleration 0.3 °/s² (each with a 10 % margin), so where the return starts at
rest the driver does not feel it.  The velocity the platform has when the return starts
is carried over (no jump in velocity).  Braking that velocity is allowed a larger
acceleration (``brake_*``): braking a 3 °/s tilt at 0.27 °/s² would take 11 s and carry
the cab 17° further, out of the workspace, so a short perceptible stop is the lesser evil.
Where the workspace is known (``feasible``, the hexapod's), braking is harder still when the
pose it would stop at is outside it: a plan that ended near a stroke with speed carried the
cab beyond it at 1 m/s² (up to 5 mm beyond the usable stroke on the shipped bags, cut at
0.25 s steps, for the limiter to clip: a hard stop), so the limits and the tracking rate
are scaled together by the least of BRAKE_FACTORS whose stop is feasible, which scales the
stopping distance by its inverse.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from motion_common.constants import (ANGULAR_ACCELERATION_THRESHOLD,
                                     ANGULAR_VELOCITY_THRESHOLD,
                                     TRANSLATIONAL_ACCELERATION_THRESHOLD)


@dataclass(frozen=True)
class ReturnLimits:
    """Bounds of the return motion per DOF group."""

    max_accel: float = 0.9 * TRANSLATIONAL_ACCELERATION_THRESHOLD   # m/s²
    max_speed: float = 0.1                                          # m/s
    max_angular_accel: float = 0.9 * ANGULAR_ACCELERATION_THRESHOLD   # rad/s²
    max_angular_speed: float = 0.9 * ANGULAR_VELOCITY_THRESHOLD     # rad/s
    brake_accel: float = 1.0                                        # m/s²
    brake_angular_accel: float = math.radians(5.0)                  # rad/s²
    omega: float = 1.0        # rad/s: final exponential approach rate
    tracking_rate: float = 5.0  # 1/s: how hard the velocity target is tracked

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(a_max, v_max, a_brake), each (6,) over x, y, z, roll, pitch, yaw."""
        a = np.array([self.max_accel] * 3 + [self.max_angular_accel] * 3)
        v = np.array([self.max_speed] * 3 + [self.max_angular_speed] * 3)
        b = np.array([self.brake_accel] * 3 + [self.brake_angular_accel] * 3)
        return a, v, np.maximum(a, b)


BRAKE_FACTORS = np.array([1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0])
"""Scales of the braking limits tried in turn when the workspace is known (8: 8 m/s² and
40 °/s² at most, felt for the fraction of a second it takes, against the actuators'
tens of m/s² in cueing)."""


class NeutralReturn:
    """Drives a pose (6,) with velocity (6,) to zero; ``step(dt)`` gives the next pose."""

    def __init__(self, pose: np.ndarray, velocity: np.ndarray,
                 limits: ReturnLimits = ReturnLimits(),
                 feasible: Callable[[np.ndarray], np.ndarray] | None = None) -> None:
        """feasible: poses (n, 6) → (n,) bool, the workspace (Hexapod.feasible); None:
        braking at the limits alone."""
        self.pose = np.array(pose, dtype=float)
        self.velocity = np.array(velocity, dtype=float)
        self.accel = np.zeros(6)
        self.limits = limits
        self.feasible = feasible
        self.brake_factor = 1.0           # the last step's (diagnostics, tests)
        self._a_max, self._v_max, self._a_brake = limits.arrays()

    def step(self, dt: float) -> np.ndarray:
        """Advance by dt (s); returns the pose (6,)."""
        p, v = self.pose, self.velocity
        target = -np.sign(p) * np.minimum.reduce([
            self._v_max, np.sqrt(self._a_max * np.abs(p)), self.limits.omega * np.abs(p)])
        # Inherited motion that a_max cannot stop in time (moving away from neutral, or
        # towards it faster than a_max can brake before neutral) may use the brake limit.
        braking = (v * p > 0.0) | (v * v > 2.0 * self._a_max * np.abs(p) + 1e-12)
        braking &= (target - v) * v < 0.0
        k = self._brake_factor(braking) if braking.any() else 1.0
        self.brake_factor = k
        a_lim = np.where(braking, k * self._a_brake, self._a_max)
        rate = np.where(braking, k * self.limits.tracking_rate, self.limits.tracking_rate)
        a = np.clip(rate * (target - v), -a_lim, a_lim)
        # Do not let the acceleration take the velocity past its target in one step.
        a = np.where(np.abs(a * dt) > np.abs(target - v), (target - v) / dt, a)
        v_new = v + a * dt
        self.pose = p + 0.5 * (v + v_new) * dt
        self.velocity = v_new
        self.accel = a
        return self.pose

    def _brake_factor(self, braking: np.ndarray) -> float:
        """The least of BRAKE_FACTORS whose stop is feasible (the largest if none is).

        Tracked at rate r within a_b, a speed v stops in (v² − v₁²)/(2a_b) + v₁/r with
        v₁ = a_b/r (|v| > v₁), else |v|/r; both scaled by k, the distance is 1/k of it.
        The target (towards neutral, slow) is left out: the distance is the longer for it.
        """
        if self.feasible is None:
            return 1.0
        speed, rate = np.abs(self.velocity), self.limits.tracking_rate
        v1 = self._a_brake / rate
        distance = np.where(speed > v1, (speed**2 - v1**2) / (2.0 * self._a_brake) + v1 / rate,
                            speed / rate)
        step = np.where(braking, np.sign(self.velocity) * distance, 0.0)
        stops = self.pose + step / BRAKE_FACTORS[:, None]
        ok = np.asarray(self.feasible(stops), dtype=bool)
        return float(BRAKE_FACTORS[np.argmax(ok)] if ok.any() else BRAKE_FACTORS[-1])

    def at_neutral(self, position_tol: float = 1e-4, angle_tol: float = 1e-4,
                   speed_tol: float = 1e-4) -> bool:
        return bool(np.all(np.abs(self.pose[:3]) < position_tol)
                    and np.all(np.abs(self.pose[3:]) < angle_tol)
                    and np.all(np.abs(self.velocity) < speed_tol))
