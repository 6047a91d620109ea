"""The lifecycle every node executable of this project shares: init, create the node(s),
spin until told to stop, clean up.

A bad parameter or file at start is one ``NAME: error: …`` line on stderr and exit 2
(cli.fail); SIGINT and SIGTERM stop cleanly, after ``finish`` has saved what the user
made (a recorder's bag, a monitor's summary).
"""
from __future__ import annotations

import faulthandler
import os
from collections.abc import Callable, Sequence

import rclpy
from rclpy._rclpy_pybind11 import RCLError
from rclpy.exceptions import ParameterException
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from .cli import fail
from .executor import LeanExecutor

# what a node constructor raises for a bad parameter (out of its declared range or of the
# wrong type, too) or file: one line and exit 2
SETUP_ERRORS = (ParameterException, ValueError, OSError, KeyError, AttributeError,
                ImportError)


DESTROY_TIMEOUT = 10.0   # s: longest a node may take to tear down at exit

# MC_EXECUTOR=stock runs the nodes on rclpy's own executor instead, to compare the two
# (e.g. MC_EXECUTOR=stock scripts/bench_latency linear composed)
EXECUTORS: dict[str, Callable[[], Executor]] = {'lean': LeanExecutor,
                                                 'stock': SingleThreadedExecutor}


def make_executor() -> Executor:
    """The executor MC_EXECUTOR names (default: lean)."""
    return EXECUTORS[os.environ.get('MC_EXECUTOR', 'lean')]()


def _spin_all(nodes: Sequence[Node]) -> None:
    executor = make_executor()
    for n in nodes:
        executor.add_node(n)
    try:
        executor.spin()
    finally:
        executor.shutdown()


def run_nodes(factory: Callable[[], Node | Sequence[Node]], name: str,
              body: Callable[[Sequence[Node]], None] | None = None,
              finish: Callable[[Sequence[Node]], None] | None = None,
              args: list[str] | None = None) -> None:
    """Create the node(s) with ``factory`` (a bad parameter ends with one line on stderr
    and exit 2), run ``body`` (default: spin them all on one executor) until it returns or
    the process is told to stop (SIGINT, SIGTERM), then ``finish`` and shut down."""
    choice = os.environ.get('MC_EXECUTOR', 'lean')
    if choice not in EXECUTORS:
        raise SystemExit(fail(name, f"MC_EXECUTOR must be one of {', '.join(EXECUTORS)}, "
                                    f"got '{choice}'"))
    rclpy.init(args=args)
    try:
        made = factory()
    except SETUP_ERRORS as exc:
        rclpy.try_shutdown()
        raise SystemExit(fail(name, exc))
    nodes = [made] if isinstance(made, Node) else list(made)
    try:
        (body or _spin_all)(nodes)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        if nodes[0].context.ok():   # a real error, not a callback racing the shutdown
            raise
    finally:
        if finish is not None:
            finish(nodes)        # what the user made (a bag, say) is safe from here on
        # Destroying the last node deletes the Fast DDS participant, which can deadlock
        # with a discovery callback when the other nodes leave at the same moment (seen
        # once here: the main thread spinning in DomainParticipant::set_listener while a
        # dds.shm thread waits on a lock in onWriterDiscovery; the same spin is reported as
        # eProsima/Fast-DDS#6513).  The spin holds the GIL, so only a watchdog in C can
        # bound it: faulthandler prints where every thread is and exits with status 1.
        faulthandler.dump_traceback_later(DESTROY_TIMEOUT, exit=True)
        for n in nodes:
            n.destroy_node()
        rclpy.try_shutdown()
        faulthandler.cancel_dump_traceback_later()
