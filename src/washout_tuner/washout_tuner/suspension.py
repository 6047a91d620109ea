"""A truck's body response to the road: the quarter-car ride model per axle.

Why a model and not a gain: a bump is a displacement of the road, and the body above
the springs feels it as an acceleration whose integral is zero once the bump has passed
(the body ends where it began, at rest).  The springs and tyres pass little of a 40 ms
bump's 25 Hz content and ring in the body's bounce mode (1-1.5 Hz) instead; that ringing,
not the bump, is what a driver in the cab feels (Gillespie, Fundamentals of Vehicle
Dynamics, 1992, ch. 5: body modes at 1-1.5 Hz, wheel hop near 10 Hz, damping ratios
0.2-0.4 on trucks).

With a dynamic index of 1 (pitch inertia = m·a·b) the half-car's heave and pitch decouple
into a quarter-car at each axle (Gillespie, ch. 5); the body's heave and pitch follow from
the two sprung masses' motions.  Units SI; z up (REP 103).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import StateSpace, lsim


@dataclass(frozen=True)
class QuarterCar:
    """One axle of a loaded truck: sprung and unsprung mass, spring, damper, tyre.

    The defaults put the body bounce at 1.4 Hz with a damping ratio of 0.29 and the wheel
    hop at 9.3 Hz (the ranges above)."""
    sprung_mass: float = 4500.0          # kg, the body's share on this axle
    unsprung_mass: float = 700.0         # kg, axle and wheels
    spring: float = 4.0e5                # N/m
    damper: float = 2.5e4                # N·s/m
    tyre: float = 2.0e6                  # N/m

    def state_space(self) -> StateSpace:
        """x = (z_s, ż_s, z_u, ż_u), input the road height z_r, output the body's z̈_s."""
        ms, mu, k, c, kt = (self.sprung_mass, self.unsprung_mass, self.spring,
                            self.damper, self.tyre)
        a = np.array([[0.0, 1.0, 0.0, 0.0],
                      [-k / ms, -c / ms, k / ms, c / ms],
                      [0.0, 0.0, 0.0, 1.0],
                      [k / mu, c / mu, -(k + kt) / mu, -c / mu]])
        b = np.array([[0.0], [0.0], [0.0], [kt / mu]])
        return StateSpace(a, b, a[1:2], np.zeros((1, 1)))

    def body_acceleration(self, t: np.ndarray, road: np.ndarray) -> np.ndarray:
        """The sprung mass's acceleration (m/s²) for a road height (m) sampled on t (s);
        the road must be sampled finely enough to resolve it (linear between samples)."""
        _, y, _ = lsim(self.state_space(), road, t)
        return np.asarray(y, dtype=float).reshape(-1)


def cosine_bump(x: np.ndarray, height: float) -> np.ndarray:
    """A bump of the given height over x in [0, 1] (fractions of its length): ½h(1−cos 2πx),
    flat and level at both ends, as road bumps are modelled in ride studies."""
    inside = (x >= 0.0) & (x <= 1.0)
    return np.where(inside, 0.5 * height * (1.0 - np.cos(2.0 * np.pi * x)), 0.0)
