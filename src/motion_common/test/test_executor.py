"""LeanExecutor against what rclpy's stock executor guarantees: every message delivered in
order, timers, services and clients (the parameter services the live tuner uses), QoS
events, coroutine callbacks, entities destroyed inside a callback, shutdown, errors.

In-process rclpy on its own context and domain (shared memory only, as scripts/test sets).
"""
from __future__ import annotations

import os
import threading
import time

import pytest
import rclpy
from motion_common.ros.executor import LeanExecutor
from rcl_interfaces.srv import SetParameters
from rclpy.context import Context
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Int32

DOMAIN = 200 + os.getpid() % 30    # away from the integration tests' 20-119
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)


@pytest.fixture
def ctx():
    os.environ.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'SHM')
    context = Context()
    rclpy.init(context=context, domain_id=DOMAIN)
    yield context
    rclpy.try_shutdown(context=context)


@pytest.fixture
def executor(ctx):
    ex = LeanExecutor(context=ctx)
    yield ex
    for n in ex.get_nodes():
        ex.remove_node(n)
        n.destroy_node()
    ex.shutdown()


def spin_until(ex: LeanExecutor, done, timeout: float = 10.0) -> None:
    end = time.monotonic() + timeout
    while not done():
        assert time.monotonic() < end, 'timed out'
        ex.spin_once(timeout_sec=0.05)


def test_every_message_in_order_without_rebuilding_per_message(ctx, executor):
    a, b = Node('talker', context=ctx), Node('listener', context=ctx)
    executor.add_node(a)
    executor.add_node(b)
    pub = a.create_publisher(Int32, 'numbers', QOS)
    got: list[int] = []
    b.create_subscription(Int32, 'numbers', lambda m: got.append(m.data), QOS)
    spin_until(executor, lambda: pub.get_subscription_count() > 0)
    rebuilds = executor.rebuilds
    for i in range(200):
        pub.publish(Int32(data=i))
    spin_until(executor, lambda: len(got) == 200)
    assert got == list(range(200))
    # the wait set is built once per change of entities, not once per message
    assert executor.rebuilds - rebuilds <= 1


def test_nodes_added_and_removed_while_spinning(ctx, executor):
    talker = Node('early_talker', context=ctx)
    executor.add_node(talker)
    pub = talker.create_publisher(Int32, 'late', QOS)
    executor.spin_once(timeout_sec=0.05)          # the wait set now exists without it
    late = Node('late_listener', context=ctx)     # entities made before add_node
    got: list[int] = []
    late.create_subscription(Int32, 'late', lambda m: got.append(m.data), QOS)
    executor.add_node(late)
    spin_until(executor, lambda: pub.get_subscription_count() > 0)
    pub.publish(Int32(data=1))
    spin_until(executor, lambda: got == [1])
    executor.remove_node(late)
    pub.publish(Int32(data=2))
    for _ in range(10):
        executor.spin_once(timeout_sec=0.02)
    assert got == [1]                             # a removed node is served no more
    late.destroy_node()


def test_timer_fires_at_its_period_and_stops_when_cancelled(ctx, executor):
    node = Node('ticker', context=ctx)
    executor.add_node(node)
    ticks: list[float] = []
    timer = node.create_timer(0.01, lambda: ticks.append(time.monotonic()))
    spin_until(executor, lambda: len(ticks) >= 20)
    period = (ticks[-1] - ticks[0]) / (len(ticks) - 1)
    assert 0.008 < period < 0.03          # 100 Hz, with a loaded machine's slack
    timer.cancel()
    n = len(ticks)
    end = time.monotonic() + 0.2
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.02)
    assert len(ticks) == n


def parameter_server_and_client(ctx, executor, server_name: str, client_name: str,
                                parameter: str, value: float) -> tuple[Node, Node, object]:
    """A node with one parameter, and another with a SetParameters client to it."""
    server = Node(server_name, context=ctx)
    server.declare_parameter(parameter, value)
    user = Node(client_name, context=ctx)
    executor.add_node(server)
    executor.add_node(user)
    return server, user, user.create_client(SetParameters, f'/{server_name}/set_parameters')


def test_parameter_service_and_client_as_the_live_tuner_uses_them(ctx, executor):
    washout, _tuner, client = parameter_server_and_client(
        ctx, executor, 'washout_like', 'tuner_like', 'k_x', 0.5)
    spin_until(executor, client.service_is_ready)
    request = SetParameters.Request(parameters=[Parameter('k_x', value=0.8).to_parameter_msg()])
    future = client.call_async(request)
    executor.spin_until_future_complete(future, timeout_sec=10.0)
    assert future.done() and future.result().results[0].successful
    assert washout.get_parameter('k_x').value == pytest.approx(0.8)


def test_coroutine_callback_awaiting_a_service(ctx, executor):
    server, node, client = parameter_server_and_client(
        ctx, executor, 'server', 'async_user', 'gain', 1.0)
    pub = node.create_publisher(Int32, 'trigger', QOS)
    results: list[bool] = []

    async def on_trigger(msg: Int32) -> None:
        req = SetParameters.Request(
            parameters=[Parameter('gain', value=float(msg.data)).to_parameter_msg()])
        response = await client.call_async(req)
        results.append(response.results[0].successful)
    node.create_subscription(Int32, 'trigger', on_trigger, QOS)
    spin_until(executor, lambda: client.service_is_ready() and pub.get_subscription_count() > 0)
    pub.publish(Int32(data=3))
    spin_until(executor, lambda: results == [True])
    assert server.get_parameter('gain').value == pytest.approx(3.0)
    assert not executor._tasks            # finished tasks are dropped


def test_subscription_destroyed_in_its_own_callback(ctx, executor):
    node = Node('one_shot', context=ctx)
    executor.add_node(node)
    pub = node.create_publisher(Int32, 'once', QOS)
    got: list[int] = []
    holder = {}

    def once(msg: Int32) -> None:
        got.append(msg.data)
        node.destroy_subscription(holder['sub'])
    holder['sub'] = node.create_subscription(Int32, 'once', once, QOS)
    spin_until(executor, lambda: pub.get_subscription_count() > 0)
    pub.publish(Int32(data=1))
    pub.publish(Int32(data=2))
    spin_until(executor, lambda: got)
    for _ in range(10):
        pub.publish(Int32(data=9))
        executor.spin_once(timeout_sec=0.02)
    assert got == [1]


def test_incompatible_qos_event_reaches_its_callback(ctx, executor):
    node = Node('qos_checker', context=ctx)
    executor.add_node(node)
    events = []
    node.create_publisher(Int32, 'mismatch',
                          QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
    node.create_subscription(
        Int32, 'mismatch', lambda m: None,
        QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
        event_callbacks=SubscriptionEventCallbacks(incompatible_qos=events.append))
    spin_until(executor, lambda: events)
    assert events[0].total_count >= 1


def test_error_in_a_callback_reaches_the_caller(ctx, executor):
    node = Node('faulty', context=ctx)
    executor.add_node(node)

    def boom() -> None:
        raise RuntimeError('callback failed')
    node.create_timer(0.01, boom)
    with pytest.raises(RuntimeError, match='callback failed'):
        spin_until(executor, lambda: False, timeout=5.0)


def test_spin_ends_when_a_callback_shuts_the_context_down(ctx, executor):
    node = Node('stopper', context=ctx)
    executor.add_node(node)
    node.create_timer(0.05, lambda: ctx.try_shutdown())
    t0 = time.monotonic()
    executor.spin()                       # returns, as the stock executor's spin does
    assert time.monotonic() - t0 < 5.0


def test_shutdown_during_the_wait_raises_external_shutdown(ctx, executor):
    node = Node('idle', context=ctx)
    executor.add_node(node)
    threading.Timer(0.2, ctx.try_shutdown).start()   # as SIGINT does, from outside
    t0 = time.monotonic()
    with pytest.raises(ExternalShutdownException):
        executor.spin()
    assert time.monotonic() - t0 < 5.0


def test_signal_guard_then_late_context_shutdown_still_ends_spin(ctx, executor):
    """rclpy's signal thread triggers the SIGINT guard, then shuts the context down; with
    no KeyboardInterrupt (a backgrounded process ignores SIGINT) spin must not go back to
    sleep between the two.  The gap is stretched to 50 ms here to make the race certain."""
    node = Node('signalled', context=ctx)
    executor.add_node(node)

    def signal_thread() -> None:
        time.sleep(0.2)
        executor._sigint_gc.trigger()
        time.sleep(0.05)
        ctx.handle.shutdown()   # C-level, as rclpy's signal thread: no on_shutdown wake-up
    outcome = []

    def spin() -> None:
        try:
            executor.spin()
            outcome.append('returned')
        except ExternalShutdownException:
            outcome.append('external shutdown')
    threading.Thread(target=signal_thread, daemon=True).start()
    spinner = threading.Thread(target=spin, daemon=True)
    spinner.start()
    spinner.join(timeout=5.0)
    assert outcome, 'spin slept through the shutdown'
