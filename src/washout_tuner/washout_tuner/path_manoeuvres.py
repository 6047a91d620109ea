"""Manoeuvres of kinds the shipped bags do not have, driven along a path: the truck's
speed v(t) and the path's curvature κ(t) give its acceleration at the head (REP 103, cab
frame, gravity excluded) as a point mass without side-slip: a_x = v̇, a_y = v²κ, and the
yaw rate r = vκ (so α = ṙ).  A fourth held-out set (variants.holdout4) is built from them,
so that "a manoeuvre it has never seen" can mean a new kind, not only new numbers.

Each generator returns (t (T,), u (T, 6)) as scenarios.py does.  Figures for a truck:
air brakes build their pressure within 0.45 s (FMVSS 121 S5.3.3) and a loaded truck's
full braking stays near 5-6 m/s²; motorway curves are laid out as clothoids (linear
curvature), whose radius at a design speed keeps the lateral acceleration near 1-2.5
m/s² (AASHTO, side friction factor 0.1-0.25 g).
"""
from __future__ import annotations

import math

import numpy as np

from motion_cueing.standstill import integrated_speed

from .scenarios import RATE, Driven, _t, smoothstep


def pulse(t: np.ndarray, on: float, off: float, ramp_on: float, ramp_off: float) -> np.ndarray:
    """1 between ``on`` and ``off`` (s), each edge a smoothstep of its ramp (s) centred on
    the edge's time: its integral over all t is exactly off − on (each edge's rise is
    antisymmetric about its centre), so a speed profile built of pulses ends where its
    areas say."""
    return smoothstep((t - on) / ramp_on + 0.5) - smoothstep((t - off) / ramp_off + 0.5)


def along_path(t: np.ndarray, v0: float, a_x: np.ndarray, curvature: np.ndarray
               ) -> np.ndarray:
    """(T, 6) the head's input for a truck at v0 (m/s) with surge a_x (m/s²) along a path
    of curvature κ (1/m, positive to the left): a_y = v²κ, α_z = d(vκ)/dt."""
    v = integrated_speed(t, a_x, v0)
    if np.any(v < -1e-3):     # beyond the trapezoids' rounding at a standstill
        raise ValueError('the speed profile goes below standstill')
    v = np.maximum(v, 0.0)
    u = np.zeros((t.size, 6))
    u[:, 0] = a_x
    u[:, 1] = v * v * curvature
    u[:, 5] = np.gradient(v * curvature, t)
    return u


def emergency_braking(duration: float = 10.0, rate: float = RATE, speed: float = 15.0,
                      decel: float = 6.0) -> tuple[np.ndarray, np.ndarray]:
    """Full braking from ``speed`` at ``decel`` (its build 0.45 s, the air brakes'), held
    to standstill, where the deceleration ends within 0.15 s (the stop's jolt); beyond
    the platform's reach at any time (a tilt sustains about 1 m/s²)."""
    t = _t(duration, rate)
    on = 2.0
    off = on + speed / decel                  # ∫ a dt = −speed exactly (pulse)
    u = np.zeros((t.size, 6))
    u[:, 0] = -decel * pulse(t, on, off, 0.45, 0.15)
    return Driven((t, u), speed)


def slowing_down(duration: float = 14.0, rate: float = RATE, speed: float = 22.0,
                 to: float = 8.0, decel: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """A braking released at speed: from ``speed`` to ``to`` (m/s) at ``decel`` (built
    within 0.45 s, eased off over 0.6 s, a driver slowing for a junction or in traffic),
    then on at ``to``: the braking ends where the driver chooses, not at standstill."""
    t = _t(duration, rate)
    on = 2.0
    a_x = -decel * pulse(t, on, on + (speed - to) / decel, 0.45, 0.6)
    return Driven((t, along_path(t, speed, a_x, np.zeros(t.size))), speed)


def stop_and_go(levels: tuple[tuple[float, float, float], ...] = ((1.0, 5.0, 1.5),
                                                                 (0.8, 4.0, 2.0)),
                rate: float = RATE, cruise: float = 3.0, stand: float = 3.0
                ) -> tuple[np.ndarray, np.ndarray]:
    """City traffic from standstill: per cycle (accel m/s², for s, brake m/s²) pull away,
    cruise ``cruise`` s, brake to standstill (the braking's length from the speed
    reached), stand ``stand`` s; every cycle ends at rest (∫ a dt = 0 per cycle)."""
    events, t0 = [], 1.0
    for accel, length, brake in levels:
        top = accel * length
        b_on = t0 + length + cruise
        events.append((accel, t0, t0 + length, -brake, b_on, b_on + top / brake))
        t0 = b_on + top / brake + stand
    t = _t(t0, rate)
    a_x = np.zeros(t.size)
    for accel, on, off, brake, b_on, b_off in events:
        a_x += accel * pulse(t, on, off, 0.6, 0.4) + brake * pulse(t, b_on, b_off, 0.45, 0.3)
    return Driven((t, along_path(t, 0.0, a_x, np.zeros(t.size))), 0.0)


def clothoid_curve(t: np.ndarray, start: float, entry: float, hold: float,
                   radius: float) -> np.ndarray:
    """(T,) the curvature of a curve of ``radius`` (m; negative: to the right) entered
    and left along clothoids of ``entry`` s (κ linear in time at a steady speed), held
    ``hold`` s between."""
    rise = np.clip((t - start) / entry, 0.0, 1.0)
    fall = np.clip((t - start - entry - hold) / entry, 0.0, 1.0)
    return (rise - fall) / radius


def long_curve(duration: float = 22.0, rate: float = RATE, speed: float = 20.0,
               radius: float = 150.0, entry: float = 3.0, hold: float = 10.0
               ) -> tuple[np.ndarray, np.ndarray]:
    """A motorway curve at a steady ``speed``: clothoid in, ``hold`` s on the radius
    (a_y = v²/R held: 2.7 m/s² at 20 m/s on 150 m), clothoid out."""
    t = _t(duration, rate)
    kappa = clothoid_curve(t, 2.0, entry, hold, radius)
    return Driven((t, along_path(t, speed, np.zeros(t.size), kappa)), speed, on_road=True)


def braking_in_curve(duration: float = 20.0, rate: float = RATE, speed: float = 22.0,
                     radius: float = 250.0, decel: float = 2.5
                     ) -> tuple[np.ndarray, np.ndarray]:
    """An exit ramp: into a curve of ``radius`` at ``speed``, then braking at ``decel``
    while on it (from 6 s, for 3.5 s): the lateral acceleration falls with v² as the
    longitudinal one is held, both axes at once."""
    t = _t(duration, rate)
    a_x = -decel * pulse(t, 6.0, 9.5, 0.45, 0.3)
    kappa = clothoid_curve(t, 2.0, 3.0, 11.0, radius)
    return Driven((t, along_path(t, speed, a_x, kappa)), speed, on_road=True)


def lane_change_in_curve(duration: float = 22.0, rate: float = RATE, speed: float = 20.0,
                         radius: float = 250.0, width: float = 3.5, length: float = 90.0,
                         start: float = 8.0) -> tuple[np.ndarray, np.ndarray]:
    """A lane change of ``width`` m (> 0: to the left) over ``length`` m of road, begun at
    ``start`` s (default 3 s into the curve) in a curve of ``radius`` (clothoid in over 3 s
    from 2 s, 12 s held, out): the
    driver's sway (a one-period sine, as scenarios.lane_change) on top of the road's v²κ,
    which is all the road tells ahead (Driven.road_lateral); small offsets, so the
    lane's curvature at the offset is the centreline's."""
    t = _t(duration, rate)
    kappa = clothoid_curve(t, 2.0, 3.0, 12.0, radius)
    road = along_path(t, speed, np.zeros(t.size), kappa)
    period, t0 = length / speed, start
    w = 2 * math.pi / period
    inside = (t >= t0) & (t <= t0 + period)
    u = road.copy()
    u[:, 1] += np.where(inside, width * w * w / (2 * math.pi) * np.sin(w * (t - t0)), 0.0)
    u[:, 5] = np.gradient(u[:, 1] / speed, t)
    return Driven((t, u), speed, on_road=True, road_lateral=road[:, 1].copy())


def roundabout(duration: float = 26.0, rate: float = RATE, speed: float = 14.0,
               ring: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """Brake on the approach (from ``speed`` to 6 m/s at 1.6 m/s²), deflect right onto
    the ring (radius 30 m, 1.5 s), round the ring to the left (``ring`` m, 6 s), deflect
    right to leave it, pull away at 0.6 m/s²: lateral reversals at a low speed between
    a braking and an acceleration."""
    t = _t(duration, rate)
    slow = (speed - 6.0) / 1.6
    a_x = -1.6 * pulse(t, 2.0, 2.0 + slow, 0.45, 0.3)
    enter = 2.0 + slow + 0.5
    a_x += 0.6 * pulse(t, enter + 10.0, enter + 15.0, 0.6, 0.4)
    kappa = (clothoid_curve(t, enter, 1.0, 1.5, -30.0)
             + clothoid_curve(t, enter + 3.0, 1.0, 6.0, ring)
             + clothoid_curve(t, enter + 11.0, 1.0, 1.5, -30.0))
    return Driven((t, along_path(t, speed, a_x, kappa)), speed, on_road=True)


def weave_sweep(duration: float = 30.0, rate: float = RATE, speed: float = 20.0,
                f0: float = 0.15, f1: float = 0.6, peak: float = 1.0
                ) -> tuple[np.ndarray, np.ndarray]:
    """A driver's weaving within the lane swept in frequency: sway at ±``peak`` m/s²
    whose frequency rises linearly from f0 to f1 Hz (faded in and out over 2 s); yaw from
    ψ̇ = a_y / v.  Where it is quicker than a tilt at 3 °/s can follow, it asks the
    translation alone."""
    t = _t(duration, rate)
    start, length = 2.0, duration - 4.0
    tau = np.clip(t - start, 0.0, length)
    phase = 2 * math.pi * (f0 * tau + 0.5 * (f1 - f0) * tau * tau / length)
    env = smoothstep((t - start) / 2.0) * (1 - smoothstep((t - start - length + 2.0) / 2.0))
    u = np.zeros((t.size, 6))
    u[:, 1] = peak * env * np.sin(phase)
    u[:, 5] = np.gradient(u[:, 1] / speed, t)
    return Driven((t, u), speed)
