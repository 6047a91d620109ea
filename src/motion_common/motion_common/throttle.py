"""Once a period per kind: which of a node's warnings to say now.

rclpy's ``throttle_duration_sec`` throttles per call site, so one frequent fault said
from a line hides every other fault said from that line within the period (an Imu
without orientation, then a sample of 1e300 m/s²: the second went unsaid).  A node
keeps one of these and asks it per kind of refusal instead.
"""
from __future__ import annotations

from collections.abc import Hashable


class OncePer:
    """``due(kind, now)``: True at most once per ``period`` (s) for each ``kind``, ``now``
    a monotonic clock's seconds (passed in, so that the logic is testable without one)."""

    def __init__(self, period: float = 1.0) -> None:
        self.period = period
        self._said: dict[Hashable, float] = {}

    def due(self, kind: Hashable, now: float) -> bool:
        if now - self._said.get(kind, -float('inf')) < self.period:
            return False
        self._said[kind] = now
        return True
