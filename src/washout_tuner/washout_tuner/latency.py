"""``ros2 run washout_tuner latency``: end-to-end latency of the running graph.

Publishes /vehicle/accel at each requested rate (a braking-like signal, header stamp =
the wall clock at publication) from its own thread, and records when /platform/
actuator_cmd and /platform/head_accel with that stamp arrive (wall clock in the
subscription callback).  Reports p50, p99 and max latency, the messages that never
arrived, and, for the PIDs given with --pids, each process's CPU use over the phase
(from /proc/<pid>/stat).  The graph (washout, inverse_kinematics, platform) must run.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import threading
import time

import numpy as np
import rclpy
from geometry_msgs.msg import AccelStamped
from sensor_msgs.msg import JointState

from motion_common.ros.cli import fail, own_args
from motion_common.ros.executor import LeanExecutor
from motion_common.ros.messages import set_stamp, stamp_ns
from motion_common.ros.qos import TOOL_QOS as QOS
TICK = os.sysconf('SC_CLK_TCK')
WARM_UP = 1.0   # s at each rate before measuring
DRAIN = 1.0     # s at each rate after measuring, for the last arrivals


def cpu_seconds(pid: int) -> float:
    with open(f'/proc/{pid}/stat', encoding='ascii') as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def wake_up_lateness(seconds: float, period: float = 1e-3) -> np.ndarray:
    """How late a thread that sleeps ``period`` wakes up, in s, over ``seconds``.

    The machine's own floor: every hop of the graph is a thread woken by the kernel, so no
    hop can be more punctual than this.  On a virtual machine whose idle vCPU is halted,
    the host takes its time to run it again."""
    late = []
    end = time.perf_counter() + seconds
    while True:
        t = time.perf_counter()
        if t > end:
            break
        time.sleep(period)
        late.append(time.perf_counter() - t - period)
    return np.array(late)


def _arguments(argv: list[str] | None) -> tuple[argparse.Namespace, list[float]]:
    ap = argparse.ArgumentParser(prog='latency', description=__doc__)
    ap.add_argument('--rates', default='100,500,1000', help='Hz, comma separated')
    ap.add_argument('--seconds', type=float, default=10.0, help='per rate')
    ap.add_argument('--pids', default='', help='name=pid,... of the nodes, for CPU use')
    ap.add_argument('--jitter-seconds', type=float, default=5.0,
                    help='first measure how late a 1 ms sleep wakes on this machine (0: skip)')
    args = ap.parse_args(own_args(argv))
    try:
        rates = [float(r) for r in args.rates.split(',')]
    except ValueError:
        ap.error(f'--rates must be numbers (Hz), comma separated, got {args.rates!r}')
    if not all(0 < r <= 10_000 for r in rates) or not 0 < args.seconds <= 3600:
        ap.error('--rates must lie in (0, 10000] Hz and --seconds in (0, 3600]')
    return args, rates


class _Probe:
    """The probe's node, spun in a thread of its own, and its test signal."""

    def __init__(self) -> None:
        self.node = rclpy.create_node('latency_probe')
        self.pub = self.node.create_publisher(AccelStamped, '/vehicle/accel', QOS)
        self.arrivals: dict[str, dict[int, int]] = {'actuator_cmd': {}, 'head_accel': {}}
        for topic, kind in (('actuator_cmd', JointState), ('head_accel', AccelStamped)):
            got = self.arrivals[topic]
            self.node.create_subscription(
                kind, f'/platform/{topic}',
                lambda m, got=got: got.setdefault(stamp_ns(m), time.time_ns()), QOS)
        self._executor = LeanExecutor()
        self._executor.add_node(self.node)
        self._running = True
        self._spin = threading.Thread(target=self._spin_loop, daemon=True)
        self._spin.start()
        self.signal_time = 0.0   # s, of the test signal: continuous across the phases

    def _spin_loop(self) -> None:
        while self._running:
            self._executor.spin_once(timeout_sec=0.05)

    def graph_ready(self, timeout: float = 30.0) -> bool:
        """Whether the graph listens and answers within ``timeout`` s."""
        end = time.monotonic() + timeout
        while not (self.pub.get_subscription_count() > 0
                   and self.node.count_publishers('/platform/head_accel') > 0):
            if time.monotonic() > end:
                return False
            time.sleep(0.05)
        time.sleep(1.5)
        return True

    def publish_for(self, rate: float, seconds: float, sent: list[int] | None = None) -> None:
        period = 1.0 / rate
        t0 = time.perf_counter()
        for k in range(int(seconds * rate)):
            # sleep, never spin: a spinning publisher thread would hold the GIL and delay
            # the receiving callbacks, which would then measure the probe, not the graph
            left = t0 + k * period - time.perf_counter()
            if left > 0:
                time.sleep(left)
            msg = AccelStamped()
            ns = time.time_ns()
            set_stamp(msg.header, ns)
            tk = self.signal_time
            self.signal_time += period
            msg.accel.linear.x = -2.0 * math.sin(0.5 * tk)
            msg.accel.linear.y = 1.0 * math.sin(0.9 * tk)
            self.pub.publish(msg)
            if sent is not None:
                sent.append(ns)

    def close(self) -> None:
        self._running = False
        self._spin.join()
        self._executor.shutdown()
        self.node.destroy_node()


def _measure(probe: _Probe, rate: float, seconds: float, pids: dict[str, str]) -> str:
    """One row of the table: latency and loss at ``rate``, and the CPU of each process.

    The input never pauses between the phases: a pause longer than the washout's
    input_timeout (0.2 s) reads as loss of input, and the washout then returns to neutral
    below the perception thresholds (several seconds) ignoring input meanwhile -- which an
    earlier version of this probe counted as messages lost."""
    probe.publish_for(rate, WARM_UP)           # not counted: the graph settles at this rate
    for a in probe.arrivals.values():
        a.clear()
    cpu0 = {n: cpu_seconds(int(p)) for n, p in pids.items()}
    w0 = time.monotonic()
    sent: list[int] = []
    probe.publish_for(rate, seconds, sent)
    wall = time.monotonic() - w0
    cpu = {name: 100 * (cpu_seconds(int(p)) - cpu0[name]) / wall for name, p in pids.items()}
    probe.publish_for(rate, DRAIN)             # input goes on while the last ones arrive
    row = f'{rate:6.0f} {len(sent):6d} |'
    for topic in ('actuator_cmd', 'head_accel'):
        got = probe.arrivals[topic]
        lat = np.array([got[s] - s for s in sent if s in got]) * 1e-6
        lost = sum(1 for s in sent if s not in got)
        if lat.size:
            row += (f' {np.percentile(lat, 50):10.3f} {np.percentile(lat, 99):10.3f} '
                    f'{lat.max():10.3f} {lost:5d} |')
        else:
            row += f' {"-":>10} {"-":>10} {"-":>10} {lost:5d} |'
    return row + ' ' + ', '.join(f'{k} {v:.0f}' for k, v in cpu.items())


def main(argv: list[str] | None = None) -> int:
    args, rates = _arguments(argv)
    pids = dict(p.split('=') for p in args.pids.split(',') if p)
    pids['probe'] = str(os.getpid())   # this process shares the cores too
    sys.setswitchinterval(1e-4)   # hand the GIL to the receiving thread promptly
    rclpy.init()
    probe = _Probe()
    try:
        if not probe.graph_ready():
            return fail('latency', 'the graph (washout, inverse_kinematics, platform) is not '
                        'running')
        if args.jitter_seconds > 0:
            late = wake_up_lateness(args.jitter_seconds) * 1e3
            print(f'machine: a 1 ms sleep wakes late by p50 {np.percentile(late, 50):.3f}, '
                  f'p99 {np.percentile(late, 99):.3f}, max {late.max():.3f} ms '
                  f'({late.size} sleeps, graph idle; no hop can be more punctual)', flush=True)
        print(f'{"rate":>6} {"sent":>6} | {"to actuator_cmd p50/p99/max (ms)":>34} '
              f'{"lost":>5} | {"to head_accel p50/p99/max (ms)":>32} {"lost":>5} | '
              'CPU per node (% of a core)')
        for rate in rates:
            print(_measure(probe, rate, args.seconds, pids), flush=True)
    finally:
        probe.close()
        rclpy.try_shutdown()
    return 0
