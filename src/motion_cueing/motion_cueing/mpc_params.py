"""Parameters of the model predictive cueing (mpc.py): one table for the node, YAML files
and the tuner, in the manner of params.py.

Axes: x, y, z (REP 103, cab frame).  Weights multiply squared errors integrated over the
horizon (so their units are those of 1/(error² · s)); the ``weight.*`` ranges are wide and
log-mapped by the tuner, since a factor matters, not a difference.  Defaults: chosen by
hand on the shipped bags, then the weights that ``tune --algorithm mpc --fitness driver``
found on random_linear + braking (population 24 × 15; rounded), which met the criteria on
the same axes with a lower RMS error on random_linear x (README); meant to be tuned.  The
heave weights (z) were chosen by hand on road_bumps once its heave was made physical (a
quarter-car; the tuning bags have none): the earlier ones, a jerk weight 0.02 against a
force weight 0.3, kept the planned heave all but still.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from motion_common.constants import ANGULAR_VELOCITY_THRESHOLD
from motion_common.vestibular import PARAMETER_SETS

from .heave_feedthrough import FeedthroughParams
from .params import SETTING_BY_NAME, TEXT_SETTINGS, ParamSpec, as_float, check_settings
from .params import SPEC_BY_NAME as WASHOUT_SPECS
from .params import is_ros_own, load_params_and_settings, outside, unknown_message

AXES = ('x', 'y', 'z')
REFERENCES = ('trend', 'decay', 'hold')   # live predictions of the input over the horizon
COMPARES = ('specific_force', 'perceived')   # what the cost compares
LEAD_SERVES = {'x': 'the longitudinal specific force and the pitch rate',
               'y': 'the lateral specific force, the roll and the yaw rate',
               'z': 'the heave'}


def _mpc_specs() -> list[ParamSpec]:
    s: list[ParamSpec] = []
    for i, ax in enumerate(AXES):   # the same scaling as the washout's (eq. 3), so J compares
        w = WASHOUT_SPECS[f'translation.{ax}.a_max']
        s.append(ParamSpec(w.name, 'a_max', i, w.default, w.low, w.high, w.unit,
                           w.description))
    for name, attr, default, low, high, unit, desc in (
            ('weight.specific_force', 'w_force', (1.0, 0.75, 1.0), 1e-4, 1e4, '1/(m^2 s^3)',
             'weight of the specific-force error against the vehicle\'s'),
            ('weight.position', 'w_position', (0.7, 0.6, 0.3), 1e-4, 1e4, '1/(m^2 s)',
             'weight pulling the platform\'s translation towards neutral'),
            ('weight.velocity', 'w_velocity', (0.85, 0.4, 0.3), 1e-4, 1e4, 's/m^2',
             'weight pulling the platform\'s translational velocity towards zero'),
            ('weight.jerk', 'w_jerk', (0.02, 0.02, 0.001), 1e-6, 1e2, 's^3/m^2',
             'weight of the change of the platform\'s acceleration (smoothness)')):
        for i, ax in enumerate(AXES):
            s.append(ParamSpec(f'{name}.{ax}', attr, i, default[i], low, high, unit,
                               f'{desc} ({ax})'))
    for i, ax in enumerate(AXES):   # not a gene: the GA's genome and its results unchanged
        s.append(ParamSpec(f'weight.jerk_forecast.{ax}', 'w_jerk_forecast', i, 0.0, 0.0, 1e2,
                           's^3/m^2', 'weight.jerk of a plan whose forecast gives this '
                           f'axis ({ax}; 0: weight.jerk\'s): where the level ahead is known '
                           'a smooth cue costs its timing nothing', tunable=False))
    for name, attr, default, low, high, unit, desc in (
            ('weight.tilt_rate', 'w_tilt_rate', 20.0, 1e-3, 1e5, 's/rad^2',
             'weight of the tilt rate against the vehicle\'s roll and pitch rate (a false '
             'rotation cue above the 3 deg/s threshold)'),
            ('weight.tilt', 'w_tilt', 0.1, 1e-5, 1e3, '1/(rad^2 s)',
             'weight pulling the tilt towards level'),
            ('weight.yaw_rate', 'w_yaw_rate', 2.3, 1e-4, 1e4, 's/rad^2',
             'weight of the yaw rate error against the vehicle\'s'),
            ('weight.yaw', 'w_yaw', 1.0, 1e-4, 1e4, '1/(rad^2 s)',
             'weight pulling the yaw towards neutral'),
            ('weight.effort', 'w_effort', 1e-3, 1e-7, 1e2, 's^3/m^2',
             'weight of the translational acceleration itself (input effort)'),
            ('horizon', 'horizon', 2.0, 0.3, 6.0, 's',
             'length of the prediction horizon'),
            ('steps', 'steps', 12.0, 4.0, 30.0, '1',
             'intervals of the horizon (the first lasts control_period, the rest grow '
             'geometrically to fill the horizon)'),
            ('control_period', 'control_period', 0.05, 0.005, 0.2, 's',
             'how often the plan is made again; the first input is held in between'),
            ('prediction_hold_after', 'hold_after', 0.5, 0.0, 10.0, 's',
             'how long the input must stay within 0.05 m/s² + 5 % of a level before it '
             'counts as held'),):
        s.append(ParamSpec(name, attr, None, default, low, high, unit, desc))
    for i, ax in enumerate(AXES):
        s.append(ParamSpec(f'prediction_lead.{ax}', 'lead', i, 0.13, 0.0, 0.5, 's',
                           f'lag planned ahead for, on {LEAD_SERVES[ax]}: the reference '
                           'over the horizon is the prediction this much later (the actuators, '
                           '2ζ/ω ≈ 36 ms, and the held input, half a control period; '
                           '0.13 s: the braking\'s delay 0.28 s at 0 → 0.14 s, measured '
                           'before the pose was commanded ahead of the actuators\' lag, '
                           'which takes 0.02-0.04 s more off)'))
    s += _prediction_specs()
    s.append(ParamSpec('prediction_persistence_speeding_up', 'persistence_speeding_up', None,
                       1.0, 0.0, 1.0, '1', 'share of prediction_persistence.x that holds while '
                       'the vehicle speeds up (x input > 0, driving forward): a truck\'s '
                       'pull-away is power-limited (a = P/(m·v) falls as it gathers speed) and '
                       'ends where '
                       'the driver has the speed wanted, where a braking\'s level is held to '
                       'the stop; 1: the same both ways', tunable=False))
    s.append(ParamSpec('weight.false_cue', 'w_false', None, 3.0, 0.0, 1e5, '1/(m^2 s^3)',
                       'weight of a specific force felt (beyond the 0.1 m/s^2 threshold, x '
                       'and y) opposite to the predicted vehicle\'s, or where it predicts '
                       'none, on top of its error; 0: off (no slack variables in the QP)',
                       tunable=False))
    s.append(ParamSpec('false_cue.margin', 'false_margin', None, 0.01, 0.0, 0.09, 'm/s^2',
                       'how far below the 0.1 m/s^2 threshold weight.false_cue begins: the '
                       'plan holds a cue it must not feel at that bound, and the chain lies '
                       'beyond the linear plan there by 0.003-0.005 m/s^2 (median) and '
                       '0.009-0.012 (90th percentile; random_linear), so that at 0 such a cue '
                       'is felt; 0: at the threshold', tunable=False))
    s.append(ParamSpec('false_cue.spurious_share', 'false_spurious', None, 0.5, 0.0, 1.0, '1',
                       'the share of weight.false_cue a cue costs where the predicted '
                       'vehicle\'s x and y are nil (spurious: a tilt coming back, a platform '
                       'making room), rising to the whole weight as the larger reaches the '
                       '0.1 m/s^2 threshold (a cue the wrong way): below 1 the plan lets a '
                       'tilt\'s return be felt a little rather than run the platform to a '
                       'stop, where the next braking finds no room and is felt the wrong way '
                       '(stop-and-go); 1: as much as a cue the wrong way', tunable=False))
    s.append(ParamSpec('weight.specific_force_rate', 'w_force_rate', None, 0.0, 0.0, 1e4,
                       '1/(m^2 s)',
                       'weight of the specific force\'s (x, y) rate-of-change error against '
                       'the vehicle\'s, between the horizon\'s intervals within '
                       'prediction_preview (where a forecast gives the reference): a cue held '
                       'below a level out of reach falls when the vehicle\'s does, not only '
                       'once it is below the cue (the paper\'s J weighs the error\'s jerk, '
                       'q2); 0: off, and no effect without a preview', tunable=False))
    # what the vehicle model knows ahead: a property of the simulator, not tuned
    s.append(ParamSpec('prediction_preview', 'preview', None, 0.0, 0.0, 5.0, 's', 'how far '
                       'ahead a forecast of the vehicle\'s acceleration (forecast_topic live; '
                       'the bag\'s own future offline) is trusted: over it the reference is '
                       'the forecast, beyond it the trend prediction carries on from the '
                       'forecast\'s end; 0: no forecast (a truck\'s air brakes give a '
                       'vehicle model up to 0.45 s, README)',
                       tunable=False))
    s.append(ParamSpec('prediction_forecast_deviation', 'forecast_deviation', None, 1.0, 0.0,
                       1.0, '1', 'share of the present\'s deviation from the forecast (the '
                       'input now against the forecast at now, per axis) carried on over the '
                       'forecast, fading with prediction_decay, as the live prediction carries '
                       'the present: a forecast of part of the vehicle\'s motion (the road\'s '
                       'curve) then leaves the driver\'s own (a lane change in the curve) to '
                       'the prediction; nothing changes where the forecast agrees with the '
                       'present; 0: the forecast alone', tunable=False))
    return s + _input_specs() + _heave_specs() + _limit_specs()


def _input_specs() -> list[ParamSpec]:
    """What the input's noise is (input_tracker.py): a property of the vehicle model or
    sensor that sends it, not tuned."""
    return [ParamSpec('input.noise', 'input_noise', None, 0.0, 0.0, 2.0, 'm/s^2',
                      'RMS of the noise on the vehicle\'s x and y acceleration (a sensor\'s, '
                      'a vibration the platform is not to follow): the live prediction then '
                      'plans on their level and rate of change tracked through it (an alpha-'
                      'beta filter), and counts a level as held within 3 times the noise '
                      'left on it; 0: off, the samples as they come.  With input.noise_window '
                      '> 0 (the default) only until its first estimate', tunable=False),
            ParamSpec('input.variability', 'input_variability', None, 50.0, 0.1, 1e4,
                      'm/s^4', 'how fast the rate of change of the vehicle\'s acceleration '
                      'changes, for the tracker of input.noise (with the noise it sets how '
                      'quickly the tracked level follows: natural frequency '
                      'sqrt(variability/noise), 12.9 rad/s at 50 and 0.3; chosen on the '
                      'choice sets with 0.3 m/s² of noise over 10, 20, 50, 100)',
                      tunable=False),
            ParamSpec('input.noise_window', 'input_noise_window', None, 2.0, 0.0, 60.0, 's',
                      'estimate the noise\'s RMS online over this window (the median '
                      'magnitude of x and y\'s second differences, robust to a step\'s '
                      'edge): the tracker then runs on the estimate, input.noise only until '
                      'the first one (0.5 s in at 100 Hz), and is off while it is below '
                      '0.01 m/s^2 (on again above 0.02: a clean input is planned on as it '
                      'comes, to the bit); 0: input.noise as set, fixed (chosen on the '
                      'choice sets with 0.1-0.3 m/s^2 of noise over 1, 2, 4, 8 s)',
                      tunable=False)]


def _prediction_specs() -> list[ParamSpec]:
    """The live prediction's per-axis numbers: per axis since a forecast may give one axis
    and not the other (mpc_standstill.yaml: x from the speed, y on the live prediction)."""
    out: list[ParamSpec] = []
    for i, ax in enumerate(AXES):
        out.append(ParamSpec(f'prediction_decay.{ax}', 'decay', i, 0.8, 0.02, 5.0, 's',
                             f'on {LEAD_SERVES[ax]}: time constant with which the predicted '
                             'input fades over the horizon'))
        out.append(ParamSpec(f'prediction_trend.{ax}', 'trend', i, 0.5, 0.0, 5.0, 's',
                             f'on {ax}: how far the input\'s present rate of change is carried '
                             'on (reference:=trend: a + ȧ·τ_t·(1 − e^(−τ/τ_t)), then decaying)'))
        out.append(ParamSpec(f'prediction_persistence.{ax}', 'persistence', i, 0.0, 0.0, 5.0,
                             '1', f'on {ax}: how much longer a held level is expected to last '
                             'per second it has been held: its fade time constant becomes '
                             'prediction_decay + this × (time held − prediction_hold_after); '
                             '0: off (reference:=trend and decay)'))
    return out


def _heave_specs() -> list[ParamSpec]:
    """The heave feedthrough (heave_feedthrough.py) and the actuators' model the command
    is led by: properties of the platform and of the split, not tuned (the tuning bags have
    no heave)."""
    return [ParamSpec('heave.split_frequency', 'heave_split', None, 1.0, 0.0, 10.0, 'Hz',
                      'above it the vehicle\'s heave goes straight to the platform (led by '
                      'the actuators\' lag), below it the MPC plans it; 0: the MPC plans '
                      'all of it', tunable=False),
            ParamSpec('heave.feedthrough_limit', 'heave_limit', None, 0.015, 0.0, 0.05, 'm',
                      'largest heave command offset of the feedthrough (within the stroke '
                      'margin; its displacement fades out smoothly at 2/3 of it)',
                      tunable=False),
            ParamSpec('actuator.omega', 'actuator_omega', None, 38.9, 1.0, 500.0, 'rad/s',
                      'natural frequency of the actuators\' position loop (identified from '
                      'the hydraulic tier; the feedthrough commands ahead of its lag)',
                      tunable=False),
            ParamSpec('actuator.zeta', 'actuator_zeta', None, 0.7, 0.05, 5.0, '1',
                      'damping ratio of the actuators\' position loop', tunable=False),
            ParamSpec('actuator.lag_compensation', 'lag_compensation', None, 1.0, 0.0, 1.0,
                      '1', 'share of the actuators\' lag the plan\'s pose is commanded '
                      'ahead of (h_cmd = q + k(2ζ/ω q̇ + q̈/ω²)); the heave feedthrough is '
                      'always led in full', tunable=False)]


def _limit_specs() -> list[ParamSpec]:
    """The hard limits of the plan: not tuned."""
    return [ParamSpec('tilt.rate_limit', 'tilt_rate_limit', None, ANGULAR_VELOCITY_THRESHOLD,
                      1e-3, math.radians(30.0), 'rad/s', 'largest tilt rate (hard; 3 deg/s is '
                      'the angular velocity perception threshold, Table 1)', tunable=False),
            ParamSpec('tilt.return_rate_limit', 'tilt_return_rate_limit', None,
                      ANGULAR_VELOCITY_THRESHOLD, 1e-3, math.radians(30.0), 'rad/s',
                      'largest tilt rate back towards level (hard; never below '
                      'tilt.rate_limit, which it equals by default): above it a tilt that '
                      'sustained a level goes sooner when the level ends, at the price of a '
                      'rotation above the 3 deg/s threshold while it goes', tunable=False),
            ParamSpec('tilt.felt_rate_limit', 'tilt_felt_rate_limit', None, 0.0, 0.0,
                      math.radians(30.0), 'rad/s',
                      'largest tilt rate as the canals perceive it (hard, where the tilt '
                      'rate limit can reach it; the canal model of vestibular_model over the '
                      'horizon): a tilt that reverses after a long one is felt above the '
                      'rate itself (the canal\'s aftereffect); 0: off', tunable=False),
            ParamSpec('tilt.lookahead', 'tilt_lookahead', None, 0.0, 0.0, 10.0, 's',
                      'how far beyond the horizon a forecast bounds the tilt at its end: '
                      'there it must be able, at tilt.rate_limit, to reach by each later '
                      'time the tilt that time\'s specific force asks the other way (a '
                      'curve\'s reversal the road shows); the forecast must reach the horizon '
                      'and this; 0: off', tunable=False),
            *(ParamSpec(f'tilt.{ax}.max_angle', 'tilt_max_angle', i, math.radians(20.0),
                        math.radians(1.0), math.radians(30.0), 'rad',
                        f'largest {rot} angle, the tilt that gives the {ax} specific force '
                        '(hard)', tunable=False)
              for i, (ax, rot) in enumerate((('x', 'pitch'), ('y', 'roll')))),
            ParamSpec('limit.accel', 'accel_limit', None, 6.0, 0.1, 20.0, 'm/s^2', 'largest '
                      'translational acceleration of the platform (hard)', tunable=False),
            ParamSpec('limit.velocity', 'velocity_limit', None, 0.8, 0.01, 5.0, 'm/s', 'largest '
                      'translational velocity of the platform (hard)', tunable=False),
            ParamSpec('limit.yaw_accel', 'yaw_accel_limit', None, 2.0, 0.01, 50.0, 'rad/s^2',
                      'largest yaw acceleration (hard)', tunable=False),
            ParamSpec('limit.yaw_rate_error', 'yaw_rate_error_limit', None,
                      ANGULAR_VELOCITY_THRESHOLD, 1e-3, math.radians(30.0), 'rad/s',
                      'largest difference between the platform\'s yaw rate and the '
                      'vehicle\'s predicted one (hard, where the yaw acceleration limit can '
                      'reach it; 3 deg/s, the angular velocity threshold of Table 1: without '
                      'it the plan yawed up to 9.8 deg/s on random_linear, which has no yaw, '
                      'to make room in the workspace)', tunable=False),
            ParamSpec('limit.stroke_margin', 'stroke_margin', None, 0.02, 0.0, 0.2, 'm', 'extra '
                      'margin on every actuator\'s stroke for the linearised workspace',
                      tunable=False)]


SPECS: tuple[ParamSpec, ...] = tuple(_mpc_specs())
SPEC_BY_NAME: dict[str, ParamSpec] = {p.name: p for p in SPECS}
VECTOR_FIELDS = {'a_max': 3, 'w_force': 3, 'w_position': 3, 'w_velocity': 3, 'w_jerk': 3,
                 'w_jerk_forecast': 3, 'lead': 3, 'decay': 3, 'trend': 3, 'persistence': 3,
                 'tilt_max_angle': 2}
# Names of earlier files standing for several of today's: a file written before the lead
# and the tilt limit were split per axis sets them all (an axis's own name, given as
# well, wins); tune's tuned.yaml and the presets of that time load unchanged.
ALIASES = {'prediction_lead': ('prediction_lead.x', 'prediction_lead.y', 'prediction_lead.z'),
           **{f'prediction_{name}': tuple(f'prediction_{name}.{ax}' for ax in AXES)
              for name in ('decay', 'trend', 'persistence')},
           'tilt.max_angle': ('tilt.x.max_angle', 'tilt.y.max_angle')}
# text parameters: default, allowed values, description
TEXT_SPECS = {
    'reference': ('trend', REFERENCES, 'prediction of the input over the horizon'),
    'compare': ('specific_force', COMPARES, 'what the cost compares with the vehicle\'s: '
                'the raw specific force and angular velocity, or what the driver perceives '
                'of them (otolith and canal models, mpc_perception.py)'),
    'vestibular_model': ('reid_nahon', tuple(PARAMETER_SETS), 'vestibular parameter set of '
                         'compare:=perceived'),
}
TEXT = {k: v[0] for k, v in TEXT_SPECS.items()}


@dataclass(frozen=True)
class MpcParams:
    """One MPC parameter set: vectors (3,) over x, y, z, scalars as floats."""

    a_max: np.ndarray
    w_force: np.ndarray
    w_position: np.ndarray
    w_velocity: np.ndarray
    w_jerk: np.ndarray
    w_jerk_forecast: np.ndarray     # (3,) w_jerk where a forecast gives the axis; 0: w_jerk
    w_tilt_rate: float
    w_tilt: float
    w_yaw_rate: float
    w_yaw: float
    w_effort: float
    w_false: float
    false_margin: float
    false_spurious: float
    w_force_rate: float
    horizon: float
    steps: float
    control_period: float
    decay: np.ndarray
    lead: np.ndarray
    trend: np.ndarray
    persistence: np.ndarray
    hold_after: float
    persistence_speeding_up: float
    preview: float
    forecast_deviation: float
    input_noise: float
    input_variability: float
    input_noise_window: float
    heave_split: float
    heave_limit: float
    actuator_omega: float
    actuator_zeta: float
    lag_compensation: float
    tilt_rate_limit: float
    tilt_return_rate_limit: float
    tilt_felt_rate_limit: float
    tilt_lookahead: float
    tilt_max_angle: np.ndarray
    accel_limit: float
    velocity_limit: float
    yaw_accel_limit: float
    yaw_rate_error_limit: float
    stroke_margin: float
    reference: str = 'trend'
    compare: str = 'specific_force'
    vestibular_model: str = 'reid_nahon'

    @staticmethod
    def defaults() -> 'MpcParams':
        return MpcParams(**_values_to_fields({}))

    def get(self, name: str) -> float:
        """A parameter's value by its ROS name; an earlier name (ALIASES) gives its first
        axis's."""
        p = spec_of(name)
        v = getattr(self, p.attr)
        return float(v if p.index is None else v[p.index])

    def as_dict(self) -> dict[str, float]:
        return {p.name: self.get(p.name) for p in SPECS}

    def text_values(self) -> dict[str, str]:
        return {k: getattr(self, k) for k in TEXT}

    def with_values(self, values: Mapping[str, Any]) -> 'MpcParams':
        """A copy with some parameters (by ROS name, or ``reference``) changed; validated."""
        merged = {**self.as_dict(), **self.text_values(), **expand_aliases(values)}
        return MpcParams(**_values_to_fields(merged))

    @property
    def forecast_span(self) -> float:
        """How far ahead (s) a forecast is used: the preview, or with tilt.lookahead the
        horizon and that beyond it (0: none)."""
        if self.preview <= 0.0:
            return 0.0
        if self.tilt_lookahead <= 0.0:
            return self.preview
        return max(self.preview, self.horizon + self.tilt_lookahead)

    def feedthrough(self) -> FeedthroughParams:
        """The heave feedthrough's parameters (heave_feedthrough.py)."""
        return FeedthroughParams(self.heave_split, self.heave_limit,
                                 self.actuator_omega, self.actuator_zeta)

    @property
    def intervals(self) -> np.ndarray:
        """The horizon's interval lengths (s): control_period, then geometric growth."""
        return horizon_grid(self.horizon, int(round(self.steps)), self.control_period)


def _values_to_fields(values: Mapping[str, Any]) -> dict[str, Any]:
    """Validated fields from {ROS name: value}; defaults where not given."""
    values = expand_aliases(values)
    unknown = [k for k in values if k not in SPEC_BY_NAME and k not in TEXT]
    if unknown:
        raise ValueError('unknown MPC parameter(s): ' + ', '.join(sorted(unknown)))
    out: dict[str, Any] = {f: np.zeros(k) for f, k in VECTOR_FIELDS.items()}
    for p in SPECS:
        v = as_float(p.name, values.get(p.name, p.default))
        if not (math.isfinite(v) and p.low <= v <= p.high):
            raise outside(p.name, v, p.low, p.high, p.unit)
        if p.index is None:
            out[p.attr] = v
        else:
            out[p.attr][p.index] = v
    for name, (default, allowed, _) in TEXT_SPECS.items():
        v = values.get(name, default)
        if v not in allowed:
            raise ValueError(f'{name} must be one of {", ".join(allowed)}, got {v!r}')
        out[name] = v
    if out['heave_limit'] > out['stroke_margin']:
        raise ValueError('heave.feedthrough_limit must be within limit.stroke_margin (the '
                         'plan keeps that room for it)')
    if out['control_period'] * 2 > out['horizon']:
        raise ValueError('horizon must be at least twice the control_period')
    return out


def spec_of(name: str) -> ParamSpec:
    """The spec of a parameter by its ROS name; an earlier name (ALIASES): its first
    axis's, whose range all of them share."""
    return SPEC_BY_NAME[ALIASES[name][0] if name in ALIASES else name]


def alias_value(old: str, value: Any) -> float:
    """The value of an earlier name (ALIASES), checked as the per-axis ones it stands for
    and refused under the name the user wrote."""
    spec = SPEC_BY_NAME[ALIASES[old][0]]
    v = as_float(old, value)
    if not (math.isfinite(v) and spec.low <= v <= spec.high):
        raise outside(old, v, spec.low, spec.high, spec.unit)
    return v


def expand_aliases(values: Mapping[str, Any]) -> dict[str, Any]:
    """``values`` with every name of ALIASES replaced by the per-axis names it stands for
    (where those are not given themselves)."""
    out = {k: v for k, v in values.items() if k not in ALIASES}
    for old, new in ALIASES.items():
        if old in values:
            v = alias_value(old, values[old])
            for name in new:
                out.setdefault(name, v)
    return out


def horizon_grid(horizon: float, steps: int, first: float) -> np.ndarray:
    """``steps`` interval lengths summing to ``horizon``, the first ``first`` s and each
    next one ρ times the last (ρ ≥ 1 found by bisection; ρ = 1 when the grid is uniform)."""
    steps = max(2, int(steps))
    if first * steps >= horizon:
        return np.full(steps, horizon / steps)
    lo, hi = 1.0, 10.0
    for _ in range(80):
        rho = 0.5 * (lo + hi)
        total = first * (rho ** steps - 1.0) / (rho - 1.0)
        lo, hi = (rho, hi) if total < horizon else (lo, rho)
    h = first * rho ** np.arange(steps)
    h[1:] *= (horizon - first) / h[1:].sum()      # the first interval is exactly ``first``
    return h


# Parameters of the mpc_cueing node that are neither the MPC's nor the shared settings
NODE_TEXT = {'solver': 'daqp'}
NODE_NUMBERS = {'step_budget': (0.02, 0.0, 1.0, 's', 'longest a solve may take; a slower '
                                'one is not used (the previous plan goes on) and counted')}
KNOWN = (tuple(SPEC_BY_NAME) + tuple(ALIASES) + tuple(TEXT) + tuple(SETTING_BY_NAME)
         + tuple(TEXT_SETTINGS) + tuple(NODE_TEXT) + tuple(NODE_NUMBERS))


def validate(values: Mapping[str, Any]) -> tuple[MpcParams, dict[str, float]]:
    """The one validation of MPC parameters, for the mpc_cueing node and the tools: the
    MPC's own, the node settings it shares with the washout (checked as the washout's),
    ROS's own keys ignored, an unknown key refused naming the closest known one."""
    unknown = [k for k in values if k not in KNOWN and not is_ros_own(k)]
    if unknown:
        raise ValueError(unknown_message(unknown, KNOWN, 'MPC'))
    settings = {s.name: as_float(s.name, values.get(s.name, s.default))
                for s in SETTING_BY_NAME.values()}
    check_settings(settings)
    mine = {k: v for k, v in values.items()
            if k in SPEC_BY_NAME or k in TEXT or k in ALIASES}
    return MpcParams.defaults().with_values(mine), settings


def load_mpc_params_file(path: str, node_name: str = 'mpc_cueing') -> MpcParams:
    """MPC parameters from a ROS 2 parameter file (``tune --algorithm mpc`` writes one)."""
    return load_params_and_settings(path, node_name, validate)[0]
