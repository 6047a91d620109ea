"""When an earlier stamp is a fault and when it is a new beginning."""
import pytest

from motion_common.timebase import Arrival, StreamClock

S = 1_000_000_000


def test_a_running_stream_refuses_repeats_and_reorders_but_takes_later_stamps():
    c = StreamClock(silence=0.2)
    assert c.judge(10 * S, 0.0).arrival is Arrival.FIRST
    c.accept(10 * S, 0.0)
    v = c.judge(10 * S + S // 100, 0.01)
    assert v.arrival is Arrival.ADVANCE and v.dt == pytest.approx(0.01)
    c.accept(10 * S + S // 100, 0.01)
    assert c.judge(10 * S + S // 100, 0.02).arrival is Arrival.REFUSED      # repeated
    assert c.judge(9 * S, 0.05).arrival is Arrival.REFUSED                  # 1 s back, live
    assert c.last_ns == 10 * S + S // 100                                   # judging is free


def test_an_earlier_stamp_after_silence_starts_a_new_time_base():
    c = StreamClock(silence=0.2)
    c.accept(10 * S, 5.0)
    v = c.judge(1 * S, 5.25)                         # the bag again, 0.25 s later
    assert v.arrival is Arrival.NEW_TIME_BASE and v.previous_ns == 10 * S
    assert '1.000000 s after 10.000000 s' in v.describe(1 * S)
    assert c.judge(1 * S, 5.1).arrival is Arrival.REFUSED       # not silent long enough


def test_a_long_jump_back_starts_a_new_time_base_where_allowed():
    c = StreamClock(silence=0.2, jump=0.2)
    c.accept(10 * S, 0.0)
    assert c.judge(10 * S - S // 10, 0.01).arrival is Arrival.REFUSED       # 0.1 s back
    assert c.judge(9 * S, 0.01).arrival is Arrival.NEW_TIME_BASE            # 1 s back
    with pytest.raises(ValueError):
        StreamClock(silence=0.0)
