"""Input checks, timing, return to neutral and live parameter changes, without ROS."""
import math

import numpy as np
import pytest

from motion_common.refusal import RefusalKind
from motion_cueing.neutral_return import NeutralReturn
from motion_cueing.supervisor import CueingSupervisor, Mode

# The paper's Table 1, written out here as the independent figures the return must respect
TRANSLATIONAL_ACCEL_THRESHOLD = 0.1                 # m/s²
ANGULAR_VELOCITY_THRESHOLD = math.radians(3.0)      # rad/s
ANGULAR_ACCEL_THRESHOLD = math.radians(0.3)         # rad/s²

STEP = np.array([1.5, -1.0, 0.3, 0.0, 0.0, 0.1])
NS = 10_000_000  # 10 ms


def drive(sup, n, u=STEP, t0=0, wall0=0.0):
    cmds = []
    for k in range(n):
        cmd, reason = sup.on_input(t0 + k * NS, u, wall0 + k * 0.01)
        assert reason is None
        cmds.append(cmd)
    return cmds


@pytest.mark.parametrize('bad', [
    [np.nan, 0, 0, 0, 0, 0], [0, np.inf, 0, 0, 0, 0], [60.0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, -80.0]])
def test_invalid_input_is_refused_and_counts_as_loss(bad):
    sup = CueingSupervisor()
    drive(sup, 50)
    for k in range(50, 80):
        cmd, reason = sup.on_input(k * NS, np.array(bad, dtype=float), k * 0.01)
        assert cmd is None and reason
        sup.on_tick(k * 0.01)
    # 0.3 s of refused input > 0.2 s timeout: returning, and every command finite.
    assert sup.mode is Mode.RETURNING
    assert all(np.all(np.isfinite(c.position)) for c in [sup.on_tick(0.81)])


def test_stamps_going_backwards_are_ignored():
    sup = CueingSupervisor()
    drive(sup, 10)
    cmd, reason = sup.on_input(5 * NS, STEP, 0.11)
    assert cmd is None and reason.kind is RefusalKind.STAMP_NOT_ADVANCING
    cmd, reason = sup.on_input(10 * NS, STEP, 0.12)
    assert cmd is not None and reason is None


def test_large_stamp_steps_are_clipped_to_max_dt():
    a, b = CueingSupervisor(), CueingSupervisor()
    drive(a, 1)
    drive(b, 1)
    a.on_input(15 * NS, STEP, 0.01)                    # 150 ms step → clipped to 50 ms
    b.on_input(5 * NS, STEP, 0.01)                     # a true 50 ms step
    np.testing.assert_allclose(a.filter.state.wash, b.filter.state.wash, atol=0)


def test_timeout_returns_to_neutral_and_input_restarts_from_neutral():
    sup = CueingSupervisor()
    cmds = drive(sup, 100)
    assert np.abs(cmds[-1].position).max() > 0.01
    wall = 1.0
    assert sup.on_tick(wall + 0.1) is None            # within the 0.2 s timeout
    poses = []
    for k in range(3000):
        cmd = sup.on_tick(wall + 0.3 + k * 0.01)
        poses.append(np.concatenate([cmd.position, cmd.rpy]))
        if sup.mode is Mode.NEUTRAL:
            break
    assert sup.mode is Mode.NEUTRAL
    assert np.abs(poses[-1]).max() == 0.0
    cmd, _ = sup.on_input(200 * NS, STEP, 40.0)
    assert sup.mode is Mode.ACTIVE and np.abs(cmd.position).max() == 0.0


def test_return_from_rest_stays_below_the_perception_thresholds():
    """Table 1: 0.1 m/s², 3 °/s, 0.3 °/s² — a return that starts at rest stays below."""
    r = NeutralReturn(np.array([0.2, -0.15, 0.1, 0.1, -0.12, 0.2]), np.zeros(6))
    dt = 0.01
    poses = [r.pose.copy()]
    for _ in range(20000):
        poses.append(r.step(dt).copy())
        if r.at_neutral():
            break
    assert r.at_neutral()
    p = np.array(poses)
    vel = np.diff(p, axis=0) / dt
    acc = np.diff(vel, axis=0) / dt
    assert np.abs(acc[:, :3]).max() <= TRANSLATIONAL_ACCEL_THRESHOLD
    assert np.abs(vel[:, 3:]).max() <= ANGULAR_VELOCITY_THRESHOLD
    assert np.abs(acc[:, 3:]).max() <= ANGULAR_ACCEL_THRESHOLD
    # It goes straight back: no overshoot through neutral beyond rounding.
    assert np.all(p * np.sign(p[0]) >= -1e-6)


def _excursion(ret: NeutralReturn, dt: float = 0.01, n: int = 300) -> np.ndarray:
    """The poses (n, 6) of a return."""
    return np.array([ret.step(dt).copy() for _ in range(n)])


def test_braking_a_carried_speed_stops_within_a_known_workspace():
    """0.5 m/s outwards at x = 0: at 1 m/s² tracked at 5/s the stop is ≈ 0.145 m out
    ((v² − v₁²)/2a + v₁/r, v₁ = a/r); a workspace of |x| ≤ 5 cm (checked here, a box
    independent of the return's own prediction) must not be left, with braking at most 8
    times the limits (8 m/s²), and without the workspace the same return leaves it."""
    def box(poses):
        return np.abs(np.asarray(poses)[..., 0]) <= 0.05
    v0 = np.array([0.5, 0, 0, 0, 0, 0])
    free = _excursion(NeutralReturn(np.zeros(6), v0))
    assert 0.12 < free[:, 0].max() < 0.145
    ret = NeutralReturn(np.zeros(6), v0, feasible=box)
    kept = _excursion(ret)
    assert np.abs(kept[:, 0]).max() <= 0.05
    accel = np.diff(np.r_[[v0[0]], np.diff(kept[:, 0]) / 0.01]) / 0.01
    assert np.abs(accel).max() <= 8.0 + 1e-9
    assert 1.0 < np.abs(accel).max()      # it did brake harder than the limit


def test_braking_with_room_to_spare_is_the_plain_return():
    """Where the stop is well inside the workspace the return is the one without it."""
    p0, v0 = np.array([0.05, 0, 0, 0, 0.02, 0]), np.array([0.2, 0, 0, 0, 0.03, 0])
    plain = _excursion(NeutralReturn(p0, v0))
    ret = NeutralReturn(p0, v0, feasible=lambda poses: np.ones(len(poses), dtype=bool))
    assert np.array_equal(_excursion(ret), plain) and ret.brake_factor == 1.0


def test_a_hexapod_return_from_near_a_stroke_end_stays_within_the_strokes():
    """The truck-cab hexapod driven towards its forward reach at 0.3 m/s, then the
    input lost: every pose of the return within the strokes less the margin."""
    from hexapod_kinematics.geometry import truck_cab_hexapod
    from hexapod_kinematics.kinematics import Hexapod
    hexapod = Hexapod(truck_cab_hexapod())
    xs = np.linspace(0.0, 1.0, 1001)
    reach = xs[np.argmin(hexapod.feasible(np.outer(xs, [1, 0, 0, 0, 0, 0])))] - 1e-3
    p0, v0 = np.array([reach - 0.03, 0, 0, 0, 0, 0]), np.array([0.3, 0, 0, 0, 0, 0])
    assert not np.all(hexapod.feasible(_excursion(NeutralReturn(p0, v0))))
    assert np.all(hexapod.feasible(_excursion(NeutralReturn(p0, v0,
                                                            feasible=hexapod.feasible))))


def test_neutral_request_holds_until_resume():
    sup = CueingSupervisor()
    drive(sup, 50)
    sup.request_neutral(0.5)
    assert sup.mode is Mode.RETURNING
    k = 0
    while sup.mode is not Mode.NEUTRAL:
        sup.on_tick(0.5 + k * 0.01)
        cmd, _ = sup.on_input((60 + k) * NS, STEP, 0.5 + k * 0.01)  # input keeps coming
        assert cmd is None
        k += 1
        assert k < 5000
    cmd, _ = sup.on_input((60 + k) * NS, STEP, 0.5 + k * 0.01)
    assert cmd is None and sup.mode is Mode.NEUTRAL
    sup.resume()
    cmd, _ = sup.on_input((61 + k) * NS, STEP, 0.51 + k * 0.01)
    assert sup.mode is Mode.ACTIVE


def test_parameter_change_does_not_jump_the_pose():
    sup = CueingSupervisor()
    cmds = drive(sup, 150)
    steps = [np.abs(np.r_[b.position - a.position, b.rpy - a.rpy]).max()
             for a, b in zip(cmds[-20:], cmds[-19:])]
    new = sup.filter.params.with_values({'translation.x.onset_gain': 0.3,
                                         'translation.x.omega_washout': 4.0,
                                         'tilt.x.omega': 0.5, 'translation.x.a_max': 1.0})
    sup.set_params(new)
    after = drive(sup, 2, t0=150 * NS, wall0=1.5)
    jump = np.abs(np.r_[after[0].position - cmds[-1].position,
                        after[0].rpy - cmds[-1].rpy]).max()
    assert jump <= 3 * max(steps) + 1e-6
    assert math.isfinite(jump)


def test_jittered_stamps_keep_filter_time_with_the_stamps():
    rng = np.random.default_rng(3)
    sup = CueingSupervisor()
    stamps = np.concatenate([[0], np.cumsum(rng.integers(9_000_000, 11_000_000, 3000))])
    for k, ns in enumerate(stamps):
        cmd, reason = sup.on_input(int(ns), STEP, k * 0.01)
        assert reason is None and cmd is not None
    assert abs(sup.filter_time - stamps[-1] * 1e-9) <= 5e-6
    # A regular stream is integrated with its exact steps.
    sup = CueingSupervisor()
    for k in range(100):
        sup.on_input(k * NS, STEP, k * 0.01)
    assert sup.filter_time == pytest.approx(0.99, abs=1e-12)


def _pose(cmd):
    return np.concatenate([cmd.position, cmd.rpy])


def _cue_and_stall(sup, n=300, stall=0.4, u=STEP):
    """n samples at 100 Hz, then no input for ``stall`` s while the watchdog ticks."""
    cmds = drive(sup, n, u=u)
    wall = (n - 1) * 0.01
    k = 0
    while k * 0.01 < stall:
        k += 1
        c = sup.on_tick(wall + k * 0.01)
        if c is not None:
            cmds.append(c)
    return cmds, wall + stall, n - 1 + k


def test_input_returning_during_a_return_resumes_cueing_at_once_and_continuously():
    """A 0.4 s stall while tilted: the return starts, and the first sample that comes
    back resumes cueing from the current pose (no step), not after the whole return."""
    sway = np.array([0.0, 2.0, 0.0, 0.0, 0.0, 0.0])
    sup = CueingSupervisor()
    cmds, wall, k = _cue_and_stall(sup, u=sway)
    assert sup.mode is Mode.RETURNING
    last = _pose(cmds[-1])
    assert abs(last[3]) > math.radians(3.0)          # the cab is rolled several degrees
    cmd, note = sup.on_input((k + 1) * NS, sway, wall + 0.01)
    assert sup.mode is Mode.ACTIVE and cmd is not None and note is None
    np.testing.assert_allclose(_pose(cmd), last, atol=1e-12)   # exactly where it was
    after = [cmd] + drive(sup, 200, u=sway, t0=(k + 2) * NS, wall0=wall + 0.02)
    p = np.array([_pose(c) for c in after])
    steps = np.abs(np.diff(p, axis=0)).max(axis=1)
    typical = np.abs(np.diff(np.array([_pose(c) for c in cmds[-40:-20]]), axis=0)).max()
    assert steps.max() <= 3 * typical + 1e-6, (steps.max(), typical)
    # and cueing goes on: the roll heads back to the sustained tilt of the sway
    steady = math.asin(sup.filter.state.u_prev[1] / 9.80665)
    assert abs(p[-1, 3] - steady) < abs(last[3] - steady)


def test_a_bag_played_again_starts_a_new_time_base_and_cues_again():
    sup = CueingSupervisor()
    drive(sup, 200)                                  # the first play, stamps 0 … 1.99 s
    sup.on_tick(2.5)                                 # silence → returning
    for k in range(10):
        sup.on_tick(2.5 + 0.01 * k)
    cmd, note = sup.on_input(0, STEP, 2.7)           # the same bag again: stamp 0
    assert note is not None and note.kind is RefusalKind.NEW_TIME_BASE
    assert cmd is not None and sup.mode is Mode.ACTIVE and cmd.stamp_ns == 0
    later = drive(sup, 50, t0=NS, wall0=2.71)
    assert all(c is not None for c in later)
    assert [c.stamp_ns for c in later] == [k * NS for k in range(1, 51)]


def test_a_stamp_from_the_past_inside_a_running_stream_is_still_refused():
    sup = CueingSupervisor()
    drive(sup, 100)
    cmd, reason = sup.on_input(50 * NS, STEP, 1.0)   # 0.5 s back, no silence
    assert cmd is None and reason.kind is RefusalKind.STAMP_NOT_ADVANCING


def test_a_series_is_refused_as_a_whole_if_any_sample_would_be():
    """A forecast (T, 6) checked at once, by the rules of one sample."""
    sup = CueingSupervisor()
    series = np.zeros((4, 6))
    assert sup.check_input(series) is None
    nan, big, spin = series.copy(), series.copy(), series.copy()
    nan[2, 1] = np.nan
    big[3, 0] = 1e6
    spin[1, 5] = 1e6
    assert sup.check_input(nan).kind is RefusalKind.NOT_FINITE
    assert sup.check_input(big).kind is RefusalKind.TOO_LARGE
    assert 'angular' in sup.check_input(spin).detail
    assert sup.check_input(np.zeros((4, 5))).kind is RefusalKind.WRONG_SHAPE
