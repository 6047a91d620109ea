"""The hydraulic tier against statics, its own linearisation and the linear tier."""
import math

import numpy as np
import pytest
from scipy.signal import lsim

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.constants import G
from platform_sim.hydraulic import HydraulicParams, HydraulicPlatform
from platform_sim.runner import PlatformRunner
from platform_sim.tiers import Platform

HX = Hexapod(truck_cab_hexapod())


@pytest.mark.parametrize('pose', [np.zeros(6), np.array([0.1, -0.05, 0.03, 0.04, -0.06, 0.1])])
def test_held_pose_leg_forces_balance_gravity(pose):
    """Statics: Σ F_i u_i = m g e_z and Σ (X_i − c_g) × F_i u_i = 0, from the settled
    simulation's own leg forces (not from its equilibrium solver)."""
    p = Platform(HX, 'hydraulic')
    h = HX.extensions(pose)
    for _ in range(300):                       # 3 s held
        st = p.step(0.01, h)
    hp = p.hydraulic
    s = hp.state
    from platform_sim.hydraulic import _quat_to_matrix
    r = _quat_to_matrix(s.q)
    _, _, u, top, cg = hp.legs(s.o, r, s.v, s.w)
    f = st.force[:, None] * u
    m = HydraulicParams().mass
    np.testing.assert_allclose(f.sum(axis=0), [0, 0, m * G], rtol=0, atol=m * G * 1e-3)
    moment = np.cross(top - cg, f).sum(axis=0)
    assert np.abs(moment).max() < m * G * 1e-3 * 1.0        # N·m, lever arm ~1 m
    np.testing.assert_allclose(st.pose, pose, atol=2e-4)


def test_tilted_cab_at_rest_reads_g_sin_theta_hydraulic():
    theta = math.radians(5.0)
    pose = np.array([0, 0, 0, 0, -theta, 0])
    r = PlatformRunner(Platform(HX, 'hydraulic'), np.zeros(3))
    h = HX.extensions(pose)
    for k in range(400):
        out, _ = r.on_command(k * 10_000_000, h, k * 0.01)
    assert out.head_accel[0] == pytest.approx(G * math.sin(theta), abs=2e-3)


def linearised_heave_model(hp: HydraulicPlatform):
    """The heave of the symmetric platform, linearised by hand: per leg an effective mass
    m/(6 c²) (c = vertical share of the leg), the two chambers at their static pressures
    and volumes, the valve, PI, dynamic pressure feedback, and Coulomb friction as the
    viscous slope F_c/v_c of its tanh."""
    p = hp.p
    g = HX.geometry
    legs = HX.legs(np.zeros(6))
    c = legs[0, 2] / np.linalg.norm(legs[0])
    m = p.mass / (6 * c * c)
    a = p.area
    x0 = g.stroke[0] / 2
    va, vb = p.dead_volume + a * x0, p.dead_volume + a * (g.stroke[0] - x0)
    pa0, pb0 = hp.state.pa[0], hp.state.pb[0]
    kqa = p.flow_constant * math.sqrt(p.supply_pressure - pa0)
    kqb = p.flow_constant * math.sqrt(pb0 - p.tank_pressure)
    b = p.viscous + p.coulomb / p.coulomb_velocity
    be, ci, w, z = p.bulk_modulus, p.leakage, p.valve_omega, p.valve_zeta
    kp, ki, kpf, tau = p.kp, p.ki, p.pressure_feedback, p.pressure_feedback_tau
    # states: x, xd, pa, pb, xv, xvd, integral, lowpass(pL); input r (the command)
    A = np.zeros((8, 8))
    B = np.zeros(8)
    A[0, 1] = 1
    A[1, 1], A[1, 2], A[1, 3] = -b / m, a / m, -a / m
    A[2, 1], A[2, 2], A[2, 3], A[2, 4] = -be / va * a, -be / va * ci, be / va * ci, be / va * kqa
    A[3, 1], A[3, 2], A[3, 3], A[3, 4] = be / vb * a, be / vb * ci, -be / vb * ci, -be / vb * kqb
    A[4, 5] = 1
    # u = kp (r − x) + ki ∫ − kpf (pL − l)
    A[5, 0], A[5, 2], A[5, 3], A[5, 6], A[5, 7] = -w * w * kp, -w * w * kpf, w * w * kpf, \
        w * w * ki, w * w * kpf
    A[5, 4], A[5, 5] = -w * w, -2 * z * w
    B[5] = w * w * kp
    A[6, 0], B[6] = -1, 1
    A[7, 2], A[7, 3], A[7, 7] = 1 / tau, -1 / tau, -1 / tau
    return A, B


def test_small_actuator_step_matches_the_linearised_analytical_response():
    hp = HydraulicPlatform(HX)
    A, B = linearised_heave_model(hp)
    h0, _ = hp.extensions()
    # 50 µm: slow enough (|ẋ| < v_c) for the linearised Coulomb friction to hold
    dt, n, step = 0.001, 600, 0.00005
    x = []
    for _ in range(n):
        hp.step(dt, h0 + step)
        x.append(hp.extensions()[0].mean() - h0.mean())
    t = dt * np.arange(1, n + 1)
    c = np.zeros((1, 8))
    c[0, 0] = 1
    _, y, _ = lsim((A, B[:, None], c, np.zeros((1, 1))), np.full(n + 1, step),
                   np.r_[0, t])
    err = np.array(x) - y[1:]
    print(f'linearised vs simulated: largest {np.abs(err).max() / step:.3%} of the step')
    assert np.abs(err).max() < 0.05 * step
    assert np.sqrt(np.mean(err ** 2)) < 0.02 * step


def test_linear_tier_tracks_hydraulic_on_small_signals():
    """Identified on a heave step; checked on a different signal: a 0.7 Hz surge + pitch
    motion of ±2 cm and ±1°.  Tolerance: RMS difference of the extensions below 5 % of
    their RMS motion."""
    dt = 0.005
    t = np.arange(0, 6, dt)
    poses = np.zeros((t.size, 6))
    poses[:, 0] = 0.02 * np.sin(2 * np.pi * 0.7 * t)
    poses[:, 4] = math.radians(1.0) * np.sin(2 * np.pi * 0.7 * t + 1.0)
    cmds = HX.extensions(poses)
    out = {}
    for tier in ('linear', 'hydraulic'):
        p = Platform(HX, tier)
        out[tier] = np.array([p.step(dt, c).extension for c in cmds])
    motion = out['hydraulic'] - out['hydraulic'][0]
    diff = out['linear'] - out['hydraulic']
    rel = np.sqrt(np.mean(diff ** 2)) / np.sqrt(np.mean(motion ** 2))
    print(f'linear vs hydraulic: RMS difference {rel:.2%} of the RMS motion')
    assert rel < 0.05


def test_hydraulic_tier_stays_within_stroke_on_an_impossible_command():
    p = Platform(HX, 'hydraulic')
    for k in range(200):
        cmd = np.full(6, 5.0 if (k // 50) % 2 == 0 else -5.0)
        st = p.step(0.01, cmd)
        assert np.all(st.extension > -0.005) and np.all(st.extension < HX.geometry.stroke + 0.005)
        assert np.all(np.isfinite(st.pose))
