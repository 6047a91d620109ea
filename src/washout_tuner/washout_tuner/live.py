"""Evaluation through the running ROS graph (``evaluate --live``, ``tune --live``).

The graph is the nodes ``washout``, ``inverse_kinematics`` and ``platform`` (started by
the user with ``ros2 run``).  For each candidate the evaluator
1. sets the candidate's parameters on ``washout`` through its parameter service;
2. waits until the platform is at rest at neutral;
3. replays the scenario into /vehicle/accel as fast as the graph keeps up: sample k is
   published once the head acceleration of sample k − ``window`` has come back (so no
   message is lost and none waits in a queue), with header stamps on the scenario's own
   time grid (stamps drive every node's dt); for an MPC with a preview, each sample is
   preceded by a forecast of the next ``prediction_preview`` + FORECAST_MARGIN s of the
   scenario on /vehicle/accel_forecast (what a vehicle model that knows ahead would send;
   the margin makes a forecast that overtakes its sample harmless);
4. collects /platform/pose_cmd and /platform/head_accel by stamp and scores J with the
   offline chain's formulas;
5. for mpc_cueing, reads how many of its solves over the run failed or overran its
   ``step_budget`` from its next /diagnostics report (the previous plan went on for 0.1 s,
   then the return to neutral, so the pose commands then differ from offline by design: a
   loaded machine).

The live head sensor differentiates causally (the three-point stencil over the last three
samples), so its value at sample k describes sample k − 1; the series is shifted back by
one sample before scoring.
J_ear is a property of the washout's output (tilt rate, return acceleration), which is
checked to equal the offline washout's (the largest pose-command difference is reported);
it is taken from one offline run of the same parameters, which also gives the workspace
violation (the nodes never pass an unreachable pose on, so it cannot be measured live).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import AccelStamped, PoseStamped
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.node import Node
from trajectory_msgs.msg import MultiDOFJointTrajectory

from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.messages import (diagnostic_value, pose_of, set_accel, set_stamp,
                                        stamp_ns, xyz)
from motion_common.ros.qos import TOOL_QOS as QOS
from motion_common.ros.runner import make_executor
from motion_cueing.mpc_params import MpcParams
from motion_cueing.params import WashoutParams
from motion_cueing.washout import tanh_scale

from .chain import Scores, Weights, candidate, candidates, evaluate_batch, score_series
from .driver import driver_fitness
from .errors import LiveError
from .forecast import MARGIN as FORECAST_MARGIN
from .forecast import TOPIC as FORECAST_TOPIC
from .forecast import ForecastError, FromSpeed, forecast_message, sent_forecasts
from .genes import Gene, decode
from .problem import Problem

class LiveGraph(Node):
    """The evaluator's node; ``cueing`` names the cueing node (washout or mpc_cueing)."""

    def __init__(self, cueing: str = 'washout') -> None:
        super().__init__('live_evaluator')
        self.cueing = cueing
        self.pub = self.create_publisher(AccelStamped, '/vehicle/accel', QOS)
        self.pub_forecast = self.create_publisher(MultiDOFJointTrajectory,
                                                  FORECAST_TOPIC, QOS)
        self.head: dict[int, np.ndarray] = {}
        self.cmd: dict[int, np.ndarray] = {}
        self.platform_pose = np.full(6, np.nan)
        self.last_stamp = 0
        self.chain_ok = False     # a platform pose seen under a washout command's stamp
        self.create_subscription(AccelStamped, '/platform/head_accel', self._on_head, QOS)
        self.create_subscription(PoseStamped, '/platform/pose_cmd', self._on_cmd, QOS)
        self.create_subscription(PoseStamped, '/platform/pose', self._on_pose, QOS)
        self.fallback_report: tuple[int, int] | None = None   # (report's stamp ns, count)
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 10)
        self.params = self.create_client(SetParameters, f'/{cueing}/set_parameters')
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
        s = stamp_ns(m)
        self.last_stamp = max(self.last_stamp, s)
        self.head[s] = xyz(m.accel.linear)

    def _on_cmd(self, m: PoseStamped) -> None:
        s = stamp_ns(m)
        self.last_stamp = max(self.last_stamp, s)
        self.cmd[s] = pose_of(m)

    def _on_pose(self, m: PoseStamped) -> None:
        s = stamp_ns(m)
        self.last_stamp = max(self.last_stamp, s)
        if s in self.cmd:
            self.chain_ok = True
        self.platform_pose = pose_of(m)

    def _on_diagnostics(self, m: DiagnosticArray) -> None:
        count = diagnostic_value(m, f'{self.cueing}: solver', 'fallbacks')
        if count is not None:
            self.fallback_report = (stamp_ns(m), int(count))

    def fallbacks_since(self, before: int | None, since_ns: int,
                        timeout: float = 3.0) -> int | None:
        """Fallbacks of the cueing node (mpc_cueing's solver) counted since the report that
        said ``before``, from its first report stamped after ``since_ns`` (it reports once
        a second); None for a node without a solver or with no report in time."""
        if before is None:
            return None
        try:
            self.spin_until(lambda: self.fallback_report is not None
                            and self.fallback_report[0] >= since_ns, timeout,
                            f'/diagnostics from {self.cueing}')
        except LiveError:
            return None
        after = self.fallback_report[1]
        return after - before if after >= before else after     # the node restarted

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
                        and self.params.service_is_ready() and self.chain_ok
                        and (self.cueing != 'mpc_cueing'
                             or self.fallback_report is not None),
                        timeout,
                        f'the {self.cueing}, inverse_kinematics and platform nodes, '
                        'connected (start them with ros2 run)')
        end = time.monotonic() + 1.0      # matched is not yet connected
        while time.monotonic() < end:
            self.spin_once(timeout_sec=0.01)

    def set_parameters(self, params: WashoutParams | MpcParams) -> None:
        values = [Parameter(name=k, value=ParameterValue(
            type=ParameterType.PARAMETER_DOUBLE, double_value=float(v)))
            for k, v in params.as_dict().items()]
        values += [Parameter(name=k, value=ParameterValue(
            type=ParameterType.PARAMETER_STRING, string_value=v))
            for k, v in getattr(params, 'text_values', dict)().items()]
        fut = self.params.call_async(SetParameters.Request(parameters=values))
        self.spin_until(fut.done, 10.0, f'/{self.cueing}/set_parameters')
        bad = [r.reason for r in fut.result().results if not r.successful]
        if bad:
            raise LiveError(f'{self.cueing} refused the parameters: ' + '; '.join(bad))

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

    def replay(self, t: np.ndarray, u: np.ndarray, window: int = 16, timeout: float = 10.0,
               forecast: float = 0.0, error: ForecastError | FromSpeed | None = None
               ) -> tuple[np.ndarray, np.ndarray]:
        """(head a_out (T, 3), pose_cmd (T, 6)) by stamp, every sample accounted for;
        ``forecast`` s of the scenario ahead sent before each sample (0: none), as
        recorded or as ``error`` makes it (forecast.sent_forecasts)."""
        self.head.clear()       # bounded memory over a long live tuning run
        self.cmd.clear()
        base = max(time.time_ns(), self.last_stamp + 1_000_000_000)
        stamps = base + np.rint(t * 1e9).astype(np.int64)
        sent = sent_forecasts(stamps, u, forecast, error) if forecast > 0.0 else None
        made = error is not None and not error.exact    # made at every sample, as offline
        for k, (s, uk) in enumerate(zip(stamps, u)):
            if k >= window:
                need = int(stamps[k - window])
                self.spin_until(lambda: need in self.head, timeout,
                                f'/platform/head_accel of sample {k - window}')
            if sent is not None and (k + 1 < t.size or made):  # recorded: nothing ahead
                self.pub_forecast.publish(forecast_message(int(s), *sent(k)))
            msg = AccelStamped()
            set_stamp(msg.header, int(s))
            msg.header.frame_id = 'cab'
            set_accel(msg, uk)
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


def cueing_node(params: WashoutParams | MpcParams) -> str:
    """The node that runs these parameters: washout or mpc_cueing."""
    return 'mpc_cueing' if isinstance(params, MpcParams) else 'washout'


@dataclass(frozen=True)
class LiveRun:
    """One candidate through the graph: J and its parts, the series, and how it ran."""

    scores: Scores
    violation: float                 # from the offline limiter (0 = feasible)
    pose_cmd_max_difference_to_offline: float
    samples: int
    wall_seconds: float
    a: np.ndarray                    # (T, 3) desired
    a_out: np.ndarray                # (T, 3) reproduced, the sensor's lag removed
    j_driver: float = math.nan       # driver.py's fitness (with fitness='driver')
    fallbacks: int | None = None     # mpc_cueing's solves failed or over budget in the run

    def fitness(self, weights: Weights) -> float:
        """What the GA minimises: J, or J_driver (as chain.BatchResult.fitness)."""
        return self.j_driver if weights.fitness == 'driver' else float(self.scores.j)

    @property
    def samples_per_second(self) -> float:
        return self.samples / self.wall_seconds


def evaluate_live(graph: LiveGraph, params: WashoutParams | MpcParams, t: np.ndarray,
                  u: np.ndarray, hexapod: Hexapod, weights: Weights = Weights(),
                  reference: WashoutParams | MpcParams | None = None,
                  count_fallbacks: bool = True,
                  forecast: ForecastError | FromSpeed | None = None,
                  vehicle: np.ndarray | None = None,
                  vehicle_std: np.ndarray | None = None) -> LiveRun:
    """One candidate through the graph, scored by the offline chain's own formula;
    ``count_fallbacks`` (mpc_cueing): wait for the node's next report of its fallbacks
    after the run (it reports once a second; at most 3 s), which ``tune --live`` does not
    (up to a second per candidate); ``forecast``: what is sent ahead with a preview
    (None: the series' own next P s), offline the same; ``vehicle``: what J_driver
    compares with where ``u`` carries noise (Scenario.clean; None: ``u``) and
    ``vehicle_std`` its standard deviation (Scenario.clean_std)."""
    graph.set_parameters(params)
    graph.wait_at_rest()
    before = graph.fallback_report[1] if graph.fallback_report and count_fallbacks else None
    t0 = time.monotonic()
    preview = params.preview if isinstance(params, MpcParams) else 0.0
    head, cmd = graph.replay(t, u, forecast=preview + FORECAST_MARGIN if preview > 0 else 0.0,
                             error=forecast)
    wall = time.monotonic() - t0
    fallbacks = graph.fallbacks_since(before, time.time_ns())
    a_out = np.vstack([head[1:], head[-1:]])          # the sensor's one-sample lag
    dt = float(t[1] - t[0])
    a = tanh_scale(u[:, :3], (params if reference is None else reference).a_max)
    off = evaluate_batch(candidates(params), t, u, hexapod, 'ideal', weights,
                         keep_series=True, reference=reference, forecast_error=forecast)
    s = off.series
    scores = score_series(a, a_out, s['tilt'][0], s['platform_accel'][0], dt, weights)
    j_driver = math.nan if weights.fitness != 'driver' else \
        float(driver_fitness(u if vehicle is None else vehicle, a_out, dt, vehicle_std))
    return LiveRun(scores, float(off.violation[0]),
                   float(np.abs(cmd - s['pose_cmd'][0]).max()), int(t.size), wall, a, a_out,
                   j_driver, fallbacks)


class LiveScorer:
    """Scores a population through the running graph, one candidate after the other (the
    PopulationScorer of ``tune --live``)."""

    workers = 1

    def __init__(self, problem: Problem, genes: tuple[Gene, ...]) -> None:
        import rclpy
        self.problem, self.genes = problem, genes
        rclpy.init()
        self.graph = LiveGraph(cueing_node(problem.base))
        self.graph.wait_for_graph()
        self.hexapod = Hexapod(problem.geometry)

    def __call__(self, population: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        params, _ = decode(self.genes, population, self.problem.base)
        n, n_s = population.shape[0], len(self.problem.scenarios)
        per = np.zeros((n, n_s))
        violation = np.zeros(n)
        for i in range(n):
            cand = candidate(params, i)
            for k, sc in enumerate(self.problem.scenarios):
                run = evaluate_live(self.graph, cand, sc.t, sc.u, self.hexapod,
                                    self.problem.weights, self.problem.base,
                                    count_fallbacks=False, forecast=sc.forecast,
                                    vehicle=sc.clean, vehicle_std=sc.clean_std)
                violation[i] = max(violation[i], run.violation)
                per[i, k] = run.fitness(self.problem.weights)
        return violation, per.sum(axis=1), per

    def close(self) -> None:
        import rclpy
        self.graph.destroy_node()
        rclpy.try_shutdown()
