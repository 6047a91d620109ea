"""ROS 2 node ``mpc_cueing``: model predictive cueing in place of ``washout`` in the graph.

The washout's topics, services, QoS, supervisor and safety (washout_node.CueingNode:
input checks, time base, loss of input → return to neutral below the thresholds, input
back → resume at once, no NaN, and the limiter downstream keeps every command within the
stroke), with the MPC of mpc.py.  Parameters: the MPC's table (mpc_params.py: weights,
horizon, prediction, limits; may be set at run time without a jump), the node settings it
shares with the washout, ``reference`` (trend | decay | hold), ``compare``
(specific_force | perceived) and ``vestibular_model``, ``geometry_file`` (the
hexapod whose workspace the plan keeps to), ``solver`` (daqp | osqp | clarabel),
``step_budget``, ``forecast_topic``.
It also subscribes ``forecast_topic`` (trajectory_msgs/MultiDOFJointTrajectory,
motion_common.ros.messages.forecast_of: what the vehicle model knows of its acceleration
ahead, stamped on the /vehicle/accel time base), used with ``prediction_preview`` > 0 (and
ignored otherwise): the latest forecast is the reference as far as the preview reaches
(mpc.py).  Without a
fresh one the plan uses the live prediction (counted: forecast_misses); with one reaching
less than the preview, it as far as it reaches (counted: forecast_short); one NaN on every
axis says the sender knows nothing ahead now (standstill.py: not braking), and the plan uses
the live prediction (counted: forecast_declined).
/diagnostics: solves, fallbacks (a failed or over-budget solve: the previous plan's next
input is used instead), yaw_relaxed (plans made again with the yaw-rate band stretched to
a still platform, when the vehicle's yaw was beyond the workspace), the solve time,
forecasts used, refused, missed, short and declined, and with ``input.noise_window`` the
noise estimated on the input and the one the tracker runs on (m/s²).
"""
from __future__ import annotations

import motion_common.ros.blas  # noqa: F401  (one BLAS thread; before numpy)

from collections.abc import Callable

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import AccelStamped, PoseStamped
from trajectory_msgs.msg import MultiDOFJointTrajectory

from motion_common.ros.messages import forecast_of, stamp_ns
from motion_common.ros.params import declare_float, described
from motion_common.ros.qos import CHAIN_QOS, DIAGNOSTICS_DEPTH
from motion_common.ros.runner import run_nodes

from . import mpc_params
from .mpc import MpcCueing, forecast_axes
from .qp_solvers import SOLVERS
from .supervisor import SupervisorSettings
from .washout_node import CueingNode


HOLD_AHEAD_NS = 500_000_000   # a forecast up to 0.5 s ahead of the last input waits for its sample
MAX_HELD = 64                  # forecasts held at most (at 100 Hz: 0.64 s of them)


class MpcNode(CueingNode):
    specs = mpc_params.SPECS
    read_overrides: set[str]      # given names it reads without declaring them (ALIASES)

    def __init__(self, on_pose_cmd: Callable[[PoseStamped], None] | None = None) -> None:
        self.read_overrides = set()
        super().__init__('mpc_cueing', on_pose_cmd)
        self._names.update(mpc_params.TEXT)
        self.pub_diag = self.create_publisher(DiagnosticArray, '/diagnostics',
                                              DIAGNOSTICS_DEPTH)
        self._fallbacks_said = 0          # fallbacks already warned about
        self.create_timer(1.0, self._diagnose)

    def subscribe_ahead(self) -> None:
        """The forecast before /vehicle/accel: a forecast and its sample queued together
        (a loaded node, a bag replayed faster than real time) are then taken in the order
        sent, forecast first.  Made after the sample's subscription, every plan of such a
        run used the forecast of the sample before (evaluate --live with the stop forecast
        from the speed: 6.3e-5 m from the offline plans, exactly the offline plans fed each
        forecast a sample late)."""
        self.forecasts = self.forecasts_refused = 0
        self._held: list[tuple[int, np.ndarray, np.ndarray]] = []
        self.create_subscription(MultiDOFJointTrajectory,
                                 self.get_parameter('forecast_topic').value,
                                 self._on_forecast, CHAIN_QOS)

    def _on_accel(self, msg: AccelStamped) -> None:
        """The forecasts held for this sample (stamped at or before it) first."""
        self._use_held(stamp_ns(msg))
        super()._on_accel(msg)

    def start_default(self, spec) -> float:
        """An earlier name given for several axes (mpc_params.ALIASES: a file of before the
        per-axis split) starts each of them, unless the axis's own name is given too.  The
        earlier names are not declared: ``ros2 param dump`` nests by the dots, and
        ``prediction_lead`` could not hold both a value and ``prediction_lead.x``."""
        given = getattr(self, '_parameter_overrides', {})   # rclpy: no public accessor
        for old, new in mpc_params.ALIASES.items():
            if spec.name in new and old in given:
                self.read_overrides.add(old)
                return mpc_params.alias_value(old, given[old].value)
        return spec.default

    def declare_extra(self) -> None:
        for name, (default, allowed, desc) in mpc_params.TEXT_SPECS.items():
            self.declare_parameter(name, default, described(f'{desc}: ' + ', '.join(allowed)))
        self.declare_parameter('solver', 'daqp', described(
            'QP solver: ' + ', '.join(SOLVERS), read_only=True))
        self.declare_parameter('forecast_topic', '/vehicle/accel_forecast', described(
            'forecast of the vehicle\'s acceleration (trajectory_msgs/MultiDOFJointTrajectory'
            '), used with prediction_preview > 0', read_only=True))
        default, low, high, unit, desc = mpc_params.NODE_NUMBERS['step_budget']
        self._budget = declare_float(self, 'step_budget', default, desc, low, high, unit,
                                     read_only=True)

    def _values(self) -> dict[str, object]:
        return {**super()._values(),
                **{k: self.get_parameter(k).value for k in mpc_params.TEXT}}

    def validate(self, values: dict):
        return mpc_params.validate(values)

    def make_cueing(self, params, settings: SupervisorSettings) -> MpcCueing:
        solver = self.get_parameter('solver').value
        if solver not in SOLVERS:
            raise ValueError(f'parameter solver must be one of {", ".join(SOLVERS)}, got '
                             f'{solver!r}')
        cueing = MpcCueing(params, self.hexapod, solver=solver, budget=self._budget)
        cueing.step(0.0, np.zeros(6))      # the first solve loads the solver (a reset
        # then starts it cold again, as every new stream does)
        cueing.reset()
        cueing.solves = cueing.fallbacks = cueing.yaw_relaxed = 0
        cueing.solve_seconds.clear()
        return cueing

    def _on_forecast(self, msg: MultiDOFJointTrajectory) -> None:
        """The latest forecast, put on the filter's time base through the last input's
        stamp; refused (and warned about once a second) when malformed, non-finite (but
        for an axis NaN at every point: one it does not forecast), not increasing in time
        or beyond the input limits.  One stamped after the last input handled, by up to
        HOLD_AHEAD_NS, is held until its own sample comes (_on_accel): taken before the
        sample ahead of it, it would have replaced that sample's forecast in its plan."""
        m, last = self.sup.filter, self.sup.clock.last_ns
        if m.params.preview <= 0.0 or last is None:
            return
        try:
            stamp, times, accel = forecast_of(msg)
            # an axis the sender does not forecast is NaN at every point: checked as 0
            bad = self.sup.check_input(np.where(forecast_axes(accel)[None, :], accel, 0.0))
            if bad is not None:
                raise ValueError(str(bad))
            if 0 < stamp - last <= HOLD_AHEAD_NS:
                self._held.append((stamp, times, accel))
                del self._held[:-MAX_HELD]          # bounded: a newer one supersedes them
            else:
                m.use_forecast(m.now + (stamp - last) * 1e-9 + times, accel)
        except ValueError as exc:
            self.forecasts_refused += 1
            self.get_logger().warn(f'forecast refused: {exc} ({self.forecasts_refused} so '
                                   'far)', throttle_duration_sec=1.0)
            return
        self.forecasts += 1

    def _use_held(self, sample_ns: int) -> None:
        """Hand the MPC, in the order sent, the held forecasts stamped at or before the
        sample about to be planned; the later ones wait for theirs."""
        m, last = self.sup.filter, self.sup.clock.last_ns
        if last is not None and sample_ns <= last:   # time went back: a bag played again
            self._held.clear()
            return
        due = [h for h in self._held if h[0] <= sample_ns]
        self._held = [h for h in self._held if h[0] > sample_ns]
        for stamp, times, accel in due:
            if last is not None and m.params.preview > 0.0:
                m.use_forecast(m.now + (stamp - last) * 1e-9 + times, accel)

    def _diagnose(self) -> None:
        if not self.context.ok():
            return
        m = self.sup.filter
        if m.fallbacks > self._fallbacks_said:    # once a second at most, as the report
            self.get_logger().warn(
                f'{m.fallbacks - self._fallbacks_said} solves failed or over step_budget '
                f'in the last second ({m.fallbacks} of {m.solves} so far): the previous '
                'plan went on, and once it ran out the return to neutral')
            self._fallbacks_said = m.fallbacks
        took = np.array(m.solve_seconds[-1000:]) * 1e3
        del m.solve_seconds[:-1000]
        st = DiagnosticStatus(name='mpc_cueing: solver', hardware_id='cueing')
        st.level = DiagnosticStatus.WARN if m.fallbacks else DiagnosticStatus.OK
        st.message = (f'{m.fallbacks} fallbacks in {m.solves} solves' if m.fallbacks
                      else f'{m.solves} solves, none failed')
        st.values = [KeyValue(key='solves', value=str(m.solves)),
                     KeyValue(key='fallbacks', value=str(m.fallbacks)),
                     KeyValue(key='yaw_relaxed', value=str(m.yaw_relaxed))]
        if m.params.preview > 0.0:
            st.values += [KeyValue(key='forecasts', value=str(self.forecasts)),
                          KeyValue(key='forecasts_refused', value=str(self.forecasts_refused)),
                          KeyValue(key='forecast_misses', value=str(m.forecast_misses)),
                          KeyValue(key='forecast_short', value=str(m.forecast_short)),
                          KeyValue(key='forecast_declined', value=str(m.forecast_declined))]
            if m.forecast_misses and st.level == DiagnosticStatus.OK:
                st.level = DiagnosticStatus.WARN
                st.message += (f'; {m.forecast_misses} plans without a forecast (the live '
                               'prediction used)')
        if m.params.input_noise_window > 0.0:   # the noise estimated, and the tracker's
            tracked, estimate = m.input_noise
            st.values += [KeyValue(key='input_noise_estimate_m_s2',
                                   value='none yet' if estimate is None else f'{estimate:.4f}'),
                          KeyValue(key='input_noise_tracked_m_s2', value=f'{tracked:.4f}')]
        if m.params.heave_split > 0.0:     # heave jolts clipped at the feedthrough's limit
            st.values.append(KeyValue(key='heave_feedthrough_limited_steps',
                                      value=str(m.heave_limited)))
        if took.size:
            st.values += [KeyValue(key='solve_ms_p50', value=f'{np.percentile(took, 50):.3f}'),
                          KeyValue(key='solve_ms_max', value=f'{took.max():.3f}')]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)


def main(args: list[str] | None = None) -> None:
    run_nodes(MpcNode, 'mpc_cueing', args=args, description=__doc__.split('\n\n')[0])
