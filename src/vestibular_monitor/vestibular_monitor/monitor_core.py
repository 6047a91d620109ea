"""The monitor node's logic without ROS: perceive both streams, pair them, count
threshold crossings and false cues, and keep running fidelity metrics over a window.

Each stream has its own time base (motion_common.timebase): an earlier stamp after
``TIME_BASE_SILENCE`` of silence starts a new one (the vehicle's: a bag played again), and
so does one further back than that on the platform's stream, which only goes back when
the washout's time starts again.  Perception state is kept across it."""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from motion_common.refusal import Refusal, RefusalKind, too_large
from motion_common.timebase import Arrival, StreamClock

from .metrics import fidelity
from motion_common.vestibular import REID_NAHON, VestibularParams
from .perception import StreamingPerception
from .thresholds import FALSE_CUE_KINDS, Thresholds, above, false_cues

AXES = ('x', 'y', 'z', 'roll', 'pitch', 'yaw')
TIME_BASE_SILENCE = 0.5   # s


@dataclass
class Source:
    """One signal source (vehicle or platform): its perception state and last sample."""

    perception: StreamingPerception
    clock: StreamClock
    stamp_ns: int | None = None
    raw: np.ndarray = field(default_factory=lambda: np.zeros(6))        # a (3), α (3)
    perceived: np.ndarray = field(default_factory=lambda: np.zeros(6))  # â (3), ω̂ (3)
    samples: int = 0
    refused: int = 0

    def update(self, stamp_ns: int, a: np.ndarray, alpha: np.ndarray, wall: float
               ) -> Refusal | None:
        """One sample at wall time ``wall`` (monotonic s); None, why it was refused, or
        the note of a new time base."""
        u = np.concatenate([a, alpha]).astype(float)
        if not np.all(np.isfinite(u)):
            self.refused += 1
            return Refusal(RefusalKind.NOT_FINITE)
        beyond = too_large(u)
        if beyond is not None:
            # what the cueing refuses too; taken, 1e300 m/s² sat in the otoliths' state
            # (1e296 published 2 s later) and made the window's metrics inf and NaN
            self.refused += 1
            return beyond
        verdict = self.clock.judge(stamp_ns, wall)
        if verdict.arrival is Arrival.REFUSED:
            self.refused += 1
            return Refusal(RefusalKind.STAMP_NOT_ADVANCING)
        self.clock.accept(stamp_ns, wall)
        note = None
        if verdict.arrival is Arrival.ADVANCE:
            pa, pw = self.perception.step(verdict.dt, u[:3], u[3:])
        else:   # first sample, or a new time base: the perception goes on from its state
            pa, pw = self.perception.restart(u[:3], u[3:])
            if verdict.arrival is Arrival.NEW_TIME_BASE:
                note = Refusal(RefusalKind.NEW_TIME_BASE, verdict.describe(stamp_ns))
        self.stamp_ns, self.raw, self.samples = stamp_ns, u, self.samples + 1
        self.perceived = np.concatenate([pa, pw])
        return note


class Monitor:
    def __init__(self, params: VestibularParams = REID_NAHON,
                 thresholds: Thresholds = Thresholds(), window: float = 10.0,
                 max_pair_gap: float = 0.05) -> None:
        thresholds.validate()
        self.thresholds = thresholds
        self.vehicle = Source(StreamingPerception(params), StreamClock(TIME_BASE_SILENCE))
        self.platform = Source(StreamingPerception(params),
                               StreamClock(TIME_BASE_SILENCE, jump=TIME_BASE_SILENCE))
        self.window = window
        self._rows: deque = deque()   # (stamp_ns, vehicle raw+perceived, platform raw+perceived)
        self.crossings = {'translational_acceleration': 0, 'angular_velocity': 0,
                          'angular_acceleration': 0}
        self.false_cue_counts = {k: np.zeros(6, dtype=int) for k in FALSE_CUE_KINDS}
        self.paired = 0
        self.max_pair_gap = max_pair_gap   # s: a platform sample pairs with a vehicle
        # sample at most this much older (else the vehicle stream has stopped)

    def _thr(self) -> np.ndarray:
        t = self.thresholds
        return np.array([t.translational_acceleration] * 3 + [t.angular_velocity] * 3)

    def on_vehicle(self, stamp_ns: int, a, alpha, wall: float) -> Refusal | None:
        return self.vehicle.update(stamp_ns, np.asarray(a), np.asarray(alpha), wall)

    def on_platform(self, stamp_ns: int, a, alpha, wall: float) -> Refusal | None:
        """A platform sample; paired with the latest vehicle sample (zero-order hold)."""
        reason = self.platform.update(stamp_ns, np.asarray(a), np.asarray(alpha), wall)
        if (reason is not None and reason.kind is not RefusalKind.NEW_TIME_BASE) \
                or self.vehicle.stamp_ns is None:
            return reason
        if abs(stamp_ns - self.vehicle.stamp_ns) > self.max_pair_gap * 1e9:
            return reason                    # perceived, but nothing current to compare
        p, v = self.platform, self.vehicle
        thr = self._thr()
        t = self.thresholds
        if np.any(above(p.perceived[:3], t.translational_acceleration)):
            self.crossings['translational_acceleration'] += 1
        if np.any(above(p.perceived[3:], t.angular_velocity)):
            self.crossings['angular_velocity'] += 1
        if np.any(above(p.raw[3:], t.angular_acceleration)):
            self.crossings['angular_acceleration'] += 1
        for kind, mask in false_cues(v.perceived, p.perceived, thr).items():
            self.false_cue_counts[kind] += mask
        self.paired += 1
        self._rows.append((stamp_ns, np.concatenate([v.raw, v.perceived]),
                           np.concatenate([p.raw, p.perceived])))
        while self._rows and (stamp_ns - self._rows[0][0] > self.window * 1e9
                              or stamp_ns < self._rows[0][0]):
            self._rows.popleft()     # older than the window, or of an earlier time base
        return reason

    def metrics(self) -> dict[str, dict[str, float]]:
        """Per axis, for raw (a vs a_out, and α) and perceived signals, over the window."""
        if len(self._rows) < 10:
            return {}
        stamps = np.array([r[0] for r in self._rows], dtype=float) * 1e-9
        dt = float(np.median(np.diff(stamps)))
        veh = np.array([r[1] for r in self._rows])
        pla = np.array([r[2] for r in self._rows])
        out: dict[str, dict[str, float]] = {}
        for j, kind in ((0, 'raw'), (6, 'perceived')):
            for i, axis in enumerate(AXES):
                f = fidelity(veh[:, j + i], pla[:, j + i], dt, max_delay=0.5)
                out[f'{kind}.{axis}'] = {'rms_error': f.rms_error,
                                         'correlation': f.correlation, 'delay': f.delay}
        return out
