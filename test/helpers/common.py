"""Small rclpy helpers for the integration tests (never used by the packages)."""
from __future__ import annotations

import time
from typing import Callable

import rclpy
from rclpy.node import Node


def spin_until(node: Node, done: Callable[[], bool], timeout: float,
               what: str = 'condition') -> None:
    """Spin ``node`` until ``done()`` or raise TimeoutError after ``timeout`` s."""
    end = time.monotonic() + timeout
    while not done():
        if time.monotonic() > end:
            raise TimeoutError(f'timed out after {timeout:g} s waiting for {what}')
        rclpy.spin_once(node, timeout_sec=0.02)


def spin_for(node: Node, seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.01)


def stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def set_stamp(header, ns: int) -> None:
    header.stamp.sec, header.stamp.nanosec = divmod(int(ns), 1_000_000_000)


LATE_LISTENER_MAX = 300   # samples (3 s at 100 Hz): longer, and it is no discovery delay


def late_listener_prefix(sent: list[int], commanded: set[int], answered: set[int]) -> int:
    """How many of the first samples (stamps ``sent``) the listener has no pose command
    for only because its connection to the cueing node's writer came late: the leading run
    of samples without one, every one of them answered by the platform (so the graph did
    command it).  A subscription counts as matched when its own side has matched, the
    writer's side can follow later on a loaded machine (seen: 1.46 s), and the commands
    published before are not delivered to it."""
    n = 0
    while n < len(sent) and sent[n] not in commanded and sent[n] in answered:
        n += 1
    return n
