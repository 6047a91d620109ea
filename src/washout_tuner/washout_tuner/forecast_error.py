"""An imperfect vehicle model's forecast, built from a recorded series: how good the
forecast must be for the preview's cueing to hold.

Offline the bag's own next ``prediction_preview`` s stand for what the vehicle model knows
ahead of its acceleration.  A real one knows it through a model of its own actuation
(the air brakes' lag from the pedal to the brake force, the tyres' and the yaw's lag from
the steering wheel to the lateral force), so it errs as that model does:

- in size (``gain``): a load, a road friction or a tyre it does not know makes the change
  it forecasts from now ``gain`` times the true change;
- in timing (``stretch``): an actuation faster or slower than modelled makes what comes
  τ ahead appear in the forecast at τ / stretch (stretch > 1: early, < 1: late);
- in reach (``reach``): a model that knows less far ahead (a quicker actuation, a
  command that is only partly on its way) sends a forecast ending ``reach`` s ahead; the
  node then uses it that far and its live prediction beyond;
- in the axes it gives (``axes``): one that models the brakes' lag but not the steering's
  knows x ahead and not y; an axis it does not give is NaN at every point, and the node
  plans it on its live prediction.

None of them changes the present (the forecast at τ = 0 is the input now, which the node
measures anyway): a forecast with gain 0 holds the present for the preview.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from motion_cueing.mpc import Forecasts
from motion_cueing.road_preview import WINDOW, merged, road_lateral, road_offset
from motion_cueing.standstill import MOVING, speed_series, standstill_forecasts

MARGIN = 0.1   # s of forecast sent beyond the preview: one that overtakes its sample is harmless
GAIN_RANGE = (0.0, 3.0)
STRETCH_RANGE = (0.25, 4.0)
REACH_RANGE = (0.01, 10.0)
MAX_SPEED = 100.0   # m/s: an initial speed beyond this is a typo, not a truck
MAX_ROAD_LEAD = 2.0   # s: a driver further off the road's timing than this is not on it


@dataclass(frozen=True)
class ForecastError:
    """The forecast from sample k at τ ahead: u(t_k) + gain·(u(t_k + stretch·τ) − u(t_k)),
    for τ up to ``reach`` (None: the preview and MARGIN beyond, as the tools send)."""

    gain: float = 1.0
    stretch: float = 1.0
    reach: float | None = None
    axes: str = 'xyz'       # the linear axes the forecast gives

    def __post_init__(self) -> None:
        if not self.axes or any(a not in 'xyz' for a in self.axes) \
                or len(set(self.axes)) != len(self.axes):
            raise ValueError(f'forecast axes {self.axes!r}: one or more of x, y, z, each once')
        checks = [('gain', self.gain, GAIN_RANGE), ('stretch', self.stretch, STRETCH_RANGE)]
        if self.reach is not None:
            checks.append(('reach', self.reach, REACH_RANGE))
        for name, value, (lo, hi) in checks:
            if not (np.isfinite(value) and lo <= value <= hi):
                raise ValueError(f'forecast {name} {value!r} outside [{lo:g}, {hi:g}]')

    @property
    def exact(self) -> bool:
        return self.gain == 1.0 and self.stretch == 1.0 and self.reach is None \
            and set(self.axes) == set('xyz')

    def forecasts(self, t: np.ndarray, u: np.ndarray, preview: float,
                  span: float = 0.0) -> Forecasts:
        """k → (times s after t[0], u (M, 6)): the forecast sent before sample k, of the
        next ``preview`` (or ``span``, the farther: MpcParams.forecast_span) + MARGIN s (as
        evaluate --live sends the exact one) or ``reach`` s, on the samples' own spacing,
        as far as the series knows (at least two points: at its end the last value)."""
        t = np.asarray(t, float)
        u = np.asarray(u, float)
        rel = t - t[0]
        dt = float(np.median(np.diff(rel)))
        span = max(preview, span) + MARGIN if self.reach is None else self.reach
        ahead = np.arange(0.0, max(span, dt) + 0.5 * dt, dt)        # (M ≥ 2,) τ
        missing = [i for i, a in enumerate('xyz') if a not in self.axes]

        def at(k: int) -> tuple[np.ndarray, np.ndarray]:
            known = int(np.searchsorted(self.stretch * ahead, rel[-1] - rel[k] + 1e-9))
            tau = ahead[:max(known, 2)]
            when = rel[k] + self.stretch * tau
            true = np.stack([np.interp(when, rel, u[:, i]) for i in range(u.shape[1])],
                            axis=-1)
            sent = u[k] + self.gain * (true - u[k])
            sent[:, missing] = np.nan
            return rel[k] + tau, sent

        return at


@dataclass(frozen=True)
class FromSpeed:
    """The forecast of a vehicle model that knows no more ahead than its speed tells
    (motion_cueing.standstill): a braking held to standstill, x only, reaching the preview
    and MARGIN beyond (or ``reach`` s); nothing known otherwise.  ``v0`` (m/s): the
    manoeuvre's speed at its start (scenarios.initial_speed), the speed after it from its
    a_x; None: a series with no vehicle speed, of which nothing is known ahead.
    ``measured`` (T,) m/s: the forward speed at the head at every sample (an Odometry
    bag's, bags.read_driven), used instead of v0 and the integral.  ``road``: the
    series' lateral acceleration is the road's (v²κ of the lane it follows), so the
    vehicle model also knows it ahead from the road (motion_cueing.road_preview), of
    which the series is the only record: κ = a_y / v² where the truck moves.
    ``road_lead`` (s): the driver does not follow the road's centreline to the second —
    the curves the road forecast shows are met that much earlier than the truck meets
    them (> 0: a driver who turns in late behind the road's forecast; < 0: one who cuts
    into the curve before it).  ``road_lateral`` (T,) m/s²: the road's part of the
    lateral where the driver adds a manoeuvre of his own (scenarios.Driven.road_lateral):
    the road is then made of it, and the driver's timing still told from the truck's
    whole lateral, as vehicle_input measures it."""

    v0: float | None = None
    measured: np.ndarray | None = field(default=None, compare=False, repr=False)
    reach: float | None = None
    road: bool = False
    road_lead: float = 0.0
    road_lateral: np.ndarray | None = field(default=None, compare=False, repr=False)

    exact = False

    def __post_init__(self) -> None:
        if self.v0 is not None and not (np.isfinite(self.v0) and 0.0 <= self.v0 <= MAX_SPEED):
            raise ValueError(f'initial speed {self.v0!r} m/s outside [0, {MAX_SPEED:g}]')
        if not (np.isfinite(self.road_lead) and abs(self.road_lead) <= MAX_ROAD_LEAD):
            raise ValueError(f'road lead {self.road_lead!r} s outside ±{MAX_ROAD_LEAD:g}')
        if self.road_lead != 0.0 and not self.road:
            raise ValueError('a road lead needs the road\'s forecast')
        if self.v0 is not None and self.measured is not None:
            raise ValueError('a speed measured at every sample and an initial speed: one of them')
        if self.road_lateral is not None and not self.road:
            raise ValueError('a road lateral of its own needs the road\'s forecast')

    def speed(self, t: np.ndarray, u: np.ndarray) -> np.ndarray:
        """(T,) the forward speed the forecast is made from (NaN: not known)."""
        if self.measured is not None:
            v = np.asarray(self.measured, float)
            if v.shape != (np.asarray(t).size,):
                raise ValueError(f'{v.size} speeds for {np.asarray(t).size} samples')
            return v
        if self.v0 is None:
            return np.full(np.asarray(t).size, np.nan)
        return speed_series(np.asarray(t, float), np.asarray(u, float)[:, 0], self.v0)

    def forecasts(self, t: np.ndarray, u: np.ndarray, preview: float,
                  span: float = 0.0) -> Forecasts:
        """The stop forecast of the next ``preview`` + MARGIN (or ``reach``) s, and with
        ``road`` the road's lateral as far, or ``span`` + MARGIN s if farther (the tilt's
        look-ahead beyond the horizon, MpcParams.forecast_span: vehicle_input's
        road_forecast_reach)."""
        t = np.asarray(t, float)
        u = np.asarray(u, float)
        reach = preview + MARGIN if self.reach is None else self.reach
        speed = self.speed(t, u)
        stops = standstill_forecasts(t, u, speed, reach)
        if not self.road:
            return stops
        road_reach = max(reach, span + MARGIN) if span > 0.0 else reach
        lane = u[:, 1] if self.road_lateral is None else np.asarray(self.road_lateral, float)
        if lane.shape != (t.size,):
            raise ValueError(f'{lane.size} road laterals for {t.size} samples')
        return _with_road(stops, t, u, speed, road_reach, self.road_lead, lane)


def _with_road(stops: Forecasts, t: np.ndarray, u: np.ndarray, speed: np.ndarray,
               span: float, lead: float, lane: np.ndarray) -> Forecasts:
    """The stop forecasts with y from the road the series followed (FromSpeed.road): its
    curvature κ = a_y / v² (a_y the road's part ``lane``, (T,) m/s²; 0 where the truck
    is at rest, below MOVING), along the
    distance it covered, shown ``lead`` s early, on the samples' own spacing ahead; the
    sender registers the driver's timing against the road's from the lateral measured
    so far (road_preview.road_offset, the last offset told held), as vehicle_input does."""
    rel = t - t[0]
    dt = float(np.median(np.diff(rel)))
    ahead = np.arange(0.0, max(span, dt) + 0.5 * dt, dt)        # (M ≥ 2,) τ
    v = np.nan_to_num(speed)
    moving = v >= MOVING
    kappa = np.where(moving, lane / np.where(moving, v * v, 1.0), 0.0)
    s = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(rel))])
    on = np.concatenate([[True], np.diff(s) > 0.0])             # the road where it moved
    road_s, road_kappa = s[on], kappa[on]
    offsets = _registered(rel, s, v, u[:, 1], road_s, road_kappa, lead)

    def at(k: int) -> tuple[np.ndarray, np.ndarray]:
        times, fu = stops(k)
        # the road as shown (lead s early), then as registered to the driver's timing
        shown = road_s - s[k] - (lead + offsets[k]) * float(v[k])
        a_y = road_lateral(float(speed[k]), float(u[k, 0]), shown, road_kappa, ahead)
        if a_y is None:
            return times, fu
        road = np.full((ahead.size, fu.shape[1]), np.nan)
        road[:, 1] = a_y
        tau, both = merged((times - rel[k], fu), (ahead, road))
        return rel[k] + tau, both

    return at


def _registered(rel: np.ndarray, s: np.ndarray, v: np.ndarray, lateral: np.ndarray,
                road_s: np.ndarray, road_kappa: np.ndarray, lead: float) -> np.ndarray:
    """(T,) s: the sender's estimate at each sample of how far the truck runs ahead of the
    road it shows (lead s early), from the samples up to it (0 until one is told)."""
    out = np.zeros(rel.size)
    last = 0.0
    for k in range(rel.size):
        past = slice(int(np.searchsorted(rel, rel[k] - WINDOW)), k + 1)
        moving = v[past] >= MOVING
        told = road_offset(s[past][moving], v[past][moving], lateral[past][moving],
                           road_s - lead * float(v[k]), road_kappa)
        last = last if told is None else told
        out[k] = last
    return out
