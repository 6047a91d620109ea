"""The path manoeuvres (path_manoeuvres.py) against the kinematics they stand for: a
speed that ends where the braking's area says, a curve's a_y = v²/R and yaw rate v/R,
a sweep's count of half-periods; and the fourth held-out set new in every series."""
from __future__ import annotations

import math

import numpy as np
import pytest

from washout_tuner import path_manoeuvres as pm
from washout_tuner import scenarios as sc
from washout_tuner.forecast_error import FromSpeed


def _speed(t: np.ndarray, a: np.ndarray, v0: float = 0.0) -> np.ndarray:
    return v0 + np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * np.diff(t))])


@pytest.mark.parametrize('speed, decel', [(15.0, 6.0), (25.0, 5.0)])
def test_an_emergency_braking_stops_the_truck_and_builds_within_the_air_brakes_time(
        speed, decel):
    """∫ a dt = −v0 (at rest after it, not rolling back); the deceleration is reached
    0.45 s after it began (FMVSS 121: 0.45 s to full brake pressure) and held."""
    t, u = pm.emergency_braking(duration=12.0, speed=speed, decel=decel)
    v = _speed(t, u[:, 0], speed)
    assert v[-1] == pytest.approx(0.0, abs=1e-6)
    assert v.min() >= -1e-6
    braking = t[u[:, 0] < -1e-9]
    full = t[u[:, 0] <= -decel + 1e-9]
    assert full[0] - braking[0] == pytest.approx(0.45, abs=0.02)
    assert full[-1] - full[0] == pytest.approx(speed / decel - 0.225 - 0.075, abs=0.02)
    assert np.abs(u[:, 1:]).max() == 0.0


def test_stop_and_go_reaches_each_cycles_speed_and_ends_every_cycle_at_rest():
    levels = ((1.3, 3.0, 2.5), (0.6, 6.0, 1.0))
    t, u = pm.stop_and_go(levels, cruise=2.0, stand=2.0)
    v = _speed(t, u[:, 0])
    assert v.min() >= -1e-5 and v[-1] == pytest.approx(0.0, abs=1e-5)
    stops = np.flatnonzero((v[1:] < 1e-4) & (v[:-1] >= 1e-4))
    assert len(stops) == len(levels)
    tops = [v[:stops[0]].max(), v[stops[0]:].max()]
    assert tops == pytest.approx([1.3 * 3.0, 0.6 * 6.0], abs=1e-4)
    assert u[:, 0].min() == pytest.approx(-2.5)


@pytest.mark.parametrize('speed, radius', [(20.0, 150.0), (11.0, -60.0)])
def test_a_long_curve_holds_v2_over_r_and_yaws_at_v_over_r(speed, radius):
    """On the radius a_y = v²/R and the yaw rate (the integral of α) v/R; straight
    again after it (no yaw rate left)."""
    t, u = pm.long_curve(speed=speed, radius=radius)
    on = (t > 2.0 + 3.0 + 0.5) & (t < 2.0 + 3.0 + 10.0 - 0.5)
    assert u[on, 1] == pytest.approx(speed ** 2 / radius, rel=1e-9)
    yaw_rate = _speed(t, u[:, 5])
    assert yaw_rate[on] == pytest.approx(speed / radius, rel=2e-3)
    assert yaw_rate[-1] == pytest.approx(0.0, abs=2e-3 * abs(speed / radius))


def test_braking_in_a_curve_lowers_the_lateral_acceleration_with_the_speed_squared():
    t, u = pm.braking_in_curve(speed=22.0, radius=250.0, decel=2.5)
    before, after = np.searchsorted(t, 5.5), np.searchsorted(t, 12.0)
    assert u[before, 1] == pytest.approx(22.0 ** 2 / 250.0, rel=1e-9)
    assert u[after, 1] == pytest.approx((22.0 - 2.5 * 3.5) ** 2 / 250.0, rel=1e-4)
    assert u[:, 0].min() == pytest.approx(-2.5)


def test_a_roundabout_reverses_the_sway_twice_between_a_braking_and_a_pull_away():
    t, u = pm.roundabout()
    v = _speed(t, u[:, 0], 14.0)
    assert v.min() == pytest.approx(6.0, abs=1e-4)
    big = np.sign(u[np.abs(u[:, 1]) > 0.5, 1])
    assert list(big[np.r_[True, big[1:] != big[:-1]]]) == [-1.0, 1.0, -1.0]
    ring = u[np.searchsorted(t, 2.0 + 5.0 + 0.5 + 6.0), 1]
    assert ring == pytest.approx(6.0 ** 2 / 20.0, rel=1e-3)


def test_a_weave_sweep_has_as_many_half_periods_as_its_mean_frequency_gives():
    """Linear chirp from f0 to f1 over L s: (f0 + f1)/2 · L periods, the crossings of
    zero twice that; the peak as asked."""
    t, u = pm.weave_sweep(duration=30.0, f0=0.15, f1=0.6, peak=1.0)
    inside = (t > 2.0 + 1e-9) & (t < 28.0 - 1e-9)
    s = np.sign(u[inside, 1])
    crossings = np.count_nonzero(s[1:] != s[:-1])
    assert crossings == math.floor(2 * 0.5 * (0.15 + 0.6) * 26.0)
    assert np.abs(u[:, 1]).max() == pytest.approx(1.0, abs=0.01)


def test_a_speed_below_standstill_is_refused():
    t = np.arange(0.0, 5.0, 0.01)
    with pytest.raises(ValueError, match='standstill'):
        pm.along_path(t, 1.0, np.full(t.size, -1.0), np.zeros(t.size))


def _new_in_every_series(h: dict, earlier: list[dict]) -> int:
    """Asserts that no x, y, z series of ``h`` equals one of the earlier sets' or the
    shipped generators' defaults; returns its count of axes above the criteria's 0.5 m/s²."""
    from washout_tuner.scenarios import SCENARIOS
    others = [u[:, :3] for s in earlier for _, u in s.values()] + \
        [f()[1][:, :3] for f in SCENARIOS.values()]
    for name, (_, u) in h.items():
        assert not any(o.shape == u[:, :3].shape and np.allclose(o, u[:, :3])
                       for o in others), name
    return sum(int(np.abs(u[:, c]).max() > 0.5) for _, u in h.values() for c in range(3))


def test_the_fourth_holdout_set_is_new_in_every_series():
    from washout_tuner.variants import holdout, holdout2, holdout3, holdout4, variants
    assert _new_in_every_series(holdout4(), [variants(), holdout(), holdout2(),
                                             holdout3()]) == 14


def test_the_fifth_holdout_set_is_new_in_every_series():
    from washout_tuner.variants import (holdout, holdout2, holdout3, holdout4, holdout5,
                                        variants)
    assert _new_in_every_series(holdout5(), [variants(), holdout(), holdout2(), holdout3(),
                                             holdout4()]) == 10


def test_the_sixth_holdout_set_is_new_in_every_series():
    from washout_tuner.variants import (holdout, holdout2, holdout3, holdout4, holdout5,
                                        holdout6, variants)
    assert _new_in_every_series(holdout6(), [variants(), holdout(), holdout2(), holdout3(),
                                             holdout4(), holdout5()]) == 10


def test_the_seventh_holdout_set_is_new_in_every_series():
    from washout_tuner.variants import (holdout, holdout2, holdout3, holdout4, holdout5,
                                        holdout6, holdout7, variants)
    assert _new_in_every_series(holdout7(), [variants(), holdout(), holdout2(), holdout3(),
                                             holdout4(), holdout5(), holdout6()]) == 10


def test_the_eighth_holdout_set_is_new_in_every_series():
    from washout_tuner.variants import (holdout, holdout2, holdout3, holdout4, holdout5,
                                        holdout6, holdout7, holdout8, shipped, variants)
    assert _new_in_every_series(holdout8(), [shipped(), variants(), holdout(), holdout2(),
                                             holdout3(), holdout4(), holdout5(), holdout6(),
                                             holdout7()]) == 20


def test_the_ninth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8()]
    assert _new_in_every_series(v.holdout9(), earlier) == 20


def test_the_tenth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9()]
    assert _new_in_every_series(v.holdout10(), earlier) == 20


def test_the_eleventh_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9(), v.holdout10()]
    assert _new_in_every_series(v.holdout11(), earlier) == 25


def test_the_twelfth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9(), v.holdout10(), v.holdout11()]
    assert _new_in_every_series(v.holdout12(), earlier) == 25


def test_the_thirteenth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9(), v.holdout10(), v.holdout11(), v.holdout12()]
    assert _new_in_every_series(v.holdout13(), earlier) == 4


def test_the_fourteenth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9(), v.holdout10(), v.holdout11(), v.holdout12(), v.holdout13()]
    assert _new_in_every_series(v.holdout14(), earlier) == 5


def test_the_fifteenth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9(), v.holdout10(), v.holdout11(), v.holdout12(), v.holdout13(),
               v.holdout14()]
    assert _new_in_every_series(v.holdout15(), earlier) == 28


def test_the_sixteenth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9(), v.holdout10(), v.holdout11(), v.holdout12(), v.holdout13(),
               v.holdout14(), v.holdout15()]
    assert _new_in_every_series(v.holdout16(), earlier) == 27


def test_the_seventeenth_holdout_set_is_new_in_every_series():
    from washout_tuner import variants as v
    earlier = [v.shipped(), v.variants(), v.holdout(), v.holdout2(), v.holdout3(),
               v.holdout4(), v.holdout5(), v.holdout6(), v.holdout7(), v.holdout8(),
               v.holdout9(), v.holdout10(), v.holdout11(), v.holdout12(), v.holdout13(),
               v.holdout14(), v.holdout15(), v.holdout16()]
    assert _new_in_every_series(v.holdout17(), earlier) == 27


@pytest.mark.parametrize('width', [3.5, -3.5])
def test_a_lane_change_in_a_curve_ends_a_lane_over_with_the_road_s_lateral_apart(width):
    """The driver's sway integrates twice to the lane's width, its lateral velocity back
    to 0 (a lane change ends parallel to the road); the road's part is v²κ of the
    clothoid curve alone (v²/R held), and all the road's forecast is made of."""
    t, u = series = pm.lane_change_in_curve(speed=20.0, radius=250.0, width=width)
    road = sc.road_lateral(series)
    sway = u[:, 1] - road
    dt = t[1] - t[0]
    velocity = np.concatenate([[0.0], np.cumsum(0.5 * (sway[1:] + sway[:-1]) * dt)])
    offset = np.sum(0.5 * (velocity[1:] + velocity[:-1]) * dt)
    assert offset == pytest.approx(width, rel=1e-3) and abs(velocity[-1]) < 1e-9
    assert road.max() == pytest.approx(20.0 ** 2 / 250.0) and sc.follows_road(series)
    known = FromSpeed(20.0, road=True, road_lateral=road)
    k = int(np.searchsorted(t, 9.0))                 # within the lane change
    times, fu = known.forecasts(t, u, 2.0)(k)
    np.testing.assert_allclose(fu[:, 1], np.interp(times, t, road), atol=1e-3)


def test_slowing_down_ends_its_braking_at_the_speed_asked_for():
    t, u = pm.slowing_down(speed=22.0, to=8.0, decel=2.0)
    v = _speed(t, u[:, 0], 22.0)
    assert v[-1] == pytest.approx(8.0, abs=1e-3) and v.min() > 7.99
    assert u[:, 0].min() == pytest.approx(-2.0, abs=1e-3)
    assert np.all(np.abs(u[t > 2.0 + 7.0 + 0.31, 0]) < 1e-12)     # eased off over 0.6 s


def test_a_roundabout_through_the_preview_preset_never_falls_back():
    """The ring reverses the vehicle's yaw from −11 to +17 °/s and holds it for 6 s: the
    hard yaw-rate band (within 3 °/s of the vehicle's estimated rate over the horizon)
    then asks more yaw than the workspace holds, and the QP has no solution (before the
    relaxation 100 of 521 plans fell back to the previous plan).  The plan is made again
    with the band stretched to a still platform: none falls back, every pose is inside
    the exact workspace."""
    from hexapod_kinematics.geometry import truck_cab_hexapod
    from hexapod_kinematics.kinematics import Hexapod
    from motion_cueing.mpc import MpcCueing
    from motion_cueing.mpc_params import load_mpc_params_file
    from pathlib import Path
    preset = Path(__file__).resolve().parents[2] / 'motion_cueing' / 'config' / 'mpc_preview.yaml'
    hx = Hexapod(truck_cab_hexapod())
    t, u = pm.roundabout()
    mpc = MpcCueing(load_mpc_params_file(str(preset)), hx)
    mpc.use_forecast(t - t[0], u, recorded=True)
    poses = []
    for k in range(t.size):
        out = mpc.step(0.0 if k == 0 else float(t[k] - t[k - 1]), u[k])
        poses.append(np.concatenate([out.position, out.rpy]))
    assert mpc.fallbacks == 0 and mpc.yaw_relaxed > 0
    assert np.all(hx.feasible(np.array(poses)))
