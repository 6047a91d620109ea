"""Publish malformed forecasts on /vehicle/accel_forecast, 1.2 s apart (the node warns
about refused forecasts at most once a second): a NaN, times going backwards, a point
without an acceleration, an absurd 1e6 m/s²; from 1 s after the first /vehicle/accel
sample (before it the node has no time base to put a forecast on, and ignores it).  Each
is stamped now; prints what it sent, then the node's count of refused forecasts from
/diagnostics (its warnings are throttled to one a second, so on a loaded machine two
refusals can share one warning: the count is what says each was refused)."""
import sys
import time

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import AccelStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from trajectory_msgs.msg import MultiDOFJointTrajectory

from common import spin_for, spin_until
from motion_common.ros.messages import diagnostic_value
from washout_tuner.forecast import forecast_message


def main() -> int:
    rclpy.init()
    node = rclpy.create_node('forecast_faults')
    pub = node.create_publisher(MultiDOFJointTrajectory, '/vehicle/accel_forecast',
                                QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
    seen = []
    node.create_subscription(AccelStamped, '/vehicle/accel', seen.append,
                             QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    refused = []

    def on_diagnostics(msg: DiagnosticArray) -> None:
        n = diagnostic_value(msg, 'mpc_cueing: solver', 'forecasts_refused')
        if n is not None:
            refused.append(int(n))

    node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 10)
    spin_until(node, lambda: pub.get_subscription_count() > 0, 30.0, 'mpc_cueing')
    spin_until(node, lambda: len(seen) > 0, 60.0, 'the first /vehicle/accel sample')
    times = np.linspace(0.0, 0.5, 6)
    good = np.zeros((6, 6))
    nan, absurd = good.copy(), good.copy()
    nan[2, 0] = np.nan
    absurd[3, 1] = 1e6
    faults = {'nan': forecast_message(time.time_ns(), times, nan),
              'backwards': forecast_message(time.time_ns(), times[::-1], good),
              'no acceleration': forecast_message(time.time_ns(), times, good),
              'absurd': forecast_message(time.time_ns(), times, absurd)}
    faults['no acceleration'].points[1].accelerations = []
    spin_for(node, 1.0)
    for name, msg in faults.items():
        pub.publish(msg)
        print(f'sent: {name}', flush=True)
        spin_for(node, 1.2)
    n = len(faults)
    spin_until(node, lambda: refused and refused[-1] >= n, 10.0,
               f'/diagnostics to count {n} refused forecasts')
    print(f'refused (/diagnostics): {refused[-1]}', flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
