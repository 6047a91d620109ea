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

An Odometry whose velocity carries noise (its RMS on v_x, v_y estimated as vehicle_input
estimates it live, over its 2 s window, above odometry_rate.NOISE_ON anywhere in the bag):
x and y are what vehicle_input sends, the velocity tracked causally (odometry_rate), and
the vehicle's acceleration the criteria compare with is the velocity's smoothed rate
(odometry_smoothing: no lag, little noise), rather than central differences of the noise.
Likewise an Imu or Odometry whose angular velocity carries a gyro's noise (estimated as
vehicle_input estimates it, angular_rate.py): α is what vehicle_input sends, ω tracked
causally, and the vehicle's the smoothed rate of ω, at the head's lever arm as well.
"""
from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from motion_common.constants import ABSURD_ACCELERATION, ABSURD_ANGULAR_ACCELERATION
from motion_common.constants import G  # noqa: F401  (re-exported for the tests)
from motion_common.ros.messages import NS_PER_S, accel_of, quaternion_of, stamp_ns, xyz
from motion_common.vehicle import (accel_from_imu, accel_from_odometry, at_head,
                                   forward_speed_at, series_rate)

from motion_cueing.angular_rate import AngularRate
from motion_cueing.odometry_rate import VelocityRate
from motion_cueing.sensor_checks import check_sample

from .errors import BagError  # readers raise it; re-exported
from .odometry_smoothing import gyro_rate, vehicle_rate

ACCEL = 'geometry_msgs/msg/AccelStamped'
IMU = 'sensor_msgs/msg/Imu'
ODOM = 'nav_msgs/msg/Odometry'
SUPPORTED = (ACCEL, IMU, ODOM)
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


class Driven(NamedTuple):
    """One bag's series: ``t`` (T,) s from the first stamp; ``u`` (T, 6) the input as the
    graph is sent it; ``speed`` (T,) m/s the forward speed at the head where the bag records
    it (Odometry), else None; ``vehicle`` (T, 6) the vehicle's acceleration where it
    differs from ``u`` (a noisy Odometry: the smoothed one), else None, and
    ``vehicle_std`` (T, 6) m/s² its standard deviation (the smoother's; 0 on the axes
    taken as they are); ``velocity_noise`` m/s the RMS estimated on a noisy Odometry's
    velocity, else None; ``what`` the source; ``angular_noise`` rad/s the RMS estimated on
    a noisy gyro's ω (Imu or Odometry), else None."""
    t: np.ndarray
    u: np.ndarray
    speed: np.ndarray | None
    vehicle: np.ndarray | None
    vehicle_std: np.ndarray | None
    velocity_noise: float | None
    what: str
    angular_noise: float | None = None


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
    driven = read_driven(path, topic, head_offset)
    return driven.t, driven.u, driven.what


def read_driven(path: str | Path, topic: str | None = None,
                head_offset: np.ndarray = np.zeros(3)) -> Driven:
    """As read_scenario, with the forward speed at the head where the bag records it (an
    Odometry's v + ω × r, as vehicle_input computes it live) and, for a noisy Odometry,
    the vehicle's acceleration apart from what is sent (Driven)."""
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
    if conn.msgtype == ACCEL and np.any(offset):
        raise BagError(f'{path}: {conn.topic} is an AccelStamped, at the driver\'s head '
                       'already (the topic contract): a head offset is for an Imu or an '
                       'Odometry')
    _sensible(path, conn.topic, conn.msgtype, rows, t)
    if conn.msgtype == ODOM:
        u, vehicle, std, noise, w_noise = _odometry(rows, t, offset)
        speed = _forward_speed(rows, offset)
    else:
        u, vehicle, w_noise = _to_accel(conn.msgtype, rows, t, offset)
        speed = noise = None
        std = None if vehicle is None else np.zeros_like(u)
    _finite(path, conn.topic, u)
    _within(path, conn.topic, t, u)
    what = f'{path.name}:{conn.topic} [{conn.msgtype}]'
    return Driven(t, u, speed, vehicle, std, noise, what, w_noise)


def _finite(path: Path, topic: str, x: np.ndarray) -> None:
    """The one-line refusal of samples (rows of ``x``) with NaN or infinity."""
    bad = int(np.sum(~np.all(np.isfinite(x), axis=1)))
    if bad:
        raise BagError(f'{path}: {topic} has {bad} samples with NaN or infinity')


def _within(path: Path, topic: str, t: np.ndarray, u: np.ndarray) -> None:
    """The one-line refusal of samples (rows of ``u`` (T, 6) at ``t``) beyond what the
    cueing takes (the topic contract's bound, which washout and mpc_cueing refuse live):
    evaluated, one sample of 1e300 m/s² made J_driver and the RMS errors infinite."""
    linear, angular = np.abs(u[:, :3]).max(axis=1), np.abs(u[:, 3:]).max(axis=1)
    over = np.flatnonzero((linear > ABSURD_ACCELERATION)
                          | (angular > ABSURD_ANGULAR_ACCELERATION))
    if over.size:
        k = over[0]
        raise BagError(f'{path}: {topic} has {over.size} samples beyond what the cueing '
                       f'takes ({ABSURD_ACCELERATION:g} m/s^2, {ABSURD_ANGULAR_ACCELERATION:g} '
                       f'rad/s^2: a jump in the vehicle\'s state, or another unit), the first '
                       f'at {t[k]:.3f} s: {linear[k]:.3g} m/s^2, {angular[k]:.3g} rad/s^2')


def _sensible(path: Path, topic: str, msgtype: str, rows: list, t: np.ndarray) -> None:
    """The one-line refusal of an Imu's or Odometry's samples that no vehicle's sensor
    sends (NaN, an orientation that is not a unit quaternion, a speed, ω or specific force
    beyond any sensor's: sensor_checks.py, as vehicle_input refuses them live), naming
    how many and the first.  Converted, they gave NaN or infinity, and the refusal said
    only that."""
    if msgtype == ACCEL:
        return
    odometry = msgtype == ODOM
    source = 'odometry' if odometry else 'imu'
    why = [check_sample(source, xyz(m.twist.twist.linear), xyz(m.twist.twist.angular), None)
           if odometry else
           check_sample(source, xyz(m.linear_acceleration), xyz(m.angular_velocity),
                        None if m.orientation_covariance[0] == -1.0
                        else quaternion_of(m.orientation)) for m in rows]
    bad = [k for k, w in enumerate(why) if w is not None]
    if bad:
        raise BagError(f'{path}: {topic} has {len(bad)} samples no vehicle sensor sends, the '
                       f'first at {t[bad[0]]:.3f} s: {why[bad[0]]}')


def _forward_speed(rows: list, head_offset: np.ndarray) -> np.ndarray:
    """(T,) m/s the forward speed at the head from Odometry messages: (v + ω × r)_x."""
    return forward_speed_at(np.array([xyz(m.twist.twist.linear) for m in rows]),
                            np.array([xyz(m.twist.twist.angular) for m in rows]), head_offset)


def _alpha(t: np.ndarray, w: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray | None, float | None]:
    """(α (T, 3) as sent, the vehicle's α where it differs or None, the gyro's noise rad/s
    or None) of an angular velocity ``w`` (T, 3): a clean one's central differences; a
    noisy one (vehicle_input's live estimate above NOISE_ON at some sample) as
    vehicle_input tracks it, and the vehicle's its smoothed rate."""
    live, sent, tracked = AngularRate(), np.empty_like(w), False
    for k in range(t.size):
        sent[k] = live(float(t[k]), w[k])
        tracked = tracked or live.noise > 0.0
    if not tracked:
        return series_rate(t, w), None, None
    smoothed, noise = gyro_rate(t, w)
    return sent, smoothed.rate, noise


def _odometry(rows: list, t: np.ndarray, head_offset: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None, float | None,
                         float | None]:
    """(u (T, 6) as sent, the vehicle's (T, 6) and its std or None, the velocity noise
    m/s or None, the gyro's rad/s or None) of Odometry messages: a clean velocity by
    central differences; a noisy one (vehicle_input's live estimate above NOISE_ON at
    some sample) with x and y as vehicle_input tracks them, and the vehicle's
    acceleration from the smoothed rate; α likewise (_alpha)."""
    v = np.array([xyz(m.twist.twist.linear) for m in rows])
    w = np.array([xyz(m.twist.twist.angular) for m in rows])
    alpha, alpha_vehicle, w_noise = _alpha(t, w)

    def head(rate: np.ndarray, a: np.ndarray) -> np.ndarray:
        acc = accel_from_odometry(v, w, rate)
        return np.concatenate([at_head(acc, w, a, head_offset), a], axis=1)
    rate = series_rate(t, v)
    sent, live, tracked = rate.copy(), VelocityRate(), False
    for k in range(t.size):
        sent[k, :2] = live(float(t[k]), v[k])[:2]
        tracked = tracked or live.noise > 0.0
    if not tracked and alpha_vehicle is None:
        return head(rate, alpha), None, None, None, None
    std, noise, judged = np.zeros((t.size, 6)), None, rate
    if tracked:     # the velocity's noise: x and y as sent, judged on the smoothed rate
        smoothed, noise = vehicle_rate(t, v[:, :2])
        judged = rate.copy()
        judged[:, :2] = smoothed.rate
        std[:, :2] = smoothed.std[:, None]
    else:
        sent = rate
    judged_alpha = alpha if alpha_vehicle is None else alpha_vehicle
    return head(sent, alpha), head(judged, judged_alpha), std, noise, w_noise


def _to_accel(msgtype: str, rows: list, t: np.ndarray, head_offset: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray | None, float | None]:
    """(u (T, 6) at the driver's head as sent, the vehicle's where it differs or None,
    the gyro's noise rad/s or None) from AccelStamped or Imu messages
    (motion_common.vehicle; an Imu's α as _alpha makes it)."""
    if msgtype == ACCEL:
        return np.array([accel_of(m) for m in rows]), None, None
    f = np.array([xyz(m.linear_acceleration) for m in rows])
    w = np.array([xyz(m.angular_velocity) for m in rows])
    known = np.array([m.orientation_covariance[0] != -1.0 for m in rows])
    a = accel_from_imu(f, None)                  # where no orientation is given: level
    if known.any():
        q = np.array([quaternion_of(m.orientation) for m in rows])
        a[known] = accel_from_imu(f[known], q[known])
    alpha, alpha_vehicle, w_noise = _alpha(t, w)

    def head(al: np.ndarray) -> np.ndarray:
        return np.concatenate([at_head(a, w, al, head_offset), al], axis=1)
    return head(alpha), None if alpha_vehicle is None else head(alpha_vehicle), w_noise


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
