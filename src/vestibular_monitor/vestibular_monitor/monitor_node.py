"""ROS 2 node ``monitor``: what the driver perceives of the vehicle and of the platform.

Subscribes  /vehicle/accel, /platform/head_accel (geometry_msgs/AccelStamped).
Publishes   /vestibular/{vehicle,platform}/specific_force (geometry_msgs/Vector3Stamped,
            perceived a, m/s²), /vestibular/{vehicle,platform}/angular_velocity
            (Vector3Stamped, perceived ω, rad/s), /diagnostics (threshold crossings of the
            platform's cues, false cues per axis, running fidelity over ``window``).
Parameters  parameter_set (reid_nahon | telban_cardullo), threshold_* (Table 1),
            window (s), diagnostics_period (s).  Logs a summary when it stops.
"""
from __future__ import annotations

import motion_common.ros.blas  # noqa: F401  (one BLAS thread; before numpy)

import time
from collections.abc import Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import AccelStamped, Vector3Stamped
from rclpy.node import Node

from motion_common.refusal import RefusalKind
from motion_common.ros.messages import accel_of, set_xyz, stamp_ns
from motion_common.ros.params import declare_float, described
from motion_common.ros.qos import CHAIN_QOS, DIAGNOSTICS_DEPTH
from motion_common.ros.runner import run_nodes
from motion_common.throttle import OncePer

from motion_common.vestibular import PARAMETER_SETS
from .monitor_core import AXES, Monitor
from .thresholds import Thresholds


class MonitorNode(Node):
    def __init__(self) -> None:
        super().__init__('monitor')
        self.declare_parameter('parameter_set', 'reid_nahon', described(
            'vestibular model parameters: ' + ', '.join(sorted(PARAMETER_SETS)),
            read_only=True))
        table1 = Thresholds()
        v = {name: declare_float(self, name, default, desc, low, high, unit, read_only=True)
             for name, default, desc, low, high, unit in (
                ('threshold_translational_acceleration', table1.translational_acceleration,
                 'perception threshold (Table 1)', 1e-4, 10.0, 'm/s^2'),
                ('threshold_angular_velocity', table1.angular_velocity,
                 'perception threshold (Table 1)', 1e-5, 1.0, 'rad/s'),
                ('threshold_angular_acceleration', table1.angular_acceleration,
                 'perception threshold (Table 1)', 1e-5, 1.0, 'rad/s^2'),
                ('window', 10.0, 'metrics window', 0.5, 600.0, 's'),
                ('diagnostics_period', 1.0, 'period of /diagnostics reports', 0.05, 60.0,
                 's'))}
        name = self.get_parameter('parameter_set').value
        if name not in PARAMETER_SETS:
            raise ValueError(f'unknown parameter_set {name!r}: one of '
                             + ', '.join(sorted(PARAMETER_SETS)))
        self.core = Monitor(PARAMETER_SETS[name], Thresholds(
            translational_acceleration=v['threshold_translational_acceleration'],
            angular_velocity=v['threshold_angular_velocity'],
            angular_acceleration=v['threshold_angular_acceleration']), v['window'])
        qos = CHAIN_QOS
        self.pubs = {(src, what): self.create_publisher(
            Vector3Stamped, f'/vestibular/{src}/{what}', qos)
            for src in ('vehicle', 'platform') for what in ('specific_force', 'angular_velocity')}
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics',
                                              DIAGNOSTICS_DEPTH)
        self.create_subscription(AccelStamped, '/vehicle/accel',
                                 lambda m: self._on(m, 'vehicle'), qos)
        self.create_subscription(AccelStamped, '/platform/head_accel',
                                 lambda m: self._on(m, 'platform'), qos)
        self._warnings = OncePer(1.0)    # refused samples, per source and kind of reason
        self.create_timer(v['diagnostics_period'], self._diagnose)
        self.get_logger().info(f'monitor ready ({PARAMETER_SETS[name].citation})')

    def _on(self, msg: AccelStamped, source: str) -> None:
        u = accel_of(msg)
        fn = self.core.on_vehicle if source == 'vehicle' else self.core.on_platform
        reason = fn(stamp_ns(msg), u[:3], u[3:], time.monotonic())
        if reason is not None and reason.kind is RefusalKind.NEW_TIME_BASE:
            self.get_logger().info(f'{source}: {reason}')
        elif reason is not None:
            if self._warnings.due((source, reason.kind), time.monotonic()):
                self.get_logger().warn(f'{source} sample refused: {reason}')
            return
        if not self.context.ok():
            return
        src = self.core.vehicle if source == 'vehicle' else self.core.platform
        for what, vec in (('specific_force', src.perceived[:3]),
                          ('angular_velocity', src.perceived[3:])):
            out = Vector3Stamped()
            out.header = msg.header
            set_xyz(out.vector, vec)
            self.pubs[(source, what)].publish(out)

    def summary(self) -> list[tuple[str, str]]:
        c = self.core
        rows = [('vehicle_samples', str(c.vehicle.samples)),
                ('platform_samples', str(c.platform.samples)), ('paired', str(c.paired)),
                ('refused', str(c.vehicle.refused + c.platform.refused))]
        rows += [(f'above_threshold.{k}', str(v)) for k, v in c.crossings.items()]
        for kind, counts in c.false_cue_counts.items():
            rows += [(f'false_cue.{kind}.{ax}', str(int(n))) for ax, n in zip(AXES, counts)
                     if n]
        for key, m in c.metrics().items():
            rows += [(f'{key}.{k}', f'{v:.4g}') for k, v in m.items()]
        return rows

    def _diagnose(self) -> None:
        if not self.context.ok():
            return
        c = self.core
        fc = int(sum(v.sum() for v in c.false_cue_counts.values()))
        st = DiagnosticStatus(name='vestibular_monitor: perception', hardware_id='driver')
        over = sum(c.crossings.values())
        st.level = DiagnosticStatus.OK if over == 0 and fc == 0 else DiagnosticStatus.WARN
        st.message = (f'{over} platform samples above a perception threshold, '
                      f'{fc} false cues (axis-samples) so far')
        st.values = [KeyValue(key=k, value=v) for k, v in self.summary()]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def _print_summary(nodes: Sequence[MonitorNode]) -> None:
    # printed, not logged: the context may be shut down already (SIGINT)
    print('monitor summary: ' + ', '.join(f'{k}={v}' for k, v in nodes[0].summary()),
          flush=True)


def main(args: list[str] | None = None) -> None:
    run_nodes(MonitorNode, 'monitor', finish=_print_summary, args=args,
              description=__doc__.split('\n\n')[0])
