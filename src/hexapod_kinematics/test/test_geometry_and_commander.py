"""Geometry files and the node's command logic."""
import math

import numpy as np
import pytest
import yaml

from hexapod_kinematics.commander import ActuatorCommander
from motion_common.refusal import RefusalKind
from hexapod_kinematics.geometry import HexapodGeometry, truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod


def test_default_geometry_neutral_is_mid_stroke():
    g = truck_cab_hexapod()
    np.testing.assert_allclose(g.neutral_extensions(), g.stroke / 2, atol=1e-12)


def test_yaml_round_trip_and_shipped_file_is_the_default(tmp_path):
    g = truck_cab_hexapod()
    path = tmp_path / 'g.yaml'
    path.write_text(yaml.safe_dump({'hexapod': g.to_dict()}))
    back = HexapodGeometry.from_yaml(str(path))
    np.testing.assert_allclose(back.base_joints, g.base_joints, atol=1e-9)
    shipped = HexapodGeometry.from_yaml(
        str(__import__('pathlib').Path(__file__).parents[1] / 'config' / 'hexapod.yaml'))
    np.testing.assert_allclose(shipped.platform_joints, g.platform_joints, atol=1e-9)
    assert shipped.neutral_height == pytest.approx(g.neutral_height, abs=1e-9)


@pytest.mark.parametrize('change,message', [
    ({'stroke_length': 1.0}, 'unknown geometry key'),
    ({'base_joints': [[0, 0, 0]] * 5}, 'shape'),
    ({'neutral_height': 3.0}, 'outside the stroke'),
    ({'h0': float('nan')}, 'finite'),
])
def test_bad_geometry_is_refused_with_a_reason(change, message):
    d = {**truck_cab_hexapod().to_dict(), **change}
    with pytest.raises(ValueError, match=message):
        HexapodGeometry.from_dict(d)


def test_commander_refuses_nan_limits_and_differentiates():
    c = ActuatorCommander(Hexapod(truck_cab_hexapod()))
    cmd, reason = c.on_pose(0, np.zeros(3), np.array([0, 0, 0, 1.0]))
    assert reason is None and cmd.velocity is None
    np.testing.assert_allclose(cmd.extension, 0.375, atol=1e-12)
    cmd, reason = c.on_pose(10_000_000, np.array([0.01, 0, 0]), np.array([0, 0, 0, 1.0]))
    assert cmd.velocity is not None and np.all(np.isfinite(cmd.velocity))
    assert np.abs(cmd.velocity).max() == pytest.approx(
        np.abs(cmd.extension - 0.375).max() / 0.01)
    cmd, reason = c.on_pose(20_000_000, np.array([np.nan, 0, 0]), np.array([0, 0, 0, 1.0]))
    assert cmd is None and reason.kind is RefusalKind.NOT_FINITE
    cmd, reason = c.on_pose(30_000_000, np.zeros(3), np.zeros(4))
    assert cmd is None and reason.kind is RefusalKind.ZERO_QUATERNION
    s = math.sin(0.5)
    cmd, reason = c.on_pose(40_000_000, np.array([2.0, 0, 0]),
                            np.array([0, s, 0, math.cos(0.5)]))
    assert cmd.scale < 1.0 and reason.kind is RefusalKind.OUTSIDE_WORKSPACE
    g = truck_cab_hexapod()
    assert np.all(cmd.extension <= g.stroke - g.stroke_margin)
    assert c.refused == 2 and c.limited == 1
