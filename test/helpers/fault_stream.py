"""Stream /vehicle/accel (a 1 m/s² surge with a slow sway) at 100 Hz for --seconds, with
faults injected when --garbage: NaN, infinity, an absurd 1e6 m/s², a stamp that goes
backwards, every few samples.  Collects /platform/pose_cmd and /platform/actuator_cmd and
reports the largest step between consecutive pose commands, against the typical one.
Writes one JSON line of figures to stdout."""
import argparse
import json
import math
import sys
import time

import numpy as np
import rclpy
from geometry_msgs.msg import AccelStamped, PoseStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from common import set_stamp, spin_for, spin_until


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument('--seconds', type=float, default=3.0)
    ap.add_argument('--garbage', action='store_true')
    ap.add_argument('--subscribers', type=int, default=1,
                    help='wait for this many subscriptions to /vehicle/accel (the cueing '
                    'node and, say, the monitor: on a loaded machine the second can match '
                    'seconds after the first)')
    args = ap.parse_args()
    rclpy.init()
    node = rclpy.create_node('fault_stream')
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(AccelStamped, '/vehicle/accel', qos)
    poses, cmds = [], []
    node.create_subscription(PoseStamped, '/platform/pose_cmd', poses.append, qos)
    node.create_subscription(JointState, '/platform/actuator_cmd', cmds.append, qos)
    spin_until(node, lambda: pub.get_subscription_count() >= args.subscribers, 20.0,
               f'{args.subscribers} subscriptions to /vehicle/accel')
    spin_for(node, 1.0)
    t0 = time.time_ns()
    start = len(poses), len(cmds)
    injected = 0
    n = int(args.seconds * 100)
    for k in range(n):
        msg = AccelStamped()
        ns = t0 + k * 10_000_000
        msg.accel.linear.x = 1.0
        msg.accel.linear.y = 0.5 * math.sin(0.02 * k)
        if args.garbage and k % 7 == 3:
            injected += 1
            kind = (k // 7) % 4
            if kind == 0:
                msg.accel.linear.x = float('nan')
            elif kind == 1:
                msg.accel.angular.z = float('inf')
            elif kind == 2:
                msg.accel.linear.y = 1e6
            else:
                ns = t0 + (k - 50) * 10_000_000         # a stamp from the past
        set_stamp(msg.header, ns)
        pub.publish(msg)
        spin_for(node, 0.01)
    spin_for(node, 0.5)
    p = np.array([[m.pose.position.x, m.pose.position.y, m.pose.orientation.x,
                   m.pose.orientation.y] for m in poses[start[0]:]])
    h = np.array([m.position for m in cmds[start[1]:]])
    steps = np.abs(np.diff(p, axis=0)).max(axis=1) if len(p) > 2 else np.zeros(1)
    out = {'sent': n, 'injected': injected, 'pose_cmds': int(len(p)),
           'actuator_cmds': int(len(h)), 'finite': bool(np.all(np.isfinite(p))
                                                        and np.all(np.isfinite(h))),
           'largest_step': float(steps.max()), 'median_step': float(np.median(steps)),
           'p99_step': float(np.percentile(steps, 99))}
    print(json.dumps(out))
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
