"""Platform tiers and the head sensor against physics and closed forms."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.constants import G
from motion_common.ros.messages import NS_PER_S
from motion_common.refusal import RefusalKind
from platform_sim.head import HeadSensor, head_signals_series
from platform_sim.runner import PlatformRunner
from platform_sim.tiers import LinearActuator, Platform, linear_batch

HX = Hexapod(truck_cab_hexapod())


@pytest.mark.parametrize('tier', ['ideal', 'linear'])
def test_tilted_cab_at_rest_reads_g_sin_theta(tier):
    theta = math.radians(6.0)
    pose = np.array([0, 0, 0, 0, -theta, 0])          # tilted back by θ (REP 103)
    h = HX.extensions(pose)
    r = PlatformRunner(Platform(HX, tier), np.zeros(3))
    for k in range(400):                               # 4 s at 100 Hz: settled
        out, _ = r.on_command(k * 10_000_000, h, k * 0.01)
    np.testing.assert_allclose(out.state.pose, pose, atol=1e-6)
    assert out.head_accel[0] == pytest.approx(G * math.sin(theta), abs=1e-6)
    assert out.head_accel[1] == pytest.approx(0.0, abs=1e-9)
    assert out.head_accel[2] == pytest.approx(G * (math.cos(theta) - 1), abs=1e-6)


def test_small_step_of_one_actuator_matches_second_order_closed_form():
    act = LinearActuator()
    p = Platform(HX, 'linear', act)
    h0 = p.state.extension.copy()
    cmd = h0.copy()
    cmd[2] += 0.001                                     # 1 mm on actuator 3
    dt = 0.002
    hs = [p.step(dt, cmd).extension[2] - h0[2] for _ in range(500)]
    t = dt * np.arange(0, 500)      # a command takes effect from its own sample on
    w, z = act.omega, act.zeta
    wd = w * math.sqrt(1 - z * z)
    closed = 0.001 * (1 - np.exp(-z * w * t) * (np.cos(wd * t) + z / math.sqrt(1 - z * z)
                                                  * np.sin(wd * t)))
    np.testing.assert_allclose(hs, closed, atol=1e-12)
    others = p.state.extension[[0, 1, 3, 4, 5]] - h0[[0, 1, 3, 4, 5]]
    assert np.abs(others).max() < 1e-12


def test_batch_linear_tier_agrees_with_per_sample_tier():
    dt = 0.01
    t = np.arange(0, 8, dt)
    pose_cmd = np.zeros((t.size, 6))
    pose_cmd[:, 0] = 0.2 * np.sin(1.3 * t)
    pose_cmd[:, 4] = 0.08 * np.sin(0.7 * t)
    pose_cmd[:, 2] = 0.05 * np.sin(2.1 * t)
    batch_pose, _ = linear_batch(HX, pose_cmd[None], dt)
    p = Platform(HX, 'linear')
    rows = [p.state.pose] + [p.step(dt, HX.extensions(q)).pose for q in pose_cmd[1:]]
    # the batch tier is linearised about neutral: its error is second order in the motion
    err = np.abs(np.array(rows) - batch_pose[0])
    lag = np.abs(batch_pose[0] - pose_cmd).max()
    assert lag > 1e-3
    assert err[:, :3].max() < 3e-4 and err[:, 3:].max() < math.radians(0.02)


def test_head_signals_of_a_known_motion():
    """Surge x = A sin(ωt) under a yaw ψ(t): the cab-frame reading is the world
    acceleration turned by −ψ: a_out_x = cos ψ · (−Aω² sin ωt); gyro z = ψ̇."""
    t = np.arange(0, 10, 0.001)
    pose = np.zeros((t.size, 6))
    pose[:, 0] = 0.1 * np.sin(2.0 * t)
    pose[:, 5] = 0.05 * np.sin(1.0 * t)
    a, w, _ = head_signals_series(t, pose, np.zeros(3))
    inner = slice(10, -10)
    psi = pose[inner, 5]
    np.testing.assert_allclose(a[inner, 0], np.cos(psi) * -0.4 * np.sin(2.0 * t[inner]),
                               atol=1e-5)
    np.testing.assert_allclose(a[inner, 1], -np.sin(psi) * -0.4 * np.sin(2.0 * t[inner]),
                               atol=1e-5)
    np.testing.assert_allclose(w[inner, 2], 0.05 * np.cos(t[inner]), atol=1e-6)


def test_the_offline_head_sensor_reads_what_the_live_one_reads_a_sample_later():
    """A jolt at 100 Hz (a 9 Hz ring, as road_bumps' wheel hop) on a pitching and
    rolling cab: the live HeadSensor's accelerometer and gyro at sample k + 1 equal the
    offline series' at k (the same three-point stencil, the same attitude: a wider
    stencil attenuated the jolt, the newest attitude turned the reading a sample early;
    either made live and offline J differ), and a sampled parabola's acceleration is
    exact."""
    t = np.arange(0.0, 1.0, 0.01)
    pose = np.zeros((t.size, 6))
    pose[:, 2] = 0.003 * np.exp(-3.0 * t) * np.sin(2 * math.pi * 9.0 * t)
    pose[:, 0] = 0.02 * np.sin(2 * math.pi * 2.0 * t)
    pose[:, 4] = 0.1 * np.sin(2 * math.pi * 1.0 * t)     # pitching: the attitude counts
    pose[:, 3] = 0.05 * np.sin(2 * math.pi * 0.7 * t)
    offset = np.array([0.3, 0.0, 0.8])
    a, w, _ = head_signals_series(t, pose, offset)
    sensor = HeadSensor(offset, 0.01)
    live = [sensor.update(q) for q in pose]
    np.testing.assert_allclose(np.array([x[0] for x in live])[2:], a[1:-1], atol=1e-9)
    np.testing.assert_allclose(np.array([x[1] for x in live])[2:], w[1:-1], atol=1e-9)
    pose[:, 2] = 0.4 * t * t
    a, _, _ = head_signals_series(t, pose * [0, 0, 1, 0, 0, 0], np.zeros(3))
    np.testing.assert_allclose(a[:, 2], 0.8, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-5.0, 5.0), min_size=6, max_size=6), st.sampled_from(['ideal', 'linear']))
def test_nothing_leaves_the_stroke(cmd, tier):
    p = Platform(HX, tier)
    r = PlatformRunner(p, np.zeros(3))
    for k in range(30):
        out, note = r.on_command(k * 10_000_000, np.array(cmd), k * 0.01)
        h = out.state.extension
        assert np.all(h >= 0.0) and np.all(h <= HX.geometry.stroke)
        assert np.all(np.isfinite(out.head_accel))


def test_command_timeout_returns_to_neutral_at_the_return_speed():
    p = Platform(HX, 'linear')
    r = PlatformRunner(p, np.zeros(3), command_timeout=0.2, return_speed=0.05)
    h = HX.extensions(np.array([0.2, 0, 0, 0, 0, 0]))
    for k in range(200):
        r.on_command(k * 10_000_000, h, k * 0.01)
    assert r.on_tick(2.05) is None                     # within the timeout
    targets = []
    for k in range(1, 800):
        r.on_tick(2.25 + k * 0.01)
        targets.append(r.target.copy())
    steps = np.abs(np.diff(np.array(targets), axis=0)).max()
    assert steps <= 0.05 * 0.01 + 1e-12
    np.testing.assert_allclose(r.platform.state.extension, r.neutral_h, atol=1e-4)
    assert r.returning


def test_commands_after_idle_steps_are_not_refused():
    """Idle steps on wall time advance the model's time; a command that arrives later
    with a stamp behind it (its stream paused, then went on) must still be taken."""
    r = PlatformRunner(Platform(HX, 'linear'), np.zeros(3), command_timeout=0.2)
    h = HX.extensions(np.zeros(6))
    for k in range(10):
        r.on_command(k * 10_000_000, h, k * 0.01)
    for k in range(1, 100):                       # 1 s of idle steps
        r.on_tick(0.3 + k * 0.01)
    out, reason = r.on_command(10 * 10_000_000, h, 1.5)   # the stream goes on
    assert out is not None and reason is None and not r.returning
    out, reason = r.on_command(10 * 10_000_000, h, 1.51)  # but a repeat is refused
    assert out is None and reason.kind is RefusalKind.STAMP_NOT_ADVANCING


@pytest.mark.parametrize('zeta', [0.3, 0.70, 1.0, 1.6])
@pytest.mark.parametrize('dt', [1e-4, 2.137e-3, 0.05])
def test_linear_actuator_closed_form_equals_the_matrix_exponential(zeta, dt):
    """Φ, Γ in closed form (under-, critically and over-damped) against scipy's expm of
    the ZOH-augmented system."""
    from scipy.linalg import expm
    act = LinearActuator(omega=38.9, zeta=zeta)
    w = act.omega
    m = np.array([[0.0, 1.0, 0.0], [-w * w, -2 * zeta * w, w * w], [0.0, 0.0, 0.0]])
    e = expm(m * dt)
    phi, gam = act.matrices(dt)
    np.testing.assert_allclose(phi, e[:2, :2], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(gam, e[:2, 2], rtol=1e-9, atol=1e-12)


def test_commands_from_a_new_time_base_are_taken_and_the_motion_stays_continuous():
    """The washout's commands go back in time only when its own time starts again (a bag
    played again); the platform then re-anchors its clock and goes on from its state."""
    hx = Hexapod(truck_cab_hexapod())
    r = PlatformRunner(Platform(hx, 'linear'), np.zeros(3))
    h0 = hx.extensions(np.zeros(6))
    for k in range(100):
        r.on_command(10 * NS_PER_S + k * 10_000_000, h0 + 0.01, k * 0.01)
    before = r.platform.state.extension.copy()
    out, note = r.on_command(NS_PER_S, h0 + 0.01, 1.0)       # 9 s back, no silence
    assert out is not None and note.kind is RefusalKind.NEW_TIME_BASE
    assert out.stamp_ns == NS_PER_S
    assert np.abs(out.state.extension - before).max() < 1e-4
    out, note = r.on_command(NS_PER_S + 10_000_000, h0 + 0.01, 1.01)
    assert out is not None and note is None
    out, note = r.on_command(NS_PER_S - 50_000_000, h0, 1.02)  # 60 ms back: a glitch
    assert out is None and note.kind is RefusalKind.STAMP_NOT_ADVANCING
