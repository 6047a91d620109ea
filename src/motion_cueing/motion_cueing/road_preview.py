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

Live, the road is a lane's centreline ahead (Road: points in the odometry's frame, in
the direction of travel, as a nav_msgs/Path gives them); the truck is placed on it by its
position and heading, and its curvature is the polyline's turning angle per length.  A
driver keeps to the centreline only roughly (cutting into a curve, turning in late), so
the sender registers the road to the truck's timing from the lateral it measures
(road_offset) and shows the road that much earlier or later.

What it cannot know: a lane change or a swerve within a curve (the forecast gives the
road's lateral, the driver's adds to it), the driver's timing before a curve's entry has
shown it (README, "A road preview"), a speed change not yet begun.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from motion_common.constants import G

STRAIGHT = 0.05   # m/s²: a road whose v²κ stays below this within the reach is straight
MAX_OFFSET = 5.0  # m: a truck farther than this from the lane's centreline is not on it
MAX_HEADING = math.radians(60.0)   # a truck turned further from the lane's direction is
#                                    not driving along it (a U-turn, the other way)
SPACING = 0.05    # s between the points of a road forecast (the node reads it linearly)
MAX_CURVATURE = 0.1   # 1/m: a truck turns no tighter than about 10 m (a polyline's kink
#                       or a point out of place is not a curve it will drive)
MAX_LATERAL = G   # m/s²: no truck corners harder (a tyre's grip on a dry road, μ ≈ 1 at
#                   best; a laden truck rolls over near 0.35 g).  A tight curve met too
#                   fast is driven slower, or not at all: v²κ beyond it is no vehicle's
#                   forecast (2220 m/s² at 149 m/s into a kink's 10 m, measured), and
#                   mpc_cueing refused such a forecast whole beyond 50 m/s², the stop's x
#                   with it.  The sets' road manoeuvres reach 5.3 m/s² at most.
# The driver's timing against the road's (road_offset): the truck's lateral over the last
# WINDOW s matched against the road's at offsets up to ±SPAN s, in steps of STEP s; told
# only where the truck's lateral changes over the window by CHANGE or more (a curve's
# entry or exit, not a straight or a steady arc).
WINDOW, SPAN, STEP, CHANGE = 1.5, 0.5, 0.02, 0.3


def road_lateral(speed: float, a_x: float, ahead: np.ndarray, curvature: np.ndarray,
                 tau: np.ndarray) -> np.ndarray | None:
    """(M,) a_y (m/s², REP 103: positive to the left) at the times ``tau`` (M,) s ahead
    (from 0, rising) of a truck at forward ``speed`` (m/s) with surge ``a_x`` (m/s²), on a
    road whose curvature (1/m, positive to the left) is ``curvature`` (K,) at the
    distances ``ahead`` (K,) m from here (rising; behind, negative); None: the road is
    straight within the reach, or the truck is at rest, or an input is not finite."""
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
    a_y = np.clip(v * v * np.interp(s, ahead, curvature), -MAX_LATERAL, MAX_LATERAL)
    if not np.any(np.abs(a_y) >= STRAIGHT):
        return None
    return a_y


def road_offset(along: np.ndarray, speed: np.ndarray, lateral: np.ndarray,
                road_s: np.ndarray, road_kappa: np.ndarray) -> float | None:
    """The time (s) by which the truck's lateral runs ahead of the road's (> 0: the
    driver turns in before the road's centreline does, cutting the curve): the δ in
    ±SPAN that best fits a_y_i = v_i²·κ(s_i + v_i·δ) over the samples given (the last
    WINDOW s: arc lengths ``along`` m on the road, speeds m/s, measured lateral m/s²),
    κ the road's (``road_kappa`` 1/m at ``road_s`` m); None when the truck's lateral
    changes by less than CHANGE over them (nothing to tell the timing by) or an input is
    not finite.  Of offsets that fit alike, the nearest 0."""
    along, speed, lateral = (np.asarray(a, float) for a in (along, speed, lateral))
    if along.size < 2 or not (np.all(np.isfinite(along)) and np.all(np.isfinite(speed))
                              and np.all(np.isfinite(lateral))):
        return None
    if np.ptp(lateral) < CHANGE:     # the truck's lateral held: its timing not seen
        return None
    delta = np.arange(-SPAN, SPAN + 0.5 * STEP, STEP)                       # (D,)
    at = along[None, :] + speed[None, :] * delta[:, None]                   # (D, N)
    road = speed[None, :] ** 2 * np.interp(at, road_s, road_kappa)
    misfit = np.mean((road - lateral[None, :]) ** 2, axis=1)
    return float(delta[np.argmin(misfit + 1e-9 * np.abs(delta))])   # ties: the nearest 0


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


@dataclass(frozen=True)
class Road:
    """A lane's centreline: ``points`` (K, 2) m in the odometry's frame, in the direction
    of travel; ``s`` (K,) m the arc length at each; ``curvature`` (K,) 1/m at each (the
    turning angle at an inner point over the mean of its two segments, within
    ±MAX_CURVATURE; an end point takes its neighbour's).  The turning angle of points
    closer together than their positions are exact is noise (1 mm off at 0.1 m apart:
    0.01 rad, 0.1 1/m): a road is to be sent with its points a metre or more apart, or
    exact, as a scene's lane geometry is."""

    points: np.ndarray
    s: np.ndarray
    curvature: np.ndarray

    @classmethod
    def from_points(cls, xy: np.ndarray) -> 'Road':
        """The road through ``xy`` (K, 2) m; points closer than 1 mm to the one before
        are dropped.  ValueError: not finite, or fewer than two distinct points."""
        xy = np.asarray(xy, float)
        if xy.ndim != 2 or xy.shape[1] != 2 or not np.all(np.isfinite(xy)):
            raise ValueError('a road is finite x, y points (m)')
        if len(xy) < 2:
            raise ValueError('a road needs two distinct points or more')
        keep = np.concatenate([[True], np.linalg.norm(np.diff(xy, axis=0), axis=1) > 1e-3])
        xy = xy[keep]
        if len(xy) < 2:
            raise ValueError('a road needs two distinct points or more')
        seg = np.diff(xy, axis=0)
        length = np.linalg.norm(seg, axis=1)
        heading = np.arctan2(seg[:, 1], seg[:, 0])
        turn = np.angle(np.exp(1j * np.diff(heading)))          # wrapped to (−π, π]
        inner = np.clip(turn / (0.5 * (length[1:] + length[:-1])), -MAX_CURVATURE,
                        MAX_CURVATURE)
        curvature = np.concatenate([inner[:1], inner, inner[-1:]]) if inner.size \
            else np.zeros(2)
        return cls(xy, np.concatenate([[0.0], np.cumsum(length)]), curvature)

    def locate(self, position: np.ndarray, heading: float) -> float | None:
        """The arc length (m) of the point of the road nearest ``position`` (2,) m
        (negative a little before its start: a road sent as a window ahead of the truck
        may begin just ahead of it); None when the truck is farther than MAX_OFFSET from
        it, turned more than MAX_HEADING from its direction (rad, heading about z), or
        past its end."""
        p = np.asarray(position, float)
        if not (np.all(np.isfinite(p)) and math.isfinite(heading)):
            return None
        a, seg = self.points[:-1], np.diff(self.points, axis=0)
        length2 = np.einsum('ij,ij->i', seg, seg)
        f = np.einsum('ij,ij->i', p - a, seg) / length2
        near = a + np.clip(f, 0.0, 1.0)[:, None] * seg
        i = int(np.argmin(np.linalg.norm(near - p, axis=1)))
        if i == len(seg) - 1 and f[i] > 1.0 or np.linalg.norm(near[i] - p) > MAX_OFFSET:
            return None                 # past its end: nothing of it lies ahead; or off it
        fi = f[i] if i == 0 else min(max(f[i], 0.0), 1.0)   # before its start: s < 0
        along = math.atan2(seg[i, 1], seg[i, 0])
        if abs(math.remainder(heading - along, 2.0 * math.pi)) > MAX_HEADING:
            return None
        return float(self.s[i] + fi * math.sqrt(length2[i]))


def road_forecast(road: Road, position: np.ndarray, heading: float, speed: float,
                  a_x: float, reach: float, offset: float = 0.0,
                  along: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(τ (M,) s ahead from 0, u (M, 6)): the forecast of a truck at ``position`` (2,) m
    and ``heading`` (rad) in the road's frame, at forward ``speed`` (m/s) with surge
    ``a_x`` (m/s²), running ``offset`` s ahead of the road's timing (road_offset): y the
    road's lateral (road_lateral), every other column NaN; every column NaN when nothing
    is known (off the road, straight ahead, at rest).  ``along``: where Road.locate has
    placed the truck already (m), if it has."""
    if not (np.isfinite(reach) and reach > 0.0):
        raise ValueError(f'reach {reach!r} s: a positive number')
    tau = np.linspace(0.0, reach, max(int(math.ceil(reach / SPACING)), 1) + 1)
    u = np.full((tau.size, 6), np.nan)
    s0 = road.locate(position, heading) if along is None else along
    if s0 is not None and math.isfinite(offset):
        a_y = road_lateral(speed, a_x, road.s - s0 - speed * offset, road.curvature, tau)
        if a_y is not None:
            u[:, 1] = a_y
    return tau, u
