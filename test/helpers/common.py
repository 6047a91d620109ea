"""Small rclpy helpers for the integration tests (never used by the packages)."""
from __future__ import annotations

import time
from typing import Callable

import rclpy
from rclpy.node import Node


def spin_until(node: Node, done: Callable[[], bool], timeout: float,
               what: str = 'condition') -> None:
    """Spin ``node`` until ``done()`` or raise TimeoutError after ``timeout`` s."""
    end = time.monotonic() + timeout
    while not done():
        if time.monotonic() > end:
            raise TimeoutError(f'timed out after {timeout:g} s waiting for {what}')
        rclpy.spin_once(node, timeout_sec=0.02)


def spin_for(node: Node, seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.01)


def stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def set_stamp(header, ns: int) -> None:
    header.stamp.sec, header.stamp.nanosec = divmod(int(ns), 1_000_000_000)


LATE_LISTENER_MAX = 300   # samples (3 s at 100 Hz): longer, and it is no discovery delay


def late_listener_prefix(sent: list[int], commanded: set[int], answered: set[int]) -> int:
    """How many of the first samples (stamps ``sent``) the listener has no pose command
    for only because its connection to the cueing node's writer came late: the leading run
    of samples without one, every one of them answered by the platform (so the graph did
    command it).  A subscription counts as matched when its own side has matched, the
    writer's side can follow later on a loaded machine (seen: 1.46 s), and the commands
    published before are not delivered to it."""
    n = 0
    while n < len(sent) and sent[n] not in commanded and sent[n] in answered:
        n += 1
    return n


def phase_matched(stamps: list[int], accel: dict, poses: dict, plan: Callable
                  ) -> tuple[float, int, float, list] | None:
    """The live pose commands from the first commanded sample on against an offline MPC
    fed the recorded /vehicle/accel: (largest difference, shift, how far the plans fed
    nothing lie, the inputs) for the phase that matches, or None when a sample lacks its
    /vehicle/accel or pose.  The node plans every 50 ms from its own first sample, which
    the listener may not have heard (a subscription connected a little late): the offline
    run is started 0-4 samples earlier (at zero input the plan stays at neutral, so only
    the plans' phase changes) and the phase that matches is taken — out of phase the plans
    differ by 5e-3 m, far beyond the tests' tolerances, so a wrong node still fails.
    ``plan(start, t, u, fed)`` → (T, 6) poses of the offline MPC from sample ``start``,
    fed the forecasts (``fed``) or nothing."""
    import numpy as np
    first = next(i for i, s in enumerate(stamps) if s in poses)
    missing = [s for s in stamps[first:] if s not in accel or s not in poses]
    if missing:
        print(f'{len(missing)} of {len(stamps) - first} samples without /vehicle/accel or '
              'a pose')
        return None
    live = np.array([poses[s] for s in stamps[first:]])
    best = None
    for shift in range(min(first, 4) + 1):
        start = first - shift
        t = (np.array(stamps[start:], dtype=np.int64) - stamps[start]) * 1e-9
        u = np.array([accel.get(s, [0.0] * 6) if k >= first else [0.0] * 6
                      for k, s in enumerate(stamps[start:], start)])
        off = plan(start, t, u, True)[shift:]
        diff = float(np.abs(live - off).max())
        if best is None or diff < best[0]:
            apart = float(np.abs(off - plan(start, t, u, False)[shift:]).max())
            best = (diff, shift, apart, u)
    return best


def listen_accel_and_poses(node: Node, qos) -> tuple[dict, dict]:
    """({stamp: /vehicle/accel (6,)}, {stamp: /platform/pose_cmd x, y, z, roll, pitch,
    yaw}) filled as ``node`` spins."""
    import numpy as np
    from geometry_msgs.msg import AccelStamped, PoseStamped
    from motion_common.frames import rpy_from_quaternion
    accel, poses = {}, {}
    node.create_subscription(AccelStamped, '/vehicle/accel', lambda m: accel.__setitem__(
        stamp_ns(m), [m.accel.linear.x, m.accel.linear.y, m.accel.linear.z,
                      m.accel.angular.x, m.accel.angular.y, m.accel.angular.z]), qos)

    def on_pose(m: PoseStamped) -> None:
        q = m.pose.orientation
        poses[stamp_ns(m)] = [m.pose.position.x, m.pose.position.y, m.pose.position.z,
                              *rpy_from_quaternion(np.array([q.x, q.y, q.z, q.w]))]
    node.create_subscription(PoseStamped, '/platform/pose_cmd', on_pose, qos)
    return accel, poses


def offline_poses(params, t, u, hexapod, forecasts=None):
    """(T, 6) x, y, z, roll, pitch, yaw of the offline MPC (``params``) on u, fed
    ``forecasts`` (run_mpc's), or with nothing ahead (its preview off) when None."""
    import numpy as np
    from motion_cueing.mpc import run_mpc
    if forecasts is None:
        out = run_mpc(params.with_values({'prediction_preview': 0.0}), t, u, hexapod)
    else:
        out = run_mpc(params, t, u, hexapod, forecasts=forecasts)
    return np.concatenate([out.position, out.rpy], axis=1)
