"""Argument splitting, the one-line error, and message conversions (duck-typed)."""
import os
import signal
import time
from types import SimpleNamespace as NS

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from motion_common.refusal import Refusal, RefusalKind
from motion_common.ros.cli import fail, offline_tool, own_args, split_ros_args
from motion_common.ros.messages import diagnostic_value, pose_of, set_pose, set_stamp, stamp_ns


def test_ros_arguments_are_split_off():
    assert split_ros_args(['--x', '1', '--ros-args', '-p', 'a:=1']) == \
        (['--x', '1'], ['--ros-args', '-p', 'a:=1'])
    assert own_args(['a', 'b']) == ['a', 'b']


def test_fail_prints_one_line_and_returns_2(capsys):
    assert fail('tool', ValueError('first line\nsecond line')) == 2
    assert capsys.readouterr().err == 'tool: error: first line\n'
    assert fail('tool', Refusal(RefusalKind.NOT_FINITE)) == 2
    assert capsys.readouterr().err == 'tool: error: NaN or infinity\n'


def test_ctrl_c_is_one_line_and_status_130_memory_an_error_line_the_rest_passes(capsys):
    @offline_tool('tool')
    def main(kept=''):
        if kept == 'error':
            raise ValueError('not a Ctrl-C')
        if kept == 'memory':
            raise MemoryError('Unable to allocate 745. GiB')
        raise KeyboardInterrupt(kept) if kept else KeyboardInterrupt
    assert main() == 130 == 128 + 2                  # 128 + SIGINT
    assert capsys.readouterr().err == 'tool: interrupted\n'
    assert main('out/run.pkl holds what was done') == 130
    assert capsys.readouterr().err == 'tool: interrupted: out/run.pkl holds what was done\n'
    try:
        main('error')
    except ValueError:
        pass
    else:
        raise AssertionError('another error must not be taken for a Ctrl-C')
    assert main.__name__ == 'main'
    @offline_tool('tool')
    def killed():
        os.kill(os.getpid(), signal.SIGTERM)         # as `kill` or `timeout` sends it
        time.sleep(5.0)
        return 0
    before = signal.getsignal(signal.SIGTERM)
    assert killed() == 143 == 128 + 15
    assert capsys.readouterr().err == 'tool: interrupted\n'
    assert signal.getsignal(signal.SIGTERM) is before  # the handler only while it runs
    assert main('memory') == 2                       # a job larger than the memory
    assert capsys.readouterr().err == ('tool: error: not enough memory for this job (Unable '
                                       'to allocate 745. GiB); ask for fewer samples or a '
                                       'shorter series\n')


def test_stamps_round_trip_in_integer_nanoseconds():
    msg = NS(header=NS(stamp=NS(sec=0, nanosec=0)))
    set_stamp(msg.header, 1_700_000_123_456_789_012)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (1_700_000_123, 456_789_012)
    assert stamp_ns(msg) == 1_700_000_123_456_789_012


def test_pose_round_trip():
    msg = NS(pose=NS(position=NS(x=0, y=0, z=0), orientation=NS(x=0, y=0, z=0, w=1)))
    set_pose(msg, [0.1, -0.2, 0.05], [0.1, -0.05, 0.3])
    np.testing.assert_allclose(pose_of(msg), [0.1, -0.2, 0.05, 0.1, -0.05, 0.3], atol=1e-14)


def test_diagnostic_value_finds_the_named_status_and_key_only():
    arr = DiagnosticArray(status=[
        DiagnosticStatus(name='other: solver', values=[KeyValue(key='fallbacks', value='9')]),
        DiagnosticStatus(name='mpc_cueing: solver',
                         values=[KeyValue(key='solves', value='7'),
                                 KeyValue(key='fallbacks', value='2')])])
    assert diagnostic_value(arr, 'mpc_cueing: solver', 'fallbacks') == '2'
    assert diagnostic_value(arr, 'mpc_cueing: solver', 'forecasts') is None
    assert diagnostic_value(arr, 'washout: solver', 'fallbacks') is None
