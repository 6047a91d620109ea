"""Evaluation through the running ROS graph (``evaluate --live``, ``tune --live``).

The graph is the nodes ``washout``, ``inverse_kinematics`` and ``platform`` (started by
the user with ``ros2 run``).  For each candidate the evaluator
1. sets the candidate's parameters on ``washout`` through its parameter service;
2. waits until the platform is at rest at neutral;
3. replays the scenario into /vehicle/accel as fast as the graph keeps up: sample k is
   published once the head acceleration of sample k − ``window`` has come back (so no
   message is lost and none waits in a queue), with header stamps on the scenario's own
   time grid (stamps drive every node's dt);
4. collects /platform/pose_cmd and /platform/head_accel by stamp and scores J with the
   offline chain's formulas.

The live head sensor differentiates causally (backward differences), so its value at
sample k describes sample k − 1; the series is shifted back by one sample before scoring.
J_ear is a property of the washout's output (tilt rate, return acceleration), which is
checked to equal the offline washout's (the largest pose-command difference is reported);
it is taken from the offline washout run of the same parameters.
"""
from __future__ import annotations

import time

import numpy as np
from geometry_msgs.msg import AccelStamped, PoseStamped
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

from hexapod_kinematics.kinematics import Hexapod, rpy_from_quaternion
from hexapod_kinematics.node_runner import make_executor
from motion_cueing.params import WashoutParams
from motion_cueing.washout import run_batch, tanh_scale

from .chain import Weights, evaluate_batch, integrate

QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)


class LiveError(Exception):
    pass


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


class LiveGraph(Node):
    def __init__(self) -> None:
        super().__init__('live_evaluator')
        self.pub = self.create_publisher(AccelStamped, '/vehicle/accel', QOS)
        self.head: dict[int, np.ndarray] = {}
        self.cmd: dict[int, np.ndarray] = {}
        self.platform_pose = np.full(6, np.nan)
        self.last_stamp = 0
        self.chain_ok = False     # a platform pose seen under a washout command's stamp
        self.create_subscription(AccelStamped, '/platform/head_accel', self._on_head, QOS)
        self.create_subscription(PoseStamped, '/platform/pose_cmd', self._on_cmd, QOS)
        self.create_subscription(PoseStamped, '/platform/pose', self._on_pose, QOS)
        self.params = self.create_client(SetParameters, '/washout/set_parameters')
        # one executor for the node's life (rclpy.spin_once(node) adds and removes the node
        # on every call, which costs a rebuild of the wait set each time)
        self._executor = make_executor()
        self._executor.add_node(self)

    def spin_once(self, timeout_sec: float) -> None:
        self._executor.spin_once(timeout_sec=timeout_sec)

    def destroy_node(self) -> None:
        self._executor.shutdown()
        super().destroy_node()

    def _on_head(self, m: AccelStamped) -> None:
        s = _stamp(m)
        self.last_stamp = max(self.last_stamp, s)
        self.head[s] = np.array([m.accel.linear.x, m.accel.linear.y, m.accel.linear.z])

    def _on_cmd(self, m: PoseStamped) -> None:
        s = _stamp(m)
        self.last_stamp = max(self.last_stamp, s)
        o = m.pose.orientation
        self.cmd[s] = np.concatenate([[m.pose.position.x, m.pose.position.y, m.pose.position.z],
                                      rpy_from_quaternion(np.array([o.x, o.y, o.z, o.w]))])

    def _on_pose(self, m: PoseStamped) -> None:
        self.last_stamp = max(self.last_stamp, _stamp(m))
        if _stamp(m) in self.cmd:
            self.chain_ok = True
        o = m.pose.orientation
        self.platform_pose = np.concatenate(
            [[m.pose.position.x, m.pose.position.y, m.pose.position.z],
             rpy_from_quaternion(np.array([o.x, o.y, o.z, o.w]))])

    def spin_until(self, done, timeout: float, what: str) -> None:
        end = time.monotonic() + timeout
        while not done():
            if time.monotonic() > end:
                raise LiveError(f'timed out after {timeout:g} s waiting for {what}')
            self.spin_once(timeout_sec=0.005)

    def wait_for_graph(self, timeout: float = 30.0) -> None:
        self.spin_until(lambda: self.pub.get_subscription_count() > 0
                        and self.count_publishers('/platform/head_accel') > 0
                        and self.count_publishers('/platform/pose_cmd') > 0
                        and self.params.service_is_ready() and self.chain_ok, timeout,
                        'the washout, inverse_kinematics and platform nodes, connected '
                        '(start them with ros2 run)')
        end = time.monotonic() + 1.0      # matched is not yet connected
        while time.monotonic() < end:
            self.spin_once(timeout_sec=0.01)

    def set_parameters(self, params: WashoutParams) -> None:
        req = SetParameters.Request(parameters=[
            Parameter(name=k, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                   double_value=float(v)))
            for k, v in params.as_dict().items()])
        fut = self.params.call_async(req)
        self.spin_until(fut.done, 10.0, '/washout/set_parameters')
        bad = [r.reason for r in fut.result().results if not r.successful]
        if bad:
            raise LiveError('washout refused the parameters: ' + '; '.join(bad))

    def wait_at_rest(self, timeout: float = 60.0) -> None:
        """Until the washout holds neutral (its commands are exactly zero: it is in its
        ``neutral`` mode, not still returning, and takes the next input as a fresh start)
        and the platform has been at neutral for 0.5 s."""
        since = [None]

        def rest() -> bool:
            p = self.platform_pose
            last_cmd = self.cmd[max(self.cmd)] if self.cmd else np.ones(6)
            ok = bool(np.all(np.isfinite(p)) and np.abs(p[:3]).max() < 2e-4
                      and np.abs(p[3:]).max() < 2e-4 and not np.any(last_cmd))
            if not ok:
                since[0] = None
                return False
            since[0] = since[0] or time.monotonic()
            return time.monotonic() - since[0] > 0.5
        self.spin_until(rest, timeout, 'the platform to come to rest at neutral')

    def replay(self, t: np.ndarray, u: np.ndarray, window: int = 16, timeout: float = 10.0
               ) -> tuple[np.ndarray, np.ndarray]:
        """(head a_out (T, 3), pose_cmd (T, 6)) by stamp, every sample accounted for."""
        self.head.clear()       # bounded memory over a long live tuning run
        self.cmd.clear()
        base = max(time.time_ns(), self.last_stamp + 1_000_000_000)
        stamps = base + np.rint(t * 1e9).astype(np.int64)
        for k, (s, uk) in enumerate(zip(stamps, u)):
            if k >= window:
                need = int(stamps[k - window])
                self.spin_until(lambda: need in self.head, timeout,
                                f'/platform/head_accel of sample {k - window}')
            msg = AccelStamped()
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(s), 1_000_000_000)
            msg.header.frame_id = 'cab'
            (msg.accel.linear.x, msg.accel.linear.y, msg.accel.linear.z,
             msg.accel.angular.x, msg.accel.angular.y, msg.accel.angular.z) = map(float, uk)
            self.pub.publish(msg)
            self.spin_once(timeout_sec=0.0)
        last = int(stamps[-1])
        self.spin_until(lambda: last in self.head and last in self.cmd, timeout,
                        'the last samples')
        missing = [int(s) for s in stamps if int(s) not in self.head or int(s) not in self.cmd]
        if missing:
            raise LiveError(f'{len(missing)} of {len(stamps)} samples lost in the graph')
        return (np.array([self.head[int(s)] for s in stamps]),
                np.array([self.cmd[int(s)] for s in stamps]))


def evaluate_live(graph: LiveGraph, params: WashoutParams, t: np.ndarray, u: np.ndarray,
                  hexapod: Hexapod, weights: Weights = Weights(),
                  reference: WashoutParams | None = None) -> dict:
    """One candidate through the graph: J and its parts, and the series."""
    graph.set_parameters(params)
    graph.wait_at_rest()
    t0 = time.monotonic()
    head, cmd = graph.replay(t, u)
    wall = time.monotonic() - t0
    a_out = np.vstack([head[1:], head[-1:]])          # the sensor's one-sample lag
    dt = float(t[1] - t[0])
    ref = params if reference is None else reference
    a = tanh_scale(u[:, :3], ref.a_max)
    err = a - a_out
    j_a = float(integrate(np.sum(err * err, axis=-1), dt))
    derr = np.gradient(err, dt, axis=0)
    j_jerk = float(integrate(np.sum(np.maximum(derr, 0.0) ** 2, axis=-1), dt))
    off = evaluate_batch(WashoutParams.stack([params]), t, u, hexapod, 'ideal', weights,
                         reference=reference)
    wo = run_batch(params, t, u)
    offline_cmd = np.concatenate([wo.position, wo.rpy], axis=-1)
    j = weights.q1 * j_a + weights.q2 * j_jerk + weights.q3 * float(off.j_ear[0])
    return {'J': j, 'J_a': j_a, 'J_jerk': j_jerk, 'J_ear': float(off.j_ear[0]),
            'pose_cmd_max_difference_to_offline': float(np.abs(cmd - offline_cmd).max()),
            'samples': int(t.size), 'wall_seconds': wall,
            'samples_per_second': t.size / wall, 'a_out': a_out, 'a': a, 'pose_cmd': cmd}
