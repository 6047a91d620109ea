"""input.noise_window: the noise's RMS estimated online (input_tracker.NoiseEstimator)
against the RMS of the noise put on, and what the MPC does with the estimate."""
import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.input_tracker import NoiseEstimator
from motion_cueing.mpc import MpcCueing, run_mpc
from motion_cueing.mpc_params import MpcParams

DT = 0.01


def _manoeuvre(duration: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """Clean x and y (m/s²): a 0.5 Hz slalom of 2 m/s² on y, on x a step of 3 m/s² every
    4 s and a ramp (the edges and knees a mean square would count as noise)."""
    t = np.arange(0.0, duration, DT)
    x = np.where((t // 4.0) % 2 == 1, 3.0, 0.0) + np.clip(t - 13.0, 0.0, 2.0)
    y = 2.0 * np.sin(2.0 * np.pi * 0.5 * t)
    return t, np.column_stack([x, y])


def _estimates(xy: np.ndarray, window: float) -> list[float]:
    est = NoiseEstimator(window)
    out = [est.step(0.0 if k == 0 else DT, *row) for k, row in enumerate(xy.tolist())]
    return [e for e in out if e is not None]


@pytest.mark.parametrize('sigma', [0.05, 0.3, 1.0])
def test_white_noise_is_estimated_at_its_rms(sigma):
    """Gaussian white noise on the manoeuvre: every estimate over a 10 s window (2 000
    second differences; the median's standard error there is 4 %) within 15 % of the RMS
    put on, and their mean within 5 %."""
    t, xy = _manoeuvre(40.0)
    noisy = xy + sigma * np.random.default_rng(11).standard_normal(xy.shape)
    est = np.array(_estimates(noisy, 10.0))
    assert est.size > 100
    assert np.all(np.abs(est / sigma - 1.0) < 0.15)
    assert np.mean(est) == pytest.approx(sigma, rel=0.05)


def test_a_clean_manoeuvre_has_no_noise():
    """The steps, the ramp's knees and a slalom's curvature (0.002 m/s² a second
    difference) stay far below the tracker's threshold (0.02 m/s²)."""
    _, xy = _manoeuvre()
    est = _estimates(xy, 2.0)
    assert est and max(est) < 0.002


def test_a_step_edge_does_not_count_as_noise():
    """The same noise with and without the manoeuvre's steps: a median moves by the few
    differences an edge makes, a mean square would by (3 m/s²)² × 3 / 800."""
    _, xy = _manoeuvre()
    noise = 0.1 * np.random.default_rng(5).standard_normal(xy.shape)
    with_steps = np.array(_estimates(xy + noise, 4.0))
    without = np.array(_estimates(noise, 4.0))
    assert np.max(np.abs(with_steps / without - 1.0)) < 0.03


def test_a_change_of_noise_is_followed_within_a_window():
    """0.1 m/s² for 10 s, then 0.3: 4 s after the change (a 4 s window) the estimate is
    the new noise's, within 15 %; 1 s after it, still nearer the old one's."""
    rng = np.random.default_rng(2)
    t = np.arange(0.0, 20.0, DT)
    sigma = np.where(t < 10.0, 0.1, 0.3)
    xy = sigma[:, None] * rng.standard_normal((t.size, 2))
    est = NoiseEstimator(4.0)
    seen = {}
    for k in range(t.size):
        e = est.step(0.0 if k == 0 else DT, float(xy[k, 0]), float(xy[k, 1]))
        if e is not None:
            seen[t[k]] = e

    def at(time: float) -> float:     # the latest estimate by then
        return seen[max(k for k in seen if k <= time)]
    assert at(11.0) < 0.2
    assert at(14.1) == pytest.approx(0.3, rel=0.15)


def test_on_a_clean_input_the_mpc_plans_as_without_it():
    """The estimate (input.noise_window 2 s, the default) stays below the threshold: the
    tracker never runs, every output as without the window, to the bit."""
    hexapod = Hexapod(truck_cab_hexapod())
    t, xy = _manoeuvre(8.0)
    u = np.zeros((t.size, 6))
    u[:, :2] = xy
    assert MpcParams.defaults().input_noise_window == 2.0
    a = run_mpc(MpcParams.defaults().with_values({'input.noise_window': 0.0}), t, u, hexapod)
    b = run_mpc(MpcParams.defaults(), t, u, hexapod)
    for f in a._fields:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))


def _stream(mpc: MpcCueing, xy: np.ndarray) -> list[tuple[float, float | None]]:
    seen = []
    for k, row in enumerate(xy):
        mpc.step(0.0 if k == 0 else DT, np.array([row[0], row[1], 0.0, 0.0, 0.0, 0.0]))
        seen.append(mpc.input_noise)
    return seen


def test_the_tracker_runs_on_the_estimate_and_stops_when_the_noise_does():
    """0.3 m/s² for 8 s, then none: the tracker starts once 100 second differences are in
    (0.5 s of x and y; input.noise 0 until then), runs on the estimate (within 35 % from
    so few, 20 % once the 2 s window is full), and is off again within a window of the
    noise's end; a reset starts the estimate anew."""
    hexapod = Hexapod(truck_cab_hexapod())
    mpc = MpcCueing(MpcParams.defaults().with_values({'input.noise_window': 2.0}), hexapod)
    t = np.arange(0.0, 12.0, DT)
    xy = np.ones((t.size, 2))
    xy[t < 8.0] += 0.3 * np.random.default_rng(4).standard_normal((int(np.sum(t < 8.0)), 2))
    seen = _stream(mpc, xy)
    noise = np.array([s[0] for s in seen])
    assert np.all(noise[t < 0.45] == 0.0)
    assert np.all(np.abs(noise[(t > 0.55) & (t < 8.0)] / 0.3 - 1.0) < 0.35)
    assert np.all(np.abs(noise[(t > 2.1) & (t < 8.0)] / 0.3 - 1.0) < 0.2)
    assert np.all(noise[t > 10.1] == 0.0)
    assert mpc._hold_band == pytest.approx(0.05)
    mpc.reset()
    assert mpc.input_noise == (0.0, None)


def test_estimated_the_mpc_cues_the_step_as_told():
    """The noisy step of test_input_tracker: with the noise estimated, the cue's jitter
    after the first estimate (0.5 s in) is within 15 % of the MPC told the noise's."""
    hexapod = Hexapod(truck_cab_hexapod())
    t = np.arange(0.0, 12.0, DT)
    u = np.zeros((t.size, 6))
    u[t >= 1.0, 0] = 1.0
    u[:, :2] += 0.3 * np.random.default_rng(7).standard_normal((t.size, 2))
    runs = {k: run_mpc(MpcParams.defaults().with_values(v), t, u, hexapod) for k, v in
            (('told', {'input.noise': 0.3, 'input.noise_window': 0.0}),
             ('estimated', {'input.noise_window': 2.0}))}

    def jitter(o):       # RMS change a sample of the surge specific force a + g·θ_x
        cue = o.accel[:, 0] - 9.80665 * o.tilt[:, 1]
        return float(np.sqrt(np.mean(np.diff(cue[t > 2.0]) ** 2)))
    assert jitter(runs['estimated']) == pytest.approx(jitter(runs['told']), rel=0.15)


def test_a_burst_at_the_start_does_not_size_the_window():
    """The first difference 1 ms after its sample (a burst), then 100 Hz: the 2 s window
    is sized by the mean period of the first 50 samples, so 2.2 s after the noise goes from
    0.1 to 0.3 m/s² the estimate is the new one's within 20 % (sized by the burst's period
    alone, the window would hold 20 s, and be nine tenths the old noise's)."""
    rng = np.random.default_rng(8)
    t = np.arange(0.0, 16.0, DT)
    sigma = np.where(t < 10.0, 0.1, 0.3)
    xy = sigma[:, None] * rng.standard_normal((t.size, 2))
    est = NoiseEstimator(2.0)
    last = None
    for k in range(t.size):
        dt = 0.0 if k == 0 else (0.001 if k == 2 else DT)
        e = est.step(dt, float(xy[k, 0]), float(xy[k, 1]))
        if e is not None and t[k] <= 12.2:
            last = e
    assert last == pytest.approx(0.3, rel=0.2)
