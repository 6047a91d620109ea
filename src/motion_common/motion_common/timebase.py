"""The time base of one stamped input stream: when an earlier stamp is a fault, and when
it is a new beginning.

A stream's header stamps drive a node's dt, so within a running stream a stamp that does
not advance (repeated, reordered, from the past) is refused.  But a stamp earlier than
the last one is also what a user sees whenever time starts again: a bag played a second
time or in a loop, a simulator restarting its scenario, a node restarted upstream.  Then
refusing every sample leaves the platform standing still.  The rule here: an earlier (or
equal) stamp starts a **new time base** when the stream has been silent for at least
``silence`` s of wall time (no valid sample: the stream ended and began again), or when
it lies more than ``jump`` s behind the last stamp (a jump no reordering in a running
stream makes; only for streams whose publisher already refuses glitches, such as the
washout's commands: ``jump=None`` switches it off).  The node keeps its state, so what it
commands stays continuous; only its clock is re-anchored.
"""
from __future__ import annotations

import enum
from dataclasses import dataclass


class Arrival(enum.Enum):
    FIRST = 'first'                 # the first sample of the stream
    ADVANCE = 'advance'             # a later stamp: dt is its distance to the last
    NEW_TIME_BASE = 'new time base'  # an earlier stamp after silence or a long jump back
    REFUSED = 'refused'             # an earlier or equal stamp inside a running stream


@dataclass(frozen=True)
class Verdict:
    arrival: Arrival
    dt: float = 0.0                 # s since the last stamp (ADVANCE only)
    previous_ns: int | None = None  # the last stamp before this one

    def describe(self, stamp_ns: int) -> str:
        """The log line of a new time base: both stamps."""
        return (f'new time base: stamp {stamp_ns * 1e-9:.6f} s after '
                f'{(self.previous_ns or 0) * 1e-9:.6f} s')


class StreamClock:
    """Judges each stamp of one stream; ``accept`` only what the node then takes."""

    def __init__(self, silence: float, jump: float | None = None) -> None:
        if not silence > 0.0 or (jump is not None and not jump > 0.0):
            raise ValueError('silence and jump must be positive times (s)')
        self.silence = float(silence)
        self.jump = jump
        self.last_ns: int | None = None
        self.last_wall: float | None = None

    def judge(self, stamp_ns: int, wall: float) -> Verdict:
        """What ``stamp_ns`` arriving at ``wall`` (monotonic s) would be; changes nothing."""
        if self.last_ns is None:
            return Verdict(Arrival.FIRST)
        if stamp_ns > self.last_ns:
            return Verdict(Arrival.ADVANCE, (stamp_ns - self.last_ns) * 1e-9, self.last_ns)
        silent = self.last_wall is not None and wall - self.last_wall >= self.silence
        jumped = self.jump is not None and (self.last_ns - stamp_ns) * 1e-9 > self.jump
        arrival = Arrival.NEW_TIME_BASE if silent or jumped else Arrival.REFUSED
        return Verdict(arrival, 0.0, self.last_ns)

    def accept(self, stamp_ns: int, wall: float) -> None:
        """The node took the sample: its stamp is the stream's latest."""
        self.last_ns = int(stamp_ns)
        self.last_wall = wall

    def reset(self) -> None:
        self.last_ns = None
        self.last_wall = None
