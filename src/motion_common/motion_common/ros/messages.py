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
