"""Reading and writing scenario bags (rosbag2; ROS 1 bags are read too) with rosbags.

Accepted input topics (one is picked by ``--topic`` or found by type):
- geometry_msgs/msg/AccelStamped: a and α as they are (the topic contract);
- sensor_msgs/msg/Imu: a = linear_acceleration − Rᵀ(0, 0, g), with R the orientation when
  it is given (orientation_covariance[0] ≠ −1), else a level cab is assumed (only g is
  removed from z); α = d(angular_velocity)/dt;
- nav_msgs/msg/Odometry: a = d(v_body)/dt + ω × v_body (the body-frame velocity's
  derivative plus the transport term), α = d(ω)/dt, with v_body = twist.twist.linear.
Derivatives are central differences on the stamps.  Stamps are header stamps.  With a
head offset, Imu and Odometry input is moved to the driver's head (a + α × r + ω × (ω × r)).
The conversions are motion_common.vehicle's, which the live vehicle_input node uses too.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from motion_common.constants import G  # noqa: F401  (re-exported for the tests)
from motion_common.ros.messages import NS_PER_S, accel_of, quaternion_of, stamp_ns, xyz
from motion_common.vehicle import (accel_from_imu, accel_from_odometry, at_head,
                                   forward_speed_at, series_rate)

from .errors import BagError  # readers raise it; re-exported

ACCEL = 'geometry_msgs/msg/AccelStamped'
IMU = 'sensor_msgs/msg/Imu'
ODOM = 'nav_msgs/msg/Odometry'
SUPPORTED = (ACCEL, IMU, ODOM)
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def write_accel_bag(path: str | Path, t: np.ndarray, u: np.ndarray,
                    topic: str = '/vehicle/accel', t0_ns: int = 1_700_000_000_000_000_000,
                    storage: StoragePlugin = StoragePlugin.SQLITE3) -> None:
    """Write (t, u) as AccelStamped messages; the bag folder must not exist yet.  The
    shipped bags are sqlite3 (readable by any rosbag2); ``storage`` MCAP also works."""
    path = Path(path)
    if path.exists():
        raise BagError(f'{path} exists already: not overwriting it')
    accel_t = TYPESTORE.types[ACCEL]
    header_t = TYPESTORE.types['std_msgs/msg/Header']
    time_t = TYPESTORE.types['builtin_interfaces/msg/Time']
    vec_t = TYPESTORE.types['geometry_msgs/msg/Vector3']
    accel_msg_t = TYPESTORE.types['geometry_msgs/msg/Accel']
    with Writer(path, version=8, storage_plugin=storage) as writer:
        conn = writer.add_connection(topic, ACCEL, typestore=TYPESTORE)
        for tk, uk in zip(t, u):
            ns = t0_ns + int(round(tk * 1e9))
            sec, nsec = divmod(ns, NS_PER_S)
            msg = accel_t(header=header_t(stamp=time_t(sec=sec, nanosec=nsec), frame_id='cab'),
                          accel=accel_msg_t(linear=vec_t(*map(float, uk[:3])),
                                            angular=vec_t(*map(float, uk[3:]))))
            writer.write(conn, ns, TYPESTORE.serialize_cdr(msg, ACCEL))


def read_scenario(path: str | Path, topic: str | None = None,
                  head_offset: np.ndarray = np.zeros(3)
                  ) -> tuple[np.ndarray, np.ndarray, str]:
    """(t (T,) s from the first stamp, u (T, 6), source description) of one bag.

    head_offset (3,) m: from an Imu's or an Odometry's frame to the driver's head (body
    frame); an AccelStamped is at the head already (the topic contract)."""
    t, u, _, what = read_driven(path, topic, head_offset)
    return t, u, what


def read_driven(path: str | Path, topic: str | None = None,
                head_offset: np.ndarray = np.zeros(3)
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, str]:
    """As read_scenario, with the forward speed at the head (T,) m/s where the bag
    records it (an Odometry's v + ω × r, as vehicle_input computes it live), else None."""
    path = Path(path)
    if not path.exists():
        raise BagError(f'{path}: no such bag')
    try:
        with AnyReader([path], default_typestore=TYPESTORE) as reader:
            conns = [c for c in reader.connections if topic is None or c.topic == topic]
            if topic is not None and not conns:
                raise BagError(f'{path}: no topic {topic} (has: '
                               + ', '.join(sorted({c.topic for c in reader.connections}))
                               + ')')
            if topic is not None and conns[0].msgtype not in SUPPORTED:
                raise BagError(f'{path}: {topic} is {conns[0].msgtype}, not one of '
                               + ', '.join(SUPPORTED))
            usable = [c for c in conns if c.msgtype in SUPPORTED]
            if not usable:
                raise BagError(f'{path}: no topic of type ' + ', '.join(SUPPORTED)
                               + ' (has: ' + ', '.join(sorted(
                                   f'{c.topic} [{c.msgtype}]' for c in reader.connections))
                               + ')')
            usable.sort(key=lambda c: (SUPPORTED.index(c.msgtype), c.topic != '/vehicle/accel'))
            conn = usable[0]
            rows, stamps = [], []
            for c, _, raw in reader.messages(connections=[conn]):
                msg = reader.deserialize(raw, c.msgtype)
                stamps.append(stamp_ns(msg))
                rows.append(msg)
    except BagError:
        raise
    except Exception as exc:  # rosbags raises several types for unreadable bags
        raise BagError(f'{path}: cannot read the bag ({type(exc).__name__}: {exc})') from exc
    if len(rows) < 3:
        raise BagError(f'{path}: {conn.topic} has {len(rows)} messages; need at least 3')
    stamps_a = np.array(stamps, dtype=np.int64)
    order = np.argsort(stamps_a, kind='stable')
    stamps_a = stamps_a[order]
    rows = [rows[i] for i in order]
    keep = np.concatenate([[True], np.diff(stamps_a) > 0])
    stamps_a = stamps_a[keep]
    rows = [r for r, k in zip(rows, keep) if k]
    t = (stamps_a - stamps_a[0]) * 1e-9
    offset = np.asarray(head_offset, dtype=float)
    u = _to_accel(conn.msgtype, rows, t, offset)
    speed = _forward_speed(rows, offset) if conn.msgtype == ODOM else None
    finite = np.all(np.isfinite(u), axis=1) & (True if speed is None else np.isfinite(speed))
    if not finite.all():
        bad = int(np.sum(~finite))
        raise BagError(f'{path}: {conn.topic} has {bad} samples with NaN or infinity')
    return t, u, speed, f'{path.name}:{conn.topic} [{conn.msgtype}]'


def _forward_speed(rows: list, head_offset: np.ndarray) -> np.ndarray:
    """(T,) m/s the forward speed at the head from Odometry messages: (v + ω × r)_x."""
    return forward_speed_at(np.array([xyz(m.twist.twist.linear) for m in rows]),
                            np.array([xyz(m.twist.twist.angular) for m in rows]), head_offset)


def _to_accel(msgtype: str, rows: list, t: np.ndarray, head_offset: np.ndarray
              ) -> np.ndarray:
    """(T, 6) input at the driver's head from the messages (motion_common.vehicle)."""
    if msgtype == ACCEL:
        return np.array([accel_of(m) for m in rows])
    if msgtype == IMU:
        f = np.array([xyz(m.linear_acceleration) for m in rows])
        w = np.array([xyz(m.angular_velocity) for m in rows])
        known = np.array([m.orientation_covariance[0] != -1.0 for m in rows])
        a = accel_from_imu(f, None)              # where no orientation is given: level
        if known.any():
            q = np.array([quaternion_of(m.orientation) for m in rows])
            a[known] = accel_from_imu(f[known], q[known])
    else:
        v = np.array([xyz(m.twist.twist.linear) for m in rows])
        w = np.array([xyz(m.twist.twist.angular) for m in rows])
        a = accel_from_odometry(v, w, series_rate(t, v))
    alpha = series_rate(t, w)
    return np.concatenate([at_head(a, w, alpha, head_offset), alpha], axis=1)


def uniform(t: np.ndarray, u: np.ndarray, dt: float | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """The series (u (T, n), any n columns) on a uniform grid (the median step, rounded to
    1 µs), by linear interpolation; unchanged when already uniform."""
    steps = np.diff(t)
    if dt is None:
        dt = round(float(np.median(steps)) * 1e6) / 1e6
    if np.allclose(steps, dt, rtol=0, atol=1e-7):
        return np.arange(t.size) * dt, u
    grid = np.arange(int(np.floor(t[-1] / dt)) + 1) * dt
    return grid, np.stack([np.interp(grid, t, u[:, i]) for i in range(u.shape[1])], axis=1)
