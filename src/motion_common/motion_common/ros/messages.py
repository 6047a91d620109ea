"""Stamps, vectors and arrays of ROS 2 messages to and from numpy, duck-typed.

The functions touch only the fields of the standard messages (``header.stamp.sec``,
``.nanosec``, ``x``/``y``/``z``/``w``), so they work on rclpy messages and on the
rosbags classes alike, and import neither: the offline cores can use them.
"""
from __future__ import annotations

import array

import numpy as np

from ..frames import quaternion_from_rpy, rpy_from_quaternion

NS_PER_S = 1_000_000_000


def stamp_ns(msg) -> int:
    """The header stamp of ``msg`` (anything with ``header.stamp``) in integer ns."""
    s = msg.header.stamp
    return s.sec * NS_PER_S + s.nanosec


def set_stamp(header, ns: int) -> None:
    """Write integer nanoseconds into ``header.stamp``."""
    header.stamp.sec, header.stamp.nanosec = divmod(int(ns), NS_PER_S)


def xyz(v) -> np.ndarray:
    """A geometry_msgs Vector3 or Point as an array (3,)."""
    return np.array([v.x, v.y, v.z])


def set_xyz(v, values) -> None:
    """Write three numbers into a Vector3 or Point."""
    v.x, v.y, v.z = (float(c) for c in values)


def accel_of(msg) -> np.ndarray:
    """(a_x, a_y, a_z, α_x, α_y, α_z) of an AccelStamped."""
    a, w = msg.accel.linear, msg.accel.angular
    return np.array([a.x, a.y, a.z, w.x, w.y, w.z])


def set_accel(msg, u) -> None:
    """Write (a (3), α (3)) into an AccelStamped."""
    set_xyz(msg.accel.linear, u[:3])
    set_xyz(msg.accel.angular, u[3:])


def quaternion_of(q) -> np.ndarray:
    """A geometry_msgs Quaternion as (x, y, z, w)."""
    return np.array([q.x, q.y, q.z, q.w])


def pose_of(msg) -> np.ndarray:
    """(x, y, z, roll, pitch, yaw) of a PoseStamped."""
    p = msg.pose
    return np.concatenate([xyz(p.position), rpy_from_quaternion(quaternion_of(p.orientation))])


def set_pose(msg, position, rpy) -> None:
    """Write a position (3,) m and an attitude (3,) rad into a PoseStamped."""
    set_xyz(msg.pose.position, position)
    q = msg.pose.orientation
    q.x, q.y, q.z, q.w = (float(v) for v in quaternion_from_rpy(rpy))


def doubles(values: np.ndarray) -> array.array:
    """``values`` as ``array.array('d')`` (one memory copy).

    A float64 sequence field of a generated message stores an ``array.array('d')`` as it
    is; a list or a numpy array is copied value by value in Python.
    """
    out = array.array('d')
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return out


def forecast_of(msg) -> tuple[int, np.ndarray, np.ndarray]:
    """(stamp ns, times s after it (T,), accelerations (T, 6)) of a forecast of the
    vehicle's acceleration as a trajectory_msgs/MultiDOFJointTrajectory: one joint (the
    cab), each point's ``time_from_start`` and ``accelerations[0]`` (linear: a at the
    driver's head, gravity excluded, m/s²; angular: α, rad/s², cab frame, as
    /vehicle/accel).  Why this message: a standard one that carries accelerations at
    future times.  Raises ValueError for a point without an acceleration."""
    times, accel = [], []
    for k, p in enumerate(msg.points):
        if len(p.accelerations) < 1:
            raise ValueError(f'point {k} has no acceleration')
        a, w = p.accelerations[0].linear, p.accelerations[0].angular
        d = p.time_from_start
        times.append(d.sec + d.nanosec * 1e-9)
        accel.append((a.x, a.y, a.z, w.x, w.y, w.z))
    return stamp_ns(msg), np.array(times, float), np.array(accel, float).reshape(-1, 6)


def forecast_message(stamp: int, times: np.ndarray, u: np.ndarray):
    """The trajectory_msgs/MultiDOFJointTrajectory forecast_of reads: u (T, 6) (a m/s² at
    the head, gravity excluded; α rad/s²; cab frame; NaN on an axis not forecast) at
    ``times`` s after the stamp (ns), one joint: the cab."""
    from builtin_interfaces.msg import Duration       # message types only where built
    from geometry_msgs.msg import Twist
    from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
    msg = MultiDOFJointTrajectory()
    set_stamp(msg.header, stamp)
    msg.header.frame_id = 'cab'
    msg.joint_names = ['cab']
    for tk, uk in zip(times, u):
        acc = Twist()
        set_xyz(acc.linear, uk[:3])
        set_xyz(acc.angular, uk[3:])
        sec, nsec = divmod(int(round(tk * 1e9)), 1_000_000_000)
        msg.points.append(MultiDOFJointTrajectoryPoint(
            accelerations=[acc], time_from_start=Duration(sec=sec, nanosec=nsec)))
    return msg


def diagnostic_value(msg, status: str, key: str) -> str | None:
    """The value under ``key`` of the status named ``status`` in a
    diagnostic_msgs/DiagnosticArray, or None where it has none."""
    for st in msg.status:
        if st.name == status:
            for kv in st.values:
                if kv.key == key:
                    return kv.value
    return None
