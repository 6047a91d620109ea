"""Model predictive cueing: its prediction model against step-by-step integration, its
constraints against the exact kinematics, its cue against the vehicle's, and its safety."""
import dataclasses
import math

import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.constants import G
from motion_cueing.mpc import MpcCueing, run_mpc
from motion_cueing.mpc_qp import RY, CueingQP, Integrators
from motion_cueing.qp_solvers import ClarabelSolver, DaqpSolver, OsqpSolver
from motion_cueing.mpc_params import MpcParams, horizon_grid, validate
from motion_cueing.supervisor import CueingSupervisor, Mode

HX = Hexapod(truck_cab_hexapod())


def test_the_horizon_grid_starts_with_the_control_period_and_fills_the_horizon():
    h = horizon_grid(2.0, 12, 0.05)
    assert h[0] == pytest.approx(0.05) and h.sum() == pytest.approx(2.0)
    assert np.all(np.diff(h) > 0)
    np.testing.assert_allclose(horizon_grid(1.0, 10, 0.1), 0.1)   # uniform when it fits


def test_condensed_integrators_equal_step_by_step_integration():
    """p, v at each interval end and v at mid-interval, for random piecewise-constant
    accelerations, against integrating each interval exactly by hand."""
    h = horizon_grid(2.0, 12, 0.05)
    g = Integrators(h)
    a = np.random.default_rng(1).normal(size=h.size)
    p0, v0 = 0.3, -0.2
    p, v, ends, vels, mids = p0, v0, [], [], []
    for hk, ak in zip(h, a):
        mids.append(v + ak * hk / 2)
        p, v = p + v * hk + ak * hk * hk / 2, v + ak * hk
        ends.append(p)
        vels.append(v)
    np.testing.assert_allclose(g.sp @ a + p0 + v0 * g.t_end, ends, atol=1e-12)
    np.testing.assert_allclose(g.sv @ a + v0, vels, atol=1e-12)
    np.testing.assert_allclose(g.svm @ a + v0, mids, atol=1e-12)


def test_the_hessian_is_positive_definite():
    prob = CueingQP(MpcParams.defaults())
    assert np.linalg.eigvalsh(prob.hessian).min() > 0


def _vehicle(kind: str, seconds: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(int(seconds * 100) + 1) * 0.01
    u = np.zeros((t.size, 6))
    if kind == 'step':
        u[t >= 1.0, 0] = 1.0
    else:    # aggressive: a 0.5 Hz sway of 5 m/s² and surge steps of ±5 m/s²
        u[:, 1] = 5.0 * np.sin(2 * np.pi * 0.5 * t)
        u[:, 0] = 5.0 * np.sign(np.sin(2 * np.pi * 0.2 * t))
    return t, u


def test_a_surge_step_is_cued_at_once_in_its_direction_and_sustained_by_tilt():
    t, u = _vehicle('step')
    out = run_mpc(MpcParams.defaults(), t, u, HX)
    felt = out.accel[:, 0] + G * np.sin(-out.rpy[:, 1])        # small yaw: sf_x
    onset = np.flatnonzero(felt > 0.3)[0] * 0.01
    assert 1.0 <= onset <= 1.15                                # within 0.15 s of the step
    assert np.all(felt[t < 1.0] == 0.0) and felt.min() > -0.1  # never the wrong way
    assert felt[-100:].mean() > 0.5                            # sustained, by tilt
    rate = np.abs(np.diff(out.tilt[:, 1])) / 0.01             # the plan's (the command
    assert rate.max() <= math.radians(3.0) + 1e-9              # leads it: the actuators)


def test_every_commanded_pose_is_within_the_workspace_under_aggressive_input():
    t, u = _vehicle('aggressive')
    out = run_mpc(MpcParams.defaults(), t, u, HX)
    pose = np.concatenate([out.position, out.rpy], axis=-1)
    assert np.all(HX.feasible(pose)), 'the plan left the workspace'
    assert np.abs(out.tilt).max() <= math.radians(20.0) + 1e-9
    assert np.abs(out.velocity).max() <= 0.8 + 1e-6


def _planned(values: dict, t: np.ndarray, u: np.ndarray, of) -> tuple[np.ndarray, MpcCueing]:
    """``of(state)`` after each sample of a run with the defaults changed by ``values``,
    and the cueing (for its counters)."""
    mpc = MpcCueing(MpcParams.defaults().with_values(values), HX)
    out = []
    for k in range(t.size):
        mpc.step(0.0 if k == 0 else float(t[k] - t[k - 1]), u[k])
        out.append(of(mpc.state))
    return np.array(out), mpc


def test_the_plan_yaws_no_faster_than_the_threshold_where_the_vehicle_does_not_yaw():
    """The aggressive surge and sway has no yaw: the plan's yaw rate stays within
    limit.yaw_rate_error (3 °/s) of the vehicle's 0, with no fallback; with the bound at
    30 °/s the plan yaws faster than 3 °/s to make room (4.8 °/s measured)."""
    t, u = _vehicle('aggressive')
    peaks = {}
    for limit in (3.0, 30.0):
        rates, mpc = _planned({'limit.yaw_rate_error': math.radians(limit)}, t, u,
                              lambda s: s.yaw_rate)
        peaks[limit] = float(np.abs(rates).max())
        assert mpc.fallbacks == 0
    assert peaks[3.0] <= math.radians(3.0) + 1e-9
    assert peaks[30.0] > math.radians(3.5)


def test_the_relaxed_yaw_band_takes_in_a_still_platform_and_changes_nothing_else():
    """The yaw-rate rows sit where CueingQP.yaw_row0 says (their matrix rows are the yaw
    rate's, their bounds _yaw_rate_bounds'); relaxed() stretches only those bounds, each
    to take in both the hard band and a platform that stops yawing."""
    from motion_cueing.mpc_qp import YAW
    mpc = MpcCueing(workspace=HX)
    for k in range(120):       # a turn begun: the vehicle's yaw rate estimate at ~0.2 rad/s
        mpc.step(0.0 if k == 0 else 0.01, [0.0, 1.0, 0.0, 0.0, 0.0, 0.3 if k < 80 else 0.0])
    prob, s = mpc._problem, mpc.state
    ref = mpc._reference()
    assert prob.ns > 0 and abs(ref[0, 5]) > math.radians(5.0)
    a, upper, lower = prob.constraints(s, HX, mpc._pose(), ref)
    rows = slice(prob.yaw_row0, prob.yaw_row0 + prob.n)
    first = prob.yaw_row0 - prob.nx          # the bounds of the unknowns come first
    np.testing.assert_array_equal(a[first:first + prob.n, :prob.nv],
                                  prob._rows({YAW: prob.grid.sv}))
    lo, hi = prob._yaw_rate_bounds(s, ref)
    np.testing.assert_array_equal(lower[rows], lo)
    np.testing.assert_array_equal(upper[rows], hi)
    up2, lo2 = prob.relaxed(s, ref, upper, lower)
    outside = np.ones(upper.size, bool)
    outside[rows] = False
    np.testing.assert_array_equal(up2[outside], upper[outside])
    np.testing.assert_array_equal(lo2[outside], lower[outside])
    assert np.all(lo2[rows] <= lo) and np.all(up2[rows] >= hi)
    still = -s.yaw_rate                       # the change that stops the yaw
    assert np.all(lo2[rows] <= still) and np.all(still <= up2[rows])
    assert not np.all((lo <= still) & (still <= hi))    # the hard band did not


def test_a_felt_tilt_rate_bound_keeps_the_canals_below_it_at_reversals():
    """A 0.4 Hz sway of 2.5 m/s²: the plan's roll rate reverses at its 3 °/s limit, and the
    roll canal (Reid & Nahon, run apart by vestibular_monitor's lsim on the plan's rates)
    perceives up to 3.24 °/s, the aftereffect; with tilt.felt_rate_limit 3 °/s it stays
    within 3.05 °/s (the bound holds at the intervals' midpoints), no fallback."""
    from vestibular_monitor.perception import perceive_series
    t = np.arange(2001) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 1] = 2.5 * np.sin(2 * np.pi * 0.4 * t) * (t > 1.0)
    felt = {}
    for limit in (0.0, 3.0):
        rates, mpc = _planned({'tilt.felt_rate_limit': math.radians(limit)}, t, u,
                              lambda s: s.held[4])           # φ's rate, the roll
        alpha = np.gradient(rates, t)
        _, w = perceive_series(t, np.zeros((t.size, 3)), np.column_stack([alpha] * 3))
        felt[limit] = math.degrees(np.abs(w[:, 0]).max())
        assert mpc.fallbacks == 0 and np.abs(rates).max() <= math.radians(3.0) + 1e-9
    assert felt[0.0] > 3.15 and felt[3.0] <= 3.05


def test_switching_the_felt_and_yaw_rate_bounds_live_moves_the_pose_without_a_jump():
    """On a 0.4 Hz sway with the vehicle's yaw, tilt.felt_rate_limit switched on (3 °/s) and
    limit.yaw_rate_error widened (30 °/s) on the running filter, then back: the state is
    kept, so no pose step is larger than the motion's own before the switch plus 1 mm
    (0.001 rad)."""
    t = np.arange(0.0, 16.0, 0.01)
    u = np.zeros((t.size, 6))
    u[:, 1] = 2.5 * np.sin(2 * np.pi * 0.4 * t) * (t > 1.0)
    u[:, 5] = np.gradient(u[:, 1] / 15.0, t)          # ψ̈ of ψ̇ = a_y / v at 15 m/s
    m = MpcCueing(MpcParams.defaults(), HX)
    switches = {600: {'tilt.felt_rate_limit': math.radians(3.0),
                      'limit.yaw_rate_error': math.radians(30.0)},
                1100: {'tilt.felt_rate_limit': 0.0,
                       'limit.yaw_rate_error': math.radians(3.0)}}
    poses = []
    for k in range(t.size):
        if k in switches:
            m.set_params(m.params.with_values(switches[k]))
        out = m.step(0.01 if k else 0.0, u[k])
        poses.append(np.r_[out.position, out.rpy])
    steps = np.abs(np.diff(np.array(poses), axis=0)).max(axis=1)
    before = steps[300:598].max()
    for k in switches:
        assert steps[k - 2:k + 60].max() < before + 1e-3
    assert m.fallbacks == 0


def test_loading_a_preset_or_another_horizon_live_moves_the_pose_without_a_jump():
    """What a tuned file or a preset does to a running node (set_params; the horizon, the
    weights, the prediction all change at once): on a surge and sway of 0.25 and 0.4 Hz,
    each switched in at 7 s and back to the defaults at 12 s; the state is kept, so no
    pose step is larger than the motion's own before the switch plus 1 mm (0.001 rad)."""
    from pathlib import Path
    from motion_cueing.mpc_params import load_mpc_params_file
    config = Path(__file__).resolve().parents[1] / 'config'
    t = np.arange(0.0, 16.0, 0.01)
    u = np.zeros((t.size, 6))
    u[:, 0] = 1.5 * np.sin(2 * np.pi * 0.25 * t) * (t > 1.0)
    u[:, 1] = 2.0 * np.sin(2 * np.pi * 0.4 * t) * (t > 1.0)
    others = [load_mpc_params_file(str(config / 'mpc_sustained.yaml')),
              load_mpc_params_file(str(config / 'mpc_preview.yaml')),   # no forecast sent
              MpcParams.defaults().with_values({'horizon': 3.5}),
              MpcParams.defaults().with_values({'horizon': 1.0})]
    for other in others:
        m = MpcCueing(MpcParams.defaults(), HX)
        poses = []
        for k in range(t.size):
            if k in (700, 1200):
                m.set_params(other if k == 700 else MpcParams.defaults())
            out = m.step(0.01 if k else 0.0, u[k])
            poses.append(np.r_[out.position, out.rpy])
        steps = np.abs(np.diff(np.array(poses), axis=0)).max(axis=1)
        before = steps[300:698].max()
        for k in (700, 1200):
            assert steps[k - 2:k + 60].max() < before + 1e-3, (other.horizon, k)
        assert m.fallbacks == 0


def test_the_specific_force_rate_term_is_the_error_s_change_where_the_forecast_knows():
    """The rows of weight.specific_force_rate, for random inputs, tilt and reference,
    against the sf error integrated by hand per interval (a + g·θ at mid-interval − ref):
    each row the error's change from the interval before, weighted w/Δt over the
    mid-interval gap, for the intervals whose midpoint lies within prediction_preview
    (0.4 s) and none beyond or at the first; with no preview the term is not built."""
    from motion_cueing.mpc_qp import RX, RY, MpcState
    w = 2.0
    p = MpcParams.defaults().with_values({'prediction_preview': 0.4,
                                          'weight.specific_force_rate': w})
    prob = CueingQP(p)
    n, h = prob.n, prob.grid.h
    rng = np.random.default_rng(3)
    x = 0.3 * rng.normal(size=prob.nv)
    s = MpcState.neutral()
    s.tilt = np.array([0.02, -0.01])
    ref = rng.normal(size=(n, 6))
    rows = (prob.m @ x + prob.offsets(s, ref))[-2 * n:]
    weights = prob.w[-2 * n:]
    t_mid = np.cumsum(h) - h / 2
    for i, (c, r) in enumerate(((0, RX), (1, RY))):
        a, rate = x[c * n:(c + 1) * n], x[r * n:(r + 1) * n]
        theta, err = s.tilt[c], []
        for k in range(n):
            err.append(a[k] + G * (theta + rate[k] * h[k] / 2) - ref[k, c])
            theta += rate[k] * h[k]
        known = [k for k in range(1, n) if t_mid[k] <= 0.4]
        assert known == [1, 2, 3, 4]                   # the 0.4 s preview on this grid
        for k in range(n):
            got_w = weights[i * n + k]
            if k in known:
                assert got_w == pytest.approx(w / (t_mid[k] - t_mid[k - 1]))
                assert rows[i * n + k] == pytest.approx(err[k] - err[k - 1], abs=1e-12)
            else:
                assert got_w == 0.0
    plain = CueingQP(p.with_values({'prediction_preview': 0.0}))
    assert plain.m.shape[0] == CueingQP(MpcParams.defaults()).m.shape[0]


def test_the_jerk_of_an_axis_a_forecast_gives_weighs_weight_jerk_forecast():
    """The jerk rows, for random inputs, against Σ w/h_k (a_k − a_{k−1})² summed by hand
    (a_{−1} the held input, 0 here): w is weight.jerk_forecast on the axes the forecast
    gives (x here) and weight.jerk elsewhere, and weight.jerk everywhere without a
    forecast; with weight.jerk_forecast 0 (the default) the forecast changes nothing."""
    from motion_cueing.mpc_qp import MpcState
    p = MpcParams.defaults().with_values({'weight.jerk_forecast.x': 0.7,
                                          'weight.jerk_forecast.z': 0.4})
    rng = np.random.default_rng(5)
    s = MpcState.neutral()
    for known, want in (((True, False, False), (0.7, p.w_jerk[1], p.w_jerk[2])),
                        ((False, False, False), tuple(p.w_jerk))):
        prob = CueingQP(p, known=known)
        n, h = prob.n, prob.grid.h
        x = rng.normal(size=prob.nv)
        r = prob.m @ x + prob.offsets(s, np.zeros((n, 6)))
        for c in range(3):
            a = x[c * n:(c + 1) * n]
            by_hand = float(np.sum(want[c] / h * np.diff(a, prepend=0.0) ** 2))
            # the jerk rows of axis c: the last of its four blocks (position, velocity,
            # effort, jerk) after the six of sf x, y, z, the tilt rates and the yaw rate
            start = (6 + 4 * c + 3) * n
            rows = slice(start, start + n)
            assert float(np.sum(prob.w[rows] * r[rows] ** 2)) == pytest.approx(by_hand,
                                                                                rel=1e-12)
    plain = CueingQP(MpcParams.defaults(), known=(True, True, True))
    np.testing.assert_array_equal(plain.hessian, CueingQP(MpcParams.defaults()).hessian)


def test_a_plan_with_no_forecast_ignores_weight_jerk_forecast():
    """The standstill preset fed "nothing known" at every sample (NaN on every axis)
    plans as the same preset without weight.jerk_forecast, to 1e-12; fed the braking's
    stop it plans otherwise (the weight acts only where the forecast gives the axis)."""
    from pathlib import Path

    from motion_cueing.mpc_params import load_mpc_params_file
    from motion_cueing.standstill import speed_series, standstill_forecasts
    preset = Path(__file__).resolve().parents[1] / 'config' / 'mpc_standstill.yaml'
    base = load_mpc_params_file(str(preset))
    assert base.w_jerk_forecast[0] > 0.0
    plain = base.with_values({'weight.jerk_forecast.x': 0.0})
    t = np.arange(901) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 0] = np.interp(t, [0.0, 1.0, 1.3, 5.9, 6.1, 9.0], [0, 0, -3.0, -3.0, 0, 0])
    nothing = lambda k: (np.array([t[k], t[k] + 2.1]), np.full((2, 6), np.nan))  # noqa: E731
    stop = standstill_forecasts(t, u, speed_series(t, u[:, 0], 14.25), 2.1)

    def poses(params, fed):
        out = run_mpc(params, t, u, HX, forecasts=fed)
        return np.concatenate([out.position, out.rpy], axis=1)
    np.testing.assert_allclose(poses(base, nothing), poses(plain, nothing), atol=1e-12)
    assert np.abs(poses(base, stop) - poses(plain, stop)).max() > 1e-3


def test_with_the_specific_force_rate_term_a_cue_out_of_reach_falls_with_the_vehicle():
    """The vehicle's surge ramps to 3.5 m/s² in 4 s and back to −1 in 4 s; the preview
    preset (a 0.4 s forecast, the tilt within 6°) holds about 1 m/s².  Without the term
    the cue stays at that level until the vehicle's comes down near it (falling 0.1 m/s²
    below its top more than 1.5 s after the vehicle's peak at 5 s); with the term (0.3)
    within 0.5 s of the peak."""
    from pathlib import Path

    from motion_cueing.mpc import run_mpc
    from motion_cueing.mpc_params import load_mpc_params_file
    t = np.arange(1301) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 0] = np.interp(t, [0.0, 1.0, 5.0, 9.0, 13.0], [0.0, 0.0, 3.5, -1.0, -1.0])
    preset = Path(__file__).resolve().parents[1] / 'config' / 'mpc_preview.yaml'
    base = load_mpc_params_file(str(preset))
    peak = int(np.argmax(t >= 5.0))
    falls = {}
    for w in (0.0, 0.3):
        out = run_mpc(base.with_values({'weight.specific_force_rate': w}), t, u, HX)
        sf = out.accel[:, 0] + G * np.sin(-out.rpy[:, 1])      # small yaw: sf_x
        top = sf[peak - 50:peak + 1].max()
        assert 0.9 < top < 1.2                                  # what the tilt holds
        falls[w] = float(t[peak + int(np.argmax(sf[peak:] < top - 0.1))]) - 5.0
    assert falls[0.0] > 1.5 and falls[0.3] <= 0.5


def test_without_its_forecast_the_rate_term_is_left_out_of_the_plan():
    """The preview preset (rate weight 0.02) fed no forecast plans exactly as the same
    preset without the weight (the term would track the live prediction's guessed shape),
    and counts the misses; fed the series as its forecast, its plan differs."""
    from pathlib import Path

    from motion_cueing.mpc_params import load_mpc_params_file
    preset = Path(__file__).resolve().parents[1] / 'config' / 'mpc_preview.yaml'
    with_rate = load_mpc_params_file(str(preset))
    assert with_rate.w_force_rate > 0.0
    without = with_rate.with_values({'weight.specific_force_rate': 0.0})
    t = np.arange(801) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 0] = np.interp(t, [0.0, 1.0, 4.0, 7.0], [0.0, 0.0, 3.0, -1.0])

    def poses(params, forecast):
        m = MpcCueing(params, HX)
        if forecast:
            m.use_forecast(t, u, recorded=True)
        out = [m.step(0.0 if k == 0 else 0.01, u[k]) for k in range(t.size)]
        return np.array([np.r_[o.position, o.rpy] for o in out]), m.forecast_misses
    blind, misses = poses(with_rate, False)
    np.testing.assert_allclose(blind, poses(without, False)[0], atol=1e-12)
    assert misses > 100
    fed, none = poses(with_rate, True)
    assert none == 0 and np.abs(fed - poses(without, True)[0]).max() > 1e-3


@pytest.mark.parametrize('other', [OsqpSolver, ClarabelSolver])
def test_daqp_and_the_sparse_solvers_find_the_same_plan(other):
    """The same QP (an aggressive moment: constraints active) solved by the dense active-set
    solver and by the operator-splitting and the interior-point ones: the same optimum."""
    t, u = _vehicle('aggressive', 3.0)
    mpc = MpcCueing(workspace=HX, solver='daqp')
    for k in range(t.size):
        mpc.step(0.0 if k == 0 else 0.01, u[k])
    prob, s = mpc._problem, mpc.state
    ref = mpc._reference()
    f = prob.gain @ prob.offsets(s, ref) + prob.linear
    a, upper, lower = prob.constraints(s, HX, mpc._pose(), ref)
    x_d = mpc._solver.solve(f, a, upper, lower)
    x_o = other(prob).solve(f, a, upper, lower)
    assert x_d is not None and x_o is not None

    def cost(x):
        return 0.5 * x @ prob.hessian @ x + f @ x
    assert cost(x_d) == pytest.approx(cost(x_o), rel=1e-4)
    # translation and tilt applied now agree; yaw's cost is nearly flat where the
    # workspace is active, so only the total cost must agree for it
    first = slice(None, 5 * prob.n, prob.n)
    np.testing.assert_allclose(x_o[first], x_d[first], atol=2e-3 * np.abs(x_d).max())
    nb = prob.nx
    assert np.all(x_d <= upper[:nb] + 1e-9) and np.all(a @ x_d <= upper[nb:] + 1e-6)


def _qp_at(mpc: MpcCueing) -> tuple[CueingQP, np.ndarray, tuple]:
    prob, s = mpc._problem, mpc.state
    ref = mpc._reference()
    f = prob.gain @ prob.offsets(s, ref) + prob.linear
    return prob, f, prob.constraints(s, HX, mpc._pose(), ref)


def _daqp_direct(prob: CueingQP, f: np.ndarray, a: np.ndarray, upper: np.ndarray,
                 lower: np.ndarray) -> np.ndarray:
    """DAQP given the QP itself (its own Cholesky and A R⁻¹), no workspace kept."""
    import daqp
    x, _, flag, _ = daqp.solve(prob.hessian, f, a, upper, lower)
    assert flag > 0
    return np.asarray(x)


@pytest.mark.parametrize('false_cue', [0.0, 3.0])
def test_the_least_distance_form_gives_daqp_s_own_plan(false_cue):
    """DaqpSolver forms the least-distance problem itself (M = [R⁻¹; A R⁻¹], the
    workspace's rows only when just they change): along an aggressive run (constraints
    active), with and without the false-cue slacks, every plan equals DAQP's given the QP
    as it is, and the rows kept are not reused once another row changes."""
    t, u = _vehicle('aggressive', 3.0)
    p = dataclasses.replace(MpcParams.defaults(), w_false=false_cue)
    mpc = MpcCueing(p, workspace=HX, solver='daqp')
    checked = 0
    for k in range(t.size):
        mpc.step(0.0 if k == 0 else 0.01, u[k])
        if k % 25 == 24:
            prob, f, (a, upper, lower) = _qp_at(mpc)
            x = mpc._solver.solve(f, a, upper, lower)
            direct = _daqp_direct(prob, f, a, upper, lower)
            np.testing.assert_allclose(x, direct, atol=1e-8 * max(1.0, np.abs(direct).max()))
            checked += 1
    assert checked == 12
    # a row outside the workspace's made to bind: the first input 0.1 below the plan's
    other, up2, lo2 = a.copy(), upper.copy(), lower.copy()
    other[0] = 0.0
    other[0, 0] = 1.0
    row = upper.size - a.shape[0]
    up2[row], lo2[row] = direct[0] - 0.1, -1e30
    bound = mpc._solver.solve(f, other, up2, lo2)
    np.testing.assert_allclose(bound, _daqp_direct(prob, f, other, up2, lo2), atol=1e-8)
    assert bound[0] == pytest.approx(direct[0] - 0.1, abs=1e-9)


@pytest.mark.parametrize('false_cue', [0.0, 3.0])
def test_the_workspace_rows_alone_give_the_plan_of_the_whole_a(false_cue):
    """solve_workspace, given of A only the workspace's rows (the rest the problem's own),
    gives to the bit the plan solve gives on the whole A along an aggressive run (two
    solvers fed the same sequence, so their warm starts agree); and after a solve on
    another A (a fixed row changed), it does not keep that A's row."""
    t, u = _vehicle('aggressive', 3.0)
    p = dataclasses.replace(MpcParams.defaults(), w_false=false_cue)
    mpc = MpcCueing(p, workspace=HX, solver='daqp')
    fast, whole = DaqpSolver(mpc._problem), DaqpSolver(mpc._problem)
    checked = 0
    for k in range(t.size):
        mpc.step(0.0 if k == 0 else 0.01, u[k])
        if k % 25 == 24:
            prob, f, (a, upper, lower) = _qp_at(mpc)
            a_ws, up_ws, lo_ws = prob.constraints(mpc.state, HX, mpc._pose(), mpc._reference(),
                                                  workspace_only=True)
            assert a_ws.shape == (prob.workspace_rows.stop - prob.workspace_rows.start,
                                  prob.nv)
            np.testing.assert_array_equal(prob.full_rows(a_ws), a)
            np.testing.assert_array_equal(up_ws, upper)
            np.testing.assert_array_equal(lo_ws, lower)
            assert np.array_equal(fast.solve_workspace(f, a_ws, upper, lower),
                                  whole.solve(f, a, upper, lower))
            checked += 1
    assert checked == 12
    other = a.copy()
    other[0] = 0.0
    other[0, 0] = 1.0
    up2 = upper.copy()
    up2[upper.size - a.shape[0]] = 0.0
    assert np.array_equal(fast.solve(f, other, up2, lower), whole.solve(f, other, up2, lower))
    again = fast.solve_workspace(f, a_ws, upper, lower)
    assert np.array_equal(again, whole.solve(f, a, upper, lower))
    np.testing.assert_allclose(again, _daqp_direct(prob, f, a, upper, lower), atol=1e-8)


def test_a_hessian_that_cannot_be_factored_fails_each_solve_and_raises_nothing():
    """The least-distance form factors H itself: where it cannot (not positive definite),
    every solve fails as DAQP's own setup would, and the caller falls back."""
    mpc = MpcCueing(workspace=HX)
    for k in range(20):
        mpc.step(0.0 if k == 0 else 0.01, np.array([1.0, 0.5, 0.0, 0.0, 0.0, 0.0]))
    prob, f, (a, upper, lower) = _qp_at(mpc)
    bad = CueingQP(prob.params)                 # the same problem, before it is factored
    bad.hessian = np.zeros_like(prob.hessian)
    assert DaqpSolver(bad).solve(f, a, upper, lower) is None
    assert DaqpSolver(prob).solve(f, a, upper, lower) is not None


def test_bounds_that_contradict_each_other_are_a_failed_solve_not_the_last_plan():
    """DAQP refuses an update whose bounds contradict each other (a row's lower above its
    upper), keeps the last problem and would solve that again, its old plan flagged
    optimal; set up cold on such bounds, it has no model and its solve raises.  Both are
    failures (None), and the solver plans again once the bounds are sound."""
    mpc = MpcCueing(workspace=HX)
    for k in range(20):
        mpc.step(0.0 if k == 0 else 0.01, np.array([1.0, 0.5, 0.0, 0.0, 0.0, 0.0]))
    prob, f, (a, upper, lower) = _qp_at(mpc)
    crossed = upper.copy()
    crossed[prob.nx + 5] = lower[prob.nx + 5] - 1.0       # a general row, lower > upper
    warm = DaqpSolver(prob)
    good = warm.solve(f, a, upper, lower)
    assert good is not None
    assert warm.solve(f, a, crossed, lower) is None        # not the last plan again
    np.testing.assert_allclose(warm.solve(f, a, upper, lower), good, atol=1e-9)
    assert DaqpSolver(prob).solve(f, a, crossed, lower) is None   # cold: raises nothing


@pytest.mark.parametrize('failure', ['raises', 'crossed bounds'])
def test_a_solver_error_or_crossed_bounds_is_a_counted_fallback(failure):
    """The plan's solve guarded whatever the solver: a solver that raises (OSQP on bounds
    that contradict each other) and bounds with a row's lower above its upper never reach
    the solver's plan into the platform's command: each is a fallback, counted."""
    mpc = MpcCueing(workspace=HX)
    for k in range(50):
        mpc.step(0.0 if k == 0 else 0.01, [1.0, 0.5, 0, 0, 0, 0])
    called = []
    if failure == 'raises':
        def solve(*args):
            called.append(1)
            raise RuntimeError('solver error')
    else:
        prob = mpc._problem
        build = prob.constraints

        def crossed(*args, **kwargs):
            a_ws, upper, lower = build(*args, **kwargs)
            upper = upper.copy()
            upper[0] = lower[0] - 1.0
            return a_ws, upper, lower
        prob.constraints = crossed

        def solve(*args):
            called.append(1)
            return np.zeros(prob.nx)        # what a solver that ignored them might give
    mpc._solver.solve_workspace = solve
    before = mpc.fallbacks
    for k in range(50):
        out = mpc.step(0.01, [1.0, 0.5, 0, 0, 0, 0])
        assert np.all(np.isfinite(out.position)) and np.all(np.isfinite(out.rpy))
    assert mpc.fallbacks - before == 10                        # every 50 ms, counted
    assert bool(called) == (failure == 'raises')               # crossed: not even asked


def test_a_failed_solve_never_reaches_the_platform():
    mpc = MpcCueing(workspace=HX)
    for k in range(50):
        mpc.step(0.0 if k == 0 else 0.01, [1.0, 0.5, 0, 0, 0, 0])
    mpc._solver.solve_workspace = lambda *a: None              # the solver fails from now
    before = mpc.fallbacks
    for k in range(50):
        out = mpc.step(0.01, [1.0, 0.5, 0, 0, 0, 0])
        assert np.all(np.isfinite(out.position)) and np.all(np.isfinite(out.rpy))
    assert mpc.fallbacks - before == 10                        # every 50 ms, counted


def test_a_solver_that_keeps_failing_leaves_the_platform_at_neutral_within_its_limits():
    """After the previous plan's intervals are used up, the neutral return's law takes the
    platform home from a moving, tilted state: every pose inside the exact workspace, the
    tilt rate within the 3 °/s threshold, at neutral (1 mm, 1 mrad) within 15 s.  (The
    last interval's input repeated instead ran away: 209 m after 50 s.)  The pose as
    planned (lag_compensation 0): led past the actuators' lag, a step of the tilt rate is
    commanded as a one-step impulse on top, by design (_output)."""
    t = np.arange(0, 1001) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 0] = -2.0 * np.sin(0.6 * t)
    u[:, 1] = 1.5 * np.sin(1.1 * t)
    mpc = MpcCueing(MpcParams.defaults().with_values({'actuator.lag_compensation': 0.0}),
                    HX)
    for k in range(501):                                       # 5 s of cueing
        out = mpc.step(0.0 if k == 0 else 0.01, u[k])
    assert np.abs(out.position).max() > 0.05 and np.abs(out.rpy).max() > 0.02
    mpc._solver.solve_workspace = lambda *a: None              # fails from now on
    poses = []
    for k in range(1500):
        out = mpc.step(0.01, u[k % t.size])
        poses.append(np.r_[out.position, out.rpy])
    poses = np.array(poses)
    assert np.all(np.isfinite(poses)) and np.all(HX.feasible(poses))
    tilt_rate = np.abs(np.diff(poses[:, 3:5], axis=0)).max() / 0.01
    assert tilt_rate <= math.radians(3.0) + 1e-9
    np.testing.assert_allclose(poses[-1, :3], 0.0, atol=1e-3)
    np.testing.assert_allclose(poses[-1, 3:], 0.0, atol=1e-3)


def test_resume_goes_on_from_the_pose_given():
    mpc = MpcCueing(workspace=HX)
    pose = np.array([0.1, -0.05, 0.0, 0.05, -0.03, 0.02])
    out = mpc.resume_from(pose, np.zeros(6), [0.5, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(np.r_[out.position, out.rpy], pose, atol=1e-15)


def test_the_supervisor_drives_the_mpc_returns_and_resumes():
    sup = CueingSupervisor(cueing=MpcCueing(workspace=HX))
    ns = 10_000_000
    for k in range(300):
        cmd, reason = sup.on_input(k * ns, np.array([0, 1.5, 0, 0, 0, 0.0]), k * 0.01)
        assert reason is None
    for k in range(1, 60):
        sup.on_tick(2.99 + k * 0.01)
    assert sup.mode is Mode.RETURNING
    last = np.r_[sup._last_pose]
    cmd, _ = sup.on_input(400 * ns, np.array([0, 1.5, 0, 0, 0, 0.0]), 3.6)
    assert sup.mode is Mode.ACTIVE
    np.testing.assert_allclose(np.r_[cmd.position, cmd.rpy], last, atol=1e-12)


def test_mpc_parameters_are_validated_as_the_washout_s():
    with pytest.raises(ValueError, match='did you mean weight.position.x'):
        validate({'weight.postion.x': 1.0})
    with pytest.raises(ValueError, match='outside'):
        validate({'horizon': 100.0})
    with pytest.raises(ValueError, match='max_dt must not exceed input_timeout'):
        validate({'max_dt': 0.5, 'input_timeout': 0.1})
    p, s = validate({'horizon': 3, 'reference': 'hold', 'use_sim_time': False})
    assert p.horizon == 3.0 and p.reference == 'hold' and s['input_timeout'] == 0.2


def test_a_level_held_long_is_sustained_by_tilt_with_persistence():
    """A surge step held 20 s: with prediction_persistence the plan comes to expect the
    level to last, tilts to what sustains it, θ → asin(a_scaled/g) (the steady state of
    tilt coordination), and gives the translation back; without it the decaying
    prediction keeps a smaller tilt."""
    t, u = _vehicle('step', seconds=25.0)
    scaled = 4.0 * np.tanh(1.0 / 4.0)                          # eq. 3, a_max 4 m/s²
    steady = {}
    for k in (0.0, 1.0):
        p = MpcParams.defaults().with_values({'prediction_persistence': k})
        out = run_mpc(p, t, u, HX)
        steady[k] = (-out.rpy[-1, 1], out.position[-1, 0])
    assert steady[1.0][0] == pytest.approx(math.asin(scaled / G), rel=0.05)
    assert abs(steady[1.0][1]) < 0.05                          # the translation given back
    assert steady[0.0][0] < 0.7 * steady[1.0][0]


def test_persistence_per_axis_acts_on_its_own_axis_only():
    """A sway step held 20 s: persistence on x alone plans it as none does, on y alone as
    on every axis (x has no input, so its level is 0 however long it is held), to
    rounding; and persistence changes the sway's plan."""
    t, u = _vehicle('step', seconds=25.0)
    u[:, 1], u[:, 0] = u[:, 0], 0.0
    plans = {k: run_mpc(MpcParams.defaults().with_values(v), t, u, HX).rpy[:, 0]
             for k, v in {'x': {'prediction_persistence.x': 1.0},
                          'y': {'prediction_persistence.y': 1.0},
                          'both': {'prediction_persistence': 1.0}, 'none': {}}.items()}
    np.testing.assert_allclose(plans['x'], plans['none'], atol=1e-9)
    np.testing.assert_allclose(plans['y'], plans['both'], atol=1e-9)
    assert np.abs(plans['both'] - plans['none']).max() > 0.2 * np.abs(plans['none']).max()


@pytest.mark.parametrize('level', [1.0, -1.0])
def test_a_level_held_while_speeding_up_is_expected_to_last_less_long(level):
    """prediction_persistence_speeding_up k: a held surge level fades over the horizon as
    exp(−τ/(decay + k·persistence·(held − hold_after))) while it is positive, and with k = 1
    while it is negative (a braking), as the closed form says; the sway's is untouched."""
    base = {'prediction_persistence': 1.0, 'prediction_trend': 0.0}
    u = np.array([level, 0.5, 0.0, 0.0, 0.0, 0.0])
    refs = {}
    for k in (1.0, 0.4):
        p = MpcParams.defaults().with_values({**base, 'prediction_persistence_speeding_up': k})
        mpc = MpcCueing(p, HX)
        for i in range(301):                      # held 3 s
            mpc.step(0.0 if i == 0 else 0.01, u)
        t_mid = mpc._problem.grid.t_mid[:, None] + p.lead[[0, 1, 2, 0, 1, 1]][None, :]
        now = np.array([mpc._u[0], mpc._u[1], mpc._u[2], 0.0, 0.0, 0.0])
        refs[k] = mpc._live_reference(t_mid, now)
        held = mpc.state.held_for
        share = np.array([k if level > 0.0 else 1.0, 1.0, 1.0])
        tau = p.decay + share * p.persistence * np.maximum(held - p.hold_after, 0.0)
        np.testing.assert_allclose(refs[k][:, :3], np.exp(-t_mid[:, :3] / tau) * now[:3],
                                   rtol=1e-12)
    assert held[0] > 2.0
    np.testing.assert_allclose(refs[0.4][:, 1], refs[1.0][:, 1], rtol=1e-12)
    if level > 0.0:
        assert refs[0.4][-1, 0] < 0.9 * refs[1.0][-1, 0]
    else:
        np.testing.assert_allclose(refs[0.4], refs[1.0], rtol=1e-12)


def test_a_level_counts_as_held_only_while_the_input_stays_near_it():
    mpc = MpcCueing(MpcParams.defaults().with_values({'prediction_persistence': 1.0}), HX)
    for k in range(200):
        mpc.step(0.0 if k == 0 else 0.01, np.r_[2.0 + 0.02 * np.sin(k / 10), np.zeros(5)])
    assert mpc.state.held_for[0] == pytest.approx(1.99, abs=0.02)
    mpc.step(0.01, np.r_[2.5, np.zeros(5)])                    # beyond 0.05 + 5 %: a new level
    assert mpc.state.held_for[0] == 0.0


def test_the_sustained_preset_loads_and_sustains_a_held_level():
    from pathlib import Path
    from motion_cueing.mpc_params import load_mpc_params_file
    path = Path(__file__).resolve().parents[1] / 'config' / 'mpc_sustained.yaml'
    p = load_mpc_params_file(str(path))
    assert np.all(p.persistence == 0.41) and p.lead[0] == 0.17
    assert p.tilt_max_angle == pytest.approx(np.radians([6.4, 6.1]), rel=0.01)
    t, u = _vehicle('step', seconds=20.0)
    out = run_mpc(p, t, u, HX)
    felt = out.accel[:, 0] + G * np.sin(-out.rpy[:, 1])
    assert felt[-100:].mean() > 0.85 * 4.0 * np.tanh(0.25)       # most of the scaled 1 m/s²


def test_each_axis_is_predicted_its_own_lead_later_with_its_own_decay():
    """reference:=decay of held inputs: sf_i(τ) = a_i·e^(−(τ + lead_i)/τ_d,i) at the
    intervals' midpoints τ, θ_x's rate with x's lead and decay, φ's and ψ's with y's."""
    lead = {'x': 0.3, 'y': 0.05, 'z': 0.15}
    decay = {'x': 0.8, 'y': 0.4, 'z': 1.3}
    p = MpcParams.defaults().with_values({'reference': 'decay', 'heave.split_frequency': 0.0,
                                          **{f'prediction_lead.{a}': v
                                             for a, v in lead.items()},
                                          **{f'prediction_decay.{a}': v
                                             for a, v in decay.items()}})
    m = MpcCueing(p, HX)
    u = np.array([1.0, -0.8, 0.5, 0.02, -0.03, 0.04])    # m/s², rad/s²: roll, pitch, yaw
    for k in range(300):               # 3 s: the angular velocity's filter has settled
        m.step(0.01 if k else 0.0, u)
    tau = m._problem.grid.t_mid[:, None]
    scaled = p.a_max * np.tanh(u[:3] / p.a_max)
    at = np.array([lead['x'], lead['y'], lead['z'], lead['x'], lead['y'], lead['y']])
    w = m.state.omega                                     # the vehicle's, as integrated
    now = np.r_[scaled, -w[1], w[0], w[2]]               # θ_x = −pitch, φ = roll
    want = now * np.exp(-(tau + at) / np.array([decay[a] for a in 'xyzxyy']))
    np.testing.assert_allclose(m._reference(), want, rtol=1e-9, atol=1e-12)


def test_the_tilt_limit_is_kept_per_axis():
    """A held 2 m/s² forward and sideways wants asin(2/g) ≈ 11.8° of pitch and roll; with
    pitch within 4° and roll within 8° each tilt ends at its own limit."""
    p = MpcParams.defaults().with_values({
        'tilt.x.max_angle': math.radians(4.0), 'tilt.y.max_angle': math.radians(8.0),
        'prediction_persistence': 2.0})
    t = np.arange(0.0, 15.0, 0.01)
    u = np.zeros((t.size, 6))
    u[:, :2] = 2.0 * (t[:, None] > 0.5)
    out = run_mpc(p, t, u, HX)
    roll, pitch = np.abs(out.tilt[:, 0]), np.abs(out.tilt[:, 1])     # the plan's
    assert pitch.max() <= math.radians(4.0) + 1e-6 and roll.max() <= math.radians(8.0) + 1e-6
    assert pitch[-200:].min() > math.radians(3.9) and roll[-200:].min() > math.radians(7.9)


def test_a_faster_return_rate_lets_a_sustained_tilt_go_sooner_and_builds_it_as_before():
    """A 2 m/s² level held 8 s, then gone: the pitch builds within tilt.rate_limit (3°/s)
    either way; with tilt.return_rate_limit 6°/s it comes back at up to 6°/s (and no faster),
    so it is back within 0.5° of level sooner than at 3°/s."""
    t = np.arange(0.0, 16.0, 0.01)
    u = np.zeros((t.size, 6))
    u[(t > 0.5) & (t < 8.5), 0] = 2.0
    slow = MpcParams.defaults().with_values({'prediction_persistence': 1.0,
                                             'tilt.x.max_angle': 0.1})
    fast = slow.with_values({'tilt.return_rate_limit': math.radians(6.0)})
    back = {}
    for name, p in (('slow', slow), ('fast', fast)):
        pitch = run_mpc(p, t, u, HX).tilt[:, 1]
        rate = np.abs(np.diff(pitch)) / 0.01
        before, after = t[1:] < 8.5, t[1:] >= 8.5
        assert rate[before].max() <= math.radians(3.0) + 1e-6
        assert rate[after].max() <= math.radians(6.0 if name == 'fast' else 3.0) + 1e-6
        assert np.abs(pitch[t < 8.5]).max() > math.radians(5.0)         # it did tilt
        back[name] = t[(t > 8.5) & (np.abs(pitch) > math.radians(0.5))].max()
        if name == 'fast':
            assert rate[after].max() > math.radians(4.5)
    assert back['fast'] < back['slow'] - 0.3


def test_a_file_of_before_the_per_axis_split_loads_as_every_axis(tmp_path):
    from motion_cueing.mpc_params import load_mpc_params_file
    p = MpcParams.defaults().with_values({'prediction_lead': 0.2, 'tilt.max_angle': 0.1,
                                          'prediction_lead.y': 0.05})
    np.testing.assert_array_equal(p.lead, [0.2, 0.05, 0.2])     # an axis's own name wins
    np.testing.assert_array_equal(p.tilt_max_angle, [0.1, 0.1])
    assert p.with_values({'prediction_lead': 0.1}).get('prediction_lead.y') == 0.1
    old = tmp_path / 'tuned.yaml'             # as tune --algorithm mpc wrote it before
    old.write_text('mpc_cueing:\n  ros__parameters:\n    prediction_lead: 0.11\n'
                   '    tilt:\n      max_angle: 0.12\n')
    q = load_mpc_params_file(str(old))
    np.testing.assert_array_equal(q.lead, [0.11, 0.11, 0.11])
    np.testing.assert_array_equal(q.tilt_max_angle, [0.12, 0.12])
    with pytest.raises(ValueError, match='prediction_lead = 0.9'):   # the name written
        MpcParams.defaults().with_values({'prediction_lead': 0.9})


# -- a forecast of the vehicle's acceleration (prediction_preview) -------------------------
def _ramp_forecast(m: MpcCueing, slope: float = 0.5) -> None:
    """A forecast a_x(t) = slope·t (m/s², small enough that tanh scaling barely bends it)."""
    t = np.arange(0.0, 3.0, 0.01)
    u = np.zeros((t.size, 6))
    u[:, 0] = slope * t
    m.use_forecast(t, u, recorded=True)


def test_the_reference_is_the_forecast_as_far_as_the_preview_then_its_trend_fading():
    """The horizon's sf-x reference against the closed form of the documented prediction:
    the forecast f(now + min(τ, P)); beyond P,
    (f(now + P) + ḟ·τ_t(1 − e^(−(τ−P)/τ_t)))·e^(−(τ−P)/τ_d), each value tanh-scaled (eq. 3) where it is read from the forecast."""
    p = MpcParams.defaults().with_values({'prediction_preview': 0.3,
                                          'prediction_lead.x': 0.2})
    m = MpcCueing(p, HX)
    _ramp_forecast(m)
    for k in range(51):                       # the first step sets the start: now = 0.5 s
        u = np.zeros(6)
        u[0] = 0.5 * 0.01 * k                 # the present as forecast: no deviation
        m.step(0.01 if k else 0.0, u)
    assert m.now == pytest.approx(0.5)
    want = _ramp_reference(p, m._problem.grid.t_mid + 0.2)       # x's own lead
    np.testing.assert_allclose(m._reference()[:, 0], want, rtol=1e-9, atol=1e-12)
    assert m.forecast_misses == 0


def _ramp_reference(p: MpcParams, tau: np.ndarray, deviation: float = 0.0) -> np.ndarray:
    """The closed form of the sf-x reference on _ramp_forecast at now = 0.5 s (preview
    0.3 s), with the present ``deviation`` (scaled) m/s² from the forecast carried as
    deviation·e^(−τ/τ_d) inside the fading beyond P."""
    a_max = p.a_max[0]
    scaled = lambda a: a_max * np.tanh(a / a_max)      # noqa: E731
    beyond = np.maximum(tau - 0.3, 0.0)
    slope = (scaled(0.5 * 0.8) - scaled(0.5 * 0.7)) / 0.1
    carried = p.trend[0] * (1 - np.exp(-beyond / p.trend[0]))
    return (scaled(0.5 * (0.5 + np.minimum(tau, 0.3))) + carried * slope
            + deviation * np.exp(-tau / p.decay[0])) * np.exp(-beyond / p.decay[0])


@pytest.mark.parametrize('share', [1.0, 0.5, 0.0])
def test_the_present_s_deviation_from_the_forecast_is_carried_on_fading(share):
    """The same forecast while the input holds 0 (the vehicle does not do what the
    forecast says: a road's curve forecast, the driver's lane change in it): the
    deviation now, 0 − f(0.5 s) scaled, is added share-fold, fading with
    prediction_decay, to the forecast's reference; share 0 is the forecast alone."""
    p = MpcParams.defaults().with_values({'prediction_preview': 0.3,
                                          'prediction_lead.x': 0.2,
                                          'prediction_forecast_deviation': share})
    m = MpcCueing(p, HX)
    _ramp_forecast(m)
    for k in range(51):
        m.step(0.01 if k else 0.0, np.zeros(6))
    a_max = p.a_max[0]
    deviation = -a_max * np.tanh(0.25 / a_max)
    want = _ramp_reference(p, m._problem.grid.t_mid + 0.2, share * deviation)
    np.testing.assert_allclose(m._reference()[:, 0], want, rtol=1e-9, atol=1e-12)


def test_with_the_heave_feedthrough_the_forecast_does_not_plan_the_heave():
    """A forecast of a 3 m/s² heave leaves the plan's heave reference as the live
    prediction of the low band (the feedthrough takes the rest); with the split off the
    forecast's heave is planned as x and y are."""
    t = np.arange(0.0, 2.0, 0.01)
    f = np.zeros((t.size, 6))
    f[:, 0], f[:, 2] = 1.0, 3.0
    refs = {}
    for split in (1.0, 0.0):
        p = MpcParams.defaults().with_values({'prediction_preview': 0.4,
                                              'heave.split_frequency': split,
                                              'prediction_forecast_deviation': 0.0})
        m, live = MpcCueing(p, HX), MpcCueing(p.with_values({'prediction_preview': 0.0}), HX)
        m.use_forecast(t, f, recorded=True)
        for k in range(10):
            m.step(0.01 if k else 0.0, np.zeros(6)), live.step(0.01 if k else 0.0, np.zeros(6))
        refs[split] = (m._reference(), live._reference())
    ref, live_ref = refs[1.0]
    np.testing.assert_allclose(ref[:, 2], live_ref[:, 2], atol=1e-12)
    ax_max, az_max = MpcParams.defaults().a_max[[0, 2]]
    assert ref[0, 0] == pytest.approx(ax_max * np.tanh(1.0 / ax_max))   # x: the forecast
    assert refs[0.0][0][0, 2] == pytest.approx(az_max * np.tanh(3.0 / az_max))


def test_without_a_forecast_reaching_past_now_the_live_prediction_is_used_and_counted():
    p = MpcParams.defaults().with_values({'prediction_preview': 0.3})
    m, live = MpcCueing(p, HX), MpcCueing(MpcParams.defaults(), HX)
    u = np.zeros(6)
    u[0] = 1.0
    t = np.array([0.0, 0.08])         # ends before the present
    m.use_forecast(t, np.zeros((2, 6)))
    for k in range(30):
        m.step(0.01 if k else 0.0, u), live.step(0.01 if k else 0.0, u)
    np.testing.assert_allclose(m._reference(), live._reference(), atol=1e-12)
    assert m.forecast_misses == live.solves - 2 >= 4   # the plans at 0 and 0.05 s had it,
    # the plans since had not
    with pytest.raises(ValueError):
        m.use_forecast(np.array([0.0, 0.0]), np.zeros((2, 6)))      # not increasing
    with pytest.raises(ValueError):
        m.use_forecast(np.array([0.0, 0.1]), np.array([[0.0] * 6, [np.nan] + [0.0] * 5]))


def _held_then(level: float, after: float, t_change: float, lookahead: float
               ) -> tuple[MpcCueing, float, float]:
    """An MPC fed a lateral ``level`` m/s² for 2.5 s, its forecast that level until
    ``t_change`` s, ``after`` then; (the MPC, its last plan's roll at the horizon's end
    (rad), that end's time (s)).  The plan's roll there: the roll when it was made plus
    its tilt rates integrated over the intervals."""
    p = MpcParams.defaults().with_values({'prediction_preview': 2.0,
                                          'tilt.lookahead': lookahead})
    m = MpcCueing(p, HX)
    t = np.arange(0.0, 12.0, 0.01)
    f = np.zeros((t.size, 6))
    f[:, 1] = np.where(t < t_change, level, after)
    m.use_forecast(t, f, recorded=True)
    u = np.zeros(6)
    u[1] = level
    for k in range(251):
        m.step(0.01 if k else 0.0, u)
    n, h = m._problem.n, m._problem.grid.h
    made = m.state.tilt[1] - m.state.held[RY] * m._since_plan     # the roll rate held since
    end = made + float(m._plan[RY * n:(RY + 1) * n] @ h)
    return m, end, m.now - m._since_plan + float(h.sum())


def test_the_tilt_lookahead_keeps_the_roll_able_to_meet_a_reversal_beyond_the_horizon():
    """A curve's 1 m/s² the road shows reversing to −2 m/s² at 8 s, 3.5 s beyond the 2 s
    horizon's end: with tilt.lookahead 4 s the plan's roll there is within what the tilt
    rate limit takes to the reversal's tilt by then (closed form: φ_T ≤ φ_rev + r·(8 −
    T), φ_rev = a_max·tanh(−2/a_max)/g, on the look-ahead's 0.1 s grid); without it the
    plan holds the curve's roll, above that bound."""
    p = MpcParams.defaults()
    phi_rev = max(p.a_max[1] * math.tanh(-2.0 / p.a_max[1]) / G, -p.tilt_max_angle[1])
    _, free, _ = _held_then(1.0, -2.0, 8.0, 0.0)
    m, bounded, end = _held_then(1.0, -2.0, 8.0, 4.0)
    bound = phi_rev + p.tilt_rate_limit * (8.0 - end + 0.1)
    assert bounded <= bound + 1e-6
    assert free > bound + 0.02 and bounded < free
    assert m.fallbacks == 0


def test_the_tilt_lookahead_leaves_a_level_on_the_same_side_or_level_to_the_plan():
    """The curve's lateral ending (to 0) or growing (to 1.5 m/s²) beyond the horizon:
    nothing asks the roll the other way, so the plans are those without a look-ahead;
    and on a straight road (the platform level) a curve of −2 m/s² 0.5 s beyond the
    horizon asks no tilt before the plan sees it."""
    for level, after, at in ((1.0, 0.0, 6.0), (1.0, 1.5, 6.0), (0.0, -2.0, 5.0)):
        a, _, _ = _held_then(level, after, at, 4.0)
        b, _, _ = _held_then(level, after, at, 0.0)
        np.testing.assert_array_equal(a._plan, b._plan)


def test_the_forecast_span_covers_the_horizon_and_the_tilt_lookahead():
    p = MpcParams.defaults().with_values({'prediction_preview': 2.0, 'horizon': 2.0})
    assert p.forecast_span == 2.0
    assert p.with_values({'tilt.lookahead': 1.0}).forecast_span == pytest.approx(3.0)
    assert p.with_values({'prediction_preview': 0.0, 'tilt.lookahead': 1.0}
                         ).forecast_span == 0.0
    with pytest.raises(ValueError):
        p.with_values({'tilt.lookahead': -1.0})


def test_a_forecast_nan_on_every_axis_says_nothing_is_known_ahead():
    """standstill.py's sender between brakings: the plans from its start on are the live
    prediction's, counted as declined (not as misses) while it is fresh, and a real
    forecast after it is used again."""
    from motion_cueing.mpc import FORECAST_MAX_AGE
    p = MpcParams.defaults().with_values({'prediction_preview': 0.3})
    m, live = MpcCueing(p, HX), MpcCueing(MpcParams.defaults(), HX)
    u = np.zeros(6)
    u[0] = -1.0
    ahead = np.array([0.0, 0.4])
    m.use_forecast(ahead, np.full((2, 6), -2.0))          # a braking's forecast ...
    m.use_forecast(ahead + 0.2, np.full((2, 6), np.nan))  # ... then nothing from 0.2 s on
    for k in range(21):
        m.step(0.01 if k else 0.0, u), live.step(0.01 if k else 0.0, u)
        if k == 10:
            assert m._forecast_reach() == pytest.approx(0.3)   # kept until the decline
    np.testing.assert_allclose(m._reference(), live._reference(), atol=1e-12)
    assert (m.forecast_declined, m.forecast_misses) == (1, 0)   # the plan at 0.2 s
    for k in range(int(FORECAST_MAX_AGE / 0.01) + 6):            # the sender went quiet
        m.step(0.01, u)
    assert m.forecast_misses >= 1
    m.use_forecast(m.now + ahead, np.full((2, 6), -2.0))
    assert m._forecast_reach() == pytest.approx(0.3)


def test_a_forecast_older_than_its_max_age_is_not_used():
    """A vehicle model that sent one long forecast and stopped: used while fresh, then
    the plans go on with the live prediction, counted."""
    from motion_cueing.mpc import FORECAST_MAX_AGE
    p = MpcParams.defaults().with_values({'prediction_preview': 0.3})
    m = MpcCueing(p, HX)
    t = np.arange(0.0, 5.0, 0.01)
    m.use_forecast(t, np.zeros((t.size, 6)))
    for k in range(101):                                    # 1 s, a plan every 50 ms
        m.step(0.01 if k else 0.0, np.zeros(6))
    stale_plans = sum(1 for j in range(0, 101, 5) if j * 0.01 > FORECAST_MAX_AGE + 1e-9)
    assert m.forecast_misses == stale_plans == 10


def test_a_forecast_that_overtakes_the_samples_before_its_own_changes_nothing():
    """Live, each sample comes with the vehicle's next 0.5 s (as ``play --forecast`` sends
    it); a loaded node can handle the forecasts of samples k+1 and k+2 before sample k.
    The plans must equal those made with the recorded series standing for the forecasts
    (run_mpc), as when every forecast arrives just before its sample: the newer forecast
    takes over from its own start, the older keeps the way up to it."""
    t = np.arange(0, 301) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 0] = np.where(t > 0.6, -2.0 * np.sin(2.0 * (t - 0.6)) ** 2, 0.0)
    u[:, 1] = 0.8 * np.sin(1.7 * t)
    p = MpcParams.defaults().with_values({'prediction_preview': 0.4})
    want = run_mpc(p, t, u, HX)
    m = MpcCueing(p, HX)
    ahead = 50                                  # the forecast: 0.5 s at the bag's samples

    def forecast(k: int) -> None:               # on the filter's time base (start at 0)
        m.use_forecast(t[k:k + ahead + 1], u[k:k + ahead + 1])

    got, sent = [], -1
    for k in range(t.size):
        early = 3 if k % 7 == 3 else 1          # now and then two forecasts overtake
        while sent < min(k + early - 1, t.size - 2):
            sent += 1
            forecast(sent)
        got.append(m.step(0.0 if k == 0 else float(t[k] - t[k - 1]), u[k]).position)
    np.testing.assert_allclose(np.array(got), want.position, atol=1e-9)
    assert m.forecast_misses == 1       # the plan at the series' last sample: none ahead


def test_a_preview_moves_the_platform_no_earlier_than_the_forecast_knows():
    """Causality: with a preview P the plan may move before the vehicle does (it makes
    room for the onset: a spurious cue, README), but not before the forecast shows the
    onset (now + P ≥ 4 s, at the next plan), and the braking is cued in its direction."""
    t = np.arange(0, 801) * 0.01
    u = np.zeros((t.size, 6))
    u[t >= 4.0, 0] = -2.0                                      # a braking step at 4 s
    for preview in (0.2, 0.4):
        p = MpcParams.defaults().with_values({'prediction_preview': preview})
        out = run_mpc(p, t, u, HX)
        sf = out.accel[:, 0] + G * np.sin(-out.rpy[:, 1])
        moving = np.flatnonzero(np.abs(out.accel[:, 0]) > 1e-9)[0]
        assert 4.0 - preview - p.control_period <= t[moving] < 4.0
        assert np.all(sf[(t > 4.1) & (t < 5.0)] < -0.5)


# -- false cues: soft one-sided rows (weight.false_cue) -----------------------------------
def _tilted_against(w_false: float, vehicle: float = -1.0, margin: float = 0.0,
                    spurious: float = 1.0, forecast: float = 0.0
                    ) -> tuple[MpcCueing, np.ndarray, np.ndarray]:
    """A platform tilted to give +0.6 m/s² forward when the vehicle brakes at −1 m/s²:
    the tilt can come back only at 3 °/s, so the plan must choose between translation,
    an error, and a cue the wrong way.  ``forecast`` s > 0: the vehicle's acceleration
    forecast to hold that long.  Returns (mpc, the plan, its sf x per interval)."""
    p = MpcParams.defaults().with_values({'weight.false_cue': w_false,
                                          'false_cue.margin': margin,
                                          'false_cue.spurious_share': spurious,
                                          'prediction_preview': forecast})
    mpc = MpcCueing(p, HX)
    u = np.zeros(6)
    u[0] = vehicle
    mpc.step(0.0, u)
    if forecast > 0.0:
        mpc.use_forecast(np.linspace(0.0, forecast, 201), np.tile(u, (201, 1)))
    mpc.state.tilt[0] = 0.6 / G
    mpc._replan()
    prob = mpc._problem
    x = mpc._plan
    sf = prob.sf_rows[0] @ x[:prob.nv] + G * mpc.state.tilt[0]
    return mpc, x, sf


def test_a_cue_the_wrong_way_costs_more_than_its_error_with_the_false_cue_weight():
    """Without the weight the plan lets the tilt's +0.6 m/s² be felt against the braking
    for a while; with a large one its planned sf stays at most the 0.1 m/s² threshold the
    wrong way (translation and tilt can do it here); with a mild one some excess is left,
    and every slack is exactly the excess max(0, sf − 0.1) (an exact penalty's optimum)."""
    _, _, sf_plain = _tilted_against(0.0)
    mpc, x, sf = _tilted_against(1e4)
    prob = mpc._problem
    assert prob.nx == prob.nv + 2 * prob.n and _tilted_against(0.0)[0]._problem.nx == prob.nv
    assert sf_plain.max() > 0.2
    assert sf.max() <= 0.1 + 1e-6                   # translation and tilt can do it here
    _, x3, sf3 = _tilted_against(3.0)                # a mild weight: some excess is left
    slack = x3[prob.nv:prob.nv + prob.n]
    assert 0.1 + 1e-3 < sf3.max() < sf_plain.max()
    np.testing.assert_allclose(slack, np.maximum(0.0, sf3 - 0.1), atol=1e-6)


def test_a_cue_felt_with_no_vehicle_acceleration_costs_as_much_with_the_weight():
    """The same tilt with the vehicle at rest: the plain plan lets +0.6 m/s² be felt for a
    while; with a large weight it is brought within the 0.1 m/s² threshold both ways, the
    slack again exactly the excess max(0, |sf| − 0.1)."""
    _, _, plain = _tilted_against(0.0, vehicle=0.0)
    mpc, x, sf = _tilted_against(1e4, vehicle=0.0)
    prob = mpc._problem
    assert plain.max() > 0.2 and np.abs(sf).max() <= 0.1 + 1e-6
    _, x3, sf3 = _tilted_against(3.0, vehicle=0.0)
    np.testing.assert_allclose(x3[prob.nv:prob.nv + prob.n],
                               np.maximum(0.0, np.abs(sf3) - 0.1), atol=1e-6)


def test_the_false_cue_margin_moves_the_bound_below_the_threshold():
    """With false_cue.margin m the plan holds a cue the wrong way at 0.1 − m, not at the
    threshold itself (where the exact chain, beyond the linear plan, is felt), both
    against a braking and with the vehicle at rest; the slack is the excess over 0.1 − m."""
    for vehicle in (-1.0, 0.0):
        _, _, at_threshold = _tilted_against(1e4, vehicle)
        mpc, _, sf = _tilted_against(1e4, vehicle, margin=0.02)
        assert at_threshold.max() == pytest.approx(0.1, abs=1e-4)   # held at the bound
        assert sf.max() == pytest.approx(0.08, abs=1e-4)
        prob = mpc._problem
        _, x3, sf3 = _tilted_against(3.0, vehicle, margin=0.02)
        np.testing.assert_allclose(x3[prob.nv:prob.nv + prob.n],
                                   np.maximum(0.0, np.abs(sf3) - 0.08), atol=1e-6)


def test_a_spurious_cue_costs_the_spurious_share_of_the_weight():
    """false_cue.spurious_share s: with the vehicle at rest now and forecast (or predicted)
    at rest over the horizon, the plan is that of weight s·w (the slacks' small curvature
    aside), so more of the tilt's return is felt; against a braking now, held by the
    forecast or only faded by the live prediction, s changes nothing; the slack cost per
    interval is w·h·(s + (1 − s)·min(1, level/0.1)) on both axes' rows, the level the
    larger of x's and y's, each the reference's where a forecast gives it, elsewhere the
    larger of that and the first interval's."""
    for forecast in (2.0, 0.0):
        _, _, whole = _tilted_against(3.0, vehicle=0.0, forecast=forecast)
        mpc, _, half = _tilted_against(3.0, vehicle=0.0, spurious=0.5, forecast=forecast)
        _, _, weaker = _tilted_against(1.5, vehicle=0.0, forecast=forecast)
        np.testing.assert_allclose(half, weaker, atol=1e-4)
        assert half.max() > whole.max() + 0.02
    for forecast in (0.0, 2.0):
        _, x_whole, _ = _tilted_against(3.0, -1.0, forecast=forecast)
        _, x_share, _ = _tilted_against(3.0, -1.0, spurious=0.2, forecast=forecast)
        np.testing.assert_allclose(x_share, x_whole, atol=1e-9)
    prob, n = mpc._problem, mpc._problem.n
    ref = np.zeros((n, 6))
    ref[:, 0] = np.linspace(-0.2, 0.2, n)
    ref[:, 1] = np.linspace(0.05, 0.0, n)
    h = np.concatenate([prob.grid.h] * 2)
    within = prob.grid.t_mid <= 1.0
    cost = prob.linear_for(ref, (True, False, False), 1.0)[prob.nv:] / (3.0 * h)
    x_level = np.where(within, np.abs(ref[:, 0]), np.maximum(np.abs(ref[:, 0]), 0.2))
    level = np.maximum(x_level, 0.05)               # y's faded: at least its first 0.05
    factor = 0.5 + 0.5 * np.minimum(1.0, level / 0.1)
    want = np.concatenate([factor, factor])         # both axes' rows, one level
    assert 0 < within.sum() < n
    np.testing.assert_allclose(cost, want, rtol=1e-12)


def test_daqp_and_osqp_agree_with_the_false_cue_slacks():
    mpc, x_d, _ = _tilted_against(3.0)
    prob, s = mpc._problem, mpc.state
    ref = mpc._reference()
    f = prob.gain @ prob.offsets(s, ref) + prob.linear
    a, upper, lower = prob.constraints(s, HX, mpc._pose(), ref)
    x_o = OsqpSolver(prob).solve(f, a, upper, lower)
    x_d = mpc._solver.solve(f, a, upper, lower)

    def cost(x):
        return 0.5 * x @ prob.hessian @ x + f @ x
    assert x_o is not None and cost(x_d) == pytest.approx(cost(x_o), rel=1e-4, abs=1e-6)


def test_the_pose_is_commanded_ahead_of_the_actuators_lag():
    """The plan does not depend on actuator.lag_compensation (k = 0: the command is the
    plan); with k = 1 the linear tier's platform (ω 38.9 rad/s, ζ 0.7) follows the plan
    several times closer than the plain command does on a lane change."""
    from platform_sim.tiers import linear_batch
    t = np.arange(0.0, 8.0, 0.01)
    u = np.zeros((t.size, 6))
    u[:, 1] = np.where((t > 1) & (t < 5), 1.5 * np.sin(2 * np.pi * (t - 1) / 4), 0.0)
    plain = run_mpc(MpcParams.defaults().with_values({'actuator.lag_compensation': 0.0}),
                    t, u, HX)
    led = run_mpc(MpcParams.defaults(), t, u, HX)
    np.testing.assert_allclose(led.velocity, plain.velocity, atol=1e-9)   # the same plan
    plan = np.concatenate([plain.position, plain.rpy], axis=1)
    errors = []
    for out in (plain, led):
        pose, _ = linear_batch(HX, np.concatenate([out.position, out.rpy], axis=1)[None], 0.01)
        errors.append(np.abs(pose[0][:, 1] - plan[:, 1]).max())
    assert errors[1] < errors[0] / 3


def test_switching_the_lag_compensation_live_moves_the_command_without_a_jump():
    """During a lane change, k 1 → 0 on the running filter: the lead goes within
    LEAD_RAMP, no command step larger than the motion's own plus 1 mm."""
    t = np.arange(0.0, 6.0, 0.01)
    u = np.zeros((t.size, 6))
    u[:, 1] = np.where((t > 1) & (t < 5), 1.5 * np.sin(2 * np.pi * (t - 1) / 4), 0.0)
    m = MpcCueing(MpcParams.defaults(), HX)
    poses = []
    for k in range(t.size):
        if k == 250:
            m.set_params(m.params.with_values({'actuator.lag_compensation': 0.0}))
        out = m.step(0.01 if k else 0.0, u[k])
        poses.append(np.r_[out.position, out.rpy])
    steps = np.abs(np.diff(np.array(poses), axis=0)).max(axis=1)
    assert steps[248:262].max() < steps[230:248].max() + 1e-3
