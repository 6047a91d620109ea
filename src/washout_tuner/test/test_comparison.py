"""The driver's view of a cue against independent, hand-made signals."""
import math

import numpy as np

from washout_tuner.comparison import meets
from washout_tuner.reporting import driver_view


def test_a_delayed_half_size_copy_is_correlated_late_and_never_opposite():
    t = np.arange(2000) * 0.01
    vehicle = 2.0 * np.sin(2 * np.pi * 0.3 * t)
    cue = 0.5 * 2.0 * np.sin(2 * np.pi * 0.3 * (t - 0.1))
    v = driver_view(vehicle, cue, 0.01)
    assert v['vehicle_correlation'] > 0.98 and abs(v['vehicle_delay'] - 0.1) < 0.01
    assert v['false_cues'] == 0.0 and v['vehicle_peak'] == np.abs(vehicle).max()
    assert meets(v)


def test_a_cue_in_anti_phase_is_a_false_cue_most_of_the_time():
    t = np.arange(2000) * 0.01
    vehicle = 2.0 * np.sin(2 * np.pi * 0.4 * t)
    v = driver_view(vehicle, -vehicle, 0.01)
    assert v['vehicle_correlation'] < -0.99 and v['false_cues'] > 0.9
    assert not meets(v)
    assert not meets({**v, 'vehicle_correlation': 0.9, 'false_cues': 0.0,
                      'vehicle_delay': math.nan})
