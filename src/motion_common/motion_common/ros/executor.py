"""A single-threaded rclpy executor with less Python per message, for the 500 Hz hot path.

Why: profiled with py-spy on this project's 2-core machine, a node that only forwards a
message spent about half of its CPU in rclpy's stock ``SingleThreadedExecutor`` rather
than in the callback or the middleware.  Each ``spin_once`` there rebuilds the list of
every entity of every node (a node has ~10 services for parameters and type description,
plus a QoS event handler per publisher and subscription), enters each handle's context,
builds a new wait set, and then wraps the one callback it runs in a ``Task`` around a
coroutine.  At 500 Hz that is most of a core's worth of bookkeeping per node.

This executor keeps the same semantics for what this project's nodes use and does the
bookkeeping once:

* the entity lists and the wait set are built once and rebuilt only when a node says it
  changed (``Node._wake_executor`` calls :meth:`wake` whenever an entity is created or
  destroyed, and adding or removing a node does too);
* the handles are held (their context entered) from one rebuild to the next, so nothing
  the wait set points at can be destroyed under it -- the reason the stock executor
  enters them on every wait;
* after a wait, *every* ready entity is served in one pass (timers first, then
  subscriptions, services, clients, events and other waitables, as the stock executor
  orders them), and plain callbacks are called directly; only a callback that returns a
  coroutine (``async def``) becomes a ``Task``, run by the same loop as the stock one.

What it does not do: callback groups are not consulted (in one thread callbacks never
overlap, which is all a ``MutuallyExclusiveCallbackGroup`` guarantees; a
``ReentrantCallbackGroup`` gains nothing in one thread either); and it cannot be used
from several threads at once (neither can the stock single-threaded one).
"""
from __future__ import annotations

import inspect
import time
from contextlib import ExitStack
from typing import Any

from rclpy.exceptions import InvalidHandle
from rclpy.executors import (
    ExternalShutdownException,
    ShutdownException,
    SingleThreadedExecutor,
    TimeoutObject,
)
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.subscription import Subscription
from rclpy.utilities import timeout_sec_to_nsec


class LeanExecutor(SingleThreadedExecutor):
    """Drop-in for ``SingleThreadedExecutor`` (``add_node``, ``spin``, ``spin_once``,
    ``spin_until_future_complete``, ``create_task``, ``shutdown``)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self._dirty = True
        self._held = ExitStack()
        self._wait_set = None
        self._subs: list[Subscription] = []
        self._timers: list = []
        self._services: list = []
        self._clients: list = []
        self._guards: list = []          # the nodes' own guard conditions
        self._waitables: list = []
        self.rebuilds = 0                # how often the wait set was rebuilt (for tests)

    # --- bookkeeping, once per change ------------------------------------------------
    def wake(self) -> None:
        """Entities were added or removed (or a node): rebuild before the next wait."""
        self._dirty = True
        super().wake()

    def add_node(self, node) -> bool:
        self._dirty = True        # the stock one only triggers its guard here, not wake()
        return super().add_node(node)

    def remove_node(self, node) -> None:
        self._dirty = True
        super().remove_node(node)

    def _release(self) -> None:
        self._held.close()
        self._held = ExitStack()
        self._wait_set = None
        self._dirty = True

    def _hold(self, entities: list, handle=lambda e: e.handle) -> list:
        kept = []
        for e in entities:
            try:
                self._held.enter_context(handle(e))
            except InvalidHandle:   # destroyed since the node listed it
                continue
            kept.append(e)
        return kept

    def _rebuild(self) -> None:
        self._release()
        self._dirty = False
        nodes = self.get_nodes()
        self._subs = self._hold([s for n in nodes for s in n.subscriptions])
        self._timers = self._hold([t for n in nodes for t in n.timers])
        self._services = self._hold([s for n in nodes for s in n.services])
        self._clients = self._hold([c for n in nodes for c in n.clients])
        self._guards = self._hold([g for n in nodes for g in n.guards])
        self._waitables = self._hold([w for n in nodes for w in n.waitables], lambda w: w)
        self._held.enter_context(self._guard.handle)
        self._held.enter_context(self._sigint_gc.handle)
        self._held.enter_context(self._context.handle)
        extra = [w.get_num_entities() for w in self._waitables]   # QoS events, mostly
        self._wait_set = _rclpy.WaitSet(
            len(self._subs) + sum(e.num_subscriptions for e in extra),
            len(self._guards) + 2 + sum(e.num_guard_conditions for e in extra),
            len(self._timers) + sum(e.num_timers for e in extra),
            len(self._clients) + sum(e.num_clients for e in extra),
            len(self._services) + sum(e.num_services for e in extra),
            sum(e.num_events for e in extra),
            self._context.handle)
        self.rebuilds += 1

    # --- one wait and everything it made ready ---------------------------------------
    def spin_once(self, timeout_sec: float | None = None) -> None:
        self._spin_once_impl(timeout_sec)

    def spin_once_until_future_complete(self, future, timeout_sec: float | None = None) -> None:
        # only wake the wait (no entity changed, so no rebuild as wake() would ask for)
        future.add_done_callback(lambda _f: self._guard.trigger() if self._guard else None)
        self._spin_once_impl(timeout_sec, future.done)

    def spin(self) -> None:
        try:
            super().spin()
        finally:
            self._release()

    def shutdown(self, timeout_sec: float | None = None) -> bool:
        self._release()
        return super().shutdown(timeout_sec)

    def _spin_once_impl(self, timeout_sec=None, wait_condition=lambda: False) -> None:
        if isinstance(timeout_sec, TimeoutObject):   # from spin_until_future_complete
            timeout_sec = timeout_sec.timeout
        if self._is_shutdown or wait_condition():
            return
        if self._tasks:
            # coroutines in progress go before new work; one still waiting (for a service
            # response, say) is polled, as the stock executor polls it: no blocking wait
            self._run_tasks()
            if self._tasks:
                timeout_sec = 0.0
        if self._dirty or self._wait_set is None:
            self._rebuild()
        ws = self._wait_set
        ws.clear_entities()
        for s in self._subs:
            ws.add_subscription(s.handle)
        for c in self._clients:
            ws.add_client(c.handle)
        for s in self._services:
            ws.add_service(s.handle)
        for t in self._timers:
            ws.add_timer(t.handle)
        for g in self._guards:
            ws.add_guard_condition(g.handle)
        ws.add_guard_condition(self._guard.handle)
        ws.add_guard_condition(self._sigint_gc.handle)
        for w in self._waitables:
            w.add_to_wait_set(ws)
        ws.wait(timeout_sec_to_nsec(timeout_sec))
        if self._is_shutdown:
            return
        if self._sigint_gc.handle.pointer in ws.get_ready_entities('guard_condition'):
            self._await_signal_shutdown()
        if not self._context.ok():
            raise ExternalShutdownException()
        self._serve(ws)

    def _await_signal_shutdown(self, patience: float = 1.0) -> None:
        """SIGINT or SIGTERM arrived: rclpy's signal thread triggers this guard and *then*
        shuts the contexts down.  A process started in the background by a shell ignores
        SIGINT at the Python level (no KeyboardInterrupt), so the shutdown is the only way
        out, and a fast loop can get back into the wait between the two steps and sleep
        for ever (seen: 1 run in 3 of scripts/bench_latency).  So wait for it here."""
        end = time.monotonic() + patience
        while self._context.ok() and time.monotonic() < end:
            time.sleep(0.001)

    def _serve(self, ws) -> None:
        if self._timers:
            ready = ws.get_ready_entities('timer')
            for t in self._timers:
                if t.handle.pointer in ready and t.handle.is_timer_ready():
                    t.handle.call_timer()
                    self._call(t.callback)
        if self._subs:
            ready = ws.get_ready_entities('subscription')
            for s in self._subs:
                if s.handle.pointer in ready:
                    taken = s.handle.take_message(s.msg_type, s.raw)
                    if taken is not None:
                        if s._callback_type is Subscription.CallbackType.MessageOnly:
                            self._call(s.callback, taken[0])
                        else:
                            self._call(s.callback, *taken)
        if self._services:
            ready = ws.get_ready_entities('service')
            for s in self._services:
                if s.handle.pointer in ready:
                    request, header = s.handle.service_take_request(s.srv_type.Request)
                    if header is not None:
                        self._serve_request(s, request, header)
        if self._clients:
            ready = ws.get_ready_entities('client')
            for c in self._clients:
                if c.handle.pointer in ready:
                    header, response = c.handle.take_response(c.srv_type.Response)
                    if header is None:
                        continue
                    try:
                        future = c.get_pending_request(header.request_id.sequence_number)
                    except KeyError:   # the request was cancelled
                        continue
                    future._set_executor(self)
                    future.set_result(response)
        if self._guards:
            ready = ws.get_ready_entities('guard_condition')
            for g in self._guards:
                if g.handle.pointer in ready and g.callback is not None:
                    self._call(g.callback)
        for w in self._waitables:
            if w.is_ready(ws):
                data = w.take_data()
                for future in w._futures:
                    future._set_executor(self)
                self.create_task(w.execute, data)
        self._run_tasks()

    def _call(self, callback, *args) -> None:
        result = callback(*args)
        if inspect.iscoroutine(result):
            self.create_task(result)

    def _serve_request(self, srv, request, header) -> None:
        result = srv.callback(request, srv.srv_type.Response())
        if inspect.iscoroutine(result):
            async def finish():
                srv.send_response(await result, header)
            self.create_task(finish)
        else:
            srv.send_response(result, header)

    def _run_tasks(self) -> None:
        """Step every task not yet done, oldest first; a task's exception is raised."""
        if not self._tasks:
            return
        with self._tasks_lock:
            tasks = list(self._tasks)
        for task, _entity, _node in tasks:
            if not task.executing() and not task.done():
                task()
                if task.exception() is not None:
                    with self._tasks_lock:
                        self._tasks = [t for t in self._tasks if not t[0].done()]
                    raise task.exception()
        with self._tasks_lock:
            self._tasks = [t for t in self._tasks if not t[0].done()]


__all__ = ['ExternalShutdownException', 'LeanExecutor', 'ShutdownException']
