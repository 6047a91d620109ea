"""The vestibular organs over the MPC's horizon: the cost can compare what the driver would
perceive of the platform with what he would perceive of the vehicle, not the raw signals.

By linearity, perceived(platform) − perceived(vehicle) = perceived(platform − vehicle): one
filter per signal, fed the error e = platform − vehicle.  Over the horizon the error is
affine in the plan's inputs and taken constant over each interval (its midpoint value,
as the raw cost takes it); the filter's output at each interval's midpoint is then

    y = L e + F x0,

L (N, N) lower triangular (causal: an error now is perceived now and later, never before),
x0 the filter's state now.  The state is tracked live from the errors the MPC has made so
far, so that a perception still decaying from an earlier error enters the next plan.

Filters (motion_common.vestibular): the otolith f̂/f for the specific force x, y, z; the
canal ω̂/ω for the tilt rates (pitch for x, roll for y) and the yaw rate.  Their pass-band
gain is 1, so the weights keep their meaning; what changes is the shape: the otolith
(Young & Meiry's τ_a 13.2 s, τ_L 5.33 s, τ_S 0.66 s) stresses an onset about 2.5 times over
a sustained level and filters above ~0.25 Hz; the canal does not perceive a rotation held
over its 5–10 s time constant.
"""
from __future__ import annotations

import numpy as np

from motion_common.lti import StepCache, foh_discretise
from motion_common.vestibular import VestibularParams

STEP_CACHE = 8   # step sizes kept per filter (a stream's steps repeat)


class HorizonFilter:
    """One SISO transfer function (num, den) over the horizon grid h (N,) s."""

    def __init__(self, num: np.ndarray, den: np.ndarray, h: np.ndarray) -> None:
        # imported here: scipy.signal takes 0.7 s to import, which every start of
        # mpc_cueing paid (a restart's silence) though only compare:=perceived and
        # tilt.felt_rate_limit make these filters
        from scipy.signal import tf2ss
        a, b, c, d = tf2ss(num, den)
        self._a, self._b = a, b[:, 0]
        self._c, self._d = c[0], float(d[0, 0])
        n, nx = h.size, a.shape[0]
        self.order = nx
        self.l = np.zeros((n, n))
        self.f = np.zeros((n, nx))
        reach = np.eye(nx)              # x_k = reach x0 + drive e (e over the intervals)
        drive = np.zeros((nx, n))
        for k in range(n):
            half = foh_discretise(self._a, self._b, 0.5 * h[k])
            full = foh_discretise(self._a, self._b, h[k])
            self.f[k] = self._c @ half.phi @ reach
            self.l[k] = self._c @ half.phi @ drive
            self.l[k, k] += self._c @ half.gamma0 + self._d
            reach = full.phi @ reach
            drive = full.phi @ drive
            drive[:, k] += full.gamma0
        self._steps = StepCache(lambda dt: foh_discretise(self._a, self._b, dt), STEP_CACHE)

    def advance(self, x: np.ndarray, dt: float, e0: float, e1: float) -> np.ndarray:
        """The state after dt (s) with the error going linearly from e0 to e1."""
        return self._steps.get(dt).advance(x, np.float64(e0), np.float64(e1))


class HorizonPerception:
    """The six filters of one vestibular parameter set: otolith x, y, z for the specific
    force; canal pitch, roll, yaw for θ_x's rate (−pitch rate), φ's rate (roll) and ψ̇."""

    def __init__(self, params: VestibularParams, h: np.ndarray) -> None:
        oto = [HorizonFilter(*o.tf(), h) for o in params.otolith]
        roll, pitch, yaw = (HorizonFilter(*c.tf_velocity(), h) for c in params.canal)
        self.filters = (*oto, pitch, roll, yaw)

    def neutral(self) -> list[np.ndarray]:
        return [np.zeros(f.order) for f in self.filters]

    def advance(self, states: list[np.ndarray], dt: float, e0: np.ndarray, e1: np.ndarray
                ) -> list[np.ndarray]:
        """Every filter's state after dt, errors (6,) at the step's start and end."""
        return [f.advance(x, dt, a, b)
                for f, x, a, b in zip(self.filters, states, e0, e1)]
