"""The worker processes of the tuner's tools (tune's GA, variants' manoeuvres).

Ctrl-C sends SIGINT to every process of the terminal's group.  A pool worker that took it
would die in the middle of its task and leave the main process waiting for that result
for ever (a ``multiprocessing`` pool replaces a dead worker, never its task): ``tune`` then
hung until killed.  So the workers ignore SIGINT; the main process takes it, ends them
(``Pool.terminate``, which the pool's ``with`` block also does) and stops with one line.
"""
from __future__ import annotations

import signal
from collections.abc import Callable
from multiprocessing import get_context
from multiprocessing.pool import Pool


def _leave_sigint_to_main(initializer: Callable[..., None] | None, initargs: tuple) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if initializer is not None:
        initializer(*initargs)


def worker_pool(processes: int, initializer: Callable[..., None] | None = None,
                initargs: tuple = ()) -> Pool:
    """A pool of ``processes`` forked workers (they share the parent's scenarios without
    pickling them) that leave Ctrl-C to the main process."""
    return get_context('fork').Pool(processes, _leave_sigint_to_main, (initializer, initargs))
