"""vehicle_input's core against samples no sensor sends (sensor_checks.py): refused before
any state, so that the stream after them is the stream without them; a jump in the
vehicle's state not sent, its rates starting again; never a NaN, an infinity or a rate
the cueing refuses on /vehicle/accel."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motion_common.constants import ABSURD_ACCELERATION, ABSURD_ANGULAR_ACCELERATION, G
from motion_common.refusal import RefusalKind
from motion_cueing.sensor_checks import is_unit_quaternion
from motion_cueing.vehicle_input_node import VehicleInput

DT_NS = 10_000_000
HEAD = np.array([1.0, 0.0, 1.5])     # m from the sensor to the driver's head


def _odometry() -> VehicleInput:
    return VehicleInput('odometry', HEAD)


def _feed(core: VehicleInput, v: np.ndarray, w: np.ndarray, skip: set[int] = frozenset(),
          stamps: np.ndarray | None = None) -> list:
    """Each sample through convert (those in ``skip`` not at all): [(u or None, why)]."""
    stamps = np.arange(len(v)) * DT_NS + 10**18 if stamps is None else stamps
    return [core.convert(int(stamps[k]), k * 0.01, v[k], w[k], None) if k not in skip
            else (None, None) for k in range(len(v))]


def _braking(n: int = 400, noise: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(v (n, 3) m/s, ω (n, 3) rad/s): 20 m/s braking at 2 m/s², straight; white noise of
    ``noise`` m/s on v_x and v_y."""
    rng = np.random.default_rng(11)
    v = np.zeros((n, 3))
    v[:, 0] = 20.0 - 2.0 * np.arange(n) * 0.01
    v[:, :2] += rng.normal(0.0, noise, (n, 2))
    return v, np.zeros((n, 3))


def test_a_sample_no_sensor_sends_is_refused_and_the_stream_goes_on_as_without_it():
    """A velocity of 1e300 m/s, 200 m/s, an ω of 1e6 rad/s, 40 rad/s: each refused as too
    large, and every sample after it exactly as if it had never come.  On a clean braking
    at 2 m/s² that is -2 m/s² itself (the next difference spans two samples); with 1 cm/s
    of noise, the tracked stream without the sample, to the bit.  Before the check, the
    1e300 sample made the sent surge 1e301 m/s² and left 1e261 m/s² 3 s later."""
    for noise in (0.0, 0.01):
        v, w = _braking(noise=noise)
        bad_v, bad_w = v.copy(), w.copy()
        bad_v[200, 0], bad_v[260, 1] = 1e300, -200.0
        bad_w[320, 2], bad_w[340, 0] = 1e6, 40.0
        got = _feed(_odometry(), bad_v, bad_w)
        want = _feed(_odometry(), v, w, skip={200, 260, 320, 340})
        for k in (200, 260, 320, 340):
            assert got[k][0] is None and got[k][1].kind is RefusalKind.TOO_LARGE
        for k in range(400):
            if k not in (200, 260, 320, 340):
                assert np.array_equal(got[k][0], want[k][0]), k
        if noise == 0.0:
            assert got[201][0][0] == pytest.approx(-2.0, abs=1e-9)


def test_an_imu_orientation_of_zeros_is_refused_and_one_near_unit_normalised():
    """An Imu that gives no orientation but leaves orientation_covariance[0] at 0 sends
    (0, 0, 0, 0): refused, naming the covariance (it gave NaN on /vehicle/accel).  A level
    orientation of norm 1.05 (a float32 quaternion's rounding, far more) is normalised: a
    level sensor's 9.81 m/s² up is then no acceleration."""
    core = VehicleInput('imu', np.zeros(3))
    f = np.array([0.0, 0.0, G])
    u, why = core.convert(10**18, 0.0, f, np.zeros(3), np.zeros(4))
    assert u is None and why.kind is RefusalKind.NOT_UNIT_QUATERNION
    assert 'orientation_covariance[0] to -1' in str(why)
    u, why = core.convert(10**18 + DT_NS, 0.01, f, np.zeros(3), np.array([0, 0, 0, 1.05]))
    assert why is None and np.allclose(u, 0.0, atol=1e-12)
    assert is_unit_quaternion(np.array([0.6, 0.0, 0.0, 0.8]))
    assert not is_unit_quaternion(np.array([1e300, 0.0, 0.0, 1e300]))
    assert not is_unit_quaternion(np.array([0.0, 0.0, 0.0, math.nan]))
    u, why = core.convert(10**18 + 2 * DT_NS, 0.02, np.array([0.0, 0.0, 200.0]),
                          np.zeros(3), None)
    assert u is None and why.kind is RefusalKind.TOO_LARGE and 'specific force' in str(why)


def test_a_jump_in_the_vehicle_s_state_is_not_sent_and_the_rates_start_again():
    """The truck placed at rest from 20 m/s without a new time base (a scenario
    restarted): the jump's sample is not sent (its -2000 m/s² the cueing refuses), and the
    clean velocity after it gives exactly 0.  With 1 cm/s of noise on the velocity, no
    sample beyond ABSURD_ACCELERATION is sent and from 0.2 s after the jump the surge stays within
    1 m/s² (before: 8 samples beyond 50 m/s², the largest 406, as the tracker carried
    the jump; after the restart its first 0.11 s are differenced, as at any start)."""
    for noise in (0.0, 0.01):
        rng = np.random.default_rng(5)
        v, w = np.zeros((800, 3)), np.zeros((800, 3))
        v[:400, 0] = 20.0                 # cruising, then at rest
        v[:, :2] += rng.normal(0.0, noise, (800, 2))
        got = _feed(_odometry(), v, w)
        assert got[400][0] is None and 'jump' in str(got[400][1])
        sent = np.array([u[0] for u, _ in got[401:] if u is not None])
        assert sent.size == 399
        assert np.all(np.abs(sent) <= ABSURD_ACCELERATION)
        if noise == 0.0:
            assert np.all(sent == 0.0)
        else:
            assert np.all(np.abs(sent[19:]) < 1.0)


def test_samples_a_nanosecond_apart_are_a_jump_not_a_rate():
    """Two samples 1 ns apart (a bridge publishing one twice, restamped): the second is not
    sent (its difference would be 1e7 times the rate), and the stream goes on from it."""
    v, w = _braking(50)
    stamps = np.arange(50) * DT_NS + 10**18
    stamps[25:] -= DT_NS - 1          # sample 25 comes 1 ns after sample 24
    got = _feed(_odometry(), v, w, stamps=stamps)
    assert got[25][0] is None and got[25][1].kind is RefusalKind.TOO_LARGE
    assert got[27][0][0] == pytest.approx(-2.0, abs=1e-9)


def test_a_zero_odometry_orientation_leaves_the_road_out_of_the_forecast():
    """An Odometry's orientation is used only to place the truck on the road: a zero one
    gives the stop forecast alone (y NaN: nothing known), not a NaN heading's forecast."""
    core = VehicleInput('odometry', np.zeros(3), stop_reach=2.1, road=True)
    s = np.arange(0.0, 200.0, 1.0)
    assert core.set_road(np.column_stack([s, np.zeros_like(s)]), 'odom') is None
    u, v, w = np.r_[-3.0, np.zeros(5)], np.array([6.0, 0.0, 0.0]), np.zeros(3)
    tau, fu = core.forecast(u, v, w, np.array([10.0, 0.0, 0.0]), np.zeros(4), 'odom')
    stop_tau, stop = core.stop_forecast(u, v, w)
    assert np.array_equal(tau, stop_tau) and np.all(np.isnan(fu[:, 1]))
    assert np.array_equal(fu[:, 0], stop[:, 0])


_GLITCH = st.sampled_from([1e300, -1e300, 1e20, 1e6, 200.0, -151.0, 36.0, 0.0])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 399), st.integers(0, 5), _GLITCH), max_size=12),
       st.lists(st.sampled_from([1, 0, -DT_NS, 30 * 10**9, 3 * DT_NS]), min_size=400,
                max_size=400),
       st.sampled_from([0.0, 0.01]), st.sampled_from(['odometry', 'imu']))
def test_whatever_a_sensor_sends_nothing_sent_is_absurd(glitches, steps, noise, source):
    """Any stream of glitches (values absurd, merely large, or zero), stamps repeated,
    going back, jumping ahead: every sample sent is finite and within what the cueing
    takes (ABSURD_ACCELERATION, ABSURD_ANGULAR_ACCELERATION)."""
    v, w = _braking(noise=noise)
    if source == 'imu':
        v = np.tile([0.3, -0.2, G], (400, 1))
    for k, axis, value in glitches:
        (v if axis < 3 else w)[k, axis % 3] = value
    stamps = 10**18 + np.cumsum([DT_NS if s == 3 * DT_NS else s for s in steps])
    stamps[::3] += DT_NS                  # most steps advance
    core = VehicleInput(source, HEAD)
    for k in range(400):
        u, _ = core.convert(int(stamps[k]), k * 0.01, v[k], w[k], None)
        if u is not None:
            assert np.all(np.isfinite(u))
            assert np.max(np.abs(u[:3])) <= ABSURD_ACCELERATION
            assert np.max(np.abs(u[3:])) <= ABSURD_ANGULAR_ACCELERATION
