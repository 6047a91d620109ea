"""``ros2 run washout_tuner latency_relay --stage cueing|platform``: a stand-in node that
computes nothing, for the floor of ``scripts/bench_latency``.

``cueing`` takes /vehicle/accel and publishes /platform/pose_cmd and
/platform/actuator_cmd with the same stamp (what ``cueing_pipeline`` publishes, without
the washout and the kinematics); ``platform`` takes /platform/actuator_cmd and publishes
/platform/head_accel (what ``platform`` publishes to the probe).  Same message types and
QoS as the real nodes, so the latency of a chain of these is what rclpy and the
middleware alone cost on the machine: no node that does work can be faster.
"""
from __future__ import annotations

import argparse

from geometry_msgs.msg import AccelStamped, PoseStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState

from motion_common.constants import ACTUATOR_NAMES
from motion_common.ros.cli import split_ros_args
from motion_common.ros.qos import CHAIN_QOS as QOS   # as the nodes'
from motion_common.ros.runner import run_nodes


def _relay(stage: str) -> Node:
    node = Node(f'latency_relay_{stage}')
    if stage == 'cueing':
        pose_pub = node.create_publisher(PoseStamped, '/platform/pose_cmd', QOS)
        cmd_pub = node.create_publisher(JointState, '/platform/actuator_cmd', QOS)

        def on_accel(msg: AccelStamped) -> None:
            pose = PoseStamped()
            pose.header.stamp = msg.header.stamp
            pose.pose.orientation.w = 1.0
            pose_pub.publish(pose)
            js = JointState(name=list(ACTUATOR_NAMES), position=[0.375] * 6)
            js.header.stamp = msg.header.stamp
            cmd_pub.publish(js)
        node.create_subscription(AccelStamped, '/vehicle/accel', on_accel, QOS)
    else:
        head_pub = node.create_publisher(AccelStamped, '/platform/head_accel', QOS)

        def on_cmd(msg: JointState) -> None:
            out = AccelStamped()
            out.header.stamp = msg.header.stamp
            head_pub.publish(out)
        node.create_subscription(JointState, '/platform/actuator_cmd', on_cmd, QOS)
    node.get_logger().info(f'latency_relay {stage} ready')
    return node


def main(argv: list[str] | None = None) -> int:
    own, ros_args = split_ros_args(argv)
    ap = argparse.ArgumentParser(prog='latency_relay', description=__doc__)
    ap.add_argument('--stage', choices=('cueing', 'platform'), required=True)
    args = ap.parse_args(own)
    run_nodes(lambda: _relay(args.stage), 'latency_relay', args=['latency_relay'] + ros_args)
    return 0
