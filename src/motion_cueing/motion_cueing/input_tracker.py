"""The level and rate of change of a noisy vehicle acceleration, for the MPC's live
prediction (mpc.py, ``input.noise`` > 0).

Why: the live prediction carries the input's present rate of change on over the horizon
(reference:=trend) and counts a level as held while the input stays near it
(prediction_persistence).  Both read the input sample by sample, so noise on it (a sensor's,
a vehicle model's vibration the platform is not meant to follow) goes straight into the plan:
with white noise of 0.3 m/s² RMS at 100 Hz on x and y the standstill preset met the
criteria on 63 of the 104 choice axes instead of 102, felt with nothing to feel up to 39 %
of the time (the double lane changes, the brakings in a curve); told the noise, on 92
(README, "A noisy input").  The tuned classical filter, whose tilt is a low pass, hardly
noticed.

The tracker is the steady-state Kalman filter of a level with a constant rate of change
(an α-β filter), whose gains follow from one number, the tracking index
Λ = σ_w·T²/σ_v (Kalata, "The tracking index: a generalized parameter for α-β and α-β-γ
target trackers", IEEE Trans. AES 20(2), 1984): σ_v the noise's RMS (``input.noise``,
m/s²), σ_w how fast the acceleration's rate of change itself changes (``input.variability``,
m/s⁴, white and held over a sample), T the sample period.  Unlike a low pass it follows a
ramp without a lag once settled; where the rate of change changes it responds as a second
order filter of natural frequency √(σ_w/σ_v) with damping 1/√2 (the continuous-time limit:
12.9 rad/s at the default 50 m/s⁴ and 0.3 m/s²).  Plain floats: it runs at every sample.
"""
from __future__ import annotations

import math


def gains(noise: float, variability: float, dt: float) -> tuple[float, float]:
    """The steady-state α (level) and β (rate × dt) of the tracker (Kalata 1984, from the
    tracking index); test_input_tracker.py checks them against the Riccati equation."""
    lam = variability * dt * dt / noise
    root = math.sqrt(lam * lam + 8.0 * lam)
    alpha = -(lam * lam + 8.0 * lam - (lam + 4.0) * root) / 8.0
    beta = (lam * lam + 4.0 * lam - lam * root) / 4.0
    return alpha, beta


def level_noise_share(alpha: float, beta: float) -> float:
    """The RMS of the tracked level's noise over the input's, with white input noise: the
    square root of the α-β filter's variance reduction of its position estimate."""
    vrf = (2.0 * alpha * alpha + 2.0 * beta - 3.0 * alpha * beta) / \
        (alpha * (4.0 - 2.0 * alpha - beta))
    return math.sqrt(vrf)


class LevelTracker:
    """Level (m/s²) and rate of change (m/s³) of ``n`` axes of the input, each on its own.

    ``reset(u)`` starts at the samples (rate 0); ``step(dt, u)`` takes the next samples and
    returns the tracked levels.  The gains are made again only when dt or the parameters
    change, so a stream at a steady rate costs a few multiplications a sample."""

    def __init__(self, noise: float, variability: float, n: int = 2) -> None:
        self.noise, self.variability, self.n = noise, variability, n
        self.level = [0.0] * n
        self.rate = [0.0] * n
        self._dt = 0.0
        self._alpha = self._beta = 1.0
        self._level_noise = noise       # until the first gains: the input's own

    def set_noise(self, noise: float, variability: float) -> None:
        """New parameters (a live change): the estimates carry on, so the level does not
        jump; the gains follow at the next sample."""
        if (noise, variability) != (self.noise, self.variability):
            self.noise, self.variability, self._dt = noise, variability, 0.0

    def reset(self, u: list[float]) -> None:
        self.level = [float(v) for v in u[:self.n]]
        self.rate = [0.0] * self.n

    def level_noise(self) -> float:
        """The RMS (m/s²) of the noise left on the level, at the last sample's gains."""
        return self._level_noise

    def step(self, dt: float, u: list[float]) -> list[float]:
        if dt != self._dt:
            self._dt = dt
            self._alpha, self._beta = gains(self.noise, self.variability, dt)
            self._level_noise = self.noise * level_noise_share(self._alpha, self._beta)
        alpha, beta_dt = self._alpha, self._beta / dt
        for i in range(self.n):
            predicted = self.level[i] + self.rate[i] * dt
            residual = float(u[i]) - predicted
            self.level[i] = predicted + alpha * residual
            self.rate[i] += beta_dt * residual
        return self.level
