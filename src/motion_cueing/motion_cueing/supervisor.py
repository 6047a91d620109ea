"""The washout node's logic without ROS: input checks, timing, and return to neutral.

Modes: ``ACTIVE`` (the washout follows the input), ``RETURNING`` (input lost, invalid, or
neutral requested: a sub-threshold return, neutral_return.py) and ``NEUTRAL`` (at rest).
From NEUTRAL the next valid input restarts the washout from neutral; valid input that
comes back during a return resumes cueing at once from the current pose and velocity
(``WashoutFilter.resume_from``: a stall of a few hundred ms must not cost the driver the
seconds a sub-threshold return takes).  Neutral requested (``request_neutral``) holds
until ``resume()``.  A stamp earlier than the last one after ``input_timeout`` of silence
starts a new time base (a bag played again, a simulator restarted: motion_common.timebase);
inside a running stream it is refused.  Stamps are in integer nanoseconds (ROS header
stamps); wall time for the watchdog is a monotonic clock in seconds, passed in so that
the logic is testable without a clock.
"""
from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from motion_common.constants import ABSURD_ACCELERATION, ABSURD_ANGULAR_ACCELERATION
from motion_common.refusal import Refusal, RefusalKind, too_large
from motion_common.timebase import Arrival, StreamClock

from .neutral_return import NeutralReturn, ReturnLimits
from .params import WashoutParams
from .washout import WashoutFilter


class CueingAlgorithm(Protocol):
    """What the supervisor drives: washout.WashoutFilter or mpc.MpcCueing."""

    @property
    def params(self) -> object: ...

    @property
    def desired(self) -> np.ndarray: ...

    def step(self, dt: float, u_in: np.ndarray): ...

    def reset(self) -> None: ...

    def resume_from(self, pose: np.ndarray, velocity: np.ndarray, u_in: np.ndarray): ...

    def set_params(self, params) -> None: ...


def washout_filter_options(settings: SupervisorSettings) -> dict:
    """How the supervisor's washout discretises: steps are on the 10 µs grid
    (CueingSupervisor._quantised_dt), so a new step size is discretised from powers (~50 µs,
    not an expm's ~1.5 ms: with jittered stamps nearly every sample has a new size) and
    every size up to max_dt stays cached (at most max_dt / 10 µs + 1 entries of ~4 kB)."""
    q = CueingSupervisor.DT_QUANTUM
    return {'cache_size': int(math.ceil(settings.max_dt / q)) + 1, 'quantum': q}


class Mode(enum.Enum):
    ACTIVE = 'active'
    RETURNING = 'returning'
    NEUTRAL = 'neutral'


@dataclass(frozen=True)
class SupervisorSettings:
    input_timeout: float = 0.2          # s without valid input → return to neutral
    max_dt: float = 0.05                # s: larger stamp steps are clipped to this
    max_input_accel: float = ABSURD_ACCELERATION   # m/s²: larger inputs are refused
    max_input_angular_accel: float = ABSURD_ANGULAR_ACCELERATION   # rad/s²
    limits: ReturnLimits = field(default_factory=ReturnLimits)

    def validate(self) -> None:
        if not 0.0 < self.max_dt <= self.input_timeout:
            raise ValueError('need 0 < max_dt <= input_timeout')
        if self.max_input_accel <= 0.0 or self.max_input_angular_accel <= 0.0:
            raise ValueError('input magnitude limits must be positive')


@dataclass
class PoseCommand:
    """What the node publishes: pose of the centre of rotation relative to neutral."""

    stamp_ns: int
    position: np.ndarray   # (3,) m, lower frame
    rpy: np.ndarray        # (3,) rad
    desired: np.ndarray    # (6,) scaled a (m/s²) and α (rad/s²); zeros when not active
    mode: Mode


class CueingSupervisor:
    """Turns a stream of stamped inputs into pose commands, safely."""

    def __init__(self, params: WashoutParams | None = None,
                 settings: SupervisorSettings = SupervisorSettings(),
                 cueing: CueingAlgorithm | None = None,
                 feasible: Callable[[np.ndarray], np.ndarray] | None = None) -> None:
        """cueing: the algorithm (default: the washout of ``params``); feasible: poses
        (n, 6) → (n,) bool, the workspace the return to neutral brakes within
        (Hexapod.feasible; None: at its limits alone, neutral_return.py)."""
        settings.validate()
        self.clock = StreamClock(settings.input_timeout)
        self._settings = settings
        self.filter = cueing if cueing is not None else WashoutFilter(
            params, **washout_filter_options(settings))
        self.mode = Mode.NEUTRAL
        self.hold = False                 # neutral requested: stay until resume()
        self._returner: NeutralReturn | None = None
        self._feasible = feasible
        self._last_tick_wall: float | None = None
        self._last_pose = np.zeros(6)
        self._last_velocity = np.zeros(6)
        self.refused = 0                  # inputs refused (invalid, stamps backwards)
        self._last_out_stamp_ns = -1
        self._dt_carry = 0.0
        self.filter_time = 0.0            # s of input the filter has integrated
        self._last_hold_wall: float | None = None

    @property
    def settings(self) -> SupervisorSettings:
        return self._settings

    @settings.setter
    def settings(self, value: SupervisorSettings) -> None:
        value.validate()
        self._settings = value
        self.clock.silence = value.input_timeout

    @property
    def return_brake_factor(self) -> float | None:
        """While returning, how many times its limits the return's last step braked at
        (1: within them; neutral_return.py), else None."""
        return None if self._returner is None else self._returner.brake_factor

    # -- inputs -------------------------------------------------------------------------
    def check_input(self, u: np.ndarray) -> Refusal | None:
        """None if u (6,) is usable, else why it is refused; u (T, 6), a series (a
        forecast), is refused as a whole if any of its samples would be."""
        u = np.asarray(u, dtype=float)
        if u.ndim not in (1, 2) or u.shape[-1] != 6:
            return Refusal(RefusalKind.WRONG_SHAPE, f'expected 6, got shape {u.shape}')
        if not np.all(np.isfinite(u)):
            return Refusal(RefusalKind.NOT_FINITE)
        return too_large(u, self.settings.max_input_accel,
                         self.settings.max_input_angular_accel)

    def on_input(self, stamp_ns: int, u: np.ndarray, wall: float
                 ) -> tuple[PoseCommand | None, Refusal | None]:
        """One input sample.  Returns (command or None, why it was refused or None; also a
        note with a command: a new time base, a gap bridged)."""
        reason = self.check_input(u)
        verdict = self.clock.judge(stamp_ns, wall)
        if reason is None and verdict.arrival is Arrival.REFUSED:
            reason = Refusal(RefusalKind.STAMP_NOT_ADVANCING)
        if reason is not None:
            self.refused += 1
            return None, reason
        u = np.asarray(u, dtype=float)
        self.clock.accept(stamp_ns, wall)
        note = None
        if verdict.arrival is Arrival.NEW_TIME_BASE:
            self._last_out_stamp_ns = -1        # the commands follow the new time base
            note = Refusal(RefusalKind.NEW_TIME_BASE, verdict.describe(stamp_ns))
        gap = verdict.dt if verdict.arrival is Arrival.ADVANCE else None
        if self.mode is Mode.ACTIVE and (verdict.arrival is Arrival.NEW_TIME_BASE
                                         or (gap is not None
                                             and gap > self.settings.input_timeout)):
            # silence the watchdog has not seen yet: go on from where the platform is
            return self._resume(stamp_ns, u), note or Refusal(RefusalKind.INPUT_GAP,
                                                              f'{gap:.3f} s')
        if self.mode is Mode.RETURNING and not self.hold:
            return self._resume(stamp_ns, u), note
        if self.mode is Mode.NEUTRAL and not self.hold:
            self.filter.reset()
            self._dt_carry = 0.0
            self.filter.step(0.0, u)
            self.mode = Mode.ACTIVE
            return self._command(stamp_ns, np.zeros(6), self.filter.desired), note
        if self.mode is not Mode.ACTIVE:
            return None, note
        dt = self._quantised_dt(min(gap, self.settings.max_dt))
        self.filter_time += dt
        out = self.filter.step(dt, u)
        pose = np.concatenate([out.position, out.rpy])
        self._last_velocity = np.concatenate([out.velocity, out.rpy_rate])
        return self._command(stamp_ns, pose, out.desired), note

    def _resume(self, stamp_ns: int, u: np.ndarray) -> PoseCommand:
        """Cueing again from the current pose and velocity, continuously."""
        self.filter.resume_from(self._last_pose, self._last_velocity, u)
        self._dt_carry = 0.0
        self._returner = None
        self.mode = Mode.ACTIVE
        return self._command(stamp_ns, self._last_pose, self.filter.desired)

    # -- time ---------------------------------------------------------------------------
    def on_tick(self, wall: float) -> PoseCommand | None:
        """Periodic: the watchdog, and the return motion.  Returns a command to publish
        when not ACTIVE (None when ACTIVE: commands then follow the input)."""
        dt = 0.0 if self._last_tick_wall is None else max(0.0, wall - self._last_tick_wall)
        self._last_tick_wall = wall
        if self.mode is Mode.ACTIVE:
            last = self.clock.last_wall
            if last is None or wall - last > self.settings.input_timeout:
                self._begin_return(wall)
            else:
                return None
        if self.mode is Mode.RETURNING and self._returner is not None and dt > 0.0:
            # integrate the whole elapsed time (in steps of at most 10 ms) so that the
            # motion stays consistent with the stamps even when a tick comes late
            n = max(1, int(np.ceil(min(dt, 1.0) / 0.01)))
            for _ in range(n):
                pose = self._returner.step(min(dt, 1.0) / n)
            if self._returner.at_neutral():
                self.mode = Mode.NEUTRAL
                self._returner = None
                pose = np.zeros(6)
            self._last_velocity = np.zeros(6) if self._returner is None \
                else self._returner.velocity.copy()
            return self._command(self._stamp_now(wall), pose, np.zeros(6))
        # Holding neutral: a slower heartbeat is enough to keep the platform's command
        # watchdog fed (HOLD_PERIOD < its 0.2 s timeout) and saves CPU on every node.
        if self._last_hold_wall is not None and wall - self._last_hold_wall < self.HOLD_PERIOD:
            return None
        self._last_hold_wall = wall
        return self._command(self._stamp_now(wall), self._last_pose, np.zeros(6))

    HOLD_PERIOD = 0.05  # s, between neutral commands while holding

    def request_neutral(self, wall: float) -> None:
        """Return to neutral and stay there until resume()."""
        self.hold = True
        if self.mode is Mode.ACTIVE:
            self._begin_return(wall)

    def resume(self) -> None:
        """Let the next valid input restart cueing (once at neutral)."""
        self.hold = False

    def set_params(self, params) -> None:
        """New parameters of the algorithm; its state is kept, so the pose stays
        continuous."""
        self.filter.set_params(params)

    # -- internals ----------------------------------------------------------------------
    DT_QUANTUM = 1e-5  # s

    def _quantised_dt(self, dt: float) -> float:
        """dt on a 10 µs grid, the rounding carried into the next step.

        The filter's exact discretisation is cached per step size; stamps with jitter would
        make every step a new size (an expm each, ~0.3 ms).  On a 10 µs grid a jitter of
        ±1 ms needs at most 200 cached sizes, and carrying the remainder keeps the
        filter's time within 5 µs of the stamps' for ever.  Regular stamps (a multiple of
        10 µs apart, as a simulator's are) are not changed at all.
        """
        want = dt + self._dt_carry
        q = max(1, round(want / self.DT_QUANTUM)) * self.DT_QUANTUM
        self._dt_carry = want - q
        return q

    def _begin_return(self, wall: float) -> None:
        self.mode = Mode.RETURNING
        self._returner = NeutralReturn(self._last_pose, self._last_velocity,
                                       self.settings.limits, self._feasible)
        self._last_tick_wall = wall

    def _stamp_now(self, wall: float) -> int:
        if self.clock.last_ns is None or self.clock.last_wall is None:
            return int(wall * 1e9)
        return self.clock.last_ns + int(round((wall - self.clock.last_wall) * 1e9))

    def _command(self, stamp_ns: int, pose: np.ndarray, desired: np.ndarray) -> PoseCommand:
        stamp_ns = max(int(stamp_ns), self._last_out_stamp_ns + 1)  # stamps always advance
        self._last_out_stamp_ns = stamp_ns
        self._last_pose = np.array(pose, dtype=float)
        return PoseCommand(stamp_ns, self._last_pose[:3].copy(), self._last_pose[3:].copy(),
                           np.array(desired, dtype=float), self.mode)
