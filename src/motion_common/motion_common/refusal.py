"""Why a node did not take an input sample as it came: a kind to count and throttle by,
and a sentence for the log.

Every core returns a :class:`Refusal` (or None) beside its result instead of a string, so
that a node warns once a second per *kind* and /diagnostics can count kinds, without
parsing text.  (In the manner of rosbags' error classes: one type, the kind as data.)
"""
from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from .constants import ABSURD_ACCELERATION, ABSURD_ANGULAR_ACCELERATION


class RefusalKind(enum.Enum):
    """What was wrong with a sample; the value is the log's wording."""

    WRONG_SHAPE = 'wrong number of components'
    NOT_FINITE = 'NaN or infinity'
    TOO_LARGE = 'absurdly large'
    STAMP_NOT_ADVANCING = 'stamp does not advance (went backwards or repeated)'
    INPUT_GAP = 'gap between stamps: cueing goes on from the current pose'
    NEW_TIME_BASE = 'new time base'     # not refused: an earlier stamp after silence
    ZERO_QUATERNION = 'zero quaternion'
    NOT_UNIT_QUATERNION = 'not a unit quaternion'
    OUTSIDE_WORKSPACE = 'outside the workspace'
    WRONG_JOINTS = 'wrong joint names'
    OUTSIDE_STROKE = 'outside the stroke'


@dataclass(frozen=True)
class Refusal:
    kind: RefusalKind
    detail: str = ''       # the figures of this case, e.g. 'linear acceleration 1e6 m/s^2'

    def __str__(self) -> str:
        return f'{self.kind.value}: {self.detail}' if self.detail else self.kind.value


def too_large(u: np.ndarray, most: float = ABSURD_ACCELERATION,
              most_angular: float = ABSURD_ANGULAR_ACCELERATION) -> Refusal | None:
    """A TOO_LARGE refusal if the acceleration ``u`` (..., 6: a (m/s²), α (rad/s²); one
    sample or a series, judged whole) exceeds ``most`` or ``most_angular`` anywhere (NaN
    counts as exceeding), else None.  The one bound of the topic contract's
    /vehicle/accel, which the cueing, vehicle_input and the monitor each apply."""
    u = np.asarray(u, dtype=float)
    for part, bound, what, unit in ((u[..., :3], most, 'linear', 'm/s^2'),
                                    (u[..., 3:], most_angular, 'angular', 'rad/s^2')):
        largest = float(np.max(np.abs(part)))
        if not largest <= bound:
            return Refusal(RefusalKind.TOO_LARGE, f'{what} acceleration {largest:.3g} {unit} '
                           f'exceeds {bound:g} {unit}')
    return None
