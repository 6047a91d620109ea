"""The heave feedthrough against the closed forms of its bands, the actuators' lag taken out
(through an actuator model discretised here, independently), its bounds and continuity."""
import math

import numpy as np
import pytest
from scipy.signal import cont2discrete, lfilter

from motion_cueing.heave_feedthrough import FeedthroughParams, HeaveFeedthrough

DT = 0.01
OMEGA, ZETA = 38.9, 0.7          # the linear tier's actuators (platform_sim)


def _run(a: np.ndarray, params: FeedthroughParams = FeedthroughParams()):
    f = HeaveFeedthrough(params)
    rows = []
    for k, ak in enumerate(a):
        low = f.step(0.0 if k == 0 else DT, ak)
        rows.append((low, f.position, f.velocity, f.accel, f.offset))
    return np.array(rows).T


def _sine_fit(t: np.ndarray, y: np.ndarray, hz: float) -> complex:
    """Amplitude and phase of y at hz as a complex number (least squares)."""
    m = np.column_stack([np.sin(2 * math.pi * hz * t), np.cos(2 * math.pi * hz * t)])
    s, c = np.linalg.lstsq(m, y, rcond=None)[0]
    return complex(s, c)


@pytest.mark.parametrize('hz', [0.3, 1.0, 3.0, 8.0])
def test_the_high_band_is_s2_over_s_plus_w_squared(hz):
    """A small sine (linear range): the feedthrough's acceleration has the gain and phase
    of s²/(s + ω_s)², the band left for the MPC is the rest."""
    t = np.arange(0.0, 40.0, DT)
    a = 0.05 * np.sin(2 * math.pi * hz * t)
    low, _, _, acc, _ = _run(a)
    late = t > 20.0
    w, s = 2 * math.pi * 1.0, 2j * math.pi * hz
    want = 0.05 * s * s / (s + w) ** 2
    got = _sine_fit(t[late], acc[late], hz)
    assert abs(got) == pytest.approx(abs(want), rel=0.03)
    assert abs(np.angle(got / want)) < math.radians(3.0 + 360 * hz * DT / 2)
    np.testing.assert_allclose(low + acc, a, atol=1e-12)


def test_through_the_actuators_the_platform_moves_as_asked():
    """The offset through h/h_cmd = ω²/(s² + 2ζωs + ω²) (ZOH at 100 Hz): the platform's
    heave follows the feedthrough's displacement within a few per cent and degrees at
    6 Hz; the displacement commanded as it is would come 60° late."""
    t = np.arange(0.0, 10.0, DT)
    hz = 6.0
    a = 0.5 * np.sin(2 * math.pi * hz * t)
    _, pos, _, _, off = _run(a)
    num, den, _ = cont2discrete(([OMEGA ** 2], [1.0, 2 * ZETA * OMEGA, OMEGA ** 2]), DT,
                                method='zoh')
    late = t > 5.0

    def platform(cmd):
        return _sine_fit(t[late], lfilter(np.ravel(num), np.ravel(den), cmd)[late], hz)
    asked = _sine_fit(t[late], pos[late], hz)
    led, plain = platform(off) / asked, platform(pos) / asked
    assert abs(led) == pytest.approx(1.0, abs=0.05)
    assert abs(np.angle(led)) < math.radians(12.0)     # the held command: ½ step = 11°
    assert abs(np.angle(plain)) > math.radians(60.0)


def test_a_held_heave_holds_a_bounded_displacement_and_the_mpc_gets_the_rest():
    """A 0.3 m/s² sag (AASHTO's comfort limit) holds x = a/ω_s² (7.6 mm) under the soft
    bound, L·tanh(x/L); a 4 m/s² one never takes the offset past the limit; once the
    onset (passed as the vehicle's jolt) is past, the feedthrough fades out without a
    second jolt and the MPC plans the level."""
    t = np.arange(0.0, 20.0, DT)
    w = 2 * math.pi
    soft = 2.0 / 3.0 * 0.015
    for level in (0.3, 4.0):
        a = np.where(t >= 1.0, level, 0.0)
        low, pos, _, acc, off = _run(a)
        assert pos[-1] == pytest.approx(soft * math.tanh(level / w ** 2 / soft), rel=1e-3)
        assert np.all(np.abs(off) <= 0.015 + 1e-15)
        assert low[-1] == pytest.approx(level, abs=1e-6)
        onset = int(round(1.0 / DT))
        fade = np.max(np.abs(np.diff(acc[onset + 1:])))
        if level < 1.0:                 # linear: no faster than its own decay, 2ω_s/s
            assert fade < 1.05 * 2 * w * DT * level
        else:                           # soft-bounded: faster, yet no second jolt
            assert fade < level / 3


def test_off_plans_everything_and_a_live_switch_does_not_jump():
    t = np.arange(0.0, 6.0, DT)
    a = 2.0 * np.sin(2 * math.pi * 3.0 * t)
    low, _, _, _, off = _run(a, FeedthroughParams(split=0.0))
    np.testing.assert_array_equal(low, a)
    np.testing.assert_array_equal(off, 0.0)
    f = HeaveFeedthrough()
    offsets = []
    for k, ak in enumerate(a):
        if k == 300:
            f.set_params(FeedthroughParams(split=0.0))
        f.step(0.0 if k == 0 else DT, ak)
        offsets.append(f.offset)
    offsets = np.array(offsets)
    assert np.max(np.abs(np.diff(offsets[295:310]))) < 2e-3      # m per step
    assert abs(offsets[-1]) < 1e-4                              # back at neutral


def test_bad_numbers_stay_bounded_and_the_clipping_is_counted():
    f = HeaveFeedthrough()
    for k, ak in enumerate([0.0, 1e3, -1e3, 50.0, 0.0]):
        f.step(DT if k else 0.0, ak)
        assert math.isfinite(f.offset) and abs(f.offset) <= 0.015
    assert f.limited >= 1
    quiet = HeaveFeedthrough()
    for k in range(100):
        quiet.step(DT if k else 0.0, 0.3 * math.sin(k * 0.5))
    assert quiet.limited == 0
