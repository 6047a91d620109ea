"""Checks on what time_base_probe.py recorded.

  passes FILE N [PLAY_LOG …]
                       the accel stamps form N passes (each a new time base: stamps go
                       back); in every pass at least 97 % of the input samples come back
                       as /platform/pose_cmd and /platform/head_accel with their stamps
                       (a leading run the listener has no command for, every one of them
                       reproduced by the platform, counted as commanded: its
                       subscription to a node just started connected late,
                       common.late_listener_prefix); the samples stamped within
                       a publish the player logged as held are not counted
                       (delivered_late; a log per pass, or one for a loop)
  stall FILE           after the pause, every sample sent gets a pose command with its
                       stamp at once, and the commands do not jump across the pause"""
import json
import re
import sys

import numpy as np

from common import LATE_LISTENER_MAX, late_listener_prefix
from motion_cueing.supervisor import SupervisorSettings


HELD = re.compile(r'publishing message (\d+) was held ([\d.]+) s')   # play's warning
MARGIN = 0.02            # s: the node's return stamps against the player's clock
INPUT_TIMEOUT = SupervisorSettings().input_timeout   # s, the cueing nodes' default: a
# shorter hold costs nothing


def held_publishes(logs: list[str], sizes: list[int]) -> list[list[tuple[int, float]]]:
    """Per pass (``sizes``: its samples), (index in the pass, s) of each publish the player
    logged as held.  One log per pass, in order; a single log (played with --loop) counts
    its messages on across the passes."""
    per: list[list[tuple[int, float]]] = [[] for _ in sizes]
    for k, path in enumerate(logs):
        with open(path, encoding='utf-8') as f:
            found = HELD.findall(f.read())
        for index, seconds in found:
            i, p = int(index), (k if len(logs) > 1 else 0)
            while len(logs) == 1 and p < len(sizes) - 1 and i >= sizes[p]:
                i, p = i - sizes[p], p + 1
            if p < len(sizes):
                per[p].append((i, float(seconds)))
    return per


def delivered_late(stamps: np.ndarray, held: list[tuple[int, float]]) -> np.ndarray:
    """Which samples of a pass (stamps, ns) were stamped within a publish the player held
    longer than the cueing node's input_timeout (``held``: index of the held message, s).
    The node began its return once input_timeout passed, its commands stamped on from the
    last sample by the wall clock; the samples that came in the burst after it are cued
    under stamps moved on past the return's (supervisor: stamps always advance), not under
    their own.  A gap in the input is what the stall pass tests; this one is the
    middleware's: in 2 of 16 runs of test_graph_time_base_mpc.sh (2026-12-22) a publish of
    the player was held 0.33-0.34 s, never a node."""
    late = np.zeros(stamps.size, dtype=bool)
    for i, seconds in held:
        if seconds > INPUT_TIMEOUT and 0 < i < stamps.size:
            reach = stamps[i - 1] + int((seconds + MARGIN) * 1e9)
            late |= (stamps > stamps[i - 1]) & (stamps <= reach)
    return late


def passes(got: dict, n: int, logs: list[str]) -> None:
    acc = np.array(got['accel'], dtype=np.int64)
    starts = np.flatnonzero(np.diff(acc) < 0) + 1
    groups = [g for g in np.split(acc, starts) if g.size > 50]
    print(f'{len(groups)} passes of {[g.size for g in groups]} input samples')
    assert len(groups) >= n, f'expected {n} passes, got {len(groups)}'
    cmd, head = set(got['pose_cmd']), set(got['head_accel'])
    held = held_publishes(logs, [g.size for g in groups])
    for i, g in enumerate(groups[:n]):
        late = late_listener_prefix([int(s) for s in g], cmd, head)
        assert late <= LATE_LISTENER_MAX, f'pass {i + 1}: {late} samples before a command'
        gap = delivered_late(g, held[i])
        gap[:late] = False
        kept = [int(s) for s, x in zip(g[late:], gap[late:]) if not x]
        c = (late + sum(s in cmd for s in kept)) / (late + len(kept))
        h = np.mean([int(s) in head for s, x in zip(g, gap) if not x])
        print(f'pass {i + 1}: {100 * c:.1f} % of the samples commanded, {100 * h:.1f} % '
              'reproduced by the platform' + (f' (the first {late} reproduced, the listener '
                                             'connected to the node late)' if late else '')
              + (f'; {gap.sum()} samples stamped within a publish the player held '
                 f'{max(s for _, s in held[i]):.2f} s not counted' if gap.any() else ''))
        assert c >= 0.97 and h >= 0.97, f'pass {i + 1}: the graph did not follow'


def stall(got: dict) -> None:
    sent = np.array(got['sent'], dtype=np.int64)
    gap = int(np.argmax(np.diff(sent))) + 1
    pause = (sent[gap] - sent[gap - 1]) * 1e-9
    after = sent[gap:]
    cmd = set(got['pose_cmd'])
    first = next((i for i, s in enumerate(after) if s in cmd), None)
    taken = np.mean([s in cmd for s in after])
    print(f'pause {pause:.2f} s; after it the first sample commanded is sample {first}, '
          f'{100 * taken:.1f} % of the {after.size} samples after the pause commanded')
    if first == 1:
        # The watchdog's return commands are stamped on from the last input by the wall
        # clock; a node that serves its timer before the sample waiting for it (timers
        # first, as rclpy's executors do; a loaded machine) stamps one past the sample,
        # and the sample's command then carries the next stamp (they always advance).
        # Its signature: a command stamped 1 ns after a return command, between the two.
        between = set(s for s in got['pose_cmd'] if after[0] < s < after[1])
        bumped = [s for s in between if s - 1 in between]
        print(f'sample 0 commanded under a stamp moved on past a return command\'s: '
              f'{len(bumped)} such command(s) between samples 0 and 1')
        assert bumped, 'no command for the first sample after the stall'
        first = 0
    assert first == 0, 'cueing did not resume with the first sample after the stall'
    assert taken >= 0.97
    poses = np.array(got['poses'])
    poses = poses[np.argsort(poses[:, 0], kind='stable')]
    steps = np.abs(np.diff(poses[:, 1:], axis=0)).max(axis=1)
    near = (poses[1:, 0] >= sent[gap - 1] - 200_000_000) & (poses[1:, 0] <= sent[gap] + 200_000_000)
    typical = np.percentile(steps[~near], 99)
    print(f'largest command step around the stall {steps[near].max():.2e} '
          f'(p99 elsewhere {typical:.2e}); roll at the stall '
          f'{np.degrees(poses[np.searchsorted(poses[:, 0], sent[gap]), 4]):.2f} deg')
    assert steps[near].max() <= 3 * typical + 1e-5, 'a jump in the commands'


if __name__ == '__main__':
    data = json.load(open(sys.argv[2], encoding='utf-8'))
    passes(data, int(sys.argv[3]), sys.argv[4:]) if sys.argv[1] == 'passes' else stall(data)
