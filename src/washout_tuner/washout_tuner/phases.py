"""A cue event by event: for each phase of one axis of the vehicle's acceleration (a run
of one sign beyond a level — a pull-away, a braking, one swing of a lane change), how
late and how alike the cue is there.

Why: the criteria's delay and correlation are those of a whole manoeuvre (driver.py), so
a stop-and-go late by 0.18 s does not say whether its brakings or its pull-aways are late,
nor by how much each: what a driver meets is one event after another.  Looking cycle by
cycle is how holdout15's brisk stop-and-go was found late in its brakings only (+0.21 to
+0.52 s) while its pull-aways were in time (README, "The misses that stay").

Each phase's lag is the one that best correlates the vehicle's acceleration and the cue
over the phase and ``pad`` s either side (vestibular_monitor.metrics.delay_estimate,
searched over ±``max_lag`` s); a best lag at the search's edge is no clear one (NaN).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vestibular_monitor.metrics import delay_estimate

LEVEL = 0.3         # m/s²: a phase is where the vehicle's |a| exceeds this
SHORTEST = 0.2      # s: a shorter run beyond LEVEL is no phase (a jolt, noise)
PAD = 0.6           # s of the signals either side of a phase in its window
MAX_LAG = 0.6       # s, the lag search range (the phases of a stop-and-go are 2–4 s long)


@dataclass(frozen=True)
class Phase:
    """One run of the vehicle's acceleration beyond LEVEL, and the cue there."""
    start: float          # s, where the vehicle's |a| rises beyond LEVEL
    end: float            # s, where it falls back below
    vehicle_peak: float   # m/s², the vehicle's largest acceleration in the phase (signed)
    cue_peak: float       # m/s², the cue's largest of the same sign in the window
    lag: float            # s, positive: the cue late; NaN: no clear lag within ±max_lag
    correlation: float    # at that lag

    def text(self) -> str:
        lag = 'no clear lag' if np.isnan(self.lag) else f'{self.lag:+.2f} s'
        return (f'{self.start:.1f}–{self.end:.1f} s {self.vehicle_peak:+.2f} → '
                f'{self.cue_peak:+.2f} m/s², {lag} ({self.correlation:.2f})')


def phases(vehicle: np.ndarray, cue: np.ndarray, dt: float, level: float = LEVEL,
           shortest: float = SHORTEST, pad: float = PAD, max_lag: float = MAX_LAG
           ) -> list[Phase]:
    """The phases of one axis, in time order: ``vehicle`` and ``cue`` (T,) m/s² sampled
    every ``dt`` s from t = 0."""
    vehicle = np.asarray(vehicle, float)
    cue = np.asarray(cue, float)
    sign = np.where(vehicle > level, 1, np.where(vehicle < -level, -1, 0))
    edges = np.flatnonzero(np.diff(sign)) + 1
    bounds = np.concatenate([[0], edges, [sign.size]])
    out = []
    width = int(round(pad / dt))
    for i0, i1 in zip(bounds[:-1], bounds[1:]):
        s = sign[i0]
        if s == 0 or (i1 - i0) * dt < shortest:
            continue
        w = slice(max(0, i0 - width), min(vehicle.size, i1 + width))
        lag, corr = delay_estimate(vehicle[w], cue[w], dt, max_lag)
        if not np.isfinite(corr):       # a cue without change there: no lag to tell
            lag = float('nan')
        inside = vehicle[i0:i1]
        out.append(Phase(start=i0 * dt, end=i1 * dt,
                         vehicle_peak=float(inside[np.argmax(s * inside)]),
                         cue_peak=float(s * max(0.0, (s * cue[w]).max())) + 0.0,
                         lag=lag, correlation=corr))
    return out


def describe(who: str, found: list[Phase]) -> str:
    """``who``'s phases (an axis, an MPC's axis) in one line, as the tools print them."""
    listed = '; '.join(p.text() for p in found) or f'none beyond {LEVEL} m/s²'
    return f'  {who} by phase (the vehicle → the cue, the lag, its correlation): {listed}'
