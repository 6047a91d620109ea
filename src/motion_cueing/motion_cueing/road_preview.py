"""What a vehicle model that knows the road ahead can tell of its lateral acceleration: a
truck that follows its lane feels a_y = v²κ, κ the road's curvature where it will be.
The road is the simulator's own (its scene knows every curve); the driver's intentions
(a lane change, a swerve) are not in it.  Sent as a forecast of y (the topic contract's
/vehicle/accel_forecast), it tells mpc_cueing when a curve will end, which its live
prediction cannot know: without it a sustained lateral level is cued at less of its level
(the tilt that sustains it cannot leave faster than 3 °/s), and the classical filter's
lingering roll wins the RMS error (README, "A road preview").

- From here on the truck keeps its surge a_x (to standstill, as standstill.py's
  forecast), so it is at v(τ) = max(v + a_x·τ, 0) and has covered s(τ) = ∫v; the road's
  curvature there, κ(s(τ)), gives a_y(τ) = v(τ)²·κ(s(τ)).  Beyond the road known, its
  last curvature holds.
- A road straight within the reach (|a_y| below STRAIGHT at every point): nothing is
  sent (NaN), so that a lane change or a swerve on a straight road is planned on the
  node's live prediction; a forecast of zero there would tell the plan the driver does
  not steer.

What it cannot know: a lane change or a swerve within a curve (the forecast gives the
road's lateral, the driver's adds to it), a driver who cuts a curve or drifts in the lane
(a forecast off in timing: README, "An imperfect forecast"), a speed change not yet begun.
"""
from __future__ import annotations

import numpy as np

STRAIGHT = 0.05   # m/s²: a road whose v²κ stays below this within the reach is straight


def road_lateral(speed: float, a_x: float, ahead: np.ndarray, curvature: np.ndarray,
                 tau: np.ndarray) -> np.ndarray | None:
    """(M,) a_y (m/s², REP 103: positive to the left) at the times ``tau`` (M,) s ahead
    (from 0, rising) of a truck at forward ``speed`` (m/s) with surge ``a_x`` (m/s²), on a
    road whose curvature (1/m, positive to the left) is ``curvature`` (K,) at the
    distances ``ahead`` (K,) m from here (rising, from 0); None: the road is straight
    within the reach, or the truck is at rest, or an input is not finite."""
    ahead = np.asarray(ahead, float)
    curvature = np.asarray(curvature, float)
    tau = np.asarray(tau, float)
    if not (np.isfinite(speed) and np.isfinite(a_x) and speed > 0.0) or ahead.size == 0 \
            or not (np.all(np.isfinite(ahead)) and np.all(np.isfinite(curvature))):
        return None
    v = np.maximum(speed + a_x * tau, 0.0)
    # s(τ) = ∫v dτ, exactly for v linear until standstill, constant after it
    t_stop = speed / -a_x if a_x < 0.0 else np.inf
    run = np.minimum(tau, t_stop)
    s = speed * run + 0.5 * a_x * run * run
    a_y = v * v * np.interp(s, ahead, curvature)
    if not np.any(np.abs(a_y) >= STRAIGHT):
        return None
    return a_y


def merged(first: tuple[np.ndarray, np.ndarray], second: tuple[np.ndarray, np.ndarray]
           ) -> tuple[np.ndarray, np.ndarray]:
    """One forecast (τ (M,), u (M, 6)) of two senders' (each τ rising, u NaN in the
    columns it does not give): on the union of their times, each column from the one
    that gives it (linear between its points, as the node reads a forecast), ``first``'s
    where both do.  A column that neither gives stays NaN."""
    (ta, ua), (tb, ub) = first, second
    tau = np.union1d(ta, tb)
    u = np.full((tau.size, ua.shape[1]), np.nan)
    for tt, uu in (second, first):          # first last: it wins a column both give
        for c in range(uu.shape[1]):
            if np.all(np.isfinite(uu[:, c])):
                u[:, c] = np.interp(tau, tt, uu[:, c])
    return tau, u
