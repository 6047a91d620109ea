"""``ros2 run motion_cueing cueing_pipeline [--algorithm classical|mpc]``: the nodes
``washout`` (or ``mpc_cueing``) and ``inverse_kinematics`` composed in one process.

The same two nodes, names, parameters, services and topics as when each runs alone, but
every pose command goes from the washout to the inverse kinematics by a function call in
the same callback instead of through the middleware.  Why: on a 2-core machine each
message that crosses into another Python process costs that process several hundred µs
of rclpy and DDS work, and each extra process competes for the cores; removing one hop
is what brings the chain nearer real time at 500 Hz (scripts/bench_latency, README).
/platform/pose_cmd is still published for whoever listens (recorders, the tuner).

Parameters go to both nodes (``-p name:=value``; a name only one node declares is ignored
by the other) or to one by its node name (``-p washout:input_timeout:=1.0``), or in a
params file with a section per node.
"""
from __future__ import annotations

import argparse
import sys

from rclpy.node import Node

from hexapod_kinematics.ik_node import InverseKinematicsNode
from motion_common.ros.cli import split_ros_args
from motion_common.ros.runner import run_nodes

from .mpc_node import MpcNode
from .washout_node import WashoutNode

ALGORITHMS = {'classical': WashoutNode, 'mpc': MpcNode}


def _compose(algorithm: str) -> list[Node]:
    ik = InverseKinematicsNode(subscribe=False)
    cueing = ALGORITHMS[algorithm](on_pose_cmd=ik.handle_pose)
    cueing.get_logger().info(f'cueing_pipeline ready: /vehicle/accel → {cueing.get_name()} '
                             '→ inverse_kinematics → /platform/actuator_cmd in one process')
    return [cueing, ik]


def main(args: list[str] | None = None) -> None:
    argv = list(sys.argv if args is None else args)
    own, ros_args = split_ros_args(argv[1:])
    ap = argparse.ArgumentParser(prog='cueing_pipeline', description=__doc__.split('\n\n')[0])
    ap.add_argument('--algorithm', choices=sorted(ALGORITHMS), default='classical',
                    help='the cueing node composed with inverse_kinematics: washout '
                         '(classical) or mpc_cueing (mpc)')
    parsed, rest = ap.parse_known_args(own)
    run_nodes(lambda: _compose(parsed.algorithm), 'cueing_pipeline',
              args=[argv[0]] + rest + ros_args, description=__doc__.split('\n\n')[0])
