"""ROS 2 node ``washout``: /vehicle/accel → /platform/pose_cmd (thin wrapper of the core).

Subscribes  /vehicle/accel (geometry_msgs/AccelStamped: a at the head, gravity excluded,
            m/s²; α, rad/s²; cab frame).
Publishes   /platform/pose_cmd (geometry_msgs/PoseStamped: pose of the centre of rotation
            relative to neutral), ~/desired_accel (AccelStamped: the scaled input a that the
            fitness compares a_out against).
Services    ~/return_to_neutral (std_srvs/Trigger: return below the perception thresholds
            and hold), ~/resume (std_srvs/Trigger: let input drive the platform again).
Parameters  every washout parameter of params.py (validated; may be set at run time without
            a jump in the pose), the node settings declared below and geometry_file (the
            hexapod whose workspace the return to neutral brakes within).
"""
from __future__ import annotations

import motion_common.ros.blas  # noqa: F401  (one BLAS thread; before numpy)

import time
from collections.abc import Callable

import numpy as np
from geometry_msgs.msg import AccelStamped, PoseStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_srvs.srv import Trigger

from hexapod_kinematics.geometry import HexapodGeometry, truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.refusal import Refusal, RefusalKind
from motion_common.ros.messages import accel_of, set_accel, set_pose, set_stamp, stamp_ns
from motion_common.ros.params import described, float_range
from motion_common.ros.qos import CHAIN_QOS
from motion_common.ros.runner import run_nodes
from motion_common.throttle import OncePer

from .neutral_return import ReturnLimits
from .params import SETTING_BY_NAME, SETTINGS, SPECS, TEXT_SETTINGS, validate
from .supervisor import (CueingSupervisor, Mode, PoseCommand, SupervisorSettings,
                         washout_filter_options)
from .washout import WashoutFilter

def supervisor_settings(v: dict[str, float]) -> SupervisorSettings:
    """The supervisor's settings from the node settings (params.SETTINGS, validated)."""
    return SupervisorSettings(
        input_timeout=v['input_timeout'], max_dt=v['max_dt'],
        max_input_accel=v['max_input_accel'],
        max_input_angular_accel=v['max_input_angular_accel'],
        limits=ReturnLimits(max_accel=v['return_max_accel'],
                            max_angular_accel=v['return_max_angular_accel'],
                            omega=v['return_omega']))


class CueingNode(Node):
    """The node around a cueing algorithm: topics, services, QoS, the supervisor (input
    checks, time base, loss of input → return to neutral below the thresholds, resume),
    and live parameter changes without a jump.  Subclasses name the algorithm: its
    parameter table (``specs``), its validation and how to build it."""

    specs: tuple = SPECS

    def __init__(self, name: str, on_pose_cmd: Callable[[PoseStamped], None] | None = None
                 ) -> None:
        """on_pose_cmd: also handed every published /platform/pose_cmd, in this process
        (cueing_pipeline runs inverse_kinematics so, without a middleware hop)."""
        super().__init__(name)
        self._on_pose_cmd = on_pose_cmd
        self._names = {p.name for p in self.specs}
        for p in self.specs:
            self.declare_parameter(p.name, self.start_default(p), float_range(
                p.description, p.low, p.high, p.unit))
        for st in SETTINGS:
            self.declare_parameter(st.name, st.default, float_range(
                st.description, st.low, st.high, st.unit, read_only=st.read_only))
        self.declare_parameter('frame_id', TEXT_SETTINGS['frame_id'], described(
            'frame_id of the published pose command (the neutral pose of the centre of '
            'rotation)', read_only=True))
        self.declare_parameter('geometry_file', TEXT_SETTINGS['geometry_file'], described(
            'hexapod geometry YAML (as inverse_kinematics\'): the workspace the return to '
            'neutral brakes within (and the MPC\'s plan keeps to); empty = the default',
            read_only=True))
        self.declare_extra()
        params, settings = self.validate(self._values())   # the tools' validation too
        sup_settings = supervisor_settings(settings)
        path = self.get_parameter('geometry_file').value
        self.hexapod = Hexapod(HexapodGeometry.from_yaml(path) if path
                               else truck_cab_hexapod())
        self.hexapod.warm_up()
        self.sup = CueingSupervisor(settings=sup_settings,
                                    cueing=self.make_cueing(params, sup_settings),
                                    feasible=self.hexapod.feasible)
        self.frame_id = self.get_parameter('frame_id').value
        self.add_on_set_parameters_callback(self._on_set_parameters)

        qos = CHAIN_QOS
        self.pub_pose = self.create_publisher(PoseStamped, '/platform/pose_cmd', qos)
        self.pub_desired = self.create_publisher(AccelStamped, '~/desired_accel', qos)
        self.subscribe_ahead()
        self.create_subscription(AccelStamped, '/vehicle/accel', self._on_accel, qos)
        self.create_service(Trigger, '~/return_to_neutral', self._on_return_to_neutral)
        self.create_service(Trigger, '~/resume', self._on_resume)
        self._tick_period = 1.0 / settings['neutral_rate']
        self._timer = self.create_timer(self._tick_period, self._on_tick)
        self._timer_period = self._tick_period
        self._last_mode = self.sup.mode
        self._warnings = OncePer(1.0)     # refused samples, per kind of reason
        self.get_logger().info(f'{name} ready: /vehicle/accel → /platform/pose_cmd')

    # -- the algorithm ----------------------------------------------------------------------
    def start_default(self, spec) -> float:
        """The value a parameter of the table starts with when none is given."""
        return spec.default

    def declare_extra(self) -> None:
        """Parameters of the algorithm besides its table (none for the washout)."""

    def subscribe_ahead(self) -> None:
        """Subscriptions whose messages, when queued together with a sample, are to be
        taken before it: rclpy's executor serves the ready subscriptions of a node in the
        order they were made (none for the washout)."""

    def validate(self, values: dict) -> tuple[object, dict[str, float]]:
        return validate(values)

    def make_cueing(self, params, settings: SupervisorSettings):
        return WashoutFilter(params, **washout_filter_options(settings))

    # -- parameters -----------------------------------------------------------------------
    def _values(self) -> dict[str, object]:
        return {n: self.get_parameter(n).value for n in
                [p.name for p in self.specs] + [st.name for st in SETTINGS]}

    def _on_set_parameters(self, changed: list[Parameter]) -> SetParametersResult:
        """A live change: validated as a whole (as at start and in the tools); the
        algorithm keeps its state, so the pose stays continuous.  Read-only ones rclpy
        refuses."""
        mine = {p.name: p.value for p in changed if p.name in self._names
                or p.name in SETTING_BY_NAME}
        try:
            params, settings = self.validate({**self._values(), **mine})
        except (ValueError, KeyError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self.sup.set_params(params)
        self.sup.settings = supervisor_settings(settings)
        if mine:
            self.get_logger().info('parameters changed: ' + ', '.join(
                f'{k}={v}' for k, v in mine.items()))
        return SetParametersResult(successful=True)

    # -- callbacks ------------------------------------------------------------------------
    def _on_accel(self, msg: AccelStamped) -> None:
        cmd, reason = self.sup.on_input(stamp_ns(msg), accel_of(msg), time.monotonic())
        if reason is not None and reason.kind is RefusalKind.NEW_TIME_BASE:
            self.get_logger().info(f'/vehicle/accel: {reason}')
        elif reason is not None and cmd is not None:
            self.get_logger().warn(f'/vehicle/accel: {reason}', throttle_duration_sec=1.0)
        elif reason is not None:
            self._warn(reason)
        if cmd is not None:
            self._publish(cmd)
        self._report_mode()

    def _warn(self, reason: Refusal) -> None:
        """A refused sample, warned about at most once a second *per kind of reason*, so
        that one frequent fault does not hide another."""
        if self._warnings.due(reason.kind, time.monotonic()):
            self.get_logger().warn(f'/vehicle/accel sample refused: {reason} '
                                   f'({self.sup.refused} refused so far)')

    def _on_tick(self) -> None:
        cmd = self.sup.on_tick(time.monotonic())
        if cmd is not None:
            self._publish(cmd)
        self._report_mode()

    def _on_return_to_neutral(self, _req: Trigger.Request, resp: Trigger.Response
                              ) -> Trigger.Response:
        self.sup.request_neutral(time.monotonic())
        resp.success = True
        resp.message = 'returning to neutral; call ~/resume to let input drive it again'
        return resp

    def _on_resume(self, _req: Trigger.Request, resp: Trigger.Response) -> Trigger.Response:
        self.sup.resume()
        resp.success = True
        resp.message = ('cueing resumes with the next valid input' if
                        self.sup.mode is not Mode.RETURNING else
                        'cueing resumes with the next valid input once at neutral')
        return resp

    # -- output ---------------------------------------------------------------------------
    def _publish(self, cmd: PoseCommand) -> None:
        if not self.context.ok():   # shutting down (SIGINT/SIGTERM): publish nothing more
            return
        if not (np.all(np.isfinite(cmd.position)) and np.all(np.isfinite(cmd.rpy))):
            # Cannot happen with validated input; never pass a NaN on.
            self.get_logger().error('non-finite pose command suppressed',
                                    throttle_duration_sec=1.0)
            return
        pose = PoseStamped()
        set_stamp(pose.header, cmd.stamp_ns)
        pose.header.frame_id = self.frame_id
        set_pose(pose, cmd.position, cmd.rpy)
        self.pub_pose.publish(pose)
        if self._on_pose_cmd is not None:
            self._on_pose_cmd(pose)
        if not self.pub_desired.get_subscription_count():
            return   # a diagnostic topic: built only when someone listens (~0.1 ms each)
        des = AccelStamped()
        set_stamp(des.header, cmd.stamp_ns)     # its own header: the pose's is not touched
        des.header.frame_id = 'cab'
        set_accel(des, cmd.desired)
        self.pub_desired.publish(des)

    def _report_mode(self) -> None:
        if self.sup.mode is not self._last_mode:
            self.get_logger().info(f'mode {self._last_mode.value} → {self.sup.mode.value}')
            self._last_mode = self.sup.mode
        self._pace_timer()

    def _pace_timer(self) -> None:
        """While input drives the cue the timer is only the watchdog: a tick every
        input_timeout/8 (the return starts at most 1/8 of the timeout late) instead of
        neutral_rate.  Why: an rclpy timer tick costs ~1.2 ms of CPU on a 2-core machine
        (a no-op 100 Hz timer: 12 % of a core, measured), CPU the cueing needs."""
        period = self._tick_period
        if self.sup.mode is Mode.ACTIVE:
            period = max(period, self.sup.settings.input_timeout / 8.0)
        if period != self._timer_period:
            self._timer.timer_period_ns = int(period * 1e9)
            self._timer_period = period


class WashoutNode(CueingNode):
    """The paper's classical washout (washout.py)."""

    def __init__(self, on_pose_cmd: Callable[[PoseStamped], None] | None = None) -> None:
        super().__init__('washout', on_pose_cmd)


def main(args: list[str] | None = None) -> None:
    run_nodes(WashoutNode, 'washout', args=args,
              description=__doc__.split('\n\n')[0])
