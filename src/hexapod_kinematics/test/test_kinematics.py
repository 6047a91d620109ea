"""Kinematics against hand calculations, finite differences and its own inverse."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hexapod_kinematics.geometry import HexapodGeometry, truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.frames import quaternion_from_rpy, rotation_matrix, rpy_from_quaternion

G = truck_cab_hexapod()
HX = Hexapod(G)


def test_pure_heave_matches_law_of_cosines():
    """Default geometry: each leg spans 42° between joint circles of 1.8 m and 1.3 m, so
    its horizontal run is d = √(1.8² + 1.3² − 2·1.8·1.3·cos 42°) for every leg; at
    neutral L = h0 + stroke/2 = 1.925 m gives the height H = √(L² − d²)."""
    d2 = 1.8 ** 2 + 1.3 ** 2 - 2 * 1.8 * 1.3 * math.cos(math.radians(42.0))
    height = math.sqrt(1.925 ** 2 - d2)
    assert G.neutral_height == pytest.approx(height, abs=1e-12)
    for dz in (-0.3, -0.1, 0.0, 0.05, 0.2):
        expected = math.sqrt(d2 + (height + dz) ** 2) - 1.55
        h = HX.extensions(np.array([0, 0, dz, 0, 0, 0]))
        np.testing.assert_allclose(h, expected, atol=1e-12)


def test_rotation_is_about_the_centre_of_rotation():
    """A pure rotation leaves the centre of rotation where it was: put a joint there."""
    c = G.centre_of_rotation
    plat = G.platform_joints.copy()
    plat[0] = c
    top = plat + [0, 0, G.neutral_height]
    h0 = np.linalg.norm(top - G.base_joints, axis=1) - 0.5
    g = HexapodGeometry(base_joints=G.base_joints, platform_joints=plat, h0=h0,
                        stroke=1.0, neutral_height=G.neutral_height,
                        centre_of_rotation=c, stroke_margin=0.0)
    hx = Hexapod(g)
    l0 = hx.lengths(np.zeros(6))[0]
    for rpy in ([0.2, 0, 0], [0, -0.3, 0], [0.1, 0.2, -0.4]):
        assert hx.lengths(np.r_[0, 0, 0, rpy])[0] == pytest.approx(l0, abs=1e-12)


def test_rotation_matrix_order_and_quaternion_round_trip():
    r = rotation_matrix(np.array([0.0, math.pi / 2, 0.0]))
    np.testing.assert_allclose(r @ [1, 0, 0], [0, 0, -1], atol=1e-15)  # pitch + = nose down
    rng = np.random.default_rng(0)
    rpy = rng.uniform(-1, 1, (50, 3))
    half = rpy / 2
    cr, sr = np.cos(half[:, 0]), np.sin(half[:, 0])
    cp, sp = np.cos(half[:, 1]), np.sin(half[:, 1])
    cy, sy = np.cos(half[:, 2]), np.sin(half[:, 2])
    q = np.stack([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                  cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy], axis=1)
    np.testing.assert_allclose(rpy_from_quaternion(3.0 * q), rpy, atol=1e-12)
    # quaternion_from_rpy rotates like rotation_matrix (standard quaternion → matrix form)
    x, y, z, w = np.moveaxis(quaternion_from_rpy(rpy), -1, 0)
    m = np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                  np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                  np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)],
                 axis=-2)
    np.testing.assert_allclose(m, rotation_matrix(rpy), atol=1e-12)


def random_reachable(n, seed=1):
    rng = np.random.default_rng(seed)
    p = rng.uniform(-1, 1, (n, 6)) * [0.4, 0.4, 0.3, 0.2, 0.2, 0.3]
    return p[HX.feasible(p)]


def test_forward_inverts_inverse_over_random_reachable_poses():
    poses = random_reachable(3000)
    assert len(poses) > 300
    found, ok, iters = HX.forward(HX.extensions(poses))
    assert np.all(ok)
    assert np.abs(found - poses).max() < 1e-9
    assert iters.max() <= 6


def test_jacobian_matches_central_differences():
    eps = 1e-6
    for pose in random_reachable(200, seed=2)[:20]:
        num = np.stack([(HX.lengths(pose + eps * e) - HX.lengths(pose - eps * e)) / (2 * eps)
                        for e in np.eye(6)], axis=1)
        np.testing.assert_allclose(HX.jacobian(pose), num, atol=1e-8)


def test_limiter_keeps_feasible_poses_and_finds_the_boundary():
    inside = random_reachable(100, seed=3)
    out, s = HX.limit(inside)
    np.testing.assert_array_equal(out, inside)
    assert np.all(s == 1.0)
    far = np.array([[1.0, 0, 0, 0, 0, 0], [0, 0, 0, 0.6, -0.6, 0], [0.3, 0.3, 0.3, 0.3, 0.3, 0.3]])
    out, s = HX.limit(far)
    assert np.all(s < 1.0) and np.all(HX.feasible(out))
    # the boundary is found to the limiter's resolution (13^-4 of the segment)
    assert not np.any(HX.feasible(far * (s[:, None] + 13.0 ** -4)))


finite_or_not = st.one_of(st.floats(-1e300, 1e300), st.just(float('nan')),
                          st.just(float('inf')), st.just(float('-inf')),
                          st.floats(-2.0, 2.0))


@settings(max_examples=300, deadline=None)
@given(st.lists(finite_or_not, min_size=6, max_size=6))
def test_limiter_never_leaves_the_stroke_nor_returns_nan(values):
    out, s = HX.limit(np.array(values))
    h = HX.extensions(out)
    assert np.all(np.isfinite(out)) and np.all(np.isfinite(h))
    assert np.all(h >= G.stroke_margin - 1e-12)
    assert np.all(h <= G.stroke - G.stroke_margin + 1e-12)
    assert 0.0 <= s <= 1.0
    if not np.all(np.isfinite(values)):
        assert s == 0.0 and np.all(out == 0.0)


def test_feasibility_agrees_with_explicit_joint_angles():
    poses = np.random.default_rng(5).uniform(-1, 1, (2000, 6)) * [0.5, 0.5, 0.4, 0.3, 0.3, 0.4]
    base, top = HX.joint_angles(poses)
    h = HX.extensions(poses)
    explicit = (np.all((h >= G.stroke_margin) & (h <= G.stroke - G.stroke_margin), axis=1)
                & np.all(base <= G.base_joint_max_angle, axis=1)
                & np.all(top <= G.platform_joint_max_angle, axis=1))
    np.testing.assert_array_equal(HX.feasible(poses), explicit)
    assert 0.05 < explicit.mean() < 0.95


def test_compiled_feasibility_equals_numpy():
    rng = np.random.default_rng(7)
    poses = rng.uniform(-1, 1, (5000, 6)) * [0.6, 0.6, 0.5, 0.35, 0.35, 0.5]
    poses[::97] = np.nan
    poses[::89, 2] = 1e300
    np.testing.assert_array_equal(HX.feasible(poses, compiled=True),
                                  HX.feasible(poses, compiled=False))


# Wolfram System Modeler, IndustryExamples.IndustrialManufacturing.StewartPlatform
# (Components.Legs): the published leg lengths and unit leg directions of its 6-6 platform
# at platformHeight, in Modelica's y-up frame.  config/wolfram_stewart_platform.yaml holds
# its joints turned to z up by (x, y, z) -> (x, -z, y).
PUBLISHED_LENGTH = 0.170350338674353
PUBLISHED_DIRECTIONS_Y_UP = np.array([
    [-0.435444956563936, 0.880538313966868, 0.187189656336606],
    [0.379833475995148, 0.880538313966868, -0.283511566165877],
    [0.0556114805687882, 0.880538313966868, -0.470701222502483],
    [0.0556114805687882, 0.880538313966868, 0.470701222502483],
    [0.379833475995148, 0.880538313966868, 0.283511566165877],
    [-0.435444956563936, 0.880538313966868, -0.187189656336606]])


def _published_geometry() -> HexapodGeometry:
    from pathlib import Path
    path = Path(__file__).resolve().parents[1] / 'config' / 'wolfram_stewart_platform.yaml'
    return HexapodGeometry.from_yaml(str(path))


def test_published_6_6_platform_lengths_and_leg_directions():
    hx = Hexapod(_published_geometry())
    legs = hx.legs(np.zeros(6))
    lengths = np.linalg.norm(legs, axis=1)
    np.testing.assert_allclose(lengths, PUBLISHED_LENGTH, atol=1e-12)
    d = PUBLISHED_DIRECTIONS_Y_UP
    expected = np.column_stack([d[:, 0], -d[:, 2], d[:, 1]])       # y up -> z up
    np.testing.assert_allclose(legs / lengths[:, None], expected, atol=1e-12)
    np.testing.assert_allclose(hx.extensions(np.zeros(6)), PUBLISHED_LENGTH - 0.12,
                               atol=1e-12)


def test_compiled_single_pose_forward_equals_the_numpy_solver():
    """One pose goes to the compiled Newton solver, a (1, 6) batch to numpy's: same
    iterations, same pose, and both invert the IK."""
    from hexapod_kinematics import fast
    if fast.forward_kernel is None:
        pytest.skip('numba not installed')
    rng = np.random.default_rng(7)
    for _ in range(200):
        pose = rng.uniform(-1, 1, 6) * np.array([0.3, 0.3, 0.25, 0.15, 0.15, 0.2])
        if not HX.feasible(pose):
            continue
        h = HX.extensions(pose)
        guess = pose + rng.normal(0, 0.01, 6)
        one, ok1, it1 = HX.forward(h, guess=guess)
        batch, ok2, it2 = HX.forward(h[None], guess=guess[None])
        assert bool(ok1) and bool(ok2[0]) and int(it1) == int(it2[0])
        np.testing.assert_allclose(one, batch[0], atol=1e-12)
        np.testing.assert_allclose(one, pose, atol=1e-9)
    _, ok, _ = HX.forward(np.full(6, np.nan))
    assert not bool(ok)
