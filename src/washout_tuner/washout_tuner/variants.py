"""``ros2 run washout_tuner variants CLASSICAL.yaml [LABEL=MPC.yaml | default] ...
[--set SET[,SET…]|choice] [--forecast-gain G]
[--forecast-stretch S] [--forecast-reach R] [--forecast-axes A] [--forecast-from-speed]
[--forecast-from-road [--road-lead D]] [--input-noise SIGMA] [--speed-noise SIGMA
[--speed-differences]] [--rows ROWS.csv] [--phases]
[--jobs N]``:
the MPC against a tuned classical filter on manoeuvres it was not chosen on.

The shipped bags are also where the MPC's defaults and presets were chosen, so the
comparison there cannot say how they do on something new.  These are the same kinds of
manoeuvre with other numbers (other random seeds, other levels, speeds and sizes), built
from the scenario generators, never written as bags.  Seventeen sets (and ``shipped``, the
shipped bags' own series):

- ``variants`` (the default): looked at over several sessions, and one number was chosen
  on them (mpc_preview.yaml's weight.velocity.x, 2026-12-14): a check, no longer unseen;
- ``holdout``: other numbers again, defined in a commit of its own before any cueing was
  run on it, and never to be used for a choice.  Once a choice is made on it, it is a
  check too and a new held-out set is due (say so in the README);
- ``holdout2``: that new set, defined in a commit of its own (2026-12-14) before any
  cueing ran on it, when a change was to be made for what ``holdout`` had shown (its
  random_linear seed 4 missed by every cueing); never to be used for a choice;
- ``holdout3``: defined in a commit of its own (2026-12-14) before any cueing ran on it,
  when the sets above were found to vary the lane change, the slalom and the double lane
  change by speed alone, which changes only their yaw: their lateral acceleration there
  is the shipped bags' (variants: the lane change at 30 m/s; holdout: at 18 m/s and the
  slalom at 20 m/s; holdout2: the lane change at 15 m/s, the slalom at 12 m/s, the double
  lane change at 22 m/s), so those axes were never unseen.  Here the course stays on
  the road and speed changes timing and size; every translational series is new.  Never
  to be used for a choice;
- ``holdout4``: manoeuvres of kinds no earlier set has (path_manoeuvres.py: an emergency
  braking, stop-and-go, long clothoid curves, braking in a curve, a roundabout, a weave
  swept in frequency), defined in a commit of its own (2026-12-14) before any cueing
  ran on it, so that a choice may be made on holdout3 and still be checked on something
  unseen.  Never to be used for a choice.  Looked at (2026-12-14) with the forecast
  from speed's first rule (a braking held over the whole reach while its stop lay
  beyond it), which that showed wrong for brakings released at speed: a check set since;
- ``holdout5``: the path manoeuvres with other numbers, and brakings released at speed,
  defined in a commit of its own (2026-12-14) before any cueing ran on it, when that
  rule was to be changed.  Looked at with two candidates of the standstill preset
  (2026-12-14), so no longer quite unseen;
- ``holdout6``: the same kinds with numbers no earlier set uses, defined in a commit of its
  own (2026-12-14) before any cueing ran on it, for the next choice.  Never to be used
  for a choice;
- ``holdout7``: the same kinds again with new numbers, defined in a commit of its own
  (2026-12-14) before holdout6 was run as the check of the standstill preset as shipped,
  for the choice after that.  Never to be used for a choice;
- ``holdout8``: the shipped kinds (brakings to rest and steps among them, which holdout5
  to holdout7 lack) and the path manoeuvres, with new numbers, defined in a commit of its
  own (2026-12-15) before any cueing ran on it, for a choice of the pitch held.  Run once
  (2026-12-15) as the check of that choice, which was not kept (README): a check set
  since;
- ``holdout9``: holdout8's kinds with new numbers, defined in a commit of its own
  (2026-12-15) before any cueing ran on it, for the next choice.  Run once (2026-12-15)
  as the check of the pull-away share (README): a check set since;
- ``holdout10``: the same kinds again with new numbers, defined in a commit of its own
  (2026-12-15) before any cueing ran on it, for the next choice.  Run once (2026-12-15)
  as the check of the roll held with the road's forecast (README, "A road preview"): a
  check set since;
- ``holdout11``: holdout8's kinds with new numbers and more that follow the road, defined
  in a commit of its own (2026-12-15) before any cueing ran on it, for the next choice.
  Run once (2026-12-22) as the check of the roll's look-ahead (README, "A road
  preview"): a check set since;
- ``holdout12``: holdout11's kinds with new numbers, defined in a commit of its own
  (2026-12-22) before any cueing ran on it, for the next choice.  Run once (2026-12-22)
  as the check of the false cue's margin (README): a check set since.
- ``holdout13``: lane changes within a curve, a kind no earlier set has (the road tells
  the curve ahead, not the driver's lane change: path_manoeuvres.lane_change_in_curve),
  defined in a commit of its own (2026-12-22) before any cueing ran on it.
- ``holdout14``: the same kind with new numbers (and two lane changes back and forth in
  one curve), defined in a commit of its own (2026-12-22) after holdout13 had been
  looked at, before any cueing ran on it, as the check of what was built for it.
- ``holdout15``: holdout12's kinds with new numbers, two more stop-and-go drives of three
  cycles with short cruises and a lane change within a curve, defined in a commit of its
  own (2026-12-22) before any cueing ran on it, for the next choice.  Run once
  (2026-12-22) as the check of the spurious cue's share (README): a check set since.
- ``holdout16``: holdout15's kinds with new numbers, defined in a commit of its own
  (2026-12-23) before any cueing ran on it, for the next choice.  Run once (2026-12-24)
  as the check of vehicle_input's velocity tracker (README, "A noisy speed"): a check
  set since.
- ``holdout17``: holdout16's kinds with new numbers, defined in a commit of its own
  (2026-12-24) before any cueing ran on it, for the next choice.  Never to be used for
  a choice.

Per axis whose vehicle acceleration exceeds 0.5 m/s², the project's criteria (correlation
≥ 0.8, |delay| ≤ 0.15 s, false cues ≤ 2 %: driver.meets) and whether the RMS error against
the vehicle is below the classical filter's; the linear platform tier; a tally per MPC.
A cell reads: RMS error (↓ below the classical filter's) (the classical filter's RMS
error, its delay / its share of the time felt while the vehicle's acceleration is below
the threshold), correlation, delay, false cues / that share for the MPC: the classical
filter can win the RMS error by lingering (a long curve's roll felt after it).
An MPC with a prediction_preview gets each series as its forecast, as ``evaluate`` does,
or with ``--forecast-gain``/``-stretch``/``-reach`` an imperfect vehicle model's forecast
made from it (forecast_error.py: how good the forecast must be), or with
``--forecast-from-speed`` what its speed tells (a braking's stop; FromSpeed: each
manoeuvre's speed at its start, scenarios.initial_speed; none for the step and
random_linear, which are signals without a vehicle).  ``shipped``: the
shipped bags' own series, for the same table there.
"""
from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, replace

import numpy as np

from hexapod_kinematics.geometry import truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.cli import fail, offline_tool
from motion_cueing.mpc_params import MpcParams, load_mpc_params_file
from motion_cueing.params import WashoutParams, load_params_file
from motion_cueing.odometry_rate import NOISE_WINDOW, VelocityRate

from . import path_manoeuvres as pm
from . import scenarios as sc
from .chain import Weights
from .comparison import spurious
from .driver import counted, meets
from .forecast_error import ForecastError, FromSpeed
from .input_noise import check_sigma, with_noise, with_speed_noise
from .odometry_smoothing import vehicle_rate
from .phases import describe
from .pools import WorkerPool
from .problem import Scenario
from .reporting import axis_phases, scenario_report
from .variant_rows import Row, check_rows_path, write_rows

TIER = 'linear'


def _scaled(series: tuple[np.ndarray, np.ndarray], k: float
            ) -> tuple[np.ndarray, np.ndarray]:
    """The manoeuvre with every acceleration k times (so its speed change too, from
    k times its speed at the start)."""
    t, u = series
    v0 = sc.initial_speed(series)
    return sc.Driven((t, u * k), None if v0 is None else v0 * k, sc.follows_road(series))


def variants() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): the shipped manoeuvres with other numbers."""
    out = {f'random_linear seed {s}': sc.random_linear(seed=s) for s in (1, 2, 3)}
    out.update({
        'braking at 2 m/s²': _scaled(sc.braking(), 2.0 / 3.0),
        'braking at 4 m/s²': _scaled(sc.braking(), 4.0 / 3.0),
        'lane_change at 30 m/s': sc.lane_change(speed=30.0),
        'slalom at 0.7 of the sway': _scaled(sc.slalom(), 0.7),
        'step of 2 m/s²': _scaled(sc.unit_step(), 2.0),
        'double_lane_change 1.3 times': _scaled(sc.double_lane_change(), 1.3),
        'road_bumps at 10 m/s': sc.road_bumps(speed=10.0),
        'road_bumps at 22 m/s': sc.road_bumps(speed=22.0),
        'road_bumps 8 cm high': sc.road_bumps(height=0.08),
    })
    return out


def holdout() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): the shipped kinds with numbers neither the shipped bags nor
    variants() use, and accelerate_and_corner, which variants() lacks."""
    out = {f'random_linear seed {s}': sc.random_linear(seed=s) for s in (4, 5)}
    out.update({
        'random_linear seed 6 within 3 m/s²': sc.random_linear(seed=6, limit=3.0),
        'braking at 2.5 m/s²': _scaled(sc.braking(), 2.5 / 3.0),
        'braking at 3.5 m/s²': _scaled(sc.braking(), 3.5 / 3.0),
        'lane_change at 18 m/s': sc.lane_change(speed=18.0),
        'lane_change 1.2 times at 25 m/s': _scaled(sc.lane_change(speed=25.0), 1.2),
        'slalom at 20 m/s': sc.slalom(speed=20.0),
        'slalom at 0.85 of the sway': _scaled(sc.slalom(), 0.85),
        'step of 1.5 m/s²': _scaled(sc.unit_step(), 1.5),
        'step of -1 m/s²': _scaled(sc.unit_step(), -1.0),
        'double_lane_change 0.8 times at 16 m/s': _scaled(sc.double_lane_change(speed=16.0),
                                                          0.8),
        'accelerate_and_corner 0.8 times': _scaled(sc.accelerate_and_corner(), 0.8),
        'accelerate_and_corner 1.25 times': _scaled(sc.accelerate_and_corner(), 1.25),
        'road_bumps at 12 m/s': sc.road_bumps(speed=12.0),
        'road_bumps 6 cm high at 18 m/s': sc.road_bumps(speed=18.0, height=0.06),
    })
    return out


def holdout2() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a second held-out set, defined (2026-12-14) before any cueing ran on
    it, when a change was to be made on what holdout() had shown: numbers neither the
    shipped bags, variants() nor holdout() use."""
    out = {f'random_linear seed {s}': sc.random_linear(seed=s) for s in (7, 8)}
    out.update({
        'random_linear seed 9 within 2.5 m/s²': sc.random_linear(seed=9, limit=2.5),
        'braking at 1.5 m/s²': _scaled(sc.braking(), 1.5 / 3.0),
        'braking at 3.2 m/s²': _scaled(sc.braking(), 3.2 / 3.0),
        'lane_change at 15 m/s': sc.lane_change(speed=15.0),
        'lane_change 0.8 times at 28 m/s': _scaled(sc.lane_change(speed=28.0), 0.8),
        'slalom at 12 m/s': sc.slalom(speed=12.0),
        'slalom 1.1 times at 17 m/s': _scaled(sc.slalom(speed=17.0), 1.1),
        'step of 0.8 m/s²': _scaled(sc.unit_step(), 0.8),
        'step of -2 m/s²': _scaled(sc.unit_step(), -2.0),
        'double_lane_change at 22 m/s': sc.double_lane_change(speed=22.0),
        'double_lane_change 1.15 times': _scaled(sc.double_lane_change(), 1.15),
        'accelerate_and_corner 0.6 times': _scaled(sc.accelerate_and_corner(), 0.6),
        'accelerate_and_corner 1.1 times': _scaled(sc.accelerate_and_corner(), 1.1),
        'road_bumps 4 cm high at 16 m/s': sc.road_bumps(speed=16.0, height=0.04),
        'road_bumps at 25 m/s': sc.road_bumps(speed=25.0),
    })
    return out


def shipped() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): the shipped bags' series, from the generators make_bags writes them
    with (where every default and preset was chosen)."""
    return {name: make() for name, make in sc.SCENARIOS.items()}


def holdout3() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a third held-out set, defined (2026-12-14) before any cueing ran on
    it, when the earlier sets were found to vary some manoeuvres by speed alone, which
    changes only their yaw (a lane change, slalom or double lane change "at v m/s" had
    the shipped lateral acceleration): here those keep their course on the road
    (``over_ground``), so speed changes their timing and size.  Numbers none of the
    earlier sets use, every translational series new."""
    out = {f'random_linear seed {s}': sc.random_linear(seed=s) for s in (10, 11)}
    out.update({
        'random_linear seed 12 within 2 m/s²': sc.random_linear(seed=12, limit=2.0),
        'braking at 2.2 m/s²': _scaled(sc.braking(), 2.2 / 3.0),
        'braking at 3.8 m/s²': _scaled(sc.braking(), 3.8 / 3.0),
        'lane_change over its road at 16 m/s': sc.lane_change(speed=16.0, over_ground=True),
        'lane_change over its road at 26 m/s': sc.lane_change(speed=26.0, over_ground=True),
        'slalom through its cones at 13 m/s': sc.slalom(speed=13.0, over_ground=True),
        'slalom through its cones at 16 m/s': sc.slalom(speed=16.0, over_ground=True),
        'step of 1.2 m/s²': _scaled(sc.unit_step(), 1.2),
        'step of -1.5 m/s²': _scaled(sc.unit_step(), -1.5),
        'double_lane_change over its course at 14 m/s':
            sc.double_lane_change(speed=14.0, over_ground=True),
        'double_lane_change over its course at 18 m/s':
            sc.double_lane_change(speed=18.0, over_ground=True),
        'accelerate_and_corner 0.7 times': _scaled(sc.accelerate_and_corner(), 0.7),
        'accelerate_and_corner 1.2 times': _scaled(sc.accelerate_and_corner(), 1.2),
        'road_bumps 3 cm high at 20 m/s': sc.road_bumps(speed=20.0, height=0.03),
        'road_bumps 7 cm high at 14 m/s': sc.road_bumps(speed=14.0, height=0.07),
    })
    return out


def holdout4() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a fourth held-out set, defined (2026-12-14) before any cueing ran
    on it: kinds of manoeuvre the shipped bags and the earlier sets do not have
    (path_manoeuvres.py), for trucks; never to be used for a choice."""
    return {
        'emergency braking from 15 m/s at 6 m/s²': pm.emergency_braking(),
        'emergency braking from 25 m/s at 5 m/s²':
            pm.emergency_braking(duration=12.0, speed=25.0, decel=5.0),
        'stop_and_go, two cycles': pm.stop_and_go(),
        'stop_and_go, three short cycles':
            pm.stop_and_go(((1.3, 3.0, 2.5), (0.6, 6.0, 1.0), (1.1, 2.5, 3.0)),
                           cruise=2.0, stand=2.0),
        'long curve left, 150 m at 20 m/s': pm.long_curve(),
        'long curve right, 60 m at 11 m/s':
            pm.long_curve(speed=11.0, radius=-60.0, entry=2.0, hold=6.0, duration=16.0),
        'braking in a 250 m curve from 22 m/s': pm.braking_in_curve(),
        'braking at 1.8 m/s² in a 120 m curve from 16 m/s':
            pm.braking_in_curve(speed=16.0, radius=120.0, decel=1.8),
        'roundabout from 14 m/s': pm.roundabout(),
        'weave swept 0.15-0.6 Hz at 1 m/s²': pm.weave_sweep(),
        'weave swept 0.3-0.8 Hz at 1.5 m/s²':
            pm.weave_sweep(duration=24.0, speed=25.0, f0=0.3, f1=0.8, peak=1.5),
    }


def holdout5() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a fifth held-out set, defined (2026-12-14) before any cueing ran on
    it, when a forecast from the vehicle's speed (motion_cueing.standstill) was to be
    chosen and holdout4 had been looked at with one: the path manoeuvres with numbers
    holdout4 does not use, and brakings released at speed (slowing_down), which a
    forecast of the stop must not mistake for a braking to rest.  Never to be used for a
    choice."""
    return {
        'emergency braking from 20 m/s at 4.5 m/s²':
            pm.emergency_braking(duration=11.0, speed=20.0, decel=4.5),
        'slowing for a junction, 22 to 8 m/s at 2 m/s²': pm.slowing_down(),
        'motorway slowdown, 28 to 20 m/s at 1.2 m/s²':
            pm.slowing_down(duration=14.0, speed=28.0, to=20.0, decel=1.2),
        'stop_and_go, two brisk cycles':
            pm.stop_and_go(((1.5, 3.0, 2.8), (1.0, 4.5, 1.6)), cruise=2.5, stand=2.5),
        'long curve left, 220 m at 24 m/s':
            pm.long_curve(duration=20.0, speed=24.0, radius=220.0, entry=3.5, hold=8.0),
        'braking at 2 m/s² in a 180 m curve from 19 m/s':
            pm.braking_in_curve(speed=19.0, radius=180.0, decel=2.0),
        'roundabout from 12 m/s, 25 m of ring': pm.roundabout(speed=12.0, ring=25.0),
        'weave swept 0.2-0.7 Hz at 1.2 m/s²':
            pm.weave_sweep(duration=26.0, speed=18.0, f0=0.2, f1=0.7, peak=1.2),
    }


def holdout6() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a sixth held-out set, defined (2026-12-14) before any cueing ran on
    it, for the next choice: holdout5 was looked at with two candidates of the standstill
    preset.  The path manoeuvres and brakings released at speed with numbers no earlier
    set uses.  Never to be used for a choice."""
    return {
        'emergency braking from 12 m/s at 5.5 m/s²':
            pm.emergency_braking(duration=10.0, speed=12.0, decel=5.5),
        'slowing from 18 to 5 m/s at 2.6 m/s²': pm.slowing_down(speed=18.0, to=5.0, decel=2.6),
        'slowing from 25 to 15 m/s at 1.5 m/s²':
            pm.slowing_down(duration=12.0, speed=25.0, to=15.0, decel=1.5),
        'stop_and_go, a gentle and a brisk cycle':
            pm.stop_and_go(((0.9, 5.0, 1.2), (1.4, 2.5, 2.2)), cruise=3.5, stand=2.0),
        'long curve right, 110 m at 16 m/s':
            pm.long_curve(duration=20.0, speed=16.0, radius=-110.0, entry=2.5, hold=8.0),
        'braking at 1.5 m/s² in a 300 m curve from 20 m/s':
            pm.braking_in_curve(speed=20.0, radius=300.0, decel=1.5),
        'roundabout from 16 m/s, 18 m of ring': pm.roundabout(speed=16.0, ring=18.0),
        'weave swept 0.1-0.5 Hz at 0.9 m/s²':
            pm.weave_sweep(duration=28.0, speed=22.0, f0=0.1, f1=0.5, peak=0.9),
    }


def holdout7() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a seventh held-out set, defined (2026-12-14) before any cueing ran
    on it, when holdout6 was to be run as the check of the standstill preset as shipped:
    for the choice after that.  The same kinds with numbers no earlier set uses.  Never
    to be used for a choice."""
    return {
        'emergency braking from 18 m/s at 5 m/s²':
            pm.emergency_braking(duration=10.0, speed=18.0, decel=5.0),
        'slowing from 20 to 10 m/s at 1.8 m/s²':
            pm.slowing_down(duration=13.0, speed=20.0, to=10.0, decel=1.8),
        'slowing from 30 to 24 m/s at 1 m/s²':
            pm.slowing_down(duration=14.0, speed=30.0, to=24.0, decel=1.0),
        'stop_and_go, a brisk and a gentle cycle':
            pm.stop_and_go(((1.7, 2.5, 2.6), (0.7, 5.5, 1.0)), cruise=3.0, stand=3.0),
        'long curve left, 90 m at 14 m/s':
            pm.long_curve(duration=20.0, speed=14.0, radius=90.0, entry=3.0, hold=9.0),
        'braking at 2.4 m/s² in a 200 m curve from 21 m/s':
            pm.braking_in_curve(speed=21.0, radius=200.0, decel=2.4),
        'roundabout from 13 m/s, 22 m of ring': pm.roundabout(speed=13.0, ring=22.0),
        'weave swept 0.15-0.6 Hz at 1.4 m/s²':
            pm.weave_sweep(duration=26.0, speed=19.0, f0=0.15, f1=0.6, peak=1.4),
    }


def holdout8() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): an eighth held-out set, defined (2026-12-15) before any cueing ran on
    it, for a choice of the pitch the standstill preset may hold (tilt.x.max_angle), which
    acts on brakings to rest and on steps, kinds holdout5 to holdout7 do not have: the
    shipped kinds (random_linear, brakings, steps, lane change, slalom) and the path
    manoeuvres, with numbers no earlier set uses.  Never to be used for a choice."""
    return {
        'random_linear seed 13': sc.random_linear(seed=13),
        'random_linear seed 14 within 3 m/s²': sc.random_linear(seed=14, limit=3.0),
        'braking at 1.7 m/s²': _scaled(sc.braking(), 1.7 / 3.0),
        'braking at 2.7 m/s²': _scaled(sc.braking(), 2.7 / 3.0),
        'braking at 3.4 m/s²': _scaled(sc.braking(), 3.4 / 3.0),
        'step of 1.8 m/s²': _scaled(sc.unit_step(), 1.8),
        'step of -0.9 m/s²': _scaled(sc.unit_step(), -0.9),
        'step of -1.3 m/s²': _scaled(sc.unit_step(), -1.3),
        'lane_change over its road at 20 m/s': sc.lane_change(speed=20.0, over_ground=True),
        'slalom through its cones at 14 m/s': sc.slalom(speed=14.0, over_ground=True),
        'emergency braking from 22 m/s at 4 m/s²':
            pm.emergency_braking(duration=11.0, speed=22.0, decel=4.0),
        'slowing from 26 to 12 m/s at 2.2 m/s²':
            pm.slowing_down(duration=13.0, speed=26.0, to=12.0, decel=2.2),
        'stop_and_go, a middling and a brisk cycle':
            pm.stop_and_go(((1.2, 4.0, 1.8), (1.6, 2.8, 2.4)), cruise=2.8, stand=2.6),
        'long curve right, 180 m at 22 m/s':
            pm.long_curve(duration=20.0, speed=22.0, radius=-180.0, entry=3.2, hold=8.5),
        'braking at 2.8 m/s² in a 160 m curve from 18 m/s':
            pm.braking_in_curve(speed=18.0, radius=160.0, decel=2.8),
        'roundabout from 15 m/s, 20 m of ring': pm.roundabout(speed=15.0, ring=20.0),
    }


def holdout9() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a ninth held-out set, defined (2026-12-15) before any cueing ran on
    it, when holdout8 had been run as the check of a choice: the kinds of holdout8 with
    numbers no earlier set uses, three stop-and-go cycles among them, for the next
    choice.  Never to be used for a choice."""
    return {
        'random_linear seed 15': sc.random_linear(seed=15),
        'random_linear seed 16 within 2.5 m/s²': sc.random_linear(seed=16, limit=2.5),
        'braking at 1.9 m/s²': _scaled(sc.braking(), 1.9 / 3.0),
        'braking at 2.9 m/s²': _scaled(sc.braking(), 2.9 / 3.0),
        'braking at 3.6 m/s²': _scaled(sc.braking(), 3.6 / 3.0),
        'step of 1.4 m/s²': _scaled(sc.unit_step(), 1.4),
        'step of -1.1 m/s²': _scaled(sc.unit_step(), -1.1),
        'step of -1.7 m/s²': _scaled(sc.unit_step(), -1.7),
        'lane_change over its road at 24 m/s': sc.lane_change(speed=24.0, over_ground=True),
        'slalom through its cones at 17.5 m/s': sc.slalom(speed=17.5, over_ground=True),
        'emergency braking from 16 m/s at 4.8 m/s²':
            pm.emergency_braking(duration=10.0, speed=16.0, decel=4.8),
        'slowing from 24 to 14 m/s at 1.7 m/s²':
            pm.slowing_down(duration=13.0, speed=24.0, to=14.0, decel=1.7),
        'stop_and_go, three middling cycles':
            pm.stop_and_go(((1.4, 3.5, 2.0), (0.8, 5.0, 1.4), (1.5, 3.0, 2.6)),
                           cruise=2.4, stand=2.2),
        'long curve left, 130 m at 17 m/s':
            pm.long_curve(duration=20.0, speed=17.0, radius=130.0, entry=2.8, hold=8.0),
        'braking at 2.1 m/s² in a 220 m curve from 20 m/s':
            pm.braking_in_curve(speed=20.0, radius=220.0, decel=2.1),
        'roundabout from 11 m/s, 24 m of ring': pm.roundabout(speed=11.0, ring=24.0),
    }


def holdout10() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a tenth held-out set, defined (2026-12-15) before any cueing ran on
    it, once holdout9 had been run as the check of the pull-away share: the kinds of
    holdout8 with numbers no earlier set uses, for the next choice.  Run once as the check
    of the roll held with the road's forecast: a check set since."""
    return {
        'random_linear seed 17': sc.random_linear(seed=17),
        'random_linear seed 18 within 2.8 m/s²': sc.random_linear(seed=18, limit=2.8),
        'braking at 1.6 m/s²': _scaled(sc.braking(), 1.6 / 3.0),
        'braking at 2.6 m/s²': _scaled(sc.braking(), 2.6 / 3.0),
        'braking at 3.3 m/s²': _scaled(sc.braking(), 3.3 / 3.0),
        'step of 1.6 m/s²': _scaled(sc.unit_step(), 1.6),
        'step of -0.7 m/s²': _scaled(sc.unit_step(), -0.7),
        'step of -1.9 m/s²': _scaled(sc.unit_step(), -1.9),
        'lane_change over its road at 21 m/s': sc.lane_change(speed=21.0, over_ground=True),
        'slalom through its cones at 18.5 m/s': sc.slalom(speed=18.5, over_ground=True),
        'emergency braking from 19 m/s at 5.2 m/s²':
            pm.emergency_braking(duration=10.0, speed=19.0, decel=5.2),
        'slowing from 25 to 10 m/s at 1.9 m/s²':
            pm.slowing_down(duration=14.0, speed=25.0, to=10.0, decel=1.9),
        'stop_and_go, a gentle and a middling cycle':
            pm.stop_and_go(((0.9, 4.5, 1.6), (1.3, 3.2, 2.2)), cruise=2.6, stand=2.4),
        'long curve right, 110 m at 15 m/s':
            pm.long_curve(duration=20.0, speed=15.0, radius=-110.0, entry=2.6, hold=7.5),
        'braking at 2.5 m/s² in a 180 m curve from 19 m/s':
            pm.braking_in_curve(speed=19.0, radius=180.0, decel=2.5),
        'roundabout from 12 m/s, 26 m of ring': pm.roundabout(speed=12.0, ring=26.0),
    }


@dataclass(frozen=True)
class Kinds:
    """The numbers of one set of holdout8's kinds and those that follow the road (seeds,
    levels m/s², speeds m/s, radii m: negative to the right), as holdout11 and holdout12
    use them (_with_kinds)."""
    seeds: tuple[int, int]
    limit: float                                  # the second seed's bound
    brakings: tuple[float, float]
    steps: tuple[float, float]
    lane_change: float                            # over its road, at this speed
    slalom: float                                 # through its cones, at this speed
    emergency: tuple[float, float]                # from (speed, decel)
    slowing: tuple[float, float, float]           # (speed, to, decel), 14 s
    stop_and_go: tuple[str, tuple, float, float]  # (name, levels, cruise, stand)
    corners: tuple[float, float]                  # accelerate_and_corner scaled
    curves: tuple[tuple[float, ...], ...]         # (duration, speed, radius, entry, hold)
    curve_brakings: tuple[tuple[float, float, float], ...]   # (decel, radius, speed)
    roundabout: tuple[float, float]               # (speed, ring)


def _with_kinds(k: Kinds) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u) of one set of ``k``'s numbers, in the order holdout11 set them."""
    (s1, s2), (v_e, d_e), (v_s, to, d_s) = k.seeds, k.emergency, k.slowing
    name, levels, cruise, stand = k.stop_and_go
    out = {f'random_linear seed {s1}': sc.random_linear(seed=s1),
           f'random_linear seed {s2} within {k.limit:g} m/s²':
               sc.random_linear(seed=s2, limit=k.limit)}
    out.update({f'braking at {b:g} m/s²': _scaled(sc.braking(), b / 3.0) for b in k.brakings})
    out.update({f'step of {a:g} m/s²': _scaled(sc.unit_step(), a) for a in k.steps})
    out[f'lane_change over its road at {k.lane_change:g} m/s'] = sc.lane_change(
        speed=k.lane_change, over_ground=True)
    out[f'slalom through its cones at {k.slalom:g} m/s'] = sc.slalom(speed=k.slalom,
                                                                    over_ground=True)
    out[f'emergency braking from {v_e:g} m/s at {d_e:g} m/s²'] = pm.emergency_braking(
        duration=10.0, speed=v_e, decel=d_e)
    out[f'slowing from {v_s:g} to {to:g} m/s at {d_s:g} m/s²'] = pm.slowing_down(
        duration=14.0, speed=v_s, to=to, decel=d_s)
    out[f'stop_and_go, {name}'] = pm.stop_and_go(levels, cruise=cruise, stand=stand)
    out.update({f'accelerate_and_corner {c:g} times': _scaled(sc.accelerate_and_corner(), c)
                for c in k.corners})
    for duration, speed, radius, entry, hold in k.curves:
        side = 'left' if radius > 0.0 else 'right'
        out[f'long curve {side}, {abs(radius):g} m at {speed:g} m/s'] = pm.long_curve(
            duration=duration, speed=speed, radius=radius, entry=entry, hold=hold)
    for decel, radius, speed in k.curve_brakings:
        out[f'braking at {decel:g} m/s² in a {radius:g} m curve from {speed:g} m/s'] = \
            pm.braking_in_curve(speed=speed, radius=radius, decel=decel)
    speed, ring = k.roundabout
    out[f'roundabout from {speed:g} m/s, {ring:g} m of ring'] = pm.roundabout(speed=speed,
                                                                               ring=ring)
    return out


def holdout11() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): an eleventh held-out set, defined (2026-12-15) before any cueing ran
    on it, once holdout10 had been run as the check of the roll held with the road's
    forecast: holdout8's kinds with numbers no earlier set uses, and more of those that
    follow the road (accelerate_and_corner, a second long curve and a second braking in a
    curve), for the next choice.  Never to be used for a choice."""
    return _with_kinds(Kinds(
        seeds=(19, 20), limit=2.2, brakings=(2.3, 3.7), steps=(1.1, -1.4), lane_change=19.0,
        slalom=15.5, emergency=(21.0, 4.6), slowing=(23.0, 9.0, 2.4),
        stop_and_go=('a brisk and a middling cycle', ((1.4, 3.4, 2.3), (1.0, 4.2, 1.8)),
                     2.8, 2.6),
        corners=(0.9, 1.15), curves=((22.0, 21.0, 200.0, 3.2, 9.0),
                                     (18.0, 12.0, -75.0, 2.2, 6.5)),
        curve_brakings=((2.2, 240.0, 21.0), (1.7, 140.0, 17.0)), roundabout=(13.5, 21.0)))


def holdout12() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a twelfth held-out set, defined (2026-12-22) before any cueing ran
    on it, once holdout11 had been run as the check of the roll's look-ahead: holdout11's
    kinds with numbers no earlier set uses, for the next choice.  Run once (2026-12-22)
    as the check of the false cue's margin."""
    return _with_kinds(Kinds(
        seeds=(21, 22), limit=2.7, brakings=(2.4, 4.3), steps=(1.3, -1.2), lane_change=17.5,
        slalom=13.5, emergency=(18.0, 5.2), slowing=(20.0, 7.0, 2.1),
        stop_and_go=('a middling and a gentle cycle', ((1.2, 3.8, 2.6), (0.9, 4.6, 1.4)),
                     3.3, 2.2),
        corners=(0.75, 1.05), curves=((22.0, 19.0, 160.0, 2.8, 8.0),
                                      (18.0, 14.0, -95.0, 2.5, 7.0)),
        curve_brakings=((2.5, 200.0, 19.0), (1.5, 110.0, 15.0)), roundabout=(12.5, 25.0)))


def holdout13() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): lane changes within a curve, a kind no earlier set has, defined
    (2026-12-22) before any cueing ran on it: to the inside and the outside of left and
    right curves, at four speeds.  The road's forecast knows the curve, not the lane
    change, and the sender tells the driver's timing from a lateral that holds both."""
    return {
        'lane change to the inside of a 250 m left curve at 20 m/s':
            pm.lane_change_in_curve(speed=20.0, radius=250.0, width=3.5),
        'lane change to the outside of a 180 m left curve at 16 m/s':
            pm.lane_change_in_curve(speed=16.0, radius=180.0, width=-3.5, length=75.0),
        'lane change to the outside of a 300 m right curve at 24 m/s':
            pm.lane_change_in_curve(speed=24.0, radius=-300.0, width=3.5, length=110.0),
        'lane change to the inside of a 120 m right curve at 13 m/s':
            pm.lane_change_in_curve(speed=13.0, radius=-120.0, width=-3.5, length=65.0),
    }


def holdout14() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): holdout13's kind with new numbers, defined (2026-12-22) once holdout13
    had been looked at, before any cueing ran on it, to check what was built for it."""
    there = pm.lane_change_in_curve(speed=18.0, radius=220.0, width=3.5, length=80.0)
    back = pm.lane_change_in_curve(speed=18.0, radius=220.0, width=-3.5, length=80.0,
                                   start=12.5)             # 4.5 s after the first
    t, u = there
    road = sc.road_lateral(there)
    both = u.copy()
    both[:, 1] += back[1][:, 1] - road
    both[:, 5] = np.gradient(both[:, 1] / 18.0, t)
    return {
        'lane change to the inside of a 200 m left curve at 22 m/s':
            pm.lane_change_in_curve(speed=22.0, radius=200.0, width=3.5, length=100.0),
        'lane change to the outside of a 140 m left curve at 14 m/s':
            pm.lane_change_in_curve(speed=14.0, radius=140.0, width=-3.5, length=60.0),
        'lane change to the outside of a 260 m right curve at 21 m/s':
            pm.lane_change_in_curve(speed=21.0, radius=-260.0, width=3.5, length=85.0),
        'lane change to the inside of a 160 m right curve at 15 m/s':
            pm.lane_change_in_curve(speed=15.0, radius=-160.0, width=-3.5, length=70.0),
        'a lane change in a 220 m left curve at 18 m/s and back 4.5 s later':
            sc.Driven((t, both), 18.0, on_road=True, road_lateral=road),
    }


def holdout15() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a fifteenth held-out set, defined (2026-12-22) before any cueing ran
    on it, once holdout14 had been run: holdout12's kinds with numbers no earlier set uses,
    two more stop-and-go drives of three cycles with short cruises between (the kind of
    holdout9's miss) and a lane change within a curve, for the next choice.  Run once
    (2026-12-22) as the check of the spurious cue's share."""
    out = _with_kinds(Kinds(
        seeds=(23, 24), limit=2.4, brakings=(1.8, 3.9), steps=(0.9, -1.6), lane_change=22.5,
        slalom=16.5, emergency=(20.0, 4.4), slowing=(22.0, 11.0, 1.6),
        stop_and_go=('a long gentle and a brisk cycle', ((0.8, 5.5, 1.3), (1.5, 2.9, 2.7)),
                     3.1, 2.8),
        corners=(0.85, 1.3), curves=((21.0, 18.0, 150.0, 3.0, 8.5),
                                     (19.0, 13.0, -85.0, 2.4, 6.0)),
        curve_brakings=((2.3, 190.0, 20.0), (1.9, 130.0, 16.0)), roundabout=(14.0, 23.0)))
    out['stop_and_go, three brisk cycles, short cruises'] = pm.stop_and_go(
        ((1.6, 3.2, 2.4), (1.3, 3.6, 2.1), (1.7, 2.7, 2.9)), cruise=1.8, stand=2.0)
    out['stop_and_go, three middling cycles, short cruises'] = pm.stop_and_go(
        ((1.1, 4.4, 1.7), (1.2, 3.9, 1.9), (0.9, 5.2, 1.5)), cruise=2.2, stand=2.7)
    out['lane change to the inside of a 210 m right curve at 19 m/s'] = \
        pm.lane_change_in_curve(speed=19.0, radius=-210.0, width=-3.5, length=85.0)
    return out


def holdout16() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a sixteenth held-out set, defined (2026-12-23) before any cueing ran
    on it, once holdout15 had been run as the check of the spurious cue's share:
    holdout15's kinds with numbers no earlier set uses (among them a step beyond the
    pitch's reach and one within it, and brisk stop-and-go with short cruises, the kinds
    of the misses that stay), for the next choice.  Run once (2026-12-24) as the check of
    vehicle_input's velocity tracker (README, "A noisy speed")."""
    out = _with_kinds(Kinds(
        seeds=(25, 26), limit=2.6, brakings=(2.15, 4.1), steps=(1.25, -0.85),
        lane_change=20.5, slalom=12.5, emergency=(17.0, 5.6), slowing=(21.0, 8.0, 2.0),
        stop_and_go=('a brisk and a gentle cycle', ((1.5, 3.0, 2.5), (0.85, 5.0, 1.5)),
                     2.5, 2.3),
        corners=(0.65, 1.35), curves=((20.0, 20.0, -170.0, 3.1, 8.2),
                                      (17.0, 11.0, 70.0, 2.3, 6.2)),
        curve_brakings=((2.6, 170.0, 18.5), (1.6, 120.0, 14.0)), roundabout=(15.5, 19.0)))
    out['stop_and_go, three brisk cycles, short cruises'] = pm.stop_and_go(
        ((1.55, 3.1, 2.6), (1.45, 3.3, 2.2), (1.65, 2.9, 2.8)), cruise=1.9, stand=2.1)
    out['lane change to the outside of a 230 m left curve at 17 m/s'] = \
        pm.lane_change_in_curve(speed=17.0, radius=230.0, width=-3.5, length=80.0)
    return out


def holdout17() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Name → (t, u): a seventeenth held-out set, defined (2026-12-24) before any cueing ran
    on it, once holdout16 had been run as the check of vehicle_input's velocity tracker:
    holdout16's kinds with numbers no earlier set uses (a step beyond the pitch's reach
    and one within it, brisk stop-and-go with short cruises, brakings and slowings, the
    kinds the misses come from), for the next choice.  Never to be used for a choice."""
    out = _with_kinds(Kinds(
        seeds=(27, 28), limit=2.3, brakings=(2.35, 3.55), steps=(1.15, -1.45),
        lane_change=24.5, slalom=14.5, emergency=(19.0, 4.9), slowing=(24.0, 12.5, 1.7),
        stop_and_go=('a middling and a brisk cycle', ((1.05, 4.1, 1.8), (1.6, 2.8, 2.6)),
                     2.7, 2.6),
        corners=(0.95, 1.4), curves=((18.0, 16.0, 190.0, 2.8, 7.6),
                                      (16.0, 12.0, -95.0, 2.6, 5.8)),
        curve_brakings=((2.0, 210.0, 19.5), (2.7, 150.0, 17.0)), roundabout=(14.5, 22.0)))
    out['stop_and_go, three brisk cycles, short cruises'] = pm.stop_and_go(
        ((1.7, 2.8, 2.7), (1.5, 3.4, 2.3), (1.6, 3.0, 2.5)), cruise=1.7, stand=2.2)
    out['lane change to the inside of a 190 m right curve at 16 m/s'] = \
        pm.lane_change_in_curve(speed=16.0, radius=-190.0, width=-3.5, length=75.0)
    return out


SETS = {'variants': variants, 'holdout': holdout, 'holdout2': holdout2,
        'holdout3': holdout3, 'holdout4': holdout4, 'holdout5': holdout5,
        'holdout6': holdout6, 'holdout7': holdout7, 'holdout8': holdout8,
        'holdout9': holdout9, 'holdout10': holdout10, 'holdout11': holdout11,
        'holdout12': holdout12, 'holdout13': holdout13, 'holdout14': holdout14,
        'holdout15': holdout15, 'holdout16': holdout16, 'holdout17': holdout17,
        'shipped': shipped}


@dataclass(frozen=True)
class Feed:
    """What each MPC with a preview is told ahead (compare_sets): ``forecast_error`` (None:
    exact) makes each series' forecast, or with ``from_speed`` what its speed tells
    (FromSpeed: a braking to standstill), with ``from_road`` that and, on a manoeuvre that
    follows the road's curves (scenarios.follows_road), the road's lateral ahead
    (motion_cueing.road_preview), its curves shown ``road_lead`` s early; with
    ``input_noise`` the acceleration sent carries white noise of that RMS on x and y
    (input_noise.py), with ``speed_noise`` what vehicle_input makes of an odometry's
    velocity with white noise of that RMS (m/s) on x and y (odometry_rate.py;
    ``speed_differences``: its backward differences), the speed a stop is forecast from
    carrying that noise too; the criteria still against the vehicle's own, or with
    ``judge_smoothed`` against the noisy velocity's smoothed rate, as evaluate judges a
    noisy Odometry bag (odometry_smoothing.vehicle_rate)."""
    forecast_error: ForecastError | None = None
    from_speed: bool = False
    from_road: bool = False
    road_lead: float = 0.0
    input_noise: float = 0.0
    speed_noise: float = 0.0
    speed_differences: bool = False
    judge_smoothed: bool = False

    def scenario(self, name: str, series: tuple[np.ndarray, np.ndarray]) -> Scenario:
        t, u = series
        sent = with_noise(u, self.input_noise, name) if self.input_noise > 0.0 else u
        if self.speed_noise > 0.0:
            rate = VelocityRate(window=0.0 if self.speed_differences else NOISE_WINDOW)
            sent, velocity_noise, velocity = with_speed_noise(t, sent, self.speed_noise,
                                                              name, rate)
        clean = u if self.input_noise > 0.0 or self.speed_noise > 0.0 else None
        std = None
        if self.speed_noise > 0.0 and self.judge_smoothed:
            clean, std = _smoothed(t, u, velocity)
        if not (self.from_speed or self.from_road):
            return Scenario(name, t, sent, self.forecast_error, clean, clean_std=std)
        known = known_ahead(series, self.from_road, self.road_lead)
        if self.speed_noise > 0.0 and known.v0 is not None:    # the odometry's own speed
            known = replace(known, v0=None,
                            measured=known.speed(t, u) + velocity_noise[:, 0])
        return Scenario(name, t, sent, known, clean, clean_std=std)


def _smoothed(t: np.ndarray, u: np.ndarray, velocity: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
    """(u (T, 6) with x and y the smoothed rate of the noisy ``velocity`` (T, 2), its std
    (T, 6), 0 on the other axes): the vehicle acceleration evaluate would judge against."""
    smoothed, _ = vehicle_rate(t, velocity)
    clean, std = np.array(u, dtype=float), np.zeros(np.shape(u))
    clean[:, :2], std[:, :2] = smoothed.rate, smoothed.std[:, None]
    return clean, std


@dataclass(frozen=True)
class _Task:
    """One manoeuvre of one set, every MPC and the classical filter on it: what a worker
    process is handed (compare_sets)."""
    classical: WashoutParams
    mpcs: dict[str, MpcParams]
    hexapod: Hexapod
    which: str
    scenario: Scenario
    by_phase: bool = False      # the missing axes phase by phase (phases.py)


def _run(task: _Task) -> tuple[str, list[Row]]:
    """(the manoeuvre's line, with ``by_phase`` a line more per MPC axis that misses the
    criteria; a Row per MPC and counted axis)."""
    reference, weights, scen = WashoutParams(), Weights(), task.scenario
    base, _ = scenario_report(task.classical, scen, task.hexapod, TIER, weights,
                              reference=reference)
    cells, rows, missing = [], [], []
    for label, params in task.mpcs.items():
        r, series = scenario_report(params, scen, task.hexapod, TIER, weights,
                                    reference=reference)
        for ax, a in counted(r['axes']).items():
            ok = meets(a)
            if task.by_phase and not ok:    # where the miss lies
                missing.append(describe(f'{label} {ax}', axis_phases(r, series, ax)))
            ca = base['axes'][ax]
            c = ca['vehicle_rms_error']
            lower = a['vehicle_rms_error'] < c
            rows.append(Row(label, task.which, scen.name, ax, a['vehicle_rms_error'], c,
                            a['vehicle_correlation'], a['vehicle_delay'], a['false_cues'],
                            a['spurious_cues'], ok))
            cells.append(f"{label} {ax}: {a['vehicle_rms_error']:.3f}{' ↓' if lower else ''}"
                         f" (classical {c:.3f}, {ca['vehicle_delay']:+.2f} s"
                         f"{spurious(ca)}), {a['vehicle_correlation']:.2f}, "
                         f"{a['vehicle_delay']:+.2f} s, {100 * a['false_cues']:.1f} %"
                         f"{spurious(a)} {'✓' if ok else '✗'}")
    return '\n'.join([f'{scen.name}: ' + '; '.join(cells), *missing]), rows


def tally(mpcs: dict[str, MpcParams], rows: list[Row]) -> dict[str, tuple[int, int, int]]:
    """Per MPC (axes, meeting the criteria, meeting them with the lower RMS error)."""
    out = {label: [0, 0, 0] for label in mpcs}
    for r in rows:
        n = out[r.label]
        n[0], n[1], n[2] = n[0] + 1, n[1] + r.meets, n[2] + (r.meets and r.lower)
    return {k: tuple(v) for k, v in out.items()}


def compare_sets(classical: WashoutParams, mpcs: dict[str, MpcParams], hexapod: Hexapod,
                 sets: list[str], feed: Feed = Feed(), jobs: int = 1, by_phase: bool = False
                 ) -> dict[str, tuple[list[str], list[Row]]]:
    """Set → (a line per manoeuvre, a Row per MPC, manoeuvre and counted axis), in the
    sets' and their manoeuvres' order.  With ``jobs`` > 1 the manoeuvres of all the sets
    are shared among that many processes: each runs alone and the same way, so the lines
    and rows are those of one process (the six choice sets with two MPCs fed the road
    take 3 min of one core here; the tuner's GA shares its candidates the same way).
    On a terminal, how many have run so far is shown on stderr."""
    tasks = [_Task(classical, mpcs, hexapod, which, feed.scenario(name, series), by_phase)
             for which in sets for name, series in SETS[which]().items()]
    # the longest series first, so that no core is left idle behind a minute-long one
    order = sorted(range(len(tasks)), key=lambda i: -tasks[i].scenario.t.size)
    ran: dict[int, tuple[str, list[Row]]] = {}
    if jobs > 1 and len(tasks) > 1:
        with WorkerPool(min(jobs, len(tasks))) as pool:
            for i, result in zip(order, pool.map(_run, [tasks[i] for i in order])):
                ran[i] = result
                _progress(len(ran), len(tasks))
    else:
        for i in order:
            ran[i] = _run(tasks[i])
            _progress(len(ran), len(tasks))
    done = [ran[i] for i in range(len(tasks))]
    out: dict[str, tuple[list[str], list[Row]]] = {which: ([], []) for which in sets}
    for task, (line, rows) in zip(tasks, done):
        out[task.which][0].append(line)
        out[task.which][1].extend(rows)
    return out


def _progress(done: int, total: int) -> None:
    """``done`` of ``total`` manoeuvres run, on stderr where that is a terminal (a log or
    the demo's output gets nothing)."""
    if sys.stderr.isatty():
        print(f'\rvariants: {done} of {total} manoeuvres run', end='\n' if done == total
              else '', file=sys.stderr, flush=True)


def known_ahead(series: tuple[np.ndarray, np.ndarray], from_road: bool,
                road_lead: float = 0.0) -> FromSpeed:
    """What a vehicle model knows ahead of a manoeuvre: its stop from its speed, and with
    ``from_road`` its lateral from the road where the manoeuvre follows the road's curves
    (a lane change or a slalom is the driver's: nothing of it is in the road), the curves
    shown ``road_lead`` s early (FromSpeed.road_lead).  The road is the clean series':
    a simulator's scene knows its road whatever noise the acceleration sent carries."""
    road = from_road and sc.follows_road(series)
    lane = sc.road_lateral(series)
    if road and lane is None:   # all of the lateral is the road's: the scene's, clean even
        lane = np.asarray(series[1], float)[:, 1]   # where the acceleration sent is noisy
    return FromSpeed(sc.initial_speed(series), road=road, road_lead=road_lead if road else 0.0,
                     road_lateral=lane if road else None)


# the sets the presets have been chosen on (README, "When a braking ends, from the speed")
CHOICE = ('shipped', 'variants', 'holdout', 'holdout2', 'holdout3', 'holdout4')


def set_names(text: str) -> list[str]:
    """--set's value: one set, several joined by commas, or ``choice`` (CHOICE)."""
    names = [n for part in text.split(',') for n in
             (CHOICE if part.strip() == 'choice' else (part.strip(),))]
    unknown = [repr(n) if not n else n for n in names if n not in SETS]
    if not names or unknown:
        raise argparse.ArgumentTypeError(
            f'unknown set {", ".join(unknown) or repr(text)} (sets: {", ".join(SETS)}, '
            'or choice: ' + ','.join(CHOICE) + ')')
    return names


def _report(classical: WashoutParams, mpcs: dict[str, MpcParams], sets: list[str],
            feed: Feed, jobs: int = 1, by_phase: bool = False) -> list[Row]:
    """Each set's lines and tallies; with more than one set, each under its name and the
    tallies summed at the end.  Returns every set's rows."""
    total = {label: [0, 0, 0] for label in mpcs}
    every: list[Row] = []
    runs = compare_sets(classical, mpcs, Hexapod(truck_cab_hexapod()), sets, feed, jobs,
                        by_phase)
    for which, (lines, rows) in runs.items():
        if len(sets) > 1:
            print(f'[{which}]')
        print('\n'.join(lines))
        for label, counts in tally(mpcs, rows).items():
            _tally_line(label, counts)
            total[label] = [a + b for a, b in zip(total[label], counts)]
        every.extend(rows)
    if len(sets) > 1:
        print(f'[{",".join(sets)}]')
        for label, counts in total.items():
            _tally_line(label, counts)
    return every


def _tally_line(label: str, counts: tuple[int, int, int] | list[int]) -> None:
    n, ok, both = counts
    print(f'{label}: {ok} of {n} axes meet the criteria, {both} of them with an RMS '
          'error below the classical filter\'s')


def _mpcs(specs: list[str]) -> dict[str, MpcParams]:
    """LABEL=PARAMS.yaml, PARAMS.yaml (its path the label) or "default", each label once
    (a second would silently replace the first's lines)."""
    out = {}
    for spec in specs or ['default']:
        label, eq, path = spec.partition('=')
        if not label.strip() or (eq and not path):
            raise ValueError(f'"{spec}": an MPC is LABEL=PARAMS.yaml, PARAMS.yaml or default')
        if label in out:
            raise ValueError(f'the label "{label}" is given twice')
        out[label] = MpcParams.defaults() if not path and label == 'default' else \
            load_mpc_params_file(path or label)
    return out


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog='variants', description=__doc__.split('\n\n')[0])
    ap.add_argument('classical', help='the tuned classical washout (tuned.yaml of tune)')
    ap.add_argument('mpc', nargs='*', help='LABEL=PARAMS.yaml of an MPC, or "default" '
                    '(default: the MPC defaults)')
    ap.add_argument('--set', dest='which', type=set_names, default=['variants'],
                    metavar='SET[,SET…]|choice',
                    help='one set, several joined by commas (each set\'s tallies, then their '
                    'sum), or choice: the six the presets were chosen on (shipped to '
                    'holdout4). variants: a check set (one number was chosen on it); holdout: '
                    'the first held-out set; holdout2: defined before a change made for '
                    'what holdout showed, never used for a choice; holdout3: defined '
                    'when the earlier sets were found to vary lateral manoeuvres by speed '
                    'alone (only their yaw), never used for a choice; holdout4: kinds of '
                    'manoeuvre no earlier set has, a check since; holdout5: those with other '
                    'numbers and brakings released at speed, looked at; holdout6: the same '
                    'kinds again, never used for a choice; holdout7: again, for the choice '
                    'after that; holdout8: the shipped kinds and those, run once as the '
                    'check of a choice not kept; holdout9: the same kinds again, run once as '
                    'the check of a choice; holdout10: again, run once as the check of the '
                    'roll held with the road\'s forecast; holdout11: again and more that follow '
                    'the road, run once as the check of the roll\'s look-ahead; holdout12: '
                    'again, run once as the check of the false cue\'s margin; holdout13: '
                    'lane changes within a curve, a new kind; holdout14: that kind with new '
                    'numbers; holdout15: holdout12\'s kinds again and more stop-and-go, run '
                    'once as the check of the spurious cue\'s share; holdout16: again, run '
                    'once as the check of the velocity\'s tracker; holdout17: again, for the '
                    'next choice, never used for one; shipped: the '
                    'shipped bags\' series '
                    '(default: variants)')
    ap.add_argument('--forecast-gain', type=float, default=1.0, metavar='G',
                    help='an MPC with a preview is fed a forecast whose change from now is '
                    'G times the true one (forecast_error.py; default 1: exact)')
    ap.add_argument('--forecast-stretch', type=float, default=1.0, metavar='S',
                    help='... and shows at τ ahead what comes at S·τ (> 1: early; default 1)')
    ap.add_argument('--forecast-reach', type=float, metavar='R',
                    help='... and ends R s ahead (default: the preview and 0.1 s beyond)')
    ap.add_argument('--forecast-axes', default='xyz', metavar='A',
                    help='... and gives these linear axes only (of xyz; default all): '
                    'the others are planned on the live prediction')
    ap.add_argument('--forecast-from-speed', action='store_true',
                    help='... or instead what each manoeuvre\'s speed tells (a braking\'s '
                    'stop within the preview, x only; motion_cueing.standstill): what '
                    'vehicle_input sends from odometry with stop_forecast_reach')
    ap.add_argument('--forecast-from-road', action='store_true',
                    help='... and, on a manoeuvre whose lateral acceleration is the road\'s '
                    '(its curves: accelerate_and_corner, the curves, the roundabouts), the '
                    'road\'s v²κ ahead on y (motion_cueing.road_preview): what vehicle_input '
                    'sends from odometry with road_topic, the lane ahead')
    ap.add_argument('--road-lead', type=float, default=0.0, metavar='D',
                    help='with --forecast-from-road: the road\'s curves shown D s before the '
                    'truck meets them (a driver off the road\'s timing: > 0 one who turns '
                    'in late, < 0 one who cuts in early; within ±2; default 0)')
    _add_noise_arguments(ap)
    ap.add_argument('--rows', metavar='ROWS.csv',
                    help='also write a row per MPC, manoeuvre and counted axis there, for '
                    'variants_diff (variant_rows.py)')
    ap.add_argument('--phases', action='store_true',
                    help='under each manoeuvre, every MPC axis that misses the criteria '
                    'phase by phase: each run of the vehicle\'s acceleration beyond 0.3 '
                    'm/s² of one sign (a pull-away, a braking, a swing), its peak and the '
                    'cue\'s, the lag that best correlates them there (phases.py)')
    ap.add_argument('--jobs', type=int, default=os.cpu_count() or 1, metavar='N',
                    help='processes the manoeuvres are shared among (the same lines and '
                    'rows as one; default: the cores, %(default)s here)')
    return ap


def _add_noise_arguments(ap: argparse.ArgumentParser) -> None:
    """The noise on what the cueing is sent: the acceleration's or the odometry's speed."""
    ap.add_argument('--input-noise', type=float, default=0.0, metavar='SIGMA',
                    help='white noise of this RMS (m/s²) on every manoeuvre\'s x and y '
                    'acceleration as sent to the cueing (seeded by its name), the criteria '
                    'against the vehicle\'s own: a sensor\'s or a vibration\'s '
                    '(input_noise.py; the MPC estimates it, input.noise_window, or is '
                    'told it, input.noise, and plans through it; default 0)')
    ap.add_argument('--speed-noise', type=float, default=0.0, metavar='SIGMA',
                    help='white noise of this RMS (m/s) on an odometry\'s forward and '
                    'lateral velocity, the acceleration sent what vehicle_input makes of it '
                    '(the noise estimated and tracked through), the speed a stop is forecast '
                    'from as noisy (input_noise.py, motion_cueing.odometry_rate; default 0)')
    ap.add_argument('--speed-differences', action='store_true',
                    help='with --speed-noise: the acceleration the velocity\'s backward '
                    'differences, as vehicle_input makes it with velocity_noise_window:=0 '
                    '(1 cm/s of noise gives 1.41 m/s² at 100 Hz)')
    ap.add_argument('--judge-smoothed', action='store_true',
                    help='with --speed-noise: the criteria against the noisy velocity\'s '
                    'smoothed rate, as evaluate judges a noisy Odometry bag, rather than '
                    'against the manoeuvre\'s own acceleration (how far the two verdicts '
                    'part: README, "A noisy Odometry bag offline")')


@offline_tool('variants')
def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        classical = load_params_file(args.classical)
        mpcs = _mpcs(args.mpc)
        error = ForecastError(args.forecast_gain, args.forecast_stretch, args.forecast_reach,
                              args.forecast_axes)
        known = '--forecast-from-road' if args.forecast_from_road else '--forecast-from-speed'
        if (args.forecast_from_speed or args.forecast_from_road) and not error.exact:
            raise ValueError(f'{known} is a forecast of its own: it takes no '
                             '--forecast-gain, -stretch, -reach or -axes')
        if args.road_lead != 0.0 and not args.forecast_from_road:
            raise ValueError('--road-lead is the road\'s forecast\'s: it needs '
                             '--forecast-from-road')
        FromSpeed(None, road=True, road_lead=args.road_lead)      # its range, before the run
        check_sigma(args.input_noise)                                # likewise
        check_sigma(args.speed_noise, '--speed-noise', 'm/s')
        if args.speed_differences and args.speed_noise <= 0.0:
            raise ValueError('--speed-differences is how a noisy speed is differenced: it '
                             'needs --speed-noise')
        if args.judge_smoothed and args.speed_noise <= 0.0:
            raise ValueError('--judge-smoothed judges against a noisy speed\'s smoothed '
                             'rate: it needs --speed-noise')
        if args.rows:
            check_rows_path(args.rows)
        if args.jobs < 1:
            raise ValueError(f'--jobs {args.jobs}: at least one process')
    except (OSError, ValueError, KeyError) as exc:
        return fail('variants', exc)
    feed = Feed(error, args.forecast_from_speed, args.forecast_from_road, args.road_lead,
                args.input_noise, args.speed_noise, args.speed_differences,
                args.judge_smoothed)
    rows = _report(classical, mpcs, args.which, feed, args.jobs, args.phases)
    if args.rows:
        try:
            write_rows(args.rows, rows)
        except OSError as exc:
            return fail('variants', exc)
    return 0


if __name__ == '__main__':
    sys.exit(main())
