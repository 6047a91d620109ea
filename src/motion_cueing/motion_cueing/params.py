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

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any, Iterable, Mapping

import numpy as np
import yaml

from motion_common.constants import ANGULAR_VELOCITY_THRESHOLD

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
                raise ValueError(f'{p.name} = {bad:g} {p.unit} is outside '
                                 f'[{p.low:g}, {p.high:g}] {p.unit}')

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


def load_params_file(path: str, node_name: str = 'washout') -> WashoutParams:
    """Washout parameters from a ROS 2 parameter file (the ``--params-file`` format).

    Accepts ``{node_name: {ros__parameters: {...}}}`` (also with ``/**`` or a namespaced
    node name as key) with nested or dotted keys.  Keys that are not washout parameters
    but are node settings (see ``NODE_SETTINGS``) are ignored; any other key is an error,
    so that a typo never silently leaves a default in place.
    """
    with open(path, encoding='utf-8') as f:
        doc = yaml.safe_load(f)
    values = ros_parameters_of(doc, node_name, path)
    unknown = [k for k in values if k not in SPEC_BY_NAME and k not in NODE_SETTINGS]
    if unknown:
        raise ValueError(f'{path}: unknown washout parameter(s): {", ".join(sorted(unknown))}')
    return WashoutParams().with_values({k: float(v) for k, v in values.items()
                                        if k in SPEC_BY_NAME})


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


def write_params_file(path: str, params: WashoutParams, node_name: str = 'washout',
                      header: str = '') -> None:
    """Write a parameter file that ``--ros-args --params-file`` takes as it is."""
    body = {node_name: {'ros__parameters': {k: float(v) for k, v in params.as_dict().items()}}}
    with open(path, 'w', encoding='utf-8') as f:
        if header:
            f.write(''.join(f'# {line}\n' for line in header.splitlines()))
        yaml.safe_dump(body, f, sort_keys=False)


# Settings of the washout node that are not filter parameters (see washout_node.py).
NODE_SETTINGS = ('input_timeout', 'max_dt', 'max_input_accel', 'max_input_angular_accel',
                 'return_max_accel', 'return_max_angular_accel', 'return_omega',
                 'neutral_rate', 'frame_id')
