"""Benchmark of the MPC's live per-step form (``scripts/benchmark mpc``): the QP solvers on
this problem, and the time of every step at 100 Hz; and the offline run of the same series
(run_mpc), what a tuning's time is made of.

A step is what the node does per /vehicle/accel sample: advance the platform model and,
every control_period, make the plan again (condense, linearise the workspace, solve).  The
floor measured in the same run: how late a 1 ms sleep wakes on this machine.
"""
from __future__ import annotations

import time
import warnings

import numpy as np

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod

from .benchmark import best_of
from .mpc import MpcCueing, run_mpc
from .qp_solvers import SOLVERS
from .mpc_params import MpcParams, load_mpc_params_file


def preset(name: str) -> MpcParams:
    """One of the package's parameter files (config/), from the install or the source."""
    from pathlib import Path
    try:
        from ament_index_python.packages import get_package_share_directory
        share = Path(get_package_share_directory('motion_cueing'))
    except (ImportError, LookupError):
        share = Path(__file__).resolve().parents[1]
    return load_mpc_params_file(str(share / 'config' / name))


def _signal(seconds: float) -> tuple[np.ndarray, np.ndarray]:
    """random_linear-like: piecewise-linear surge and sway in ±4 m/s², 100 Hz."""
    rng = np.random.default_rng(0)
    t = np.arange(int(seconds * 100) + 1) * 0.01
    u = np.zeros((t.size, 6))
    for axis in (0, 1):
        knots = np.cumsum(rng.uniform(1.0, 4.0, int(seconds) + 2))
        u[:, axis] = np.interp(t, knots, rng.uniform(-4.0, 4.0, knots.size))
    return t, u


def step_times(solver: str, t: np.ndarray, u: np.ndarray, hexapod: Hexapod,
               params: MpcParams) -> tuple[np.ndarray, np.ndarray, int]:
    """(every step's wall time, every solve's, fallbacks) in s."""
    mpc = MpcCueing(params, hexapod, solver=solver)
    if params.preview > 0.0:          # the signal is its own forecast (as offline)
        mpc.use_forecast(t - t[0], u, recorded=True)
    steps = np.empty(t.size)
    for k in range(t.size):
        t0 = time.perf_counter()
        mpc.step(0.0 if k == 0 else 0.01, u[k])
        steps[k] = time.perf_counter() - t0
    return steps, np.array(mpc.solve_seconds), mpc.fallbacks


def _floor(seconds: float = 2.0) -> np.ndarray:
    late = []
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        t0 = time.perf_counter()
        time.sleep(1e-3)
        late.append(time.perf_counter() - t0 - 1e-3)
    return np.array(late)


def main() -> None:
    warnings.simplefilter('ignore', PendingDeprecationWarning)
    hexapod = Hexapod(truck_cab_hexapod())
    hexapod.warm_up()
    params = MpcParams.defaults()
    t, u = _signal(60.0)
    late = _floor() * 1e3
    print(f'machine: a 1 ms sleep wakes late by p50 {np.percentile(late, 50):.3f}, '
          f'p99 {np.percentile(late, 99):.3f} ms')
    n = params.intervals.size
    slack = 2 * n if params.w_false > 0.0 else 0
    print(f'QP: {6 * n + slack} unknowns ({slack} false-cue slacks), {6 * n + slack} bounds, '
          f'{12 * n + 2 * slack} rows (tilt, velocity, yaw rate, {6 * n} workspace, {2 * slack} '
          f'false-cue); a solve every {params.control_period * 1e3:.0f} ms')
    result = {}
    for name in SOLVERS:
        steps, solves, fallbacks = step_times(name, t, u, hexapod, params)
        s = solves * 1e3
        result[name] = steps
        print(f'{name:8s} solve: p50 {np.percentile(s, 50):.3f} ms, p99 '
              f'{np.percentile(s, 99):.3f} ms, max {s.max():.3f} ms, {fallbacks} failed of '
              f'{s.size}')
    noisy = u.copy()      # 0.3 m/s² of white noise on x and y, planned through it
    noisy[:, :2] += 0.3 * np.random.default_rng(1).standard_normal((t.size, 2))
    for label, p, signal in (
            ('compare:=perceived', params.with_values({'compare': 'perceived'}), u),
            ('sustained preset', preset('mpc_sustained.yaml'), u),
            ('preview preset', preset('mpc_preview.yaml'), u),
            ('without the false-cue slacks', params.with_values({'weight.false_cue': 0.0}), u),
            ('0.3 m/s² of noise on x, y, input.noise 0.3 told', params.with_values(
                {'input.noise': 0.3, 'input.noise_window': 0.0}), noisy),
            ('the same noise estimated (input.noise_window 2, the default)', params, noisy)):
        ms = step_times('daqp', t, signal, hexapod, p)[0][1:] * 1e3
        print(f'  {label}: step p50 {np.percentile(ms, 50):.3f} ms, p99 '
              f'{np.percentile(ms, 99):.3f} ms, max {ms.max():.3f} ms')
    # the offline form the tuner and evaluate run per candidate and bag: what a tuning's
    # time is made of
    best = best_of(lambda: run_mpc(params, t, u, hexapod), 3)
    print(f'offline run_mpc (the tuner\'s form, one candidate) of the {t[-1]:.0f}-s signal: '
          f'best of 3 {best:.3f} s, {best / t.size * 1e6:.0f} µs a sample')
    ms = result['daqp'][1:] * 1e3
    print(f'mpc step: p50 {np.percentile(ms, 50):.3f} ms, p99 {np.percentile(ms, 99):.3f} ms, '
          f'max {ms.max():.3f} ms ({ms.size} steps, horizon {params.horizon:g} s)')


if __name__ == '__main__':
    main()
