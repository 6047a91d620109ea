"""run_nodes' exit path: a teardown that never returns must not hang the process.

The real case was a Fast DDS participant deletion deadlocked in C++ with the GIL held; a
Python-level sleep stands in for it here (the watchdog is faulthandler's C thread, which
needs no GIL, so it ends both the same way)."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time

CHILD = textwrap.dedent('''
    import time
    from rclpy.node import Node
    from motion_common.ros import runner as node_runner

    node_runner.DESTROY_TIMEOUT = 0.5

    class StuckOnExit(Node):
        def destroy_node(self):
            print('teardown began', flush=True)
            time.sleep(60)

    node_runner.run_nodes(lambda: StuckOnExit('stuck_on_exit'), 'stuck',
                          body=lambda nodes: None,
                          args=['stuck', '--ros-args', '-r', '__ns:=/test_node_runner'])
''')


def test_a_teardown_that_hangs_is_cut_short_with_every_stack_printed():
    env = dict(os.environ, ROS_DOMAIN_ID=str(200 + os.getpid() % 30))
    env.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'SHM')
    t0 = time.monotonic()
    done = subprocess.run([sys.executable, '-c', CHILD], check=False, env=env,
                          capture_output=True,
                          text=True, timeout=60)
    took = time.monotonic() - t0
    assert done.returncode == 1, done.stderr
    assert 'teardown began' in done.stdout
    assert 'Timeout' in done.stderr and 'destroy_node' in done.stderr   # where it hung
    assert took < 30.0                                                  # not the 60 s sleep


def test_a_bad_topic_name_is_one_line_that_names_it():
    """rclpy's name errors put the name on a line of its own under the reason, and a caret
    under that: the one-line error keeps both."""
    from rclpy.exceptions import InvalidTopicNameException
    from rclpy.validate_topic_name import validate_topic_name
    from motion_common.ros.runner import _setup_error
    try:
        validate_topic_name('9lives')
    except InvalidTopicNameException as exc:
        line = _setup_error(exc)
    assert '\n' not in line and "'9lives'" in line and 'must not start with a number' in line
    assert _setup_error(ValueError('plain')) == 'plain'
