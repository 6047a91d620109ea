"""ROS 2 node ``vehicle_input``: a running vehicle model's sensors → /vehicle/accel.

Subscribes  ``input_topic`` (sensor_msgs/Imu with ``source:=imu``, nav_msgs/Odometry with
            ``source:=odometry``), as CARLA's, Gazebo's or Autoware's bridges publish them.
Publishes   /vehicle/accel (geometry_msgs/AccelStamped, the topic contract: acceleration
            at the driver's head, gravity excluded, m/s², and angular acceleration, rad/s²,
            cab frame), under the input's stamp.
            With ``source:=odometry`` and ``stop_forecast_reach`` > 0, also
            ``forecast_topic`` (/vehicle/accel_forecast, trajectory_msgs/
            MultiDOFJointTrajectory, before each sample under its stamp): what the speed
            tells of a braking's stop (standstill.py; x only, NaN on every axis when
            nothing is known), for mpc_cueing with prediction_preview (mpc_standstill.yaml).
            With ``road_topic`` also y: the lateral the road ahead gives (road_preview.py).
Subscribes  ``road_topic`` (nav_msgs/Path, optional): the lane's centreline ahead in the
            odometry's frame, in the direction of travel, as the simulator's scene knows
            it; the last one received holds until the next.
Parameters  source, input_topic (empty = /imu or /odom), head_offset (sensor → driver's
            head in the vehicle frame, m), stop_forecast_reach (s, 0 = off), forecast_topic,
            road_topic (empty = off), road_forecast_reach (s; 0 = as far as the stop's:
            farther for mpc_cueing's tilt.lookahead); velocity_noise (m/s, told),
            velocity_noise_window (s, the estimate's; 0 = the told noise, fixed) and
            velocity_variability (m/s³): an odometry's velocity tracked through its noise
            (odometry_rate.py; a clean one is differenced as before, to the bit);
            angular_velocity_noise (rad/s), angular_velocity_noise_window (s) and
            angular_velocity_variability (rad/s³): either source's ω tracked through a
            gyro's noise, its rate α (angular_rate.py; a clean ω differenced, to the bit).

The conversion is motion_common.vehicle's, the one the offline bag readers use: gravity
removed with the orientation (a level sensor when the Imu gives none), the transport term
for odometry, the lever arm to the head through ω and α.  Rates are backward differences
of the stamps (offline: central), so α and an odometry's dv/dt are half a sample late;
an odometry's v_x and v_y whose noise is estimated above odometry_rate.NOISE_ON are
tracked instead, their rate the acceleration (odometry_rate.py), and so is an ω whose
noise is (α its rate, angular_rate.py).
Samples with NaN or stamps that do not advance are refused (a new time base after 0.5 s
of silence restarts the differences), and so are samples no sensor sends (an orientation
that is not a unit quaternion, a speed, ω or specific force beyond any vehicle's sensor)
before they reach any state; a sample whose acceleration the cueing would refuse (a jump
in the vehicle's state) is not sent, and the rates start again from it
(sensor_checks.py).  Refusals are warned about once a second per kind.
"""
from __future__ import annotations

import motion_common.ros.blas  # noqa: F401  (one BLAS thread; before numpy)

import time
from collections import deque

import numpy as np
from geometry_msgs.msg import AccelStamped
from nav_msgs.msg import Odometry, Path
from rclpy.node import Node
from sensor_msgs.msg import Imu
from trajectory_msgs.msg import MultiDOFJointTrajectory

from motion_common.frames import rpy_from_quaternion
from motion_common.refusal import Refusal, RefusalKind
from motion_common.constants import ABSURD_ACCELERATION, ABSURD_ANGULAR_ACCELERATION
from motion_common.ros.messages import (forecast_message, quaternion_of, set_accel,
                                         stamp_ns, xyz)
from motion_common.ros.params import declare_float, described
from motion_common.ros.qos import CHAIN_QOS
from motion_common.ros.runner import run_nodes
from motion_common.throttle import OncePer
from motion_common.timebase import Arrival, StreamClock
from motion_common.vehicle import accel_from_imu, accel_from_odometry, at_head, forward_speed_at

from .angular_rate import ANGULAR_VARIABILITY, AngularRate
from .odometry_rate import NOISE_WINDOW, VARIABILITY, TrackedRate, VelocityRate
from .road_preview import WINDOW, Road, merged, road_forecast, road_offset
from .sensor_checks import check_converted, check_sample, is_unit_quaternion
from .standstill import MOVING, standstill_forecast

SOURCES = {'imu': (Imu, '/imu'), 'odometry': (Odometry, '/odom')}
SILENCE = 0.5   # s without input: an earlier stamp then starts a new time base
ROAD_QOS = 1    # the last road only (reliable, volatile: any publisher's durability)


class VehicleInput:
    """The node's logic without ROS: one sensor sample → (u (6,) or None, refusal)."""

    def __init__(self, source: str, head_offset: np.ndarray, stop_reach: float = 0.0,
                 road: bool = False, road_reach: float = 0.0,
                 velocity_rate: VelocityRate | None = None,
                 angular_rate: AngularRate | None = None,
                 most: tuple[float, float] = (ABSURD_ACCELERATION,
                                                  ABSURD_ANGULAR_ACCELERATION)) -> None:
        """``velocity_rate``: an odometry's dv/dt (None: its noise estimated over
        NOISE_WINDOW s, odometry_rate.py); ``angular_rate``: dω/dt, either source's (None:
        likewise, angular_rate.py); ``most``: the largest acceleration (m/s²) and angular
        acceleration (rad/s²) sent, the cueing's max_input_accel and max_input_angular_accel
        (a sample beyond is a jump in the vehicle's state: sensor_checks.py)."""
        if stop_reach > 0.0 and source != 'odometry':
            raise ValueError('parameter stop_forecast_reach needs source:=odometry (an Imu '
                             'gives no speed)')
        if road and stop_reach <= 0.0:
            raise ValueError('parameter road_topic needs source:=odometry and '
                             'stop_forecast_reach > 0 (how far the forecast reaches)')
        if road_reach > 0.0 and not road:
            raise ValueError('parameter road_forecast_reach needs road_topic')
        if velocity_rate is not None and velocity_rate.told > 0.0 and source != 'odometry':
            raise ValueError('parameter velocity_noise needs source:=odometry (an Imu gives '
                             'no velocity)')
        self.road: Road | None = None
        self.road_frame = ''
        self._past: deque[tuple[float, float, float, float, float, float, float]] = deque()
        self.road_offset = 0.0      # s the driver runs ahead of the road (road_offset)
        self._t = 0.0               # s since the time base's first stamp
        self._origin_ns = 0
        self.source = source
        self.offset = np.asarray(head_offset, dtype=float)
        self.stop_reach = stop_reach
        self.road_reach = road_reach if road_reach > 0.0 else stop_reach
        self.clock = StreamClock(SILENCE)
        self.angular_rate = AngularRate() if angular_rate is None else angular_rate
        self.velocity_rate = VelocityRate() if velocity_rate is None else velocity_rate
        self.most = most

    def convert(self, stamp: int, wall: float, f_or_v: np.ndarray, w: np.ndarray,
                q: np.ndarray | None) -> tuple[np.ndarray | None, Refusal | None]:
        """f (Imu: specific force) or v (Odometry: body velocity), ω, orientation.  A
        sample no sensor reads is refused before it reaches any state, and one whose rate
        the cueing would refuse is not sent, the rates starting again from it
        (sensor_checks.py says why)."""
        bad = check_sample(self.source, f_or_v, w, q)
        if bad is not None:
            return None, bad
        verdict = self.clock.judge(stamp, wall)
        if verdict.arrival is Arrival.REFUSED:
            return None, Refusal(RefusalKind.STAMP_NOT_ADVANCING)
        self.clock.accept(stamp, wall)
        note = None
        if verdict.arrival is Arrival.NEW_TIME_BASE:
            self._restart()
            note = Refusal(RefusalKind.NEW_TIME_BASE, verdict.describe(stamp))
        if verdict.arrival is not Arrival.ADVANCE:
            self._origin_ns = stamp
        # from the time base's first stamp, in integer ns, as the bag readers count: float
        # epoch seconds (ulp 2.4e-7 s at 1.8e9 s) would round each 10 ms step by 2.4e-5 of
        # it, and a differenced rate with it
        t = self._t = (stamp - self._origin_ns) * 1e-9
        alpha = self.angular_rate(t, w)
        if self.source == 'imu':
            a = accel_from_imu(f_or_v, q)
        else:
            a = accel_from_odometry(f_or_v, w, self.velocity_rate(t, f_or_v))
        u = np.concatenate([at_head(a, w, alpha, self.offset), alpha])
        jump = check_converted(u, *self.most)
        if jump is not None:        # the rates start again from this sample
            self._restart()
            self.angular_rate(t, w)
            if self.source == 'odometry':
                self.velocity_rate(t, f_or_v)
            return None, jump
        return u, note

    def _restart(self) -> None:
        """Forget the stream so far: a new time base, or a jump in the vehicle's state
        (the road's samples of the driver's timing too: the truck may be elsewhere)."""
        self.angular_rate.reset()
        self.velocity_rate.reset()
        self._past.clear()

    def stop_forecast(self, u: np.ndarray, velocity: np.ndarray, w: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
        """(τ s ahead, u (M, 6)): what the speed at the head tells of the braking now
        (standstill.py), from the head's surge u[0] and the sensor's velocity and ω."""
        forward = forward_speed_at(velocity, w, self.offset)
        return standstill_forecast(float(u[0]), float(forward), self.stop_reach)

    def set_road(self, xy: np.ndarray, frame: str) -> str | None:
        """Take the lane's centreline ``xy`` (K, 2) m in ``frame``; an error (and no road
        known) when it is no road.  The samples kept for the driver's timing are placed
        on the new road (a road sent as a window ahead changes its arc lengths)."""
        try:
            self.road, self.road_frame = Road.from_points(xy), frame
        except ValueError as exc:
            self.road = None
            self._past.clear()
            return str(exc)
        placed = [(t, x, y, h, self.road.locate(np.array([x, y]), h), v, a_y)
                  for t, x, y, h, _, v, a_y in self._past]
        self._past = deque(p for p in placed if p[4] is not None)
        return None

    def forecast(self, u: np.ndarray, velocity: np.ndarray, w: np.ndarray,
                 position: np.ndarray | None = None, q: np.ndarray | None = None,
                 frame: str = '') -> tuple[np.ndarray, np.ndarray]:
        """The stop forecast, with y from the road where one is known in the odometry's
        ``frame`` and the truck at ``position`` (3,) m, oriented ``q`` (x, y, z, w), is on
        it, registered to the driver's timing from the lateral measured over the last
        road_preview.WINDOW s (the last offset told held).  Call it after ``convert`` of
        the same sample."""
        forward = float(forward_speed_at(velocity, w, self.offset))
        stop = standstill_forecast(float(u[0]), forward, self.stop_reach)
        if self.road is None or position is None or q is None or frame != self.road_frame \
                or not (is_unit_quaternion(q) and np.all(np.isfinite(position))):
            return stop
        heading = float(rpy_from_quaternion(q)[2])
        along = self.road.locate(position[:2], heading)
        if along is None:
            return stop
        self._register(along, position, heading, forward, float(u[1]))
        road = road_forecast(self.road, position[:2], heading, forward, float(u[0]),
                             self.road_reach, self.road_offset, along)
        return merged(stop, road)

    def _register(self, along: float, position: np.ndarray, heading: float, forward: float,
                  lateral: float) -> None:
        if forward < MOVING:
            return
        self._past.append((self._t, float(position[0]), float(position[1]), heading, along,
                           forward, lateral))
        while self._past and self._past[0][0] < self._t - WINDOW:
            self._past.popleft()
        past = np.array([p[4:] for p in self._past])
        told = road_offset(past[:, 0], past[:, 1], past[:, 2], self.road.s,
                           self.road.curvature)
        if told is not None:
            self.road_offset = told


def _tracked_rate(node: Node, kind: type[TrackedRate], prefix: str, what: str, rate: str,
                  variability: float, most: float, needs: str = '') -> TrackedRate:
    """A ``kind`` of rate from its three parameters, ``prefix``_noise (as told),
    _noise_window (the estimate's) and _variability (the tracker's bandwidth), each
    declared with its range in ``kind``'s units; ``what`` names the signal, ``rate`` its
    rate, ``needs`` what the parameters need (a source)."""
    unit, module = kind.UNIT, kind.__module__.rsplit('.', 1)[-1]
    return kind(
        declare_float(node, f'{prefix}_noise', 0.0, f'{needs}the RMS of the noise on {what}, '
                      f'as told (used until the first estimate; {module}.py)', 0.0, 1.0, unit,
                      read_only=True),
        declare_float(node, f'{prefix}_noise_window', NOISE_WINDOW, f'{needs}how long the '
                      f'noise on {what} is estimated over (above 2e-4 {unit} it is tracked, '
                      f'its rate {rate}); 0: {prefix}_noise, fixed', 0.0, 60.0, 's',
                      read_only=True),
        declare_float(node, f'{prefix}_variability', variability, f'with {what} tracked: '
                      f'how much the rate of change of {rate} changes from sample to sample '
                      '(higher: quicker, noisier)', 0.1, most, kind.RATE_UNIT.replace('³', '^3'),
                      read_only=True))


class VehicleInputNode(Node):
    def __init__(self) -> None:
        super().__init__('vehicle_input')
        self.declare_parameter('source', 'imu', described(
            'what the vehicle model publishes: imu (sensor_msgs/Imu) or odometry '
            '(nav_msgs/Odometry)', read_only=True))
        self.declare_parameter('input_topic', '', described(
            'topic of the sensor (empty: /imu or /odom)', read_only=True))
        self.declare_parameter('head_offset', [0.0, 0.0, 0.0], described(
            'from the sensor to the driver\'s head in the vehicle frame (x forward, y left, '
            'z up) [m]', read_only=True))
        source = self.get_parameter('source').value
        if source not in SOURCES:
            raise ValueError(f'parameter source must be one of {", ".join(SOURCES)}, got '
                             f'{source!r}')
        offset = np.array(self.get_parameter('head_offset').value, dtype=float)
        if offset.shape != (3,) or not np.all(np.isfinite(offset)):
            raise ValueError('parameter head_offset must be three numbers (m)')
        reach = declare_float(self, 'stop_forecast_reach', 0.0, 'with source:=odometry, '
                              'how far ahead a braking\'s stop is forecast from the speed '
                              '(standstill.py; mpc_standstill.yaml: 2.1, its preview and 0.1 '
                              'beyond); 0: no forecast', 0.0, 10.0, 's', read_only=True)
        self.declare_parameter('forecast_topic', '/vehicle/accel_forecast', described(
            'where the stop forecast goes (mpc_cueing\'s forecast_topic)', read_only=True))
        self.declare_parameter('road_topic', '', described(
            'with source:=odometry and stop_forecast_reach > 0: a nav_msgs/Path of the '
            'lane\'s centreline ahead in the odometry\'s frame, whose lateral (v²κ) the '
            'forecast then gives on y (road_preview.py); empty: none', read_only=True))
        road_reach = declare_float(self, 'road_forecast_reach', 0.0, 'with road_topic, how '
                                   'far ahead the road\'s lateral is forecast (mpc_cueing\'s '
                                   'tilt.lookahead reads it beyond its horizon; '
                                   'mpc_standstill.yaml: 3.1, its horizon, look-ahead and 0.1 '
                                   'beyond); 0: as far as stop_forecast_reach', 0.0, 10.0, 's',
                                   read_only=True)
        rate = _tracked_rate(self, VelocityRate, 'velocity', 'the velocity\'s x and y',
                             'the acceleration', VARIABILITY, 1000.0, 'with source:=odometry, ')
        angular = _tracked_rate(self, AngularRate, 'angular_velocity',
                                'the angular velocity (a gyro\'s)', 'the angular acceleration',
                                ANGULAR_VARIABILITY, 10000.0)
        most = tuple(declare_float(
            self, f'max_{name}', bound, f'the largest {what} sent, as the cueing\'s '
            f'max_input_{name}: a sample whose rates give more is a jump in the vehicle\'s '
            'state (a reset, a teleport), not sent, and the rates start again from it '
            '(sensor_checks.py)', 1.0, 1000.0, unit, read_only=True)
            for name, what, bound, unit in (
                ('accel', 'acceleration', ABSURD_ACCELERATION, 'm/s^2'),
                ('angular_accel', 'angular acceleration', ABSURD_ANGULAR_ACCELERATION,
                 'rad/s^2')))
        self._velocity_noise = 0.0      # what the node last said it tracks through
        self._angular_noise = 0.0
        kind, default_topic = SOURCES[source]
        topic = self.get_parameter('input_topic').value or default_topic
        road_topic = self.get_parameter('road_topic').value
        self.core = VehicleInput(source, offset, reach, bool(road_topic), road_reach, rate,
                                 angular, most)
        if road_topic:
            self.create_subscription(Path, road_topic, self._on_road, ROAD_QOS)
        self.pub_forecast = None
        if reach > 0.0:
            self.pub_forecast = self.create_publisher(
                MultiDOFJointTrajectory, self.get_parameter('forecast_topic').value, CHAIN_QOS)
        self._warnings = OncePer(1.0)    # per kind of refusal, and per road refused
        self.pub = self.create_publisher(AccelStamped, '/vehicle/accel', CHAIN_QOS)
        self.create_subscription(kind, topic, self._on_imu if source == 'imu'
                                 else self._on_odometry, CHAIN_QOS)
        self.get_logger().info(f'vehicle_input ready: {topic} [{source}] → /vehicle/accel '
                               f'(head offset {offset.tolist()} m)' + (
                                   f', stop forecast {reach:g} s ahead' if reach else '')
                               + (f', the road from {road_topic}' if road_topic else ''))

    def _on_road(self, m: Path) -> None:
        xy = np.array([[p.pose.position.x, p.pose.position.y] for p in m.poses], float)
        error = self.core.set_road(xy.reshape(-1, 2), m.header.frame_id)
        if error is not None and self._warnings.due(error, time.monotonic()):
            self.get_logger().warn(f'road refused ({error}): nothing known of it until the '
                                   'next')

    def _on_imu(self, m: Imu) -> None:
        q = None if m.orientation_covariance[0] == -1.0 else quaternion_of(m.orientation)
        self._forward(m, xyz(m.linear_acceleration), xyz(m.angular_velocity), q)

    def _on_odometry(self, m: Odometry) -> None:
        self._forward(m, xyz(m.twist.twist.linear), xyz(m.twist.twist.angular), None,
                      xyz(m.pose.pose.position), quaternion_of(m.pose.pose.orientation))

    def _forward(self, m, f_or_v: np.ndarray, w: np.ndarray, q: np.ndarray | None,
                 position: np.ndarray | None = None, orientation: np.ndarray | None = None
                 ) -> None:
        u, reason = self.core.convert(stamp_ns(m), time.monotonic(), f_or_v, w, q)
        if reason is not None and reason.kind is RefusalKind.NEW_TIME_BASE:
            self.get_logger().info(f'input: {reason}')
        elif reason is not None and self._warnings.due(reason.kind, time.monotonic()):
            self.get_logger().warn(f'input sample refused: {reason}')
        if u is None or not self.context.ok():
            return
        self._say_noise()
        if self.pub_forecast is not None:      # before its sample, as the tools send them
            frame = m.header.frame_id if position is not None else ''
            if self.core.road is not None and position is not None \
                    and frame != self.core.road_frame:
                self.get_logger().warn(f'the road is in frame "{self.core.road_frame}", the '
                                       f'odometry in "{frame}": not used',
                                       throttle_duration_sec=5.0)
            tau, fu = self.core.forecast(u, f_or_v, w, position, orientation, frame)
            self.pub_forecast.publish(forecast_message(stamp_ns(m), tau, fu))
        out = AccelStamped()
        out.header.stamp = m.header.stamp
        out.header.frame_id = 'cab'
        set_accel(out, u)
        self.pub.publish(out)

    def _say_noise(self) -> None:
        """A line when the angular velocity, or an odometry's velocity, starts or stops
        being tracked."""
        self._angular_noise = self._said(self.core.angular_rate, self._angular_noise,
                                         'tracked')
        if self.core.source == 'odometry':
            self._velocity_noise = self._said(self.core.velocity_rate, self._velocity_noise,
                                              'x and y tracked')

    def _said(self, rate: TrackedRate, said: float, tracked: str) -> float:
        """``rate``'s noise now, and a line if it turned its tracker on or off since
        ``said`` (what the node last said it tracks through)."""
        noise = rate.noise
        if (noise > 0.0) != (said > 0.0):
            self.get_logger().info(
                f'{rate.WHAT} noise {noise:.2g} {rate.UNIT}: {tracked} through it'
                if noise > 0.0 else
                f'{rate.WHAT} noise below 1e-4 {rate.UNIT}: differenced as it comes')
        return noise


def main(args: list[str] | None = None) -> None:
    run_nodes(VehicleInputNode, 'vehicle_input', args=args,
              description='A running vehicle model\'s Imu or Odometry → /vehicle/accel '
                          'at the driver\'s head.')
