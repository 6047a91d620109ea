"""The inverse_kinematics node's logic without ROS: pose command → safe actuator command.

Every pose goes through the limiter, so an extension outside stroke (minus the margin) or
a joint beyond its angle limit never leaves; a pose with NaN, infinity or a zero
quaternion is refused and the last safe command is held.  Counts what it did, for
/diagnostics.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motion_common.frames import rpy_from_quaternion
from motion_common.refusal import Refusal, RefusalKind

from .kinematics import Hexapod


@dataclass
class ActuatorCommand:
    stamp_ns: int
    extension: np.ndarray        # (6,) m
    velocity: np.ndarray | None  # (6,) m/s, from consecutive commands; None if unknown
    scale: float                 # 1 = as commanded, < 1 = moved towards neutral
    pose: np.ndarray             # (6,) the pose actually commanded


class ActuatorCommander:
    def __init__(self, hexapod: Hexapod, max_velocity_dt: float = 0.1) -> None:
        self.hexapod = hexapod
        self.max_velocity_dt = max_velocity_dt
        self.last: ActuatorCommand | None = None
        self.commands = 0
        self.limited = 0
        self.refused = 0
        self.last_scale = 1.0
        self.largest_extension = 0.0
        self.smallest_extension = float(hexapod.geometry.stroke.max())

    def on_pose(self, stamp_ns: int, position: np.ndarray, quaternion: np.ndarray
                ) -> tuple[ActuatorCommand | None, Refusal | None]:
        """A pose command (position (3,) m, quaternion (x, y, z, w)) → (command, why it
        was refused or limited)."""
        position = np.asarray(position, dtype=float)
        quaternion = np.asarray(quaternion, dtype=float)
        if not (np.all(np.isfinite(position)) and np.all(np.isfinite(quaternion))):
            self.refused += 1
            return None, Refusal(RefusalKind.NOT_FINITE)
        norm = float(np.linalg.norm(quaternion))
        if norm < 1e-6:
            self.refused += 1
            return None, Refusal(RefusalKind.ZERO_QUATERNION)
        pose = np.concatenate([position, rpy_from_quaternion(quaternion / norm)])
        safe, scale = self.hexapod.limit(pose)
        h = self.hexapod.extensions(safe)
        velocity = None
        if self.last is not None and stamp_ns > self.last.stamp_ns:
            dt = (stamp_ns - self.last.stamp_ns) * 1e-9
            if dt <= self.max_velocity_dt:
                velocity = (h - self.last.extension) / dt
        cmd = ActuatorCommand(stamp_ns, h, velocity, float(scale), safe)
        self.last = cmd
        self.commands += 1
        self.last_scale = float(scale)
        if scale < 1.0:
            self.limited += 1
        self.largest_extension = max(self.largest_extension, float(h.max()))
        self.smallest_extension = min(self.smallest_extension, float(h.min()))
        reason = None if scale >= 1.0 else Refusal(RefusalKind.OUTSIDE_WORKSPACE,
                                                   f'scaled to {scale:.3f}')
        return cmd, reason
