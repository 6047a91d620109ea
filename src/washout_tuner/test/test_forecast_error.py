"""An imperfect vehicle model's forecast (forecast_error.py): its values against the
closed form on a ramp, its plumbing against the recorded-series path, its timing error
seen in when the platform first moves."""
import numpy as np
import pytest

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_cueing.mpc import run_mpc
from motion_cueing.mpc_params import MpcParams
from washout_tuner import path_manoeuvres as pm
from washout_tuner import scenarios as sc
from washout_tuner import variants
from washout_tuner.forecast_error import MARGIN, ForecastError, FromSpeed

HX = Hexapod(truck_cab_hexapod())


def _ramp(c: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    t = 3.0 + np.arange(0, 501) * 0.01           # not starting at 0: times are relative
    u = np.zeros((t.size, 6))
    u[:, 0] = c * (t - t[0])
    u[:, 4] = -2.0 * c * (t - t[0])
    return t, u


@pytest.mark.parametrize('gain, stretch', [(1.0, 1.0), (0.5, 1.0), (1.3, 0.75),
                                           (0.0, 1.5)])
def test_on_a_ramp_the_forecast_is_the_present_plus_gain_times_the_stretched_change(
        gain, stretch):
    """u = c·t: the forecast from t_k at τ ahead is c·t_k + gain·c·stretch·τ (closed
    form), on the filter's time base (the series' start at 0), for the preview + MARGIN;
    past the series' end the last value, changed by gain."""
    c = 0.5
    t, u = _ramp(c)
    at = ForecastError(gain, stretch).forecasts(t, u, preview=0.4)
    k = 120
    times, f = at(k)
    tau = times - (t[k] - t[0])
    assert tau[0] == pytest.approx(0.0) and tau[-1] == pytest.approx(0.4 + MARGIN)
    np.testing.assert_allclose(f[:, 0], c * (t[k] - t[0]) + gain * c * stretch * tau,
                               atol=1e-12)
    np.testing.assert_allclose(f[:, 4], -2.0 * f[:, 0], atol=1e-12)
    times, f = at(t.size - 1)                     # at the end: nothing comes any more
    np.testing.assert_allclose(f[:, 0], u[-1, 0], atol=1e-12)


def test_a_forecast_of_shorter_reach_ends_that_far_ahead_and_is_exact_so_far():
    t, u = _ramp(0.5)
    times, f = ForecastError(reach=0.2).forecasts(t, u, preview=0.4)(50)
    tau = times - (t[50] - t[0])
    assert tau[-1] == pytest.approx(0.2) and tau.size == 21
    np.testing.assert_allclose(f[:, 0], 0.5 * (t[50] - t[0] + tau), atol=1e-12)


def test_the_exact_forecast_sent_per_sample_plans_as_the_recorded_series():
    """The per-sample path (as the node gets forecasts, joined one after the other) and
    the recorded-series path (offline) are two ways to the same plans, up to the last
    sample (where the record knows nothing ahead and the sent forecast one sample)."""
    t = np.arange(0, 601) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 0] = -2.0 * np.clip((t - 1.0) / 0.5, 0, 1) * (t < 4.0)
    u[:, 1] = 1.5 * np.sin(2 * np.pi * 0.3 * t)
    p = MpcParams.defaults().with_values({'prediction_preview': 0.4})
    recorded = run_mpc(p, t, u, HX)
    sent = run_mpc(p, t, u, HX, forecasts=ForecastError().forecasts(t, u, p.preview))
    np.testing.assert_allclose(sent.position[:-1], recorded.position[:-1], atol=1e-9)
    np.testing.assert_allclose(sent.rpy[:-1], recorded.rpy[:-1], atol=1e-9)


@pytest.mark.parametrize('stretch, reach', [(0.5, None), (1.0, None), (1.0, 0.15)])
def test_a_late_or_short_forecast_shows_the_onset_later_and_the_platform_waits(
        stretch, reach):
    """A braking step at 4 s: a forecast that shows at τ what comes at stretch·τ, out to
    the preview P (or ``reach``), shows it from 4 − stretch·min(P, reach) on, so the plan
    (made every control period) moves no earlier than that, and still brakes in its
    direction."""
    t = np.arange(0, 801) * 0.01
    u = np.zeros((t.size, 6))
    u[t >= 4.0, 0] = -2.0
    p = MpcParams.defaults().with_values({'prediction_preview': 0.4})
    out = run_mpc(p, t, u, HX, forecasts=ForecastError(1.0, stretch, reach).forecasts(
        t, u, p.preview))
    moving = np.flatnonzero(np.abs(out.accel[:, 0]) > 1e-9)[0]
    shows = 4.0 - stretch * min(p.preview, reach or np.inf)
    assert shows - p.control_period - 1e-9 <= t[moving] < 4.0
    assert t[moving] < shows + 0.1                 # and it does use what it shows


def test_a_forecast_reaching_less_than_the_preview_plans_as_a_preview_that_long():
    """The rate term acts only where the forecast gives the reference: the preview
    preset's weights with P = 0.4 s fed a forecast reaching 0.2 s plan exactly as with
    P = 0.2 s (same reference, the term on the same intervals); its term then covers
    fewer intervals than the preset's own."""
    from motion_cueing.mpc import MpcCueing
    t = np.arange(0, 601) * 0.01
    u = np.zeros((t.size, 6))
    u[:, 0] = -2.5 * np.clip((t - 1.0) / 0.5, 0, 1) * (t < 4.0)
    u[:, 1] = 1.5 * np.sin(2 * np.pi * 0.3 * t)
    base = MpcParams.defaults().with_values({'weight.specific_force_rate': 0.3})
    long_, short = (base.with_values({'prediction_preview': v}) for v in (0.4, 0.2))
    sent = ForecastError(reach=0.2).forecasts(t, u, 0.4)
    a = run_mpc(long_, t, u, HX, forecasts=sent)
    b = run_mpc(short, t, u, HX, forecasts=sent)
    np.testing.assert_allclose(a.position, b.position, atol=1e-12)
    np.testing.assert_allclose(a.rpy, b.rpy, atol=1e-12)
    mpc = MpcCueing(long_, HX)
    assert mpc._problem.rate_intervals_within(0.2) < mpc._problem.rate_intervals
    for k in range(t.size):                       # every plan's forecast short, none missing
        mpc.use_forecast(*sent(k))
        mpc.step(0.0 if k == 0 else 0.01, u[k])
    assert mpc.forecast_short == mpc.solves and mpc.forecast_misses == 0
    full = run_mpc(long_, t, u, HX, forecasts=ForecastError().forecasts(t, u, 0.4))
    assert np.abs(full.position - a.position).max() > 1e-3


@pytest.mark.parametrize('given, moved', [('x', 1), ('y', 0)])
def test_an_axis_the_forecast_does_not_give_is_planned_on_the_live_prediction(given, moved):
    """A series that moves only one axis (a sway, or a braking), forecast only on the
    other: that forecast (zeros) equals the live prediction of an axis at rest, and the
    moving axis is left to the live prediction, so the plans (no rate term: the defaults)
    are those of the same MPC with no forecast at all, to 1e-12; forecast on every axis
    they are not."""
    t = np.arange(0, 601) * 0.01
    u = np.zeros((t.size, 6))
    u[:, moved] = (1.5 * np.sin(2 * np.pi * 0.3 * t) if moved else
                   -2.0 * np.clip((t - 1.0) / 0.5, 0, 1) * (t < 4.0))
    p = MpcParams.defaults().with_values({'prediction_preview': 0.4})
    none = run_mpc(p.with_values({'prediction_preview': 0.0}), t, u, HX)
    part = run_mpc(p, t, u, HX, forecasts=ForecastError(axes=given).forecasts(t, u, 0.4))
    full = run_mpc(p, t, u, HX, forecasts=ForecastError(axes='xyz').forecasts(t, u, 0.4))
    np.testing.assert_allclose(part.position, none.position, atol=1e-12)
    np.testing.assert_allclose(part.rpy, none.rpy, atol=1e-12)
    assert np.abs(full.position - none.position).max() > 1e-3


def test_a_forecast_of_some_axes_only_sends_nan_on_the_others_and_the_rate_term_skips_them():
    """forecast_error: the axes not given NaN at every point; the MPC takes such a
    forecast and refuses one NaN on a given axis at one point only; the preview preset's
    problem for a forecast of x only has the rate term's y rows at weight 0 and its x rows
    as the problem for both axes."""
    from motion_cueing.mpc import MpcCueing
    from motion_cueing.mpc_qp import CueingQP
    t, u = _ramp()
    times, f = ForecastError(axes='x').forecasts(t, u, preview=0.4)(10)
    assert np.all(np.isnan(f[:, 1:3])) and np.all(np.isfinite(f[:, 0]))
    mpc = MpcCueing(MpcParams.defaults().with_values({'prediction_preview': 0.4}), HX)
    mpc.use_forecast(times, f)
    bad = f.copy()
    bad[3, 0] = np.nan
    with pytest.raises(ValueError, match='NaN at every point'):
        mpc.use_forecast(times, bad)
    mpc.use_forecast(times, np.full_like(f, np.nan))     # no axis: nothing known ahead
    assert mpc._declined_at == times[0]                  # from its start on
    from pathlib import Path
    from motion_cueing.mpc_params import load_mpc_params_file
    preset = load_mpc_params_file(str(Path(__file__).resolve().parents[2] / 'motion_cueing'
                                      / 'config' / 'mpc_preview.yaml'))
    both, x_only = CueingQP(preset), CueingQP(preset, rate_axes=(True, False))
    n = both.n
    rate_x, rate_y = slice(-2 * n, -n), slice(-n, None)     # the last rows: x, then y
    assert np.all(x_only.w[rate_y] == 0.0) and np.any(both.w[rate_y] > 0.0)
    np.testing.assert_array_equal(x_only.w[rate_x], both.w[rate_x])
    assert not CueingQP(preset, rate_axes=(False, False)).tracks_rate


@pytest.mark.parametrize('axes', ['', 'xq', 'xx', 'w'])
def test_forecast_axes_other_than_x_y_z_once_each_are_refused(axes):
    with pytest.raises(ValueError, match='axes'):
        ForecastError(axes=axes)


@pytest.mark.parametrize('gain, stretch, reach', [(-0.1, 1.0, None), (np.nan, 1.0, None),
                                                  (1.0, 0.0, None), (1.0, np.inf, None),
                                                  (3.5, 1.0, None), (1.0, 1.0, 0.0),
                                                  (1.0, 1.0, np.nan)])
def test_an_error_outside_its_range_is_refused(gain, stretch, reach):
    with pytest.raises(ValueError, match='forecast'):
        ForecastError(gain, stretch, reach)


def test_play_sends_the_recorded_next_seconds_or_an_imperfect_model_s():
    """play --forecast F [--forecast-gain G]: before sample k the recorded samples from k
    to the first at or beyond F s (times after sample k), or with G the closed form on a
    ramp: c·(t_k + G·τ) at τ after sample k, out to F."""
    from washout_tuner.forecast import sent_forecasts
    t, u = _ramp(0.5)
    stamps = (t * 1e9).astype(np.int64) + 1_700_000_000_000_000_000
    times, f = sent_forecasts(stamps, u, 0.5)(100)
    assert 0.5 - 1e-9 <= times[-1] <= 0.51 + 1e-9
    np.testing.assert_allclose(times, np.arange(times.size) * 0.01, atol=1e-6)
    np.testing.assert_allclose(f, u[100:100 + times.size], atol=1e-12)
    times, f = sent_forecasts(stamps, u, 0.5, ForecastError(gain=0.5))(100)
    assert times[0] == pytest.approx(0.0) and times[-1] == pytest.approx(0.5)
    np.testing.assert_allclose(f[:, 0], 0.5 * (t[100] - t[0] + 0.5 * times), atol=1e-9)


def test_at_a_steady_speed_the_road_s_forecast_is_the_manoeuvre_s_own_lateral_ahead():
    """In its lane the truck feels v²κ: at a steady speed the road ahead is the series'
    own future, so the road's forecast from any sample is its next seconds exactly."""
    series = pm.long_curve()
    t, u = series
    at = variants.known_ahead(series, from_road=True).forecasts(t, u, 2.0)
    rel = t - t[0]
    for k in (150, 450, 1400, 1600):           # clothoid in, the arc, clothoid out, beyond
        times, fu = at(k)
        assert times[0] == pytest.approx(rel[k]) and times[-1] - rel[k] >= 2.0
        assert fu[:, 1] == pytest.approx(np.interp(times, rel, u[:, 1]), abs=1e-9)
        assert np.all(np.isnan(fu[:, [0, 2]]))          # no braking: x not known
    assert np.all(np.isnan(at(1900)[1]))        # the curve behind, the road straight: nothing


def test_the_road_reaches_the_tilt_lookahead_s_span_and_the_stop_the_preview():
    """A span beyond the preview (MpcParams.forecast_span: the horizon and tilt.lookahead)
    lengthens the road's lateral, the series' own future still, not the stop's reach: a
    braking's stop farther than the preview stays unknown, as vehicle_input sends it with
    road_forecast_reach beyond stop_forecast_reach."""
    series = pm.long_curve()
    t, u = series
    rel = t - t[0]
    short = variants.known_ahead(series, from_road=True).forecasts(t, u, 2.0)
    long_ = variants.known_ahead(series, from_road=True).forecasts(t, u, 2.0, 3.0)
    for k in (150, 450):
        times, fu = long_(k)
        assert times[-1] - rel[k] >= 3.0 > short(k)[0][-1] - rel[k]
        assert fu[:, 1] == pytest.approx(np.interp(times, rel, u[:, 1]), abs=1e-9)
    brake = pm.emergency_braking()
    bt, bu = brake
    a = FromSpeed(sc.initial_speed(brake)).forecasts(bt, bu, 2.0, 3.0)
    b = FromSpeed(sc.initial_speed(brake)).forecasts(bt, bu, 2.0)
    known = 0
    for k in range(0, bt.size, 50):
        np.testing.assert_array_equal(a(k)[1], b(k)[1])
        known += bool(np.isfinite(a(k)[1][:, 0]).all())
    assert known > 0                    # the stop was forecast somewhere


@pytest.mark.parametrize('lead', [0.3, -0.3])
def test_a_road_shown_off_the_driver_s_timing_is_registered_once_the_lateral_changes(lead):
    """At a steady speed a driver ``lead`` s behind the road's timing: until the truck's
    lateral has changed, the road's forecast is the series' own lateral ``lead`` s later
    (the road as shown); once it has (the clothoid in), the sender has told the offset
    and its forecast is the series' own future again."""
    series = pm.long_curve()
    t, u = series
    at = FromSpeed(sc.initial_speed(series), road=True, road_lead=lead).forecasts(t, u, 2.0)
    rel = t - t[0]
    times, fu = at(210)                      # 0.1 s into the clothoid: 0.09 m/s² of change
    assert fu[:, 1] == pytest.approx(np.interp(times + lead, rel, u[:, 1]), abs=1e-9)
    for k in (450, 1400, 1600):              # the arc, the clothoid out and beyond
        times, fu = at(k)
        assert fu[:, 1] == pytest.approx(np.interp(times, rel, u[:, 1]), abs=1e-6)


@pytest.mark.parametrize('lead, road', [(2.5, True), (np.nan, True), (0.2, False)])
def test_a_road_lead_out_of_range_or_without_the_road_is_refused(lead, road):
    with pytest.raises(ValueError, match='road'):
        FromSpeed(20.0, road=road, road_lead=lead)


def test_braking_in_a_curve_the_road_s_forecast_adds_y_to_the_stop_s_x():
    series = pm.braking_in_curve()
    t, u = series
    road = variants.known_ahead(series, from_road=True).forecasts(t, u, 2.0)
    stop = variants.known_ahead(series, from_road=False).forecasts(t, u, 2.0)
    for k in (700, 900):
        (tr, ur), (ts, us) = road(k), stop(k)
        assert np.all(np.isfinite(ur[:, 1]))
        assert ur[:, 0] == pytest.approx(np.interp(tr, ts, us[:, 0]), nan_ok=True)


def test_only_a_manoeuvre_that_follows_the_road_s_curves_has_them_forecast():
    """A lane change or a slalom is the driver's on a straight road: no road forecast."""
    assert not variants.known_ahead(sc.lane_change(), from_road=True).road
    assert not variants.known_ahead(sc.slalom(), from_road=True).road
    assert variants.known_ahead(pm.roundabout(), from_road=True).road
    assert not variants.known_ahead(pm.roundabout(), from_road=False).road
    assert sc.follows_road(variants._scaled(sc.accelerate_and_corner(), 1.2))
    assert not sc.follows_road(variants._scaled(sc.braking(), 1.2))
