"""The lifecycle every node executable of this project shares: init, create the node(s),
spin until told to stop, clean up.

A bad parameter or file at start is one ``NAME: error: …`` line on stderr and exit 2
(cli.fail); SIGINT and SIGTERM stop cleanly, after ``finish`` has saved what the user
made (a recorder's bag, a monitor's summary).
"""
from __future__ import annotations

import difflib
import faulthandler
import os
import sys
from collections.abc import Callable, Sequence

import rclpy
import yaml
from rclpy._rclpy_pybind11 import RCLError
from rclpy.exceptions import NameValidationException, ParameterException
from rclpy.executors import Executor, ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

from .cli import fail, split_ros_args
from .executor import LeanExecutor
from .params import unknown_overrides

# what a node constructor raises for a bad parameter (out of its declared range or of the
# wrong type, too) or file: one line and exit 2
SETUP_ERRORS = (ParameterException, ValueError, OSError, KeyError, AttributeError,
                ImportError, NameValidationException)


def _setup_error(exc: Exception) -> str:
    """One line for an error met making the nodes: rclpy's name errors put the name on a
    line of its own (and a caret under it), joined here."""
    if isinstance(exc, NameValidationException):
        lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
        return ' '.join([lines[0].rstrip(':') + ':'] + lines[1:2]) if lines else repr(exc)
    return str(exc)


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


def params_file_problem(ros_args: Sequence[str]) -> str | None:
    """Why a ``--params-file`` among the ROS arguments cannot be used, or None (checked
    before rcl, which would print its own error lines first)."""
    for flag, path in zip(ros_args, ros_args[1:]):
        if flag != '--params-file':
            continue
        try:
            with open(path, encoding='utf-8') as f:
                doc = yaml.safe_load(f)
        except OSError as exc:
            return f'--params-file {path}: {exc.strerror or exc}'
        except yaml.YAMLError as exc:
            return f'--params-file {path}: not valid YAML ({str(exc).splitlines()[0]})'
        if not isinstance(doc, dict):
            return f'--params-file {path}: not a ROS parameter file (expected a mapping)'
    return None


def parameter_table(nodes: Sequence[Node]) -> str:
    """Every declared parameter of the nodes: name, default, range, unit, description."""
    lines = []
    for n in nodes:
        lines.append(f'parameters of node {n.get_name()} (-p NAME:=VALUE, or '
                     '--params-file FILE; read-only ones at start only):')
        for pname in sorted(n._parameters):
            if pname in ('use_sim_time', 'start_type_description_service'):
                continue
            d = n.describe_parameter(pname)
            value = n.get_parameter(pname).value
            rng = ''
            if d.floating_point_range:
                r = d.floating_point_range[0]
                rng = f' [{r.from_value:g} .. {r.to_value:g}]'
            ro = ' (read-only)' if d.read_only else ''
            lines.append(f'  {pname} = {value!r}{rng}{ro}: {d.description}')
    return '\n'.join(lines)


def _closest(name: str, nodes: Sequence[Node]) -> str:
    known = sorted(set().union(*(set(n._parameters) for n in nodes)))
    found = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
    return f'{name} (did you mean {found[0]}?)' if found else name


def run_nodes(factory: Callable[[], Node | Sequence[Node]], name: str,
              body: Callable[[Sequence[Node]], None] | None = None,
              finish: Callable[[Sequence[Node]], None] | None = None,
              args: list[str] | None = None, description: str = '') -> None:
    """Create the node(s) with ``factory`` (a bad parameter, parameter file or argument
    ends with one line on stderr and exit 2; ``--help`` lists the parameters), run
    ``body`` (default: spin them all on one executor) until it returns or the process is
    told to stop (SIGINT, SIGTERM), then ``finish`` and shut down.

    args: the whole command line (default sys.argv); arguments before ``--ros-args``
    other than ``--help`` are refused, so a caller that has its own passes only
    ``[name, --ros-args …]``."""
    argv = list(sys.argv if args is None else args)
    own, ros_args = split_ros_args(argv[1:])
    asked_help = any(a in ('-h', '--help') for a in own)
    extra = [a for a in own if a not in ('-h', '--help')]
    if extra:
        raise SystemExit(fail(name, f'unrecognised arguments: {" ".join(extra)} (ROS '
                                    'arguments go after --ros-args; see --help)'))
    choice = os.environ.get('MC_EXECUTOR', 'lean')
    if choice not in EXECUTORS:
        raise SystemExit(fail(name, f"MC_EXECUTOR must be one of {', '.join(EXECUTORS)}, "
                                    f"got '{choice}'"))
    problem = params_file_problem(ros_args)
    if problem:
        raise SystemExit(fail(name, problem))
    try:
        rclpy.init(args=argv)
    except RCLError as exc:   # an unreadable --params-file, a malformed ROS argument
        raise SystemExit(fail(name, 'bad ROS arguments: ' + str(exc).split(', at ')[0]))
    try:
        made = factory()
    except SETUP_ERRORS as exc:
        rclpy.try_shutdown()
        if asked_help:   # parameters it needs are missing: say so, as help
            print(f'usage: ros2 run <package> {name} --ros-args -p NAME:=VALUE ...\n'
                  f'{description}\nwith no parameters given: {_setup_error(exc)}'
                  .replace('\n\n', '\n'))
            raise SystemExit(0)
        raise SystemExit(fail(name, _setup_error(exc)))
    nodes = [made] if isinstance(made, Node) else list(made)
    if asked_help:
        print(f'usage: ros2 run <package> {name} [--ros-args -p NAME:=VALUE ... '
              '--params-file FILE]')
        if description:
            print(description)
        print(parameter_table(nodes))
        for n in nodes:
            n.destroy_node()
        rclpy.try_shutdown()
        raise SystemExit(0)
    unknown = unknown_overrides(nodes)
    if unknown:
        nodes[0].get_logger().warn('parameters given but not declared, ignored: '
                                   + ', '.join(_closest(u, nodes) for u in unknown))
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
