"""ROS 2 nodes ``play`` and ``record``: bags to topics and topics to bags, without ros2cli.

``play --ros-args -p bag:=DIR [-p rate:=1.0] [-p loop:=false] [-p start_offset:=0.0]
[-p topics:=[...]] [-p wait_for_subscribers:=1]``: publishes every message of the bag (or
of the chosen topics) as it was recorded (the serialized CDR bytes, so any message type
the ROS installation knows), spaced as the bag's receive times divided by ``rate``, first
waiting up to ``wait_timeout`` s for that many subscribers on each topic.  Exits when done
(unless looping).

``record --ros-args -p bag:=DIR -p topics:=[/a,/b] [-p types:=[...]]``: writes the topics
(types looked up on the graph unless given), as received
(serialized), into a new rosbag2 bag (sqlite3, the format ``ros2 bag`` reads) until
SIGINT/SIGTERM; the bag is closed properly on the way out.
"""
from __future__ import annotations

import importlib
import time
from pathlib import Path

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Writer

from motion_common.ros.qos import TOOL_QOS as QOS
from motion_common.ros.runner import run_nodes

from .bags import TYPESTORE


def message_class(msgtype: str):
    """The rclpy class of 'pkg/msg/Type'."""
    pkg, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)


class Player(Node):
    def __init__(self) -> None:
        super().__init__('play')
        self.declare_parameter('bag', '', ParameterDescriptor(description='bag folder'))
        self.declare_parameter('rate', 1.0, ParameterDescriptor(description='speed factor'))
        self.declare_parameter('loop', False, ParameterDescriptor(description='replay forever'))
        self.declare_parameter('start_offset', 0.0, ParameterDescriptor(
            description='skip this many seconds at the start [s]'))
        self.declare_parameter('topics', [''], ParameterDescriptor(
            description='topics to play (default: all)'))
        self.declare_parameter('wait_for_subscribers', 1, ParameterDescriptor(
            description='subscribers to wait for on each topic before playing'))
        self.declare_parameter('wait_timeout', 20.0, ParameterDescriptor(
            description='longest wait for subscribers [s]'))
        bag = self.get_parameter('bag').value
        self.rate = float(self.get_parameter('rate').value)
        if not bag or not Path(bag).exists():
            raise ValueError(f'no bag at {bag!r} (set -p bag:=DIR)')
        if not self.rate > 0:
            raise ValueError('rate must be positive')
        topics = [t for t in self.get_parameter('topics').value if t]
        offset_ns = int(self.get_parameter('start_offset').value * 1e9)
        self.messages = []
        self.pubs = {}
        with AnyReader([Path(bag)], default_typestore=TYPESTORE) as reader:
            conns = [c for c in reader.connections if not topics or c.topic in topics]
            if not conns:
                raise ValueError(f'{bag}: none of the topics {topics} is in the bag')
            for c in conns:
                if c.topic not in self.pubs:
                    self.pubs[c.topic] = self.create_publisher(message_class(c.msgtype),
                                                               c.topic, QOS)
            start = None
            for c, ns, raw in reader.messages(connections=conns):
                start = ns if start is None else start
                if ns - start >= offset_ns:
                    self.messages.append((ns, c.topic, bytes(raw)))
        self.get_logger().info(f'play: {len(self.messages)} messages on '
                               f'{", ".join(sorted(self.pubs))} at rate {self.rate:g}')

    def wait(self) -> None:
        need = int(self.get_parameter('wait_for_subscribers').value)
        end = time.monotonic() + float(self.get_parameter('wait_timeout').value)
        while time.monotonic() < end and any(
                p.get_subscription_count() < need for p in self.pubs.values()):
            rclpy.spin_once(self, timeout_sec=0.05)
        time.sleep(0.5)   # matched is not yet connected: give discovery a moment

    def play(self) -> int:
        sent = 0
        while True:
            t0_bag, t0 = self.messages[0][0], time.monotonic()
            for ns, topic, raw in self.messages:
                due = t0 + (ns - t0_bag) * 1e-9 / self.rate
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
                self.pubs[topic].publish(raw)
                sent += 1
            if not self.get_parameter('loop').value:
                return sent


class Recorder(Node):
    def __init__(self) -> None:
        super().__init__('record')
        self.declare_parameter('bag', '', ParameterDescriptor(description='new bag folder'))
        self.declare_parameter('topics', [''], ParameterDescriptor(
            description='topics to record'))
        self.declare_parameter('types', [''], ParameterDescriptor(
            description='message types, one per topic (pkg/msg/Type); empty = look them '
                        'up on the graph (waits up to discovery_timeout for each topic)'))
        self.declare_parameter('discovery_timeout', 10.0, ParameterDescriptor(
            description='how long to wait for the topics to appear when types are not '
                        'given [s]'))
        bag = self.get_parameter('bag').value
        topics = [t for t in self.get_parameter('topics').value if t]
        types = [t for t in self.get_parameter('types').value if t]
        if not bag or not topics or (types and len(types) != len(topics)):
            raise ValueError('set -p bag:=DIR -p topics:=[...] and optionally '
                             '-p types:=[...] (one type per topic)')
        if Path(bag).exists():
            raise ValueError(f'{bag} exists: not overwriting it')
        if not types:
            types = self._discover(topics, float(self.get_parameter('discovery_timeout').value))
        self.writer = Writer(Path(bag), version=8)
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
    node.get_logger().info(f'play: done, {n} messages published')
    time.sleep(0.5)


def play_main(args=None) -> None:
    run_nodes(Player, 'play', _play, args=args)


def record_main(args=None) -> None:
    run_nodes(Recorder, 'record', finish=lambda nodes: nodes[0].close(), args=args)
