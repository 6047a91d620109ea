"""The worker processes of the tuner's tools (tune's GA, variants' manoeuvres,
preset_search's candidates).

Ctrl-C sends SIGINT to every process of the terminal's group.  A ``multiprocessing`` pool's
worker that took it died in the middle of its task, and the pool replaces a dead worker,
never its task: ``tune`` printed the workers' tracebacks and waited for their results
until killed.  So the workers here ignore SIGINT; the main process takes it and ends them
at once.  They are a ``ProcessPoolExecutor``'s, so that a worker that dies for another
reason (killed, out of memory) is an error of the tool (``OSError``, one line), not a hang.
"""
from __future__ import annotations

import signal
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context


def _leave_sigint_to_main(initializer: Callable[..., None] | None, initargs: tuple) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # the tool's SIGTERM handler (motion_common.ros.cli.offline_tool) is the main
    # process's: a worker dies of SIGTERM, as Pool.terminate and end_now expect
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if initializer is not None:
        initializer(*initargs)


class WorkerPool:
    """``processes`` forked workers (they share the parent's scenarios without pickling
    them), each run through ``initializer(*initargs)`` once.  As a ``with`` block, or
    ``close()`` when done (after ``end_now``, nothing to wait for); an exception, in
    ``map`` or in the ``with`` block, ends the workers at once."""

    def __init__(self, processes: int, initializer: Callable[..., None] | None = None,
                 initargs: tuple = ()) -> None:
        self._executor = ProcessPoolExecutor(processes, get_context('fork'),
                                             initializer=_leave_sigint_to_main,
                                             initargs=(initializer, initargs))

    def map(self, fn: Callable, items: Iterable) -> Iterator:
        """fn over items, the results in the items' order as each is ready.  Whatever
        stops it (Ctrl-C, a task's error, a dead worker) ends the workers at once."""
        try:
            yield from self._executor.map(fn, items)
        except BrokenProcessPool:
            self.end_now()
            raise OSError('a worker process died (killed, or out of memory?)') from None
        except BaseException:
            self.end_now()
            raise

    def close(self) -> None:
        """Wait for the workers to end (nothing left to do)."""
        self._executor.shutdown(wait=True)

    def end_now(self) -> None:
        """Cancel what is queued and end the workers without waiting for their tasks."""
        # Python 3.14 has terminate_workers(); before it, the executor's own processes
        workers = list((getattr(self._executor, '_processes', None) or {}).values())
        self._executor.shutdown(wait=False, cancel_futures=True)
        for process in workers:
            process.terminate()
        for process in workers:
            process.join()

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, kind, value, traceback) -> None:
        if kind is None:
            self.close()
        else:
            self.end_now()
