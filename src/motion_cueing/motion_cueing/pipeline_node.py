"""``ros2 run motion_cueing cueing_pipeline``: the nodes ``washout`` and
``inverse_kinematics`` composed in one process.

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

from rclpy.node import Node

from hexapod_kinematics.ik_node import InverseKinematicsNode
from motion_common.ros.runner import run_nodes

from .washout_node import WashoutNode


def _compose() -> list[Node]:
    ik = InverseKinematicsNode(subscribe=False)
    washout = WashoutNode(on_pose_cmd=ik.handle_pose)
    washout.get_logger().info('cueing_pipeline ready: /vehicle/accel → washout → '
                              'inverse_kinematics → /platform/actuator_cmd in one process')
    return [washout, ik]


def main(args: list[str] | None = None) -> None:
    run_nodes(_compose, 'cueing_pipeline', args=args,
              description=__doc__.split('\n\n')[0])
