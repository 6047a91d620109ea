"""Washout parameters: one table that the node, the YAML files and the tuner share.

Each parameter has a flat ROS name (``translation.x.a_max``), an SI unit, a default, a
closed valid range and a description.  :class:`WashoutParams` holds them as numpy arrays,
optionally with a leading candidate dimension, which is what the vectorised filter takes.

Axes: translation x, y, z (REP 103, cab frame: forward, left, up); rotation roll, pitch, yaw
(about x, y, z).  Tilt coordination: the x channel drives pitch, the y channel drives roll.

Default values: a starting point for a hydraulic hexapod with about ±0.25 m of surge and
sway travel, meant to be tuned (washout_tuner).  Cut-off frequencies of 1-3 rad/s are the
usual range for the classical washout (Reid & Nahon 1985; Jamson 2010, ch. 2); the tilt
rate limit of 3 °/s is the paper's Table 1 angular velocity threshold; ζ = 1 is fixed by
eqs. 2 and 6 and is not a parameter.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field, fields, replace
from typing import Any, Iterable, Mapping

import numpy as np
import yaml

from motion_common.constants import (ANGULAR_ACCELERATION_THRESHOLD,
                                     ANGULAR_VELOCITY_THRESHOLD,
                                     TRANSLATIONAL_ACCELERATION_THRESHOLD)

TRANSLATION_AXES = ('x', 'y', 'z')
ROTATION_AXES = ('roll', 'pitch', 'yaw')
TILT_AXES = ('x', 'y')  # x → pitch, y → roll


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter of the washout."""

    name: str
    attr: str          # WashoutParams field
    index: int | None  # index into that field's last axis, None for scalars
    default: float
    low: float
    high: float
    unit: str
    description: str
    tunable: bool = True


def _specs() -> list[ParamSpec]:
    s: list[ParamSpec] = []
    a_max = {'x': 4.0, 'y': 4.0, 'z': 2.0}
    for i, ax in enumerate(TRANSLATION_AXES):
        s.append(ParamSpec(f'translation.{ax}.a_max', 'a_max', i, a_max[ax], 0.05, 20.0,
                           'm/s^2', f'tanh scaling limit of the {ax} acceleration (eq. 3): '
                           'the scaled value never exceeds it'))
    omega_hp = (1.5, 1.5, 2.0, 1.5, 1.5, 1.5)
    omega_w = (2.0, 2.0, 2.5, 2.0, 2.0, 2.0)
    gain = (1.0, 1.0, 1.0, 1.0, 1.0, 1.0)
    for i, ax in enumerate(TRANSLATION_AXES + ROTATION_AXES):
        group = 'translation' if i < 3 else 'rotation'
        what = 'acceleration' if i < 3 else 'angular acceleration'
        s.append(ParamSpec(f'{group}.{ax}.omega_hp', 'omega_hp', i, omega_hp[i], 0.05, 20.0,
                           'rad/s', f'cut-off ω_ch of the first-order filter that splits '
                           f'off the high-frequency {ax} {what} (eq. 4)'))
        s.append(ParamSpec(f'{group}.{ax}.omega_washout', 'omega_washout', i, omega_w[i],
                           0.05, 20.0, 'rad/s', f'washout frequency ω_cw of the {ax} '
                           'double integration (eq. 5, ζ_w = 1)'))
        s.append(ParamSpec(f'{group}.{ax}.onset_gain', 'onset_gain', i, gain[i], 0.0, 2.0,
                           '1', f'onset gain K = k·ω_cw² of the {ax} channel (eq. 5; '
                           'the paper\'s k = K/ω_cw² in s²): 1 reproduces the onset '
                           'one to one'))
    for i, ax in enumerate(ROTATION_AXES):
        s.append(ParamSpec(f'rotation.{ax}.alpha_max', 'alpha_max', i, 2.0, 0.01, 50.0,
                           'rad/s^2', f'tanh scaling limit of the {ax} angular '
                           'acceleration'))
    for i, ax in enumerate(TILT_AXES):
        rot = 'pitch' if ax == 'x' else 'roll'
        s.append(ParamSpec(f'tilt.{ax}.omega', 'omega_tilt', i, 2.0, 0.05, 20.0, 'rad/s',
                           f'cut-off ω_cl of the third-order tilt coordination filter '
                           f'from the {ax} acceleration to {rot} (eq. 1, ζ_l = 1)'))
    s.append(ParamSpec('tilt.rate_limit', 'tilt_rate_limit', None, ANGULAR_VELOCITY_THRESHOLD, 0.0,
                       math.radians(30.0), 'rad/s', 'largest tilt-coordination rate; '
                       '3 °/s is the angular velocity perception threshold (Table 1); '
                       '0 switches the limit off', tunable=False))
    s.append(ParamSpec('tilt.max_angle', 'tilt_max_angle', None, math.radians(20.0),
                       math.radians(1.0), math.radians(30.0), 'rad',
                       'largest tilt-coordination angle (the paper: up to about 20°)',
                       tunable=False))
    return s


SPECS: tuple[ParamSpec, ...] = tuple(_specs())
SPEC_BY_NAME: dict[str, ParamSpec] = {p.name: p for p in SPECS}


def _default(attr: str, n: int) -> np.ndarray:
    out = np.zeros(n)
    for p in SPECS:
        if p.attr == attr:
            out[p.index] = p.default
    return out


@dataclass(frozen=True)
class WashoutParams:
    """Washout parameters as arrays; every field may carry leading candidate dimensions.

    a_max (..., 3) m/s²; alpha_max (..., 3) rad/s²; omega_hp, omega_washout, onset_gain
    (..., 6) over x, y, z, roll, pitch, yaw; omega_tilt (..., 2) over x→pitch, y→roll;
    tilt_rate_limit (...) rad/s (0 = off); tilt_max_angle (...) rad.
    """

    a_max: np.ndarray = field(default_factory=lambda: _default('a_max', 3))
    alpha_max: np.ndarray = field(default_factory=lambda: _default('alpha_max', 3))
    omega_hp: np.ndarray = field(default_factory=lambda: _default('omega_hp', 6))
    omega_washout: np.ndarray = field(default_factory=lambda: _default('omega_washout', 6))
    onset_gain: np.ndarray = field(default_factory=lambda: _default('onset_gain', 6))
    omega_tilt: np.ndarray = field(default_factory=lambda: _default('omega_tilt', 2))
    tilt_rate_limit: np.ndarray = field(
        default_factory=lambda: np.array(SPEC_BY_NAME['tilt.rate_limit'].default))
    tilt_max_angle: np.ndarray = field(
        default_factory=lambda: np.array(SPEC_BY_NAME['tilt.max_angle'].default))

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, np.asarray(getattr(self, f.name), dtype=float))
        self.validate()

    @property
    def batch_shape(self) -> tuple[int, ...]:
        return self.tilt_rate_limit.shape

    def validate(self) -> None:
        """Raise ValueError naming the first parameter that is not finite or out of range."""
        for p in SPECS:
            v = getattr(self, p.attr)
            v = v if p.index is None else v[..., p.index]
            if not np.all(np.isfinite(v)):
                raise ValueError(f'{p.name} must be finite')
            if np.any(v < p.low) or np.any(v > p.high):
                bad = np.asarray(v).ravel()
                bad = bad[(bad < p.low) | (bad > p.high)][0]
                raise outside(p.name, bad, p.low, p.high, p.unit)

    def get(self, name: str) -> float:
        p = SPEC_BY_NAME[name]
        v = getattr(self, p.attr)
        return float(v if p.index is None else v[..., p.index])

    def with_values(self, values: Mapping[str, float]) -> 'WashoutParams':
        """A copy with some parameters (by ROS name) changed; validated."""
        changes: dict[str, np.ndarray] = {}
        for name, value in values.items():
            if name not in SPEC_BY_NAME:
                raise KeyError(f'unknown washout parameter {name!r}')
            p = SPEC_BY_NAME[name]
            arr = changes.get(p.attr, np.array(getattr(self, p.attr), copy=True))
            if p.index is None:
                arr = np.broadcast_to(np.asarray(value, dtype=float), arr.shape).copy()
            else:
                arr[..., p.index] = value
            changes[p.attr] = arr
        return replace(self, **changes)

    def as_dict(self) -> dict[str, float]:
        """Flat {ROS name: value} of a single (unbatched) parameter set."""
        if self.batch_shape != ():
            raise ValueError('as_dict needs a single parameter set, not a batch')
        return {p.name: self.get(p.name) for p in SPECS}

    @staticmethod
    def stack(sets: Iterable['WashoutParams']) -> 'WashoutParams':
        """A batch (N, ...) from N single parameter sets."""
        sets = list(sets)
        return WashoutParams(**{f.name: np.stack([getattr(s, f.name) for s in sets])
                                for f in fields(WashoutParams)})

    def repeat(self, n: int) -> 'WashoutParams':
        """A batch (n, ...) of n copies of this single set."""
        if self.batch_shape != ():
            raise ValueError('repeat needs a single parameter set, not a batch')
        return WashoutParams(**{f.name: np.repeat(getattr(self, f.name)[None], n, axis=0)
                                for f in fields(WashoutParams)})

    def candidate(self, i: int) -> 'WashoutParams':
        """The i-th set of a batch."""
        return WashoutParams(**{f.name: getattr(self, f.name)[i]
                                for f in fields(WashoutParams)})


@dataclass(frozen=True)
class SettingSpec:
    """A setting of the washout node that is not a filter parameter."""

    name: str
    default: float
    low: float
    high: float
    unit: str
    description: str
    read_only: bool = False


# Defaults of the return to neutral: Table 1 with a 10 % margin (neutral_return.py)
SETTINGS: tuple[SettingSpec, ...] = (
    SettingSpec('input_timeout', 0.2, 0.01, 10.0, 's', 'no valid input for this long → '
                'smooth return to neutral; input that comes back resumes cueing at once'),
    SettingSpec('max_dt', 0.05, 0.001, 1.0, 's', 'largest time step taken from stamps; '
                'longer steps are clipped (must not exceed input_timeout)'),
    SettingSpec('max_input_accel', 50.0, 1.0, 1000.0, 'm/s^2', 'linear accelerations '
                'above this are refused as absurd'),
    SettingSpec('max_input_angular_accel', 50.0, 1.0, 1000.0, 'rad/s^2', 'angular '
                'accelerations above this are refused as absurd'),
    SettingSpec('return_max_accel', 0.9 * TRANSLATIONAL_ACCELERATION_THRESHOLD, 0.001, 2.0,
                'm/s^2', 'largest acceleration of the return to neutral; 0.1 m/s^2 is the '
                'perception threshold'),
    SettingSpec('return_max_angular_accel', 0.9 * ANGULAR_ACCELERATION_THRESHOLD, 1e-4, 1.0,
                'rad/s^2', 'largest angular acceleration of the return to neutral'),
    SettingSpec('return_omega', 1.0, 0.01, 10.0, '1/s', 'final approach rate of the return '
                'to neutral'),
    SettingSpec('neutral_rate', 100.0, 1.0, 1000.0, 'Hz', 'rate of the watchdog and of the '
                'commands published while returning (holding neutral: every 50 ms)',
                read_only=True),
)
SETTING_BY_NAME: dict[str, SettingSpec] = {s.name: s for s in SETTINGS}
# Settings that are not numbers (read at start)
TEXT_SETTINGS = {'frame_id': 'platform_neutral', 'geometry_file': ''}
# What ``ros2 param dump`` writes for every node besides its own parameters
ROS_OWN_KEYS = ('use_sim_time', 'start_type_description_service')
KNOWN = tuple(p.name for p in SPECS) + tuple(SETTING_BY_NAME) + tuple(TEXT_SETTINGS)


def is_ros_own(name: str) -> bool:
    return name in ROS_OWN_KEYS or name.startswith('qos_overrides.')


def closest_name(name: str, known: Iterable[str] = KNOWN) -> str | None:
    """The known parameter a misspelt ``name`` most likely meant."""
    found = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return found[0] if found else None


def unknown_message(names: Iterable[str], known: Iterable[str] = KNOWN,
                    what: str = 'washout') -> str:
    """'unknown washout parameter(s): a (did you mean b?), …'."""
    known = list(known)
    parts = []
    for n in sorted(names):
        c = closest_name(n, known)
        parts.append(f'{n} (did you mean {c}?)' if c else n)
    return f'unknown {what} parameter(s): ' + ', '.join(parts)


def outside(name: str, value: float, low: float, high: float, unit: str) -> ValueError:
    """The error of a value out of its range, in the parameter's unit (none written for a
    ratio, unit '1')."""
    u = '' if unit == '1' else f' {unit}'
    return ValueError(f'{name} = {value:g}{u} is outside [{low:g}, {high:g}]{u}')


def as_float(name: str, value: Any) -> float:
    """A number for a double parameter: an integer is taken as it is (2 → 2.0)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f'{name} must be a number (e.g. 2.0), got {value!r}')
    return float(value)


def check_settings(values: Mapping[str, float]) -> None:
    """Raise ValueError naming the first node setting out of range or inconsistent."""
    for name, v in values.items():
        s = SETTING_BY_NAME[name]
        if not (math.isfinite(v) and s.low <= v <= s.high):
            raise outside(name, v, s.low, s.high, s.unit)
    timeout = values.get('input_timeout', SETTING_BY_NAME['input_timeout'].default)
    if values.get('max_dt', SETTING_BY_NAME['max_dt'].default) > timeout:
        raise ValueError('max_dt must not exceed input_timeout')


def validate(values: Mapping[str, Any], base: WashoutParams | None = None
             ) -> tuple[WashoutParams, dict[str, float]]:
    """The one validation of washout parameters, for the node and the tools alike.

    values: {ROS name: value} of filter parameters and node settings (not the text
    settings); ROS's own keys (``ros2 param dump``) are ignored; any other unknown name is
    an error naming the closest known one.  Returns the filter parameters (``base`` with
    the changes) and every numeric node setting (defaults where not given).
    """
    unknown = [k for k in values if k not in SPEC_BY_NAME and k not in SETTING_BY_NAME
               and k not in TEXT_SETTINGS and not is_ros_own(k)]
    if unknown:
        raise ValueError(unknown_message(unknown))
    nums = {k: as_float(k, v) for k, v in values.items()
            if k in SPEC_BY_NAME or k in SETTING_BY_NAME}
    params = (base or WashoutParams()).with_values(
        {k: v for k, v in nums.items() if k in SPEC_BY_NAME})
    settings = {s.name: nums.get(s.name, s.default) for s in SETTINGS}
    check_settings(settings)
    return params, settings


def load_params_file(path: str, node_name: str = 'washout') -> WashoutParams:
    """Washout parameters from a ROS 2 parameter file (the ``--params-file`` format).

    Accepts ``{node_name: {ros__parameters: {...}}}`` (also with ``/**`` or a namespaced
    node name as key, and what ``ros2 param dump`` writes) with nested or dotted keys.  The
    node's settings are checked as the node checks them (range, max_dt <= input_timeout)
    and then ignored; an unknown key is an error naming the closest known one, so that a
    typo never silently leaves a default in place.
    """
    return load_params_and_settings(path, node_name)[0]


def load_params_and_settings(path: str, node_name: str = 'washout', check=None
                             ) -> tuple[Any, dict[str, float]]:
    """load_params_file with the node settings too; ``check`` is the validation of the
    algorithm (default: the washout's ``validate``)."""
    try:
        with open(path, encoding='utf-8') as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        raise ValueError(f'{path}: not valid YAML ({str(exc).splitlines()[0]})') from exc
    values = ros_parameters_of(doc, node_name, path)      # its errors name the file
    try:
        return (check or validate)(values)
    except (ValueError, KeyError) as exc:
        raise ValueError(f'{path}: {exc}') from exc


def ros_parameters_of(doc: Any, node_name: str, path: str = '<yaml>') -> dict[str, Any]:
    """Flat {dotted name: value} of one node's ``ros__parameters`` in a parsed YAML file."""
    if not isinstance(doc, dict):
        raise ValueError(f'{path}: not a ROS parameter file (expected a mapping)')
    section = None
    for key, body in doc.items():
        if str(key).strip('/').split('/')[-1] in (node_name, '**') and isinstance(body, dict) \
                and 'ros__parameters' in body:
            section = body['ros__parameters']
            break
    if section is None:
        raise ValueError(f'{path}: no "{node_name}: ros__parameters:" section')
    flat: dict[str, Any] = {}

    def walk(prefix: str, node: Any) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                walk(f'{prefix}.{k}' if prefix else str(k), v)
        else:
            flat[prefix] = node
    walk('', section or {})
    return flat


def write_params_file(path: str, params, node_name: str = 'washout',
                      header: str = '') -> None:
    """Write a parameter file that ``--ros-args --params-file`` takes as it is (washout or
    MPC parameters: anything with ``as_dict``)."""
    values = {k: float(v) for k, v in params.as_dict().items()}
    values.update(getattr(params, 'text_values', lambda: {})())
    body = {node_name: {'ros__parameters': values}}
    with open(path, 'w', encoding='utf-8') as f:
        if header:
            f.write(''.join(f'# {line}\n' for line in header.splitlines()))
        yaml.safe_dump(body, f, sort_keys=False)
