"""What vehicle_input refuses of a sensor's sample, before the sample reaches any state, and
of the acceleration a sample gives, before it is sent.

Why before any state.  These are failures that were measured (2026-12-25):
- one odometry sample of 1e300 m/s (a bridge's uninitialised field, a unit mix-up) sat in
  the velocity's tracker for seconds: /vehicle/accel still carried 1e261 m/s² 3 s later;
- differenced, the same sample overflowed to infinity on /vehicle/accel;
- an Imu whose orientation is all zeros gave NaN. That is a driver that gives no
  orientation but leaves orientation_covariance[0] at 0 rather than -1, the value
  sensor_msgs/Imu's definition asks for in that case.
The bounds lie beyond what any vehicle's sensor reads, so no real sample is refused.

Why the acceleration too.  Within those bounds, a jump in the vehicle's state can still
give a rate no vehicle has. Examples: a scenario restarted, or the truck placed elsewhere,
without a new time base; or two samples 1 ns apart. The cueing refuses such a rate anyway
(its max_input_accel, 50 m/s² by default). So the sample is not sent, and
the rates start again from it, as at a new time base; a tracked rate would otherwise carry
the jump for its settling time.  SI units; the vehicle frame of REP 103.
"""
from __future__ import annotations

import numpy as np

from motion_common.constants import ABSURD_ACCELERATION, ABSURD_ANGULAR_ACCELERATION, G
from motion_common.refusal import Refusal, RefusalKind, too_large

MAX_SPEED = 150.0               # m/s (540 km/h): beyond any road vehicle's
# the largest full-scale ranges of MEMS inertial sensors (e.g. the MPU-6050's ±2000 °/s
# and ±16 g, InvenSense PS-MPU-6000A)
MAX_ANGULAR_VELOCITY = 35.0     # rad/s (2005 °/s)
MAX_SPECIFIC_FORCE = 16.0 * G   # m/s²
UNIT_TOLERANCE = 0.1            # an orientation's quaternion: its norm within 1 ± this


def is_unit_quaternion(q: np.ndarray) -> bool:
    """True when ``q`` (4,) is finite with a norm within 1 ± UNIT_TOLERANCE (an
    orientation, to be normalised), False for a zero or absurd one."""
    return abs(_norm(q) - 1.0) <= UNIT_TOLERANCE


def _norm(q: np.ndarray) -> float:
    """|q|, inf where it is not finite, without overflowing (1e300's square would)."""
    q = np.asarray(q, dtype=float)
    largest = float(np.max(np.abs(q)))
    if not np.isfinite(largest) or largest == 0.0:
        return largest
    return largest * float(np.linalg.norm(q / largest))


def check_sample(source: str, f_or_v: np.ndarray, w: np.ndarray,
                 q: np.ndarray | None) -> Refusal | None:
    """None if the sensor's sample is usable, else why it is refused: ``f_or_v`` the
    Imu's specific force (m/s²) or the Odometry's velocity (m/s), ``w`` ω (rad/s), ``q``
    the Imu's orientation (x, y, z, w) or None where it gives none."""
    if not (np.all(np.isfinite(f_or_v)) and np.all(np.isfinite(w))
            and (q is None or np.all(np.isfinite(q)))):
        return Refusal(RefusalKind.NOT_FINITE)
    bound, what, unit = ((MAX_SPECIFIC_FORCE, 'specific force', 'm/s^2') if source == 'imu'
                         else (MAX_SPEED, 'velocity', 'm/s'))
    largest = float(np.max(np.abs(f_or_v)))
    if largest > bound:
        return Refusal(RefusalKind.TOO_LARGE, f'{what} {largest:.3g} {unit}, beyond any '
                       f'vehicle sensor\'s {bound:.3g}')
    largest = float(np.max(np.abs(w)))
    if largest > MAX_ANGULAR_VELOCITY:
        return Refusal(RefusalKind.TOO_LARGE, f'angular velocity {largest:.3g} rad/s, '
                       f'beyond any gyro\'s {MAX_ANGULAR_VELOCITY:.3g}')
    if q is not None and not is_unit_quaternion(q):
        return Refusal(RefusalKind.NOT_UNIT_QUATERNION, f'orientation of norm '
                       f'{_norm(q):.3g}; an Imu that gives none sets '
                       'orientation_covariance[0] to -1')
    return None


def check_converted(u: np.ndarray, most: float = ABSURD_ACCELERATION,
                    most_angular: float = ABSURD_ANGULAR_ACCELERATION) -> Refusal | None:
    """None if the acceleration ``u`` (6,) a sample gives (m/s² at the head, α rad/s²) is
    within what the cueing takes (``most`` m/s², ``most_angular`` rad/s²), else why it
    is not sent: a jump in the vehicle's state."""
    beyond = too_large(u, most, most_angular)
    if beyond is None:
        return None
    return Refusal(RefusalKind.TOO_LARGE, f'{beyond.detail}, the cueing\'s bound: a jump in '
                   'the vehicle\'s state (a reset, a teleport, stamps too close); its rates '
                   'start again from this sample')
