"""ROS 2 node ``inverse_kinematics``: /platform/pose_cmd → /platform/actuator_cmd.

Subscribes  /platform/pose_cmd (geometry_msgs/PoseStamped, pose of the centre of rotation
            relative to neutral).
Publishes   /platform/actuator_cmd (sensor_msgs/JointState: actuator_1 … actuator_6,
            position = extension h from fully retracted (m), velocity (m/s) where known),
            /diagnostics (diagnostic_msgs/DiagnosticArray: workspace limiting, refusals).
Parameters  geometry_file (YAML, empty = the default truck-cab hexapod),
            diagnostics_period (s).
"""
from __future__ import annotations

import motion_common.ros.blas  # noqa: F401  (one BLAS thread; before numpy)

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState

from motion_common.constants import ACTUATOR_NAMES
from motion_common.refusal import Refusal
from motion_common.ros.messages import doubles, quaternion_of, stamp_ns, xyz
from motion_common.ros.params import declare_float, described
from motion_common.ros.qos import CHAIN_QOS, DIAGNOSTICS_DEPTH
from motion_common.ros.runner import run_nodes

from .commander import ActuatorCommand, ActuatorCommander
from .geometry import HexapodGeometry, truck_cab_hexapod
from .kinematics import Hexapod


class InverseKinematicsNode(Node):
    def __init__(self, subscribe: bool = True) -> None:
        """subscribe=False: poses come by handle_pose() from the same process
        (cueing_pipeline) instead of a /platform/pose_cmd subscription."""
        super().__init__('inverse_kinematics')
        self.declare_parameter('geometry_file', '', described(
            'YAML file of the hexapod geometry (see hexapod_kinematics/geometry.py); empty '
            '= the default truck-cab hexapod', read_only=True))
        period = declare_float(self, 'diagnostics_period', 1.0, 'period of /diagnostics '
                               'reports', 0.05, 60.0, 's', read_only=True)
        path = self.get_parameter('geometry_file').value
        geometry = HexapodGeometry.from_yaml(path) if path else truck_cab_hexapod()
        hexapod = Hexapod(geometry)
        hexapod.warm_up()              # compile before the first pose arrives
        self.commander = ActuatorCommander(hexapod)
        self.pub = self.create_publisher(JointState, '/platform/actuator_cmd', CHAIN_QOS)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics',
                                              DIAGNOSTICS_DEPTH)
        if subscribe:
            self.create_subscription(PoseStamped, '/platform/pose_cmd', self.handle_pose,
                                     CHAIN_QOS)
        self.create_timer(period, self._diagnose)
        # problems seen since the last periodic report: kind → latest one
        self._problems: dict[object, Refusal] = {}
        self.get_logger().info(
            f'inverse_kinematics ready ({path or "default geometry"}): '
            '/platform/pose_cmd → /platform/actuator_cmd')

    def handle_pose(self, msg: PoseStamped) -> None:
        """One /platform/pose_cmd → one /platform/actuator_cmd (or a refusal)."""
        cmd, reason = self.commander.on_pose(stamp_ns(msg), xyz(msg.pose.position),
                                             quaternion_of(msg.pose.orientation))
        if reason is not None:
            self.get_logger().warn(f'pose command: {reason}', throttle_duration_sec=1.0)
            kind = reason.kind
            if kind not in self._problems:
                self._problems[kind] = reason
                self._diagnose(reset=False)   # report a new kind of problem at once
            self._problems[kind] = reason
        if cmd is not None:
            self._publish(cmd, msg)

    def _publish(self, cmd: ActuatorCommand, msg: PoseStamped) -> None:
        if not self.context.ok():
            return
        js = JointState()
        js.header.stamp = msg.header.stamp
        js.header.frame_id = ''
        js.name = list(ACTUATOR_NAMES)
        js.position = doubles(cmd.extension)
        if cmd.velocity is not None:
            js.velocity = doubles(cmd.velocity)
        self.pub.publish(js)

    def _diagnose(self, reset: bool = True) -> None:
        """Publish the state since the last periodic report (OK, or WARN with every kind
        of problem seen); the periodic call starts a new period."""
        if not self.context.ok():
            return
        c = self.commander
        st = DiagnosticStatus(name='inverse_kinematics: workspace', hardware_id='hexapod')
        if not self._problems:
            st.level, st.message = DiagnosticStatus.OK, 'commands within the workspace'
        else:
            st.level = DiagnosticStatus.WARN
            st.message = '; '.join(f'pose command: {r}' for r in self._problems.values())
        st.values = [KeyValue(key=k, value=v) for k, v in (
            ('commands', str(c.commands)), ('limited', str(c.limited)),
            ('refused', str(c.refused)), ('last_scale', f'{c.last_scale:.4f}'),
            ('largest_extension_m', f'{c.largest_extension:.4f}'),
            ('smallest_extension_m', f'{c.smallest_extension:.4f}'))]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)
        if reset:
            self._problems = {}


def main(args: list[str] | None = None) -> None:
    run_nodes(InverseKinematicsNode, 'inverse_kinematics', args=args,
              description=__doc__.split('\n\n')[0])
