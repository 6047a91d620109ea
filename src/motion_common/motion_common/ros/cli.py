"""What every command-line tool and node executable does with its arguments and errors.

No rclpy here: the offline tools use it too.
"""
from __future__ import annotations

import functools
import os
import signal
import sys
from collections.abc import Callable, Sequence

ROS_ARGS = '--ros-args'


def split_ros_args(argv: Sequence[str] | None = None) -> tuple[list[str], list[str]]:
    """(the tool's own arguments, ``--ros-args`` and what follows it) of argv (default:
    sys.argv[1:]).  ``ros2 run`` may pass ROS arguments to any executable."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if ROS_ARGS in argv:
        i = argv.index(ROS_ARGS)
        return argv[:i], argv[i:]
    return argv, []


def own_args(argv: Sequence[str] | None = None) -> list[str]:
    """argv without its ``--ros-args`` part."""
    return split_ros_args(argv)[0]


PLOT_SUFFIXES = ('.png', '.pdf', '.svg', '.jpg', '.jpeg', '.eps', '.ps', '.tif', '.tiff',
                 '.webp', '.gif')


def output_file_problem(path: str, new_only: bool = False) -> str | None:
    """Why a file cannot be written to ``path``, or None: a folder; with ``new_only``, a
    file that exists (what an earlier run wrote is not overwritten); no such folder, or
    one this user cannot write in.  Asked before a run of minutes, not after it."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        return f'{path}: a folder, not a file'
    if new_only and os.path.lexists(path):
        return f'{path}: exists (an earlier run\'s file is not overwritten: give a new name)'
    if not os.path.isdir(folder):
        return f'{path}: no folder {folder}'
    if not os.access(folder, os.W_OK):
        return f'{path}: cannot write in {folder}'
    return None


def plot_path_problem(path: str) -> str | None:
    """Why a plot cannot be written to ``path`` (its folder or its format), or None."""
    problem = output_file_problem(path)
    if problem:
        return problem
    if os.path.splitext(path)[1].lower() not in PLOT_SUFFIXES:
        return f'{path}: a plot must end in one of {", ".join(PLOT_SUFFIXES)}'
    return None


def fail(prog: str, what: object) -> int:
    """Print ``PROG: error: WHAT`` (its first line) on stderr; return the exit status 2."""
    text = str(what).strip()
    line = text.splitlines()[0] if text else type(what).__name__
    print(f'{prog}: error: {line}', file=sys.stderr)
    return 2


INTERRUPTED = 130   # 128 + SIGINT: what a shell reports for a command Ctrl-C stopped
TERMINATED = 143    # 128 + SIGTERM: `kill`, `timeout`, a job scheduler


class Terminated(KeyboardInterrupt):
    """SIGTERM, taken as Ctrl-C is: the tool ends the same clean way."""


def _terminated(signum, frame) -> None:
    raise Terminated


def offline_tool(prog: str) -> Callable[[Callable[..., int]], Callable[..., int]]:
    """Decorator of an offline tool's ``main``, for what its own checks cannot foresee.
    Ctrl-C (SIGINT) ends it with one line ``PROG: interrupted`` on stderr (``: WHAT`` after
    it if the tool raised ``KeyboardInterrupt(WHAT)``: what it kept) and exit status 130;
    SIGTERM the same way with 143; a job larger than the memory (``--samples 1e11``, say)
    is ``PROG: error: …`` and exit 2; never a traceback.  A tool writes its outputs only
    when they are complete, so nothing half-written is left."""
    def wrap(main: Callable[..., int]) -> Callable[..., int]:
        @functools.wraps(main)
        def run(*args, **kwargs) -> int:
            before = signal.signal(signal.SIGTERM, _terminated)
            try:
                return main(*args, **kwargs)
            except KeyboardInterrupt as stop:
                kept = str(stop).strip()
                print(f'{prog}: interrupted{": " + kept if kept else ""}', file=sys.stderr)
                return TERMINATED if isinstance(stop, Terminated) else INTERRUPTED
            except MemoryError as exc:
                return fail(prog, f'not enough memory for this job ({str(exc) or "MemoryError"}); '
                                  'ask for fewer samples or a shorter series')
            finally:
                signal.signal(signal.SIGTERM, before)
        return run
    return wrap
