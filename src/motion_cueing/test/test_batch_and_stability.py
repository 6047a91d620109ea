"""The batch API gives the step API's numbers; the filter is stable for any dt."""
import numpy as np
import pytest
from scipy.signal import lsim

from motion_cueing.linear_parts import washout_channel
from motion_cueing.params import SPECS, WashoutParams
from motion_cueing.washout import WashoutFilter, run_batch


def random_params(rng, n):
    sets = []
    for _ in range(n):
        values = {p.name: rng.uniform(p.low + 0.1 * (p.high - p.low),
                                      p.low + 0.6 * (p.high - p.low)) for p in SPECS}
        sets.append(WashoutParams().with_values(values))
    return sets


@pytest.mark.parametrize('engine', ['compiled', 'numpy'])
def test_batch_equals_step(engine):
    """Both batch engines against the step API, with steps that vary (on a 1 ns grid,
    like header stamps) and candidates that differ in every parameter."""
    rng = np.random.default_rng(1)
    dt_ns = rng.choice([1_000_000, 5_000_000, 10_000_000, 13_333_333, 20_000_000], 400)
    t = np.concatenate([[0], np.cumsum(dt_ns)]) * 1e-9
    u = rng.normal(0, 2, (t.size, 6))
    sets = random_params(rng, 4)
    batch = run_batch(WashoutParams.stack(sets), t, u, engine=engine)
    single = run_batch(sets[0], t, u, engine=engine)
    np.testing.assert_allclose(single.rpy, batch.rpy[0], atol=1e-12)
    for i, p in enumerate(sets):
        f = WashoutFilter(p)
        rows = [f.step(t[k] - t[k - 1] if k else 0.0, u[k]) for k in range(t.size)]
        for name in ('desired', 'position', 'velocity', 'accel', 'rpy', 'rpy_rate', 'tilt'):
            step = np.array([getattr(r, name) for r in rows])
            np.testing.assert_allclose(getattr(batch, name)[i], step, atol=1e-9, rtol=0,
                                       err_msg=name)


@pytest.mark.parametrize('dt', [0.001, 0.005, 0.02])
def test_accurate_for_smooth_input_at_any_dt(dt):
    """A 0.5 Hz sine through one channel against scipy's continuous-time solution."""
    wh, w, k = 1.5, 2.0, 1.0
    a, b = washout_channel(wh, w, k)
    t = np.arange(0, 10, dt)
    u = np.sin(np.pi * t)
    _, _, ref = lsim((a, b[:, None], np.eye(3), np.zeros((3, 1))), u, t, interp=True)
    p = WashoutParams().with_values({'translation.z.omega_hp': wh,
                                     'translation.z.omega_washout': w,
                                     'translation.z.onset_gain': k,
                                     'translation.z.a_max': 20.0})
    uu = np.zeros((t.size, 6))
    uu[:, 2] = u
    out = run_batch(p, t, uu)
    # FOH is exact for piecewise-linear input, so the only error is the sine's curvature.
    _, _, ref_scaled = lsim((a, b[:, None], np.eye(3), np.zeros((3, 1))),
                            20.0 * np.tanh(u / 20.0), t, interp=True)
    np.testing.assert_allclose(out.position[:, 2], ref_scaled[:, 1], atol=1e-9)
    assert np.abs(out.position[:, 2] - ref[:, 1]).max() < 1e-3


def test_stable_and_bounded_for_large_steps_and_wild_input():
    rng = np.random.default_rng(2)
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.001, 0.2, 300))])
    u = rng.normal(0, 1e4, (t.size, 6))
    out = run_batch(WashoutParams(), t, u)
    for name in ('position', 'rpy', 'accel'):
        assert np.all(np.isfinite(getattr(out, name)))
    assert np.abs(out.desired[:, :3]).max() <= WashoutParams().a_max.max()
    assert np.abs(out.position).max() < 5.0


def test_run_batch_refuses_bad_series():
    t = np.array([0.0, 0.01, 0.01])
    with pytest.raises(ValueError, match='strictly increasing'):
        run_batch(WashoutParams(), t, np.zeros((3, 6)))
    with pytest.raises(ValueError, match='NaN'):
        run_batch(WashoutParams(), np.array([0.0, 0.01]),
                  np.array([[np.nan] * 6, [0.0] * 6]))
