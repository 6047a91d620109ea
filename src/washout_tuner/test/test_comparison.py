"""The driver's view of a cue against independent, hand-made signals."""
import math

import numpy as np

from washout_tuner.comparison import meets
from washout_tuner.reporting import driver_view


def test_a_delayed_half_size_copy_is_correlated_late_and_opposite_only_at_crossings():
    """A cue 0.1 s late is felt the wrong way just after each zero crossing of the vehicle's
    acceleration: at most 2 × 0.1 s per period of 3.33 s (6 %), less where it is below the
    0.1 m/s² threshold; 0.02 s late it meets every criterion."""
    t = np.arange(2000) * 0.01
    vehicle = 2.0 * np.sin(2 * np.pi * 0.3 * t)
    late = driver_view(vehicle, np.sin(2 * np.pi * 0.3 * (t - 0.1)), 0.01)
    assert late['vehicle_correlation'] > 0.98 and abs(late['vehicle_delay'] - 0.1) < 0.01
    assert 0.0 < late['false_cues'] < 0.06 and late['vehicle_peak'] == np.abs(vehicle).max()
    prompt = driver_view(vehicle, np.sin(2 * np.pi * 0.3 * (t - 0.02)), 0.01)
    assert meets(prompt) and not meets(late)


def test_a_cue_in_anti_phase_is_a_false_cue_most_of_the_time():
    t = np.arange(2000) * 0.01
    vehicle = 2.0 * np.sin(2 * np.pi * 0.4 * t)
    v = driver_view(vehicle, -vehicle, 0.01)
    assert v['vehicle_correlation'] < -0.99 and v['false_cues'] > 0.9
    assert not meets(v)
    assert not meets({**v, 'vehicle_correlation': 0.9, 'false_cues': 0.0,
                      'vehicle_delay': math.nan})
