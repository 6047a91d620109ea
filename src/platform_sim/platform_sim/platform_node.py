"""ROS 2 node ``platform``: the simulated motion platform.

Subscribes  /platform/actuator_cmd (sensor_msgs/JointState, actuator_1..6, extension m).
Publishes   /platform/actuator_state (JointState: extension, velocity m/s, effort = leg
            force N from the hydraulic tier; empty for the ideal/linear tiers), /platform/pose (PoseStamped,
            relative to neutral), /platform/head_accel (AccelStamped: a_out and the
            head's angular acceleration, cab frame), /diagnostics.
Parameters  tier (ideal | linear | hydraulic), geometry_file, command_timeout (s), return_speed (m/s),
            idle_rate (Hz: the watchdog and the return to neutral), head_position (upper
            frame, m; empty = the centre of rotation).

Each valid command advances the model by the time between command stamps and is answered
at once with the new state under the command's stamp (so the simulated time is the
vehicle's, as in the offline evaluation); see runner.py.
"""
from __future__ import annotations

import motion_common.ros.blas  # noqa: F401  (one BLAS thread; before numpy)

import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import AccelStamped, PoseStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState

from hexapod_kinematics.geometry import HexapodGeometry, truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.constants import ACTUATOR_NAMES
from motion_common.refusal import RefusalKind
from motion_common.ros.messages import doubles, set_pose, set_stamp, set_xyz, stamp_ns
from motion_common.ros.params import declare_float, described
from motion_common.ros.qos import CHAIN_QOS, DIAGNOSTICS_DEPTH
from motion_common.ros.runner import run_nodes

from .runner import Output, PlatformRunner
from .tiers import TIERS, Platform



class PlatformNode(Node):
    def __init__(self) -> None:
        super().__init__('platform')
        self.declare_parameter('tier', 'linear', described(
            'model tier: ' + ', '.join(TIERS), read_only=True))
        self.declare_parameter('geometry_file', '', described(
            'hexapod geometry YAML; empty = the default', read_only=True))
        v = {name: declare_float(self, name, default, desc, low, high, unit, read_only=True)
             for name, default, low, high, desc, unit in (
                ('command_timeout', 0.2, 0.01, 10.0, 'no command this long → return', 's'),
                ('return_speed', 0.05, 0.001, 1.0, 'actuator speed of the return', 'm/s'),
                ('idle_rate', 100.0, 1.0, 1000.0, 'watchdog/return step rate', 'Hz'))}
        self.declare_parameter('head_position', [0.0, 0.0, 0.0], described(
            'driver head in the upper frame [m]; all zeros = the centre of rotation',
            read_only=True))
        tier = self.get_parameter('tier').value
        path = self.get_parameter('geometry_file').value
        geometry = HexapodGeometry.from_yaml(path) if path else truck_cab_hexapod()
        head = np.array(self.get_parameter('head_position').value, dtype=float)
        if head.shape != (3,) or not np.all(np.isfinite(head)):
            raise ValueError(f'parameter head_position must be three numbers (m), got '
                             f'{self.get_parameter("head_position").value!r}')
        if tier not in TIERS:
            raise ValueError(f'parameter tier must be one of {", ".join(TIERS)}, got {tier!r}')
        offset = np.zeros(3) if not np.any(head) else head - geometry.centre_of_rotation
        hexapod = Hexapod(geometry)
        hexapod.warm_up()              # compile before the first command arrives
        self.runner = PlatformRunner(
            Platform(hexapod, tier), offset,
            command_timeout=v['command_timeout'], return_speed=v['return_speed'])
        qos = CHAIN_QOS
        self.pub_state = self.create_publisher(JointState, '/platform/actuator_state', qos)
        self.pub_pose = self.create_publisher(PoseStamped, '/platform/pose', qos)
        self.pub_head = self.create_publisher(AccelStamped, '/platform/head_accel', qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics',
                                              DIAGNOSTICS_DEPTH)
        self.create_subscription(JointState, '/platform/actuator_cmd', self._on_cmd, qos)
        self._idle_period = 1.0 / v['idle_rate']
        self._timer = self.create_timer(self._idle_period, self._on_tick)
        self._timer_period = self._idle_period
        self.create_timer(1.0, self._diagnose)
        self.get_logger().info(f'platform ready: tier {tier}')

    def _on_cmd(self, msg: JointState) -> None:
        h, reason = self.runner.parse(list(msg.name), list(msg.position))
        if h is None:
            self.runner.refused += 1
            self.get_logger().warn(f'actuator command refused: {reason}',
                                   throttle_duration_sec=1.0)
            return
        out, note = self.runner.on_command(stamp_ns(msg), h, time.monotonic())
        if note is not None and note.kind is RefusalKind.NEW_TIME_BASE:
            self.get_logger().info(f'/platform/actuator_cmd: {note}')
        elif note is not None:
            self.get_logger().warn(f'actuator command: {note}', throttle_duration_sec=1.0)
        if out is not None:
            self._publish(out)
        # fed by commands: the timer is only the watchdog (see _pace_timer)
        self._pace_timer(max(self._idle_period, self.runner.command_timeout / 8.0))

    def _on_tick(self) -> None:
        out = self.runner.on_tick(time.monotonic())
        if out is not None:
            self._publish(out)
        if self.runner.returning:
            self._pace_timer(self._idle_period)

    def _pace_timer(self, period: float) -> None:
        """idle_rate while the model runs on wall time (returning, holding); while
        commands arrive only a watchdog tick every command_timeout/8.  Why: an rclpy timer
        tick costs ~1.2 ms of CPU on a 2-core machine (measured), CPU the chain needs."""
        if period != self._timer_period:
            self._timer.timer_period_ns = int(period * 1e9)
            self._timer_period = period

    def _publish(self, out: Output) -> None:
        if not self.context.ok():
            return
        st = out.state
        # The state and pose topics are built only when someone listens: each message
        # costs this process ~0.1 ms per sample (measured with py-spy at 500 Hz);
        # /platform/head_accel, the chain's output, is always published.
        if self.pub_state.get_subscription_count():
            js = JointState(name=list(ACTUATOR_NAMES), position=doubles(st.extension),
                            velocity=doubles(st.velocity),
                            effort=[] if st.force is None else doubles(st.force))
            set_stamp(js.header, out.stamp_ns)
            self.pub_state.publish(js)
        if self.pub_pose.get_subscription_count():
            pose = PoseStamped()
            set_stamp(pose.header, out.stamp_ns)
            pose.header.frame_id = 'platform_neutral'
            set_pose(pose, st.pose[:3], st.pose[3:])
            self.pub_pose.publish(pose)
        acc = AccelStamped()
        set_stamp(acc.header, out.stamp_ns)
        acc.header.frame_id = 'cab'
        set_xyz(acc.accel.linear, out.head_accel)
        set_xyz(acc.accel.angular, out.head_angular_accel)
        self.pub_head.publish(acc)

    def _diagnose(self) -> None:
        if not self.context.ok():
            return
        r = self.runner
        st = DiagnosticStatus(name='platform_sim: platform', hardware_id='hexapod')
        bad = r.clipped or r.refused
        st.level = DiagnosticStatus.WARN if bad or r.returning else DiagnosticStatus.OK
        st.message = 'returning to neutral (no commands)' if r.returning else \
            ('commands clipped or refused' if bad else 'following commands')
        st.values = [KeyValue(key='clipped', value=str(r.clipped)),
                     KeyValue(key='refused', value=str(r.refused)),
                     KeyValue(key='tier', value=r.platform.tier)]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(args: list[str] | None = None) -> None:
    run_nodes(PlatformNode, 'platform', args=args,
              description=__doc__.split('\n\n')[0])
