"""Geometry of a 6-6 hexapod (Gough-Stewart platform) and its YAML form.

Frames (REP 103): the lower frame is fixed to the ground, z up, x forward; the upper frame
moves with the cab and coincides with the lower frame translated by ``neutral_height``
along z at the neutral pose.  Joint positions are the centres of the universal/spherical
joints: ``base_joints`` in the lower frame, ``platform_joints`` in the upper frame (m).
``h0`` is the joint-to-joint length of a fully retracted actuator (eq. 7), ``stroke`` its
usable travel; an extension h is feasible when margin ≤ h ≤ stroke − margin.
``centre_of_rotation`` is the point, in the upper frame, that rotations turn about (ideally
the driver's head, eq. 7's C).  Joint angles are measured between a leg's direction and
its direction at neutral, at each end (in the frame the joint is fixed to).

The default (``truck_cab_hexapod``) is a hydraulic motion system of the size used under
truck-cab simulators: joint circles of 1.8 m (base) and 1.3 m (platform) radius, actuators
of 1.55 m retracted length and 0.75 m stroke, neutral at mid-stroke, and the centre of
rotation 1.2 m above the upper frame's origin.  These are design values chosen for this
project in the range of large hydraulic hexapods (payload of several tonnes, strokes of
0.6-1.0 m), not the data of a particular product; a real platform's numbers go into a YAML
file (``--geometry`` / the ``geometry_file`` parameter).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import yaml


def _vec6(value: Any, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(6, float(arr))
    if arr.shape != (6,):
        raise ValueError(f'{name} must be a number or a list of 6 numbers, got shape {arr.shape}')
    return arr


@dataclass(frozen=True)
class HexapodGeometry:
    """Joints (m), actuator lengths (m), neutral height (m), centre of rotation (m) and
    joint-angle limits (rad) of a 6-6 hexapod.  Validated on construction."""

    base_joints: np.ndarray
    platform_joints: np.ndarray
    h0: np.ndarray
    stroke: np.ndarray
    neutral_height: float
    centre_of_rotation: np.ndarray = field(default_factory=lambda: np.zeros(3))
    base_joint_max_angle: float = math.radians(40.0)
    platform_joint_max_angle: float = math.radians(40.0)
    stroke_margin: float = 0.01

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, 'base_joints', np.asarray(self.base_joints, dtype=float))
        set_(self, 'platform_joints', np.asarray(self.platform_joints, dtype=float))
        set_(self, 'h0', _vec6(self.h0, 'h0'))
        set_(self, 'stroke', _vec6(self.stroke, 'stroke'))
        set_(self, 'centre_of_rotation', np.asarray(self.centre_of_rotation, dtype=float))
        for name in ('neutral_height', 'base_joint_max_angle', 'platform_joint_max_angle',
                     'stroke_margin'):
            set_(self, name, float(getattr(self, name)))
        self.validate()

    def validate(self) -> None:
        for name, shape in (('base_joints', (6, 3)), ('platform_joints', (6, 3)),
                            ('centre_of_rotation', (3,))):
            v = getattr(self, name)
            if v.shape != shape:
                raise ValueError(f'{name} must have shape {shape}, got {v.shape}')
        for name in ('base_joints', 'platform_joints', 'h0', 'stroke', 'centre_of_rotation',
                     'neutral_height', 'base_joint_max_angle', 'platform_joint_max_angle',
                     'stroke_margin'):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f'{name} must be finite')
        if np.any(self.h0 <= 0) or np.any(self.stroke <= 0):
            raise ValueError('h0 and stroke must be positive')
        if not 0.0 <= self.stroke_margin < 0.5 * self.stroke.min():
            raise ValueError('stroke_margin must be in [0, stroke/2)')
        if self.neutral_height <= 0:
            raise ValueError('neutral_height must be positive (upper frame above lower)')
        for name in ('base_joint_max_angle', 'platform_joint_max_angle'):
            if not 0.0 < getattr(self, name) <= math.pi / 2:
                raise ValueError(f'{name} must be in (0, pi/2] rad')
        h = self.neutral_extensions()
        if np.any(h < self.stroke_margin) or np.any(h > self.stroke - self.stroke_margin):
            raise ValueError('the neutral pose is outside the stroke: neutral extensions '
                             + ', '.join(f'{v:.3f}' for v in h) + ' m')

    def neutral_extensions(self) -> np.ndarray:
        top = self.platform_joints + np.array([0.0, 0.0, self.neutral_height])
        return np.linalg.norm(top - self.base_joints, axis=1) - self.h0

    def with_centre_of_rotation(self, c: np.ndarray) -> 'HexapodGeometry':
        return replace(self, centre_of_rotation=np.asarray(c, dtype=float))

    # -- YAML -------------------------------------------------------------------------
    KEYS = ('base_joints', 'platform_joints', 'h0', 'stroke', 'neutral_height',
            'centre_of_rotation', 'base_joint_max_angle', 'platform_joint_max_angle',
            'stroke_margin')

    @staticmethod
    def from_dict(d: dict[str, Any], source: str = '<dict>') -> 'HexapodGeometry':
        if not isinstance(d, dict):
            raise ValueError(f'{source}: expected a mapping of geometry keys')
        unknown = sorted(set(d) - set(HexapodGeometry.KEYS))
        if unknown:
            raise ValueError(f'{source}: unknown geometry key(s): {", ".join(unknown)}')
        missing = [k for k in HexapodGeometry.KEYS[:5] if k not in d]
        if missing:
            raise ValueError(f'{source}: missing geometry key(s): {", ".join(missing)}')
        try:
            return HexapodGeometry(**d)
        except (TypeError, ValueError) as exc:
            raise ValueError(f'{source}: {exc}') from exc

    @staticmethod
    def from_yaml(path: str) -> 'HexapodGeometry':
        with open(path, encoding='utf-8') as f:
            try:
                doc = yaml.safe_load(f)
            except yaml.YAMLError as exc:
                raise ValueError(f'{path}: not valid YAML '
                                 f'({str(exc).splitlines()[0]})') from exc
        if isinstance(doc, dict) and 'hexapod' in doc:
            doc = doc['hexapod']
        return HexapodGeometry.from_dict(doc, path)

    def to_dict(self) -> dict[str, Any]:
        def r(v):
            return np.round(np.asarray(v, dtype=float), 9).tolist()
        return {'base_joints': r(self.base_joints), 'platform_joints': r(self.platform_joints),
                'h0': r(self.h0), 'stroke': r(self.stroke),
                'neutral_height': float(round(self.neutral_height, 9)),
                'centre_of_rotation': r(self.centre_of_rotation),
                'base_joint_max_angle': self.base_joint_max_angle,
                'platform_joint_max_angle': self.platform_joint_max_angle,
                'stroke_margin': self.stroke_margin}


def paired_circle(radius: float, centres_deg: tuple[float, ...], half_gap_deg: float
                  ) -> np.ndarray:
    """Six joints on a circle in z = 0, in pairs ±half_gap around each centre angle."""
    pts = []
    for c in centres_deg:
        for s in (-1.0, 1.0):
            a = math.radians(c + s * half_gap_deg)
            pts.append((radius * math.cos(a), radius * math.sin(a), 0.0))
    return np.array(pts)


def truck_cab_hexapod() -> HexapodGeometry:
    """The documented default (see the module docstring)."""
    # Platform pairs centred at 0°, 120°, 240° (one pair at the front); base pairs at 60°,
    # 180°, 300°.  Leg i joins base joint i to the platform joint of the neighbouring pair,
    # so that the legs form the usual zig-zag.
    base = paired_circle(1.8, (60.0, 180.0, 300.0), 8.0)
    top = paired_circle(1.3, (0.0, 120.0, 240.0), 10.0)
    # base order: (52, 68, 172, 188, 292, 308)°; platform: (-10, 10, 110, 130, 230, 250)°
    platform = top[[1, 2, 3, 4, 5, 0]]
    h0, stroke = 1.55, 0.75
    mid = h0 + stroke / 2.0
    d = np.linalg.norm(platform[:, :2] - base[:, :2], axis=1)
    neutral_height = float(math.sqrt(mid * mid - d[0] * d[0]))
    return HexapodGeometry(base_joints=base, platform_joints=platform, h0=h0, stroke=stroke,
                           neutral_height=neutral_height,
                           centre_of_rotation=np.array([0.0, 0.0, 1.2]))
