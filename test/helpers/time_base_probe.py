"""Watch (and optionally drive) the graph's stamps, for the time-base integration test.

  listen OUT --seconds S [--until-quiet Q]
                                record the stamps of /vehicle/accel, /platform/pose_cmd and
                                /platform/head_accel (and the pose commands) for S seconds;
                                with Q, stop once input has come and then none for Q s (a
                                fixed window cut a slow play's last samples off, their
                                commands not yet back, on a loaded machine)
  live OUT --seconds S          publish a live stream (wall-clock stamps) and record
  stall OUT --before B --pause P --after A
                                publish a 2 m/s² sway at 100 Hz for B s, nothing for P s,
                                the same again for A s, and record

Writes OUT (JSON): per topic the list of stamps (ns), the pose commands (x y z r p y) with
their stamps, and the stamps this probe published.  check_time_base.py reads it."""
import argparse
import json
import sys
import time

import rclpy
from geometry_msgs.msg import AccelStamped, PoseStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy

from common import set_stamp, spin_for, spin_until, stamp_ns
from motion_common.ros.messages import pose_of

QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)


def listen_until_quiet(node, got: dict, seconds: float, quiet: float) -> None:
    """Spin until ``seconds`` have passed, or input has come and then none for ``quiet``
    s (the graph's answers to the last samples come within milliseconds of them; the
    nodes' own heartbeat commands go on, so only the input can fall quiet)."""
    end = time.monotonic() + seconds
    seen, last = 0, time.monotonic()
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.01)
        if len(got['accel']) != seen:
            seen, last = len(got['accel']), time.monotonic()
        elif seen and time.monotonic() - last > quiet:
            return


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument('mode', choices=('listen', 'live', 'stall'))
    ap.add_argument('out')
    ap.add_argument('--seconds', type=float, default=5.0)
    ap.add_argument('--until-quiet', type=float, default=0.0)
    ap.add_argument('--before', type=float, default=5.0)
    ap.add_argument('--pause', type=float, default=0.4)
    ap.add_argument('--after', type=float, default=3.0)
    args = ap.parse_args()
    rclpy.init()
    node = rclpy.create_node('time_base_probe')
    got = {'accel': [], 'pose_cmd': [], 'head_accel': [], 'poses': [], 'sent': []}
    subs = {'/vehicle/accel': node.create_subscription(
                AccelStamped, '/vehicle/accel', lambda m: got['accel'].append(stamp_ns(m)), QOS),
            '/platform/head_accel': node.create_subscription(
                AccelStamped, '/platform/head_accel',
                lambda m: got['head_accel'].append(stamp_ns(m)), QOS)}

    def on_pose(m):
        got['pose_cmd'].append(stamp_ns(m))
        got['poses'].append([stamp_ns(m)] + [float(v) for v in pose_of(m)])
    subs['/platform/pose_cmd'] = node.create_subscription(PoseStamped, '/platform/pose_cmd',
                                                          on_pose, QOS)
    pub = node.create_publisher(AccelStamped, '/vehicle/accel', QOS)
    spin_until(node, lambda: node.count_publishers('/platform/head_accel') > 0, 30.0,
               'the platform')
    # "listening" only once the pose commands of a running cueing node are connected:
    # discovered is not yet matched, and the first commands would be missed
    if args.mode == 'listen' and node.count_publishers('/platform/pose_cmd') > 0:
        spin_until(node, lambda: subs['/platform/pose_cmd'].get_publisher_count() > 0, 30.0,
                   'the pose-command subscription to match')
    if args.mode == 'listen':
        print('listening', flush=True)
        if args.until_quiet > 0.0:
            listen_until_quiet(node, got, args.seconds, args.until_quiet)
        else:
            spin_for(node, args.seconds)
    else:
        spin_until(node, lambda: pub.get_subscription_count() > 1, 30.0, 'the washout')
        spin_for(node, 1.0)
        phases = [(args.seconds, 0.0)] if args.mode == 'live' else \
            [(args.before, 0.0), (args.after, args.pause)]
        t0 = time.time_ns()
        k = 0
        for seconds, pause in phases:
            spin_for(node, pause)
            start = time.monotonic()
            while time.monotonic() - start < seconds:
                msg = AccelStamped()
                ns = t0 + int((time.monotonic() - start) * 1e9) if args.mode == 'live' \
                    else time.time_ns()
                set_stamp(msg.header, ns)
                msg.accel.linear.y = 2.0
                pub.publish(msg)
                got['sent'].append(ns)
                k += 1
                spin_for(node, 0.01)
        spin_for(node, 1.0)
    with open(args.out, 'w', encoding='utf-8') as f:
        json.dump(got, f)
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
