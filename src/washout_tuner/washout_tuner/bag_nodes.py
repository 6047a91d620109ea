"""ROS 2 nodes ``play`` and ``record``: bags to topics and topics to bags, without ros2cli.

``play BAG [--rate R] [--loop] [--loop-pause P] [--start-offset S] [--topic T …]
[--forecast F [--forecast-gain G] [--forecast-stretch S] [--forecast-axes A]
| [--initial-speed V]]``
(as ``ros2 bag play``; or ``--ros-args -p bag:=DIR -p rate:=1.0 …``)
publishes every message of
the bag (or of the chosen topics) as it was recorded (the serialized CDR bytes, so any
message type the ROS installation knows), spaced as the bag's receive times divided by
the rate, first waiting up to ``wait_timeout`` s for ``wait_for_subscribers`` subscribers
on each topic; with ``forecast`` F > 0 also, before each /vehicle/accel sample
(AccelStamped), the bag's next F s of it on /vehicle/accel_forecast (forecast.py: what a
vehicle model that knows ahead would send, for mpc_cueing's prediction_preview; with G
or S ≠ 1 as an imperfect one would, forecast_error.py; with ``initial_speed`` V m/s what
a vehicle model knowing only its speed sends: a braking's stop, forecast_error.FromSpeed,
reaching F s).  Exits
when done unless looping; each pass of a loop starts after
``loop_pause`` s of silence, so that the graph takes its stamps as a new time base.  A
bag without a vehicle acceleration topic, or with nothing left to play, is one error line.

``record -o BAG [--storage mcap|sqlite3] TOPIC …`` (as ``ros2 bag record``; or
``--ros-args -p bag:=DIR -p topics:=[/a,/b] [-p types:=[...]] [-p storage:=mcap]``) writes
the topics (types looked up on the graph unless given), as received (serialized),
into a new rosbag2 bag, MCAP by default as ``ros2 bag record`` on Jazzy (or sqlite3),
until SIGINT/SIGTERM; the bag is closed properly on the way out.
"""
from __future__ import annotations

import argparse
import importlib
import sys
import time
from pathlib import Path

import numpy as np
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from trajectory_msgs.msg import MultiDOFJointTrajectory
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer

from motion_common.ros.cli import split_ros_args
from motion_common.ros.messages import accel_of, stamp_ns
from motion_common.ros.params import declare_float, described
from motion_common.ros.qos import TOOL_QOS as QOS
from motion_common.ros.runner import run_nodes

from .bags import SUPPORTED, TYPESTORE
from .forecast import TOPIC as FORECAST_TOPIC
from .forecast import ForecastError, FromSpeed, forecast_message, sent_forecasts
from .forecast_error import MAX_SPEED

ACCEL_TOPIC = '/vehicle/accel'
HELD_PUBLISH = 0.05       # s: a publish held longer is the middleware's, and logged


STORAGE = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}


def message_class(msgtype: str):
    """The rclpy class of 'pkg/msg/Type'."""
    pkg, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


class Player(Node):
    """Publishes a bag's messages with their recorded spacing (see the module text)."""

    def __init__(self, overrides: list[Parameter] | None = None) -> None:
        super().__init__('play', parameter_overrides=overrides or [])
        self.declare_parameter('bag', '', described('bag folder (rosbag2: MCAP or sqlite3)'))
        self.rate = declare_float(self, 'rate', 1.0, 'speed factor', 1e-3, 1e3)
        self.declare_parameter('loop', False, described('replay forever (each pass after '
                                                         'loop_pause: a new time base)'))
        offset = declare_float(self, 'start_offset', 0.0, 'skip this many seconds at the '
                               'start', 0.0, 1e9, 's')
        self.loop_pause = declare_float(self, 'loop_pause', 1.0, 'silence between passes '
                                        'of a loop; must exceed the washout\'s '
                                        'input_timeout', 0.0, 600.0, 's')
        self.declare_parameter('topics', [''], described('topics to play (default: all)'))
        self.forecast = declare_float(self, 'forecast', 0.0, 'also send, before each '
                                      f'{ACCEL_TOPIC} sample, the bag\'s next this many s '
                                      f'of it on {FORECAST_TOPIC} (0: none)', 0.0, 10.0, 's')
        self.forecast_error = ForecastError(
            declare_float(self, 'forecast_gain', 1.0, 'the forecast\'s change from each '
                          'sample on, times the recorded one (an imperfect vehicle model, '
                          'forecast_error.py)', 0.0, 3.0),
            declare_float(self, 'forecast_stretch', 1.0, 'the forecast shows at τ ahead '
                          'what the bag has at this times τ (> 1: early)', 0.25, 4.0),
            axes=self.declare_parameter('forecast_axes', 'xyz', described(
                'the linear axes the forecast gives (x, y, z; one it does not give is '
                'sent NaN at every point: the cueing plans it on its live prediction)')
            ).value)
        self.initial_speed = declare_float(
            self, 'initial_speed', -1.0, 'send instead what the vehicle\'s speed tells of a '
            'braking\'s stop (as vehicle_input from odometry), from this forward speed at '
            'the first sample played and the surge after it (forecast_error.FromSpeed); '
            '−1: not, the bag\'s own next forecast s', -1.0, MAX_SPEED, 'm/s')
        self._check_forecast_source()
        self.held: list[float] = []      # s: each publish held longer than HELD_PUBLISH
        self.declare_parameter('wait_for_subscribers', 1, described(
            'subscribers to wait for on each topic before playing'))
        self.wait_timeout = declare_float(self, 'wait_timeout', 20.0, 'longest wait for '
                                          'subscribers', 0.0, 3600.0, 's')
        bag = self.get_parameter('bag').value
        if not bag or not Path(bag).exists():
            raise ValueError(f'no bag at {bag!r} (ros2 run washout_tuner play BAG)')
        topics = [t for t in self.get_parameter('topics').value if t]
        self.messages, self.pubs, self.types = [], {}, {}
        try:
            self._read(Path(bag), topics, int(offset * 1e9))
        except (ValueError, KeyError):
            raise
        except Exception as exc:   # rosbags raises several types for unreadable bags
            raise ValueError(f'{bag}: cannot read the bag ({type(exc).__name__}: {exc})'
                             ) from exc
        if not self.messages:
            raise ValueError(f'{bag}: nothing to play (start_offset {offset:g} s is past '
                             'the end, or the topics have no messages)')
        if self.forecast > 0.0:
            self._prepare_forecasts(Path(bag))
        self.get_logger().info(f'play: {len(self.messages)} messages on '
                               f'{", ".join(sorted(self.pubs))} at rate {self.rate:g}')

    def _check_forecast_source(self) -> None:
        """initial_speed only with a forecast, and not with an imperfect one's numbers."""
        if self.initial_speed < 0.0:
            return
        if self.forecast <= 0.0:
            raise ValueError('initial_speed is for a forecast: give forecast (--forecast F, '
                             'the reach: 2.1 s with config/mpc_standstill.yaml)')
        if not self.forecast_error.exact:
            raise ValueError('initial_speed (the forecast from the speed) and '
                             'forecast_gain, forecast_stretch or forecast_axes exclude '
                             'each other')
        self.forecast_error = FromSpeed(self.initial_speed)

    def _read(self, bag: Path, topics: list[str], offset_ns: int) -> None:
        with AnyReader([bag], default_typestore=TYPESTORE) as reader:
            conns = [c for c in reader.connections if not topics or c.topic in topics]
            if topics and not conns:
                raise ValueError(f'{bag}: none of the topics {topics} is in the bag (has: '
                                 + ', '.join(sorted({c.topic for c in reader.connections}))
                                 + ')')
            if not any(c.msgtype in SUPPORTED for c in conns):
                raise ValueError(f'{bag}: no vehicle acceleration to play (no topic of type '
                                 + ', '.join(SUPPORTED) + '; has: ' + ', '.join(sorted(
                                     f'{c.topic} [{c.msgtype}]' for c in conns)) + ')')
            for c in conns:
                self.types[c.topic] = c.msgtype
                if c.topic not in self.pubs:
                    self.pubs[c.topic] = self.create_publisher(message_class(c.msgtype),
                                                               c.topic, QOS)
            start = None
            for c, ns, raw in reader.messages(connections=conns):
                start = ns if start is None else start
                if ns - start >= offset_ns:
                    self.messages.append((ns, c.topic, bytes(raw)))

    def _prepare_forecasts(self, bag: Path) -> None:
        """The /vehicle/accel samples to be played (stamps, values): the forecasts' source."""
        if self.types.get(ACCEL_TOPIC) != 'geometry_msgs/msg/AccelStamped':
            raise ValueError(f'{bag}: --forecast needs {ACCEL_TOPIC} as '
                             'geometry_msgs/msg/AccelStamped in what is played')
        msgs = [TYPESTORE.deserialize_cdr(raw, self.types[ACCEL_TOPIC])
                for _, topic, raw in self.messages if topic == ACCEL_TOPIC]
        self.accel_stamps = np.array([stamp_ns(m) for m in msgs], dtype=np.int64)
        self.accel_values = np.array([accel_of(m) for m in msgs]).reshape(-1, 6)
        if self.accel_stamps.size < 2 or np.any(np.diff(self.accel_stamps) <= 0):
            raise ValueError(f'{bag}: --forecast needs ≥ 2 {ACCEL_TOPIC} samples with '
                             'increasing stamps')
        self.pub_forecast = self.create_publisher(MultiDOFJointTrajectory, FORECAST_TOPIC, QOS)
        self._forecasts = sent_forecasts(self.accel_stamps, self.accel_values,
                                         self.forecast, self.forecast_error)
        self._sample = 0

    def _send_forecast(self) -> None:
        """Before the next /vehicle/accel sample: the bag's next ``forecast`` s from it."""
        k, st = self._sample % self.accel_stamps.size, self.accel_stamps
        self._sample += 1
        if k + 1 >= st.size and self.forecast_error.exact:
            return                              # the last sample has nothing recorded ahead
        self.pub_forecast.publish(forecast_message(int(st[k]), *self._forecasts(k)))

    def wait(self) -> None:
        need = int(self.get_parameter('wait_for_subscribers').value)
        end = time.monotonic() + self.wait_timeout
        pubs = [(p, need) for p in self.pubs.values()]
        if self.forecast > 0.0:          # the cueing node only
            pubs.append((self.pub_forecast, min(need, 1)))
        while time.monotonic() < end and any(
                p.get_subscription_count() < n for p, n in pubs):
            rclpy.spin_once(self, timeout_sec=0.05)
        time.sleep(0.5)   # matched is not yet connected: give discovery a moment

    def _timed_publish(self, index: int, seconds: float) -> None:
        """Say so when a publish was held: the messages after it go out late, in a burst,
        and a cueing node that saw no input for its input_timeout has begun its return.
        Seen (2026-12-22): a publish held 0.33-0.34 s by the middleware (rmw_fastrtps
        publishes synchronously; where in Fast DDS is not found), in 2 of 16 runs of
        test_graph_time_base_mpc.sh."""
        if seconds > HELD_PUBLISH:
            self.held.append(seconds)
            self.get_logger().warn(f'play: publishing message {index} was held {seconds:.2f} s '
                                   '(by the middleware): the messages after it went out late')

    def play(self) -> int:
        """Publish every message (again and again when looping); the number sent."""
        sent = 0
        while True:
            t0_bag, t0 = self.messages[0][0], time.monotonic()
            for ns, topic, raw in self.messages:
                due = t0 + (ns - t0_bag) * 1e-9 / self.rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                if self.forecast > 0.0 and topic == ACCEL_TOPIC:
                    self._send_forecast()
                start = time.monotonic()
                self.pubs[topic].publish(raw)
                self._timed_publish(sent, time.monotonic() - start)
                sent += 1
            if not self.get_parameter('loop').value:
                return sent
            # The stamps start again from the bag's first: after this silence every node
            # of the graph takes them as a new time base (motion_common.timebase).
            time.sleep(self.loop_pause)


class Recorder(Node):
    def __init__(self, overrides: list[Parameter] | None = None) -> None:
        super().__init__('record', parameter_overrides=overrides or [])
        self.declare_parameter('bag', '', described('new bag folder'))
        self.declare_parameter('topics', [''], described('topics to record'))
        self.declare_parameter('types', [''], described(
            'message types, one per topic (pkg/msg/Type); empty = look them up on the graph '
            '(waits up to discovery_timeout for each topic)'))
        discovery = declare_float(self, 'discovery_timeout', 10.0, 'how long to wait for '
                                  'the topics to appear when types are not given', 0.0,
                                  3600.0, 's')
        self.declare_parameter('storage', 'mcap', described('bag format: mcap (as ros2 bag '
                                                            'record on Jazzy) or sqlite3'))
        storage = self.get_parameter('storage').value
        if storage not in STORAGE:
            raise ValueError(f'parameter storage must be one of {", ".join(STORAGE)}, got '
                             f'{storage!r}')
        bag = self.get_parameter('bag').value
        topics = [t for t in self.get_parameter('topics').value if t]
        types = [t for t in self.get_parameter('types').value if t]
        if not bag or not topics or (types and len(types) != len(topics)):
            raise ValueError('need a bag and topics: record -o BAG TOPIC ... (or -p bag:=DIR '
                             '-p topics:=[...] and optionally -p types:=[...], one type '
                             'per topic)')
        if Path(bag).exists():
            raise ValueError(f'{bag} exists: not overwriting it')
        if not types:
            types = self._discover(topics, discovery)
        self.writer = Writer(Path(bag), version=8, storage_plugin=STORAGE[storage])
        self.writer.open()
        self.count = 0
        for topic, msgtype in zip(topics, types):
            conn = self.writer.add_connection(topic, msgtype, typestore=TYPESTORE)
            self.create_subscription(message_class(msgtype), topic,
                                     lambda raw, c=conn: self._on(c, raw), QOS, raw=True)
        self.get_logger().info(f'record: {", ".join(topics)} → {bag}')

    def _discover(self, topics: list[str], timeout: float) -> list[str]:
        """The type of each topic from the graph, once some node offers it."""
        end = time.monotonic() + timeout
        found: dict[str, str] = {}
        while time.monotonic() < end and len(found) < len(topics):
            for name, kinds in self.get_topic_names_and_types():
                if name in topics and kinds:
                    found[name] = kinds[0]
            time.sleep(0.1)
        missing = [t for t in topics if t not in found]
        if missing:
            raise ValueError(f'no publisher or subscriber of {", ".join(missing)} appeared '
                             f'within {timeout:g} s: give -p types:=[...]')
        return [found[t] for t in topics]

    def _on(self, conn, raw: bytes) -> None:
        self.writer.write(conn, time.time_ns(), raw)
        self.count += 1

    def close(self) -> None:
        self.writer.close()
        # the context may be shut down already (SIGINT): print, do not log to /rosout
        print(f'record: {self.count} messages written', flush=True)


def _play(nodes: list[Player]) -> None:
    node = nodes[0]
    node.wait()
    n = node.play()
    held = (f'; {len(node.held)} held longer than {HELD_PUBLISH:g} s by the middleware '
            f'(the longest {max(node.held):.2f} s)' if node.held else '')
    node.get_logger().info(f'play: done, {n} messages published{held}')
    time.sleep(0.5)


def _play_arguments(argv: list[str]) -> tuple[list[Parameter], list[str]]:
    """``play BAG [--rate R] [--loop] [--start-offset S] [--topic T …]`` (as ``ros2 bag
    play``) → parameter overrides; the ``-p`` form after --ros-args still works."""
    own, ros_args = split_ros_args(argv[1:])
    ap = argparse.ArgumentParser(prog='play', description=__doc__.split('\n\n')[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('bag', nargs='?', help='bag folder (or -p bag:=DIR)')
    ap.add_argument('--rate', type=float, help='speed factor (default 1)')
    ap.add_argument('--loop', action='store_true', help='play again and again')
    ap.add_argument('--loop-pause', type=float, help='silence between passes, s (default 1; '
                    "must exceed the washout's input_timeout)")
    ap.add_argument('--start-offset', type=float, help='skip this many seconds, s')
    ap.add_argument('--topic', action='append', help='a topic to play (repeatable)')
    ap.add_argument('--forecast', type=float, help='also send the bag\'s next F s of '
                    '/vehicle/accel before each sample on /vehicle/accel_forecast, s')
    ap.add_argument('--forecast-gain', type=float, help='... its change from each sample '
                    'on G times the recorded one (default 1)')
    ap.add_argument('--forecast-stretch', type=float, help='... showing at τ ahead what '
                    'the bag has at S·τ (default 1; > 1: early)')
    ap.add_argument('--forecast-axes', help='... giving these linear axes only (of xyz; '
                    'default all)')
    ap.add_argument('--initial-speed', type=float, help='... or what the speed tells of a '
                    'braking\'s stop, from this forward speed at the first sample, m/s')
    args = ap.parse_args(own)
    overrides = []
    for name, value in (('bag', args.bag), ('rate', args.rate), ('loop_pause',
                        args.loop_pause), ('start_offset', args.start_offset),
                        ('topics', args.topic), ('loop', True if args.loop else None),
                        ('forecast', args.forecast), ('forecast_gain', args.forecast_gain),
                        ('forecast_stretch', args.forecast_stretch),
                        ('forecast_axes', args.forecast_axes),
                        ('initial_speed', args.initial_speed)):
        if value is not None:
            overrides.append(Parameter(name, value=value))
    return overrides, [argv[0]] + ros_args


def play_main(args=None) -> None:
    overrides, ros_argv = _play_arguments(list(sys.argv if args is None else args))
    run_nodes(lambda: Player(overrides), 'play', _play, args=ros_argv)


def _record_arguments(argv: list[str]) -> tuple[list[Parameter], list[str]]:
    """``record -o BAG [--storage mcap|sqlite3] TOPIC …`` (as ``ros2 bag record``) →
    parameter overrides; the ``-p`` form after --ros-args still works."""
    own, ros_args = split_ros_args(argv[1:])
    ap = argparse.ArgumentParser(prog='record', description='Record topics into a new '
                                 'bag until SIGINT (or --ros-args -p bag:=DIR -p '
                                 'topics:=[/a,/b] [-p types:=[pkg/msg/T,...]]).')
    ap.add_argument('topics', nargs='*', help='topics to record')
    ap.add_argument('-o', '--output', help='the new bag folder')
    ap.add_argument('-s', '--storage', choices=sorted(STORAGE),
                    help='bag format (default mcap, as ros2 bag record on Jazzy)')
    args = ap.parse_args(own)
    overrides = [Parameter(name, value=value) for name, value in (
        ('bag', args.output), ('storage', args.storage), ('topics', args.topics or None))
        if value is not None]
    return overrides, [argv[0]] + ros_args


def record_main(args=None) -> None:
    overrides, ros_argv = _record_arguments(list(sys.argv if args is None else args))
    run_nodes(lambda: Recorder(overrides), 'record', finish=lambda nodes: nodes[0].close(),
              args=ros_argv)
