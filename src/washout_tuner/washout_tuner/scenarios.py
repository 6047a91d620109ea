"""Driving scenarios as series of /vehicle/accel: a (m/s², head, gravity excluded) and α
(rad/s²) in the cab frame (REP 103), sampled at a fixed rate.

Each generator returns (t (T,), u (T, 6)), as a ``Driven`` where the manoeuvre has a
vehicle speed (its forward speed at the start, ``v0`` m/s; a synthetic signal such as the
step or random_linear has none).  Shapes follow the usual test manoeuvres of
driving-simulator studies; amplitudes are typical of a loaded truck (Negele 2007 via the
paper: passenger-car drivers stay within ±4 m/s²).
"""
from __future__ import annotations

import math

import numpy as np

from .suspension import QuarterCar, cosine_bump

RATE = 100.0  # Hz


class Driven(tuple):
    """(t, u) of a manoeuvre driven from the forward speed ``v0`` (m/s) at its start: what
    a vehicle model would know of its speed (motion_cueing.standstill), which the series
    of accelerations alone does not give.  ``on_road``: its lateral acceleration is the
    road's (v²κ of a curve the truck follows in its lane), which a vehicle model knowing
    the road knows ahead (motion_cueing.road_preview); False: the driver's (a lane change,
    a slalom, a swerve) on a straight road.  ``road_lateral`` (T,) m/s²: where the truck
    follows a road but its driver adds a manoeuvre of his own (a lane change within a
    curve), the road's part of the lateral alone (v²κ of the lane's centreline), which is
    all the road tells ahead; None: the lateral is the road's.  Unpacks as (t, u)."""

    v0: float | None
    on_road: bool
    road_lateral: np.ndarray | None

    def __new__(cls, series: tuple[np.ndarray, np.ndarray], v0: float | None = None,
                on_road: bool = False, road_lateral: np.ndarray | None = None) -> 'Driven':
        if road_lateral is not None and not on_road:
            raise ValueError('a road lateral of its own needs on_road')
        out = super().__new__(cls, series)
        out.v0 = v0
        out.on_road = on_road
        out.road_lateral = road_lateral
        return out


def initial_speed(series: tuple[np.ndarray, np.ndarray]) -> float | None:
    """The forward speed (m/s) a manoeuvre starts at, None where it has none."""
    return getattr(series, 'v0', None)


def follows_road(series: tuple[np.ndarray, np.ndarray]) -> bool:
    """Whether a manoeuvre's lateral acceleration is the road's curvature (Driven), or
    holds it beside the driver's own (Driven.road_lateral)."""
    return bool(getattr(series, 'on_road', False))


def road_lateral(series: tuple[np.ndarray, np.ndarray]) -> np.ndarray | None:
    """(T,) m/s² the road's part of a manoeuvre's lateral where the driver adds his own
    (Driven.road_lateral); None: all of it is the road's, or none."""
    return getattr(series, 'road_lateral', None)


def _t(duration: float, rate: float) -> np.ndarray:
    return np.arange(int(round(duration * rate)) + 1) / rate


def smoothstep(x: np.ndarray) -> np.ndarray:
    """0 → 1 with zero slope at both ends (C¹), for x in [0, 1]."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def unit_step(duration: float = 20.0, rate: float = RATE) -> tuple[np.ndarray, np.ndarray]:
    """Figure 9: a 1 m/s² surge step at t = 1 s."""
    t = _t(duration, rate)
    u = np.zeros((t.size, 6))
    u[t >= 1.0, 0] = 1.0
    return t, u


def random_linear(duration: float = 60.0, rate: float = RATE, seed: int = 0,
                  limit: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """The paper's linear-acceleration generator: piecewise-linear surge and sway between
    random levels in ±limit m/s², a new level every 1-4 s."""
    rng = np.random.default_rng(seed)
    t = _t(duration, rate)
    u = np.zeros((t.size, 6))
    for axis, scale in ((0, 1.0), (1, 0.6)):
        knots_t = [0.0]
        while knots_t[-1] < duration:
            knots_t.append(knots_t[-1] + rng.uniform(1.0, 4.0))
        levels = rng.uniform(-limit, limit, len(knots_t)) * scale
        levels[0] = 0.0
        u[:, axis] = np.interp(t, knots_t, levels)
    return t, u


def braking(duration: float = 20.0, rate: float = RATE) -> tuple[np.ndarray, np.ndarray]:
    """Cruise, brake at −3 m/s² (0.5 s ramp), stop with the pitch-rebound jolt, stand."""
    t = _t(duration, rate)
    u = np.zeros((t.size, 6))
    on, stop = 2.0, 2.0 + 22.0 / 3.0        # 22 m/s (80 km/h) → 0 at 3 m/s²
    u[:, 0] = -3.0 * (smoothstep((t - on) / 0.5) - smoothstep((t - stop) / 0.3))
    return Driven((t, u), float(-np.trapezoid(u[:, 0], t)))   # at rest after the stop


def lane_change(duration: float = 15.0, rate: float = RATE, speed: float = 22.0,
                over_ground: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """A 3.5 m single lane change in 4 s at 22 m/s: a one-period sine of sway, with the
    matching yaw acceleration (ψ̇ = a_y / v).  ``speed`` changes only the yaw, unless
    ``over_ground``: then the lane change keeps its 88 m of road, so it takes 88 m / v and
    its sway grows as v² (quicker and harder at a higher speed)."""
    t = _t(duration, rate)
    u = np.zeros((t.size, 6))
    period, width, t0 = 4.0 * (22.0 / speed if over_ground else 1.0), 3.5, 3.0
    tau = np.clip(t - t0, 0.0, period)
    inside = (t >= t0) & (t <= t0 + period)
    w = 2 * math.pi / period
    u[:, 1] = np.where(inside, width * w * w / (2 * math.pi) * np.sin(w * tau), 0.0)
    u[:, 5] = np.gradient(u[:, 1] / speed, t)
    return Driven((t, u), speed)


def slalom(duration: float = 20.0, rate: float = RATE, speed: float = 15.0,
           over_ground: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Slalom at 0.4 Hz, ±2.5 m/s² sway, faded in and out over 2 s.  ``speed`` changes only
    the yaw, unless ``over_ground``: then the cones keep their 37.5 m period and the path
    its sway (±0.40 m), so the frequency is v / 37.5 m and the sway 2.5 m/s²·(v / 15)²."""
    t = _t(duration, rate)
    u = np.zeros((t.size, 6))
    k = speed / 15.0 if over_ground else 1.0
    env = smoothstep((t - 2.0) / 2.0) * (1 - smoothstep((t - duration + 4.0) / 2.0))
    u[:, 1] = 2.5 * k * k * env * np.sin(2 * math.pi * 0.4 * k * (t - 2.0))
    u[:, 5] = np.gradient(u[:, 1] / speed, t)
    return Driven((t, u), speed)


def road_bumps(duration: float = 15.0, rate: float = RATE, speed: float = 15.0,
               wheelbase: float = 4.0, height: float = 0.05, fine: float = 10_000.0
               ) -> tuple[np.ndarray, np.ndarray]:
    """A cosine bump (5 cm high, 0.6 m long) every 4 s under the front then the rear axle: heave and
    pitch acceleration of the body through a quarter-car at each axle (suspension.py).

    The cab sits over the front axle (a cab-over truck), so the head's heave is the front
    axle's body motion; pitch is (z_rear − z_front)/wheelbase (nose up when the front
    rises: negative about y, REP 103).  The road is resolved at `fine` Hz and the body's
    response sampled at `rate`: both integrate to zero velocity once the ringing has died
    out (the body ends at rest where it began)."""
    t = _t(duration, rate)
    tf = np.arange(int(round(duration * fine)) + 1) / fine
    length = 0.6                              # m
    front = np.zeros_like(tf)
    for start in np.arange(2.0, duration - 2.0, 4.0):
        front += cosine_bump((tf - start) * speed / length, height)
    # the rear axle meets the same road wheelbase/speed later, on the same suspension, from
    # rest: its response is the front one delayed (a linear, time-invariant system)
    body = QuarterCar().body_acceleration(tf, front)
    a_front = np.interp(t, tf, body)
    a_rear = np.interp(t - wheelbase / speed, tf, body, left=0.0)
    u = np.zeros((t.size, 6))
    u[:, 2] = a_front
    u[:, 4] = (a_rear - a_front) / wheelbase
    return t, u


def _sine_period(t: np.ndarray, t0: float, period: float, amplitude: float) -> np.ndarray:
    """One period of a sine from t0 (zero elsewhere): a lane change's sway."""
    tau = t - t0
    inside = (tau >= 0.0) & (tau <= period)
    return np.where(inside, amplitude * np.sin(2 * math.pi * tau / period), 0.0)


def double_lane_change(duration: float = 16.0, rate: float = RATE, speed: float = 19.4,
                       over_ground: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Out and back (after ISO 3888-1's obstacle avoidance): 3.5 m to the left in 2.5 s at
    70 km/h, 2 s in the other lane, 3.5 m back in 2.5 s; yaw from ψ̇ = a_y / v.  Kept out of
    the tuning and of the choice of the MPC's defaults: a manoeuvre neither has seen.
    ``speed`` changes only the yaw, unless ``over_ground``: then the course keeps its
    length (48.5 m per lane change, 38.8 m between), its times scale as 19.4 / v."""
    t = _t(duration, rate)
    u = np.zeros((t.size, 6))
    k = 19.4 / speed if over_ground else 1.0
    period, hold, width = 2.5 * k, 2.0 * k, 3.5
    amp = width * (2 * math.pi / period) ** 2 / (2 * math.pi)
    u[:, 1] = _sine_period(t, 3.0, period, amp) - \
        _sine_period(t, 3.0 + period + hold, period, amp)
    u[:, 5] = np.gradient(u[:, 1] / speed, t)
    return Driven((t, u), speed)


def accelerate_and_corner(duration: float = 24.0, rate: float = RATE
                          ) -> tuple[np.ndarray, np.ndarray]:
    """Pull away at 1.2 m/s² with a gear-shift dip every 2.5 s, a steady corner at
    2 m/s² (1 s ramps, 5 s held) while coasting, then brake at 2 m/s²; kept out of the
    tuning and of the choice of the MPC's defaults."""
    t = _t(duration, rate)
    u = np.zeros((t.size, 6))
    pull = smoothstep((t - 1.0) / 0.5) * (1 - smoothstep((t - 9.0) / 0.5))
    shifts = sum(smoothstep((t - s) / 0.15) * (1 - smoothstep((t - s - 0.4) / 0.15))
                 for s in (3.5, 6.0, 8.5))
    u[:, 0] = 1.2 * pull * (1 - 0.8 * shifts)
    u[:, 0] -= 2.0 * smoothstep((t - 18.0) / 0.5) * (1 - smoothstep((t - 22.0) / 0.3))
    u[:, 1] = 2.0 * smoothstep((t - 10.0) / 1.0) * (1 - smoothstep((t - 16.0) / 1.0))
    u[:, 5] = np.gradient(u[:, 1] / 12.0, t)                # ψ̇ = a_y / v at ~43 km/h
    return Driven((t, u), 0.0, on_road=True)     # pulls away from rest; a corner of the road


SCENARIOS = {'step': unit_step, 'random_linear': random_linear, 'braking': braking,
             'lane_change': lane_change, 'slalom': slalom, 'road_bumps': road_bumps,
             'double_lane_change': double_lane_change,
             'accelerate_and_corner': accelerate_and_corner}
