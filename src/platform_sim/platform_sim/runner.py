"""The platform node's logic without ROS: command checks, stepping, timeout and return.

Commands drive the simulation: each valid command advances the model by the time between
its stamp and the previous one (bounded by ``max_dt``), so the simulated time follows the
stamps as the offline evaluation does.  Without commands for ``command_timeout`` the
runner steps on wall time and moves the actuator targets back to their neutral extensions
at ``return_speed`` (a controlled return, not a jump).  A command stamp earlier than the
last one starts a new time base after ``command_timeout`` of silence, or when it lies more
than ``command_timeout`` behind (the washout refuses glitches in its own input and its
commands only go back when its time starts again: motion_common.timebase); a repeated or
slightly earlier stamp is refused.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motion_common.constants import ACTUATOR_NAMES as NAMES  # the order of h (6,)
from motion_common.refusal import Refusal, RefusalKind
from motion_common.timebase import Arrival, StreamClock

from .head import HeadSensor, specific_force
from .tiers import Platform, PlatformState


@dataclass
class Output:
    stamp_ns: int
    state: PlatformState
    head_accel: np.ndarray       # a_out (3,)
    head_rate: np.ndarray        # ω_b (3,)
    head_angular_accel: np.ndarray


class PlatformRunner:
    def __init__(self, platform: Platform, head_minus_cor: np.ndarray,
                 command_timeout: float = 0.2, max_dt: float = 0.05,
                 return_speed: float = 0.05) -> None:
        self.platform = platform
        self.head_minus_cor = np.asarray(head_minus_cor, dtype=float)
        self.command_timeout = command_timeout
        self.max_dt = max_dt
        self.return_speed = return_speed
        self.neutral_h = platform.hexapod.extensions(np.zeros(6))
        self.target = self.neutral_h.copy()
        self.clipped = 0
        self.refused = 0
        self.returning = False
        self._stamp_ns: int | None = None       # the model's time (commands and idle steps)
        self.clock = StreamClock(command_timeout, jump=command_timeout)   # the commands'
        self._last_tick_wall: float | None = None
        self.sensor = HeadSensor(self.head_minus_cor, 1e-3)

    def parse(self, names: list[str], positions: list[float]
              ) -> tuple[np.ndarray | None, Refusal | None]:
        """Six extensions in actuator order from a JointState's names and positions."""
        if len(positions) != len(names) or sorted(names) != sorted(NAMES):
            return None, Refusal(RefusalKind.WRONG_JOINTS, f'expected {", ".join(NAMES)} '
                                 'with one position each')
        h = np.array([positions[names.index(n)] for n in NAMES], dtype=float)
        if not np.all(np.isfinite(h)):
            return None, Refusal(RefusalKind.NOT_FINITE)
        return h, None

    def on_command(self, stamp_ns: int, h: np.ndarray, wall: float
                   ) -> tuple[Output | None, Refusal | None]:
        stroke = self.platform.hexapod.geometry.stroke
        note = None
        if np.any(h < 0.0) or np.any(h > stroke):
            self.clipped += 1
            note = Refusal(RefusalKind.OUTSIDE_STROKE, 'clipped')
            h = np.clip(h, 0.0, stroke)
        verdict = self.clock.judge(stamp_ns, wall)
        if verdict.arrival is Arrival.REFUSED:
            self.refused += 1
            return None, Refusal(RefusalKind.STAMP_NOT_ADVANCING)
        self.clock.accept(stamp_ns, wall)
        self.returning = False
        self.target = h
        if verdict.arrival is Arrival.NEW_TIME_BASE:
            # the model goes on from its state; its clock takes the new stamps
            self._stamp_ns = stamp_ns
            note = Refusal(RefusalKind.NEW_TIME_BASE, verdict.describe(stamp_ns))
            return self._output(stamp_ns, self.platform.step(1e-3, h), 1e-3), note
        if self._stamp_ns is None:
            self._stamp_ns = stamp_ns
            return self._output(stamp_ns, self.platform.state, 0.0), note
        # After idle steps on wall time (no commands for the timeout) the model's own time
        # may have run past the new command's stamp: then take one short step.
        gap = (stamp_ns - self._stamp_ns) * 1e-9
        dt = min(gap, self.max_dt) if gap > 0 else 1e-3
        self._stamp_ns = max(stamp_ns, self._stamp_ns)
        return self._output(stamp_ns, self.platform.step(dt, h), dt), note

    def on_tick(self, wall: float) -> Output | None:
        """Watchdog: after the timeout, step on wall time towards neutral."""
        last_tick, self._last_tick_wall = self._last_tick_wall, wall
        last = self.clock.last_wall
        if last is not None and wall - last <= self.command_timeout:
            return None
        if last_tick is None:
            return None
        dt = min(max(wall - last_tick, 1e-4), self.max_dt)
        self.returning = True
        move = np.clip(self.neutral_h - self.target, -self.return_speed * dt,
                       self.return_speed * dt)
        self.target = self.target + move
        base = self._stamp_ns if self._stamp_ns is not None else int(wall * 1e9)
        self._stamp_ns = base + int(round(dt * 1e9))
        return self._output(self._stamp_ns, self.platform.step(dt, self.target), dt)

    def _output(self, stamp_ns: int, state: PlatformState, dt: float) -> Output:
        # the sensor differentiates over the steps as they come (they follow the stamps)
        if dt > 0:
            self.sensor.dt = dt
            a, w, dw = self.sensor.update(state.pose)
        else:
            self.sensor.update(state.pose)
            a, w, dw = specific_force(state.pose, np.zeros(3)), np.zeros(3), np.zeros(3)
        return Output(stamp_ns, state, a, w, dw)
