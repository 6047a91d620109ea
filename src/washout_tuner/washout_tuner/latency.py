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
from hexapod_kinematics.lean_executor import LeanExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
TICK = os.sysconf('SC_CLK_TCK')
WARM_UP = 1.0   # s at each rate before measuring
DRAIN = 1.0     # s at each rate after measuring, for the last arrivals


def cpu_seconds(pid: int) -> float:
    with open(f'/proc/{pid}/stat', encoding='ascii') as f:
        fields = f.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def _stamp(m) -> int:
    return m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec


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


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if '--ros-args' in argv:
        argv = argv[:argv.index('--ros-args')]
    ap = argparse.ArgumentParser(prog='latency', description=__doc__)
    ap.add_argument('--rates', default='100,500,1000', help='Hz, comma separated')
    ap.add_argument('--seconds', type=float, default=10.0, help='per rate')
    ap.add_argument('--pids', default='', help='name=pid,... of the nodes, for CPU use')
    ap.add_argument('--jitter-seconds', type=float, default=5.0,
                    help='first measure how late a 1 ms sleep wakes on this machine (0: skip)')
    args = ap.parse_args(argv)
    try:
        rates = [float(r) for r in args.rates.split(',')]
    except ValueError:
        ap.error(f'--rates must be numbers (Hz), comma separated, got {args.rates!r}')
    if not all(0 < r <= 10_000 for r in rates) or not 0 < args.seconds <= 3600:
        ap.error('--rates must lie in (0, 10000] Hz and --seconds in (0, 3600]')
    pids = dict(p.split('=') for p in args.pids.split(',') if p)
    pids['probe'] = str(os.getpid())   # this process shares the cores too
    sys.setswitchinterval(1e-4)   # hand the GIL to the receiving thread promptly
    rclpy.init()
    node = rclpy.create_node('latency_probe')
    pub = node.create_publisher(AccelStamped, '/vehicle/accel', QOS)
    arrivals: dict[str, dict[int, int]] = {'actuator_cmd': {}, 'head_accel': {}}
    node.create_subscription(JointState, '/platform/actuator_cmd',
                             lambda m: arrivals['actuator_cmd'].setdefault(_stamp(m), time.time_ns()), QOS)
    node.create_subscription(AccelStamped, '/platform/head_accel',
                             lambda m: arrivals['head_accel'].setdefault(_stamp(m), time.time_ns()), QOS)
    ex = LeanExecutor()
    ex.add_node(node)
    running = [True]

    def spin_loop() -> None:
        while running[0]:
            ex.spin_once(timeout_sec=0.05)
    spin = threading.Thread(target=spin_loop, daemon=True)
    spin.start()
    end = time.monotonic() + 30
    while not (pub.get_subscription_count() > 0 and node.count_publishers('/platform/head_accel') > 0):
        if time.monotonic() > end:
            print('latency: error: the graph (washout, inverse_kinematics, platform) is not running',
                  file=sys.stderr)
            running[0] = False
            spin.join()
            return 2
        time.sleep(0.05)
    time.sleep(1.5)
    if args.jitter_seconds > 0:
        late = wake_up_lateness(args.jitter_seconds) * 1e3
        print(f'machine: a 1 ms sleep wakes late by p50 {np.percentile(late, 50):.3f}, '
              f'p99 {np.percentile(late, 99):.3f}, max {late.max():.3f} ms '
              f'({late.size} sleeps, graph idle; no hop can be more punctual)', flush=True)
    print(f'{"rate":>6} {"sent":>6} | {"to actuator_cmd p50/p99/max (ms)":>34} {"lost":>5} | '
          f'{"to head_accel p50/p99/max (ms)":>32} {"lost":>5} | CPU per node (% of a core)')
    signal_time = [0.0]   # s, of the test signal: continuous across the phases

    def publish_for(rate: float, seconds: float, sent: list[int] | None = None) -> None:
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
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
            tk = signal_time[0]
            signal_time[0] += period
            msg.accel.linear.x = -2.0 * math.sin(0.5 * tk)
            msg.accel.linear.y = 1.0 * math.sin(0.9 * tk)
            pub.publish(msg)
            if sent is not None:
                sent.append(ns)

    # The input never pauses between the phases: a pause longer than the washout's
    # input_timeout (0.2 s) reads as loss of input, and the washout then returns to
    # neutral below the perception thresholds (several seconds) ignoring input meanwhile
    # -- which an earlier version of this probe counted as messages lost.
    for rate in rates:
        publish_for(rate, WARM_UP)           # not counted: the graph settles at this rate
        for a in arrivals.values():
            a.clear()
        cpu0 = {n: cpu_seconds(int(p)) for n, p in pids.items()}
        w0 = time.monotonic()
        sent: list[int] = []
        publish_for(rate, args.seconds, sent)
        wall = time.monotonic() - w0
        cpu = {name: 100 * (cpu_seconds(int(p)) - cpu0[name]) / wall for name, p in pids.items()}
        publish_for(rate, DRAIN)             # input goes on while the last ones arrive
        row = f'{rate:6.0f} {len(sent):6d} |'
        for topic in ('actuator_cmd', 'head_accel'):
            got = arrivals[topic]
            lat = np.array([got[s] - s for s in sent if s in got]) * 1e-6
            lost = sum(1 for s in sent if s not in got)
            if lat.size:
                row += (f' {np.percentile(lat, 50):10.3f} {np.percentile(lat, 99):10.3f} '
                        f'{lat.max():10.3f} {lost:5d} |')
            else:
                row += f' {"-":>10} {"-":>10} {"-":>10} {lost:5d} |'
        row += ' ' + ', '.join(f'{k} {v:.0f}' for k, v in cpu.items())
        print(row, flush=True)
    running[0] = False
    spin.join()
    ex.shutdown()
    node.destroy_node()
    rclpy.try_shutdown()
    return 0
