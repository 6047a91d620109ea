"""Publish sensor_msgs/Imu as a vehicle model would (level, 1 m/s² forward, yawing at
0.2 rad/s) and check what vehicle_input makes of it on /vehicle/accel, and that the
washout cues it: with the head 0.5 m to the left of the sensor the chain's input is
a = (1, 0, 0) + ω × (ω × r) = (1, −0.02, 0) m/s² (no angular acceleration); samples with
an orientation of zeros or a specific force of 1e300 m/s² are not sent on, and the
stream after them is converted as before."""
import json
import math
import sys
import time

import numpy as np
import rclpy
from geometry_msgs.msg import AccelStamped, PoseStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu

from common import set_stamp, spin_for, spin_until, stamp_ns

QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
G = 9.80665


def main() -> int:
    rclpy.init()
    node = rclpy.create_node('imu_source')
    pub = node.create_publisher(Imu, '/imu', QOS)
    accel, poses = {}, {}
    node.create_subscription(AccelStamped, '/vehicle/accel', lambda m: accel.__setitem__(
        stamp_ns(m), [m.accel.linear.x, m.accel.linear.y, m.accel.linear.z,
                      m.accel.angular.z]), QOS)
    node.create_subscription(PoseStamped, '/platform/pose_cmd',
                             lambda m: poses.__setitem__(stamp_ns(m), m.pose.position.x), QOS)
    spin_until(node, lambda: pub.get_subscription_count() > 0, 30.0, 'vehicle_input')
    spin_until(node, lambda: node.count_publishers('/platform/pose_cmd') > 0, 30.0, 'washout')
    t0, k = time.time_ns(), 0

    def send(glitch: str = '') -> int:
        nonlocal k
        m = Imu()
        ns = t0 + k * 10_000_000
        set_stamp(m.header, ns)
        yaw = 0.2 * k * 0.01                     # the orientation turns with the yaw rate
        m.orientation.z, m.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
        if glitch == 'no orientation':           # all zeros, its covariance left at 0
            m.orientation.z = m.orientation.w = 0.0
        m.linear_acceleration.x, m.linear_acceleration.z = 1.0, G
        if glitch == 'absurd':
            m.linear_acceleration.x = 1e300
        m.angular_velocity.z = 0.2
        pub.publish(m)
        k += 1
        spin_for(node, 0.01)
        return ns

    # The same stream until a pose command comes back for it: discovered is not yet
    # connected, all the way through vehicle_input and the washout (a loaded machine took
    # over a second); then the 200 samples that are counted.
    warm = [send()]
    while not any(s in poses for s in warm):
        if len(warm) > 3000:
            raise TimeoutError('no pose command came back within 30 s of Imu samples')
        warm.append(send())
    sent = [send() for _ in range(200)]
    # samples no sensor sends, refused by vehicle_input (sensor_checks.py), then the
    # stream as before: converted as if the refused had never come
    bad = [send(g) for g in ['no orientation'] * 20 + ['absurd'] * 20]
    after = [send() for _ in range(50)]
    spin_for(node, 1.0)
    got = np.array([accel[s] for s in sent + after if s in accel])
    err = np.abs(got[1:] - [1.0, -0.02, 0.0, 0.0]).max() if len(got) > 1 else math.inf
    out = {'sent': len(sent) + len(after), 'converted': int(len(got)),
           'largest_error': float(err), 'refused_sent_on': sum(s in accel for s in bad),
           'all_finite': bool(np.all(np.isfinite(list(accel.values())))),
           'commanded': int(sum(s in poses for s in sent)),
           'largest_x_cue': float(max(poses.values(), default=0.0))}
    print(json.dumps(out))
    node.destroy_node()
    rclpy.shutdown()
    ok = out['converted'] == out['sent'] and err < 1e-9 and out['all_finite'] \
        and out['refused_sent_on'] == 0 and out['commanded'] >= 0.97 * len(sent)
    return 0 if ok and out['largest_x_cue'] > 0 else 1


if __name__ == '__main__':
    sys.exit(main())
