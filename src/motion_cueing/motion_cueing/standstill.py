"""What a vehicle model knows of its braking from its speed alone: a braking held ends at
standstill, v/|a_x| ahead.  That is physics, not a guess at the driver, and every vehicle
model knows its speed; sent as a forecast of x (the topic contract's
/vehicle/accel_forecast, the other axes NaN: planned on the node's live prediction), it
tells mpc_cueing when the braking's level will be given back, which its live prediction
cannot know (README, "When a braking ends, from the speed").

- Braking (a_x < −BRAKING m/s²) at a forward speed v of at least MOVING m/s, the stop
  within the reach: a_x held, then released to 0 over RELEASE s centred on the stop time
  v/|a_x| (a linear ramp, antisymmetric about its centre, so the forecast's area is
  exactly −v: the vehicle comes to rest where the forecast says).
- The stop beyond the reach: nothing known.  A braking released at speed (slowing for a
  junction) ends where the driver chooses; a forecast holding it over the whole reach made
  the plan linger (+0.46 and +0.51 s on holdout4's brakings in a curve, README).
- At rest (|v| below MOVING) and not pulling away: the vehicle stays at rest, what is left
  of its deceleration ends within RELEASE/2.
- Otherwise (moving without braking, pulling away, reversing: the driver's choice) nothing
  is known: every axis NaN, which the node takes as "no forecast now".

What it cannot know: a driver who eases off in the last seconds before the stop (the
forecast then says the level lasts longer than it does, at most by the time to
standstill), and the lateral axis of a braking in a curve (v²κ falls with v; not forecast,
left to the live prediction).
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

BRAKING = 0.3     # m/s²: a deceleration below this is no braking (engine drag, a slope)
MOVING = 0.05     # m/s: slower than this the vehicle is at rest
RELEASE = 0.2     # s: the deceleration's end at the stop (the stop's jolt: 0.15-0.3 s)
SPACING = 1e-6    # s: points closer than this are one (added to a stamp they could merge)


def standstill_forecast(a_x: float, speed: float, reach: float
                        ) -> tuple[np.ndarray, np.ndarray]:
    """(τ (M,) s ahead from 0, u (M, 6)): the forecast from a sample with surge ``a_x``
    (m/s², at the head) at forward ``speed`` (m/s), reaching ``reach`` s; u's x column
    as the module says, every other column NaN (all NaN when nothing is known)."""
    if not (np.isfinite(reach) and reach > 0.0):
        raise ValueError(f'reach {reach!r} s: a positive number')
    u = np.full((4, 6), np.nan)
    tau = np.array([0.0, reach / 3.0, 2.0 * reach / 3.0, reach])
    if not (np.isfinite(a_x) and np.isfinite(speed)) or a_x > BRAKING \
            or (a_x > -BRAKING and speed >= MOVING) or speed <= -MOVING:
        return tau, u       # not braking; pulling away; reversing: the driver's choice
    if abs(speed) < MOVING:             # at rest: what is left ends within RELEASE/2
        start, end = 0.0, 0.5 * RELEASE
    else:
        stop = speed / -a_x
        start = max(stop - 0.5 * RELEASE, 0.0)
        end = 2.0 * stop - start        # the ramp centred on the stop time
    if start >= reach - SPACING:        # the stop beyond the reach: whether the braking
        return tau, u                   # lasts until then is the driver's choice
    if end >= reach - SPACING:
        x_end = a_x * (end - reach) / (end - start)
        tau, x = np.array([0.0, start, reach]), np.array([a_x, a_x, x_end])
    else:
        tau, x = np.array([0.0, start, end, reach]), np.array([a_x, a_x, 0.0, 0.0])
    keep = np.concatenate([[True], np.diff(tau) > SPACING])  # start at 0: no repeat
    u = np.full((int(keep.sum()), 6), np.nan)
    u[:, 0] = x[keep]
    return tau[keep], u


def integrated_speed(t: np.ndarray, a_x: np.ndarray, v0: float) -> np.ndarray:
    """(T,) ``v0`` plus the surge a_x (T,, m/s²) integrated over t (s) by trapezoids: the
    forward speed as the accelerations say, below standstill too (a caller that builds a
    manoeuvre refuses that; speed_series stops there)."""
    t = np.asarray(t, float)
    a_x = np.asarray(a_x, float)
    return v0 + np.concatenate([[0.0], np.cumsum(0.5 * (a_x[1:] + a_x[:-1]) * np.diff(t))])


def speed_series(t: np.ndarray, a_x: np.ndarray, v0: float) -> np.ndarray:
    """(T,) the forward speed (m/s) of a vehicle at ``v0`` with surge a_x (T,) (not below
    standstill: a vehicle at rest does not roll back under its brakes)."""
    return np.maximum(integrated_speed(t, a_x, v0), 0.0)


def standstill_forecasts(t: np.ndarray, u: np.ndarray, speed: np.ndarray, reach: float
                         ) -> Callable[[int], tuple[np.ndarray, np.ndarray]]:
    """k → (times s after t[0], u (M, 6)): the forecast sent before sample k of a series
    (t (T,) s, u (T, ≥1), its forward speed (T,) m/s), as run_mpc's ``forecasts`` takes
    them and as a vehicle model knowing its speed sends them live."""
    t = np.asarray(t, float)
    rel = t - t[0]

    def at(k: int) -> tuple[np.ndarray, np.ndarray]:
        tau, fu = standstill_forecast(float(u[k, 0]), float(speed[k]), reach)
        return rel[k] + tau, fu

    return at
