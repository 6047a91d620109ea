"""phases.py against cues built with known lags: each phase's lag and peaks are those put
in, whatever the other phases do."""
import math

import numpy as np

from washout_tuner.phases import phases

DT = 0.01


def pulse(t: np.ndarray, start: float, length: float, level: float, ramp: float = 0.3
          ) -> np.ndarray:
    """A trapezoid: 0, up to ``level`` over ``ramp`` s from ``start``, held, back to 0 by
    ``start + length``."""
    return level * np.interp(t, [start, start + ramp, start + length - ramp, start + length],
                             [0.0, 1.0, 1.0, 0.0], left=0.0, right=0.0)


def test_each_phase_gets_the_lag_and_the_size_its_cue_was_given():
    """A pull-away, a braking and a second pull-away, 4 s apart (more than the window and
    the search: each phase sees only its own cue); the cue of each is the vehicle's at
    half, 0.7 and 0.4 of its size, 0.30 s late, 0.05 s early and in time."""
    t = np.arange(3001) * DT
    events = [(2.0, 3.0, 1.6, 0.30, 0.5), (9.0, 2.5, -2.4, -0.05, 0.7),
              (16.0, 3.5, 1.2, 0.0, 0.4)]
    vehicle = sum(pulse(t, s, n, a) for s, n, a, _, _ in events)
    cue = sum(k * pulse(t, s + lag, n, a) for s, n, a, lag, k in events)
    got = phases(vehicle, cue, DT)
    assert len(got) == 3
    for p, (s, n, a, lag, k) in zip(got, events):
        assert math.copysign(1.0, p.vehicle_peak) == math.copysign(1.0, a)
        assert abs(p.vehicle_peak - a) < 1e-12
        assert abs(p.cue_peak - k * a) < 1e-12
        assert abs(p.lag - lag) < 1e-9
        assert p.correlation > 1.0 - 1e-9
        # the phase spans where |a| > 0.3 m/s²: the ramp's share 0.3/|a| in from each end
        assert abs(p.start - (s + 0.3 * 0.3 / abs(a))) <= DT
        assert abs(p.end - (s + n - 0.3 * 0.3 / abs(a))) <= DT


def test_a_cue_that_does_not_move_and_a_jolt():
    """No cue at all: each phase is there with no lag to tell (NaN) and a peak of 0; a
    0.12 s jolt beyond the level is no phase."""
    t = np.arange(1501) * DT
    vehicle = pulse(t, 2.0, 3.0, -1.5) + pulse(t, 10.0, 0.12, 2.0, ramp=0.01)
    got = phases(vehicle, np.zeros_like(t), DT)
    assert len(got) == 1
    assert math.isnan(got[0].lag) and got[0].cue_peak == 0.0
    assert 'no clear lag' in got[0].text()


def test_a_lag_beyond_the_search_is_no_clear_lag():
    t = np.arange(1501) * DT
    vehicle = pulse(t, 3.0, 2.0, 1.0)
    got = phases(vehicle, pulse(t, 4.0, 2.0, 1.0), DT, max_lag=0.6)
    assert len(got) == 1 and math.isnan(got[0].lag)
    got = phases(vehicle, pulse(t, 4.0, 2.0, 1.0), DT, max_lag=1.5)
    assert abs(got[0].lag - 1.0) < 1e-9


def test_variants_line_takes_the_axis_it_names():
    """variants --phases (reporting.axis_phases, phases.describe): the y axis's line is
    y's phases (a lateral swing 0.2 s late), not x's (a braking in time)."""
    from washout_tuner.phases import describe
    from washout_tuner.reporting import axis_phases
    t = np.arange(1001) * DT
    a_in = np.zeros((t.size, 6))
    a_in[:, 0] = pulse(t, 1.0, 2.0, -2.0)
    a_in[:, 1] = pulse(t, 5.0, 2.0, 1.5)
    a_out = np.zeros((t.size, 3))
    a_out[:, 0] = 0.5 * a_in[:, 0]
    a_out[:, 1] = 0.5 * pulse(t, 5.2, 2.0, 1.5)
    report, series = {'dt': DT}, {'a_in': a_in, 'a_out': a_out}
    line = describe('base y', axis_phases(report, series, 'y'))
    assert line.startswith('  base y by phase')
    assert '+1.50 → +0.75 m/s², +0.20 s (1.00)' in line and '-2.00' not in line
    assert 'none beyond' in describe('base z', axis_phases(report, series, 'z'))


def test_evaluate_takes_each_counted_axis_event_by_event():
    """evaluate --phases (reporting.add_phases): the phases of every axis the criteria
    count go into its report entry and a line each; an axis below 0.5 m/s² gets none."""
    from washout_tuner.reporting import add_phases
    t = np.arange(1001) * DT
    a_in = np.zeros((t.size, 6))
    a_in[:, 0] = pulse(t, 1.0, 3.0, -1.8)
    a_in[:, 1] = pulse(t, 5.0, 2.0, 0.4)
    a_out = np.zeros((t.size, 3))
    a_out[:, 0] = 0.6 * pulse(t, 1.1, 3.0, -1.8)
    report = {'dt': DT, 'axes': {'x': {'vehicle_peak': 1.8}, 'y': {'vehicle_peak': 0.4},
                                 'z': {'vehicle_peak': 0.0}}}
    lines = add_phases(report, {'a_in': a_in, 'a_out': a_out})
    assert lines == ['  x by phase (the vehicle → the cue, the lag, its correlation): '
                     '1.1–4.0 s -1.80 → -1.08 m/s², +0.10 s (1.00)']
    assert abs(report['axes']['x']['phases'][0]['lag'] - 0.1) < 1e-9
    assert 'phases' not in report['axes']['y']
