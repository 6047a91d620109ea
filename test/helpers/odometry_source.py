"""Publish nav_msgs/Odometry of a truck braking to rest, as a vehicle model would, to
vehicle_input (source:=odometry, stop_forecast_reach) and mpc_cueing (mpc_standstill.yaml),
and check the graph's pose commands against the offline MPC fed the forecast from the
same speeds (motion_cueing.standstill, as ``variants --forecast-from-speed`` emulates it):

  odometry_source.py PARAMS.yaml TOLERANCE_M

The braking: 6 m/s, 1 s of cruise, 3 m/s² built over 0.3 s and released over 0.2 s about
the stop (the stop at 3.15 s), then 3 s at rest.  The forecasts must reach the node (some
used, the others declined: NaN on every axis), and the plans must differ from the offline
MPC fed nothing by far more than the tolerance, or the check proves nothing.
"""
import sys
import time

import numpy as np
import rclpy
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy
from trajectory_msgs.msg import MultiDOFJointTrajectory

from common import (listen_accel_and_poses, offline_poses, phase_matched, set_stamp,
                    spin_for, spin_until)
from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.messages import forecast_of
from motion_cueing.mpc_params import load_mpc_params_file
from motion_cueing.standstill import speed_series, standstill_forecasts

QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
DT = 0.01


def speed_profile() -> np.ndarray:
    """(T,) m/s at 100 Hz: cruise, braking to rest, standing (the a_x of module's doc)."""
    t = np.arange(0, 701) * DT
    stop = 1.15 + 6.0 / 3.0          # the onset's ramp (1.0 to 1.3 s) costs 0.15 s of level
    a = -3.0 * np.clip((t - 1.0) / 0.3, 0, 1) * np.clip((stop + 0.1 - t) / 0.2, 0, 1)
    return speed_series(t, a, 6.0)


def main() -> int:
    params_file, tol = sys.argv[1], float(sys.argv[2])
    rclpy.init()
    node = rclpy.create_node('odometry_source')
    pub = node.create_publisher(Odometry, '/odom', QOS)
    accel, poses = listen_accel_and_poses(node, QOS)
    forecasts = {}
    node.create_subscription(MultiDOFJointTrajectory, '/vehicle/accel_forecast',
                             lambda m: forecasts.__setitem__(*_known(m)), QOS)
    spin_until(node, lambda: pub.get_subscription_count() > 0, 30.0, 'vehicle_input')
    spin_until(node, lambda: node.count_publishers('/platform/pose_cmd') > 0, 30.0,
               'mpc_cueing')
    t0, k = time.time_ns(), 0

    def send(v: float) -> int:
        nonlocal k
        m = Odometry()
        ns = t0 + k * 10_000_000
        set_stamp(m.header, ns)
        m.header.frame_id, m.child_frame_id = 'odom', 'base_link'
        m.pose.pose.orientation.w = 1.0
        m.twist.twist.linear.x = v
        pub.publish(m)
        k += 1
        spin_for(node, DT)
        return ns

    # cruise until a pose command comes back (discovered is not yet connected), then the
    # braking that is checked
    warm = [send(6.0)]
    while not any(s in poses for s in warm):
        if len(warm) > 3000:
            raise TimeoutError('no pose command came back within 30 s of Odometry samples')
        warm.append(send(6.0))
    v = speed_profile()
    sent = [send(float(vk)) for vk in v]
    spin_for(node, 1.0)
    node.destroy_node()
    rclpy.shutdown()
    return check(warm, sent, v, accel, poses, forecasts, params_file, tol)


def _known(m: MultiDOFJointTrajectory) -> tuple[int, bool]:
    """(stamp, whether the forecast gives an axis: NaN on every axis says nothing)."""
    stamp, _, u = forecast_of(m)
    return stamp, bool(np.isfinite(u).any())


def check(warm, sent, v, accel, poses, forecasts, params_file, tol) -> int:
    """The live pose commands against the offline MPC fed the recorded /vehicle/accel and
    the forecast from speed, in the phase that matches (common.phase_matched)."""
    stamps = warm + sent
    speed_all = np.r_[np.full(len(warm), 6.0), v]
    params = load_mpc_params_file(params_file)
    hx = Hexapod(truck_cab_hexapod())

    def plan(start: int, t: np.ndarray, u: np.ndarray, fed: bool) -> np.ndarray:
        return offline_poses(params, t, u, hx, standstill_forecasts(
            t, u, speed_all[start:], 2.1) if fed else None)
    best = phase_matched(stamps, accel, poses, plan)
    if best is None:
        return 1
    live = [s for s in stamps if s in poses]
    diff, shift, apart, u = best
    used = sum(1 for s in sent if forecasts.get(s))
    declined = sum(1 for s in sent if s in forecasts and not forecasts[s])
    print(f'{len(live)} pose commands against the offline MPC fed the forecast from speed '
          f'(its plans started {shift} samples earlier): largest difference {diff:.2e} m or '
          f'rad (tolerance {tol:g}); the offline plans fed nothing lie {apart:.3f} away; '
          f'braking {u[:, 0].min():.2f} m/s² at the head; forecasts seen for the braking\'s '
          f'samples: {used} of the stop, {declined} with nothing known')
    return 0 if diff <= tol and apart > 10 * tol and used > 100 and declined > 100 else 1


if __name__ == '__main__':
    sys.exit(main())
