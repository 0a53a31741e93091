"""Rigid frames over time: relative poses, point/direction transforms, missing samples."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.geometry.frames import (
    compose_poses,
    continuous_quaternions,
    invert_pose,
    pose_is_valid,
    pose_matrix,
    pose_to_matrix,
    relative_pose,
    transform_directions,
    transform_points,
)


def random_poses(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, 3)), Rotation.random(n, rng=rng).as_quat()


def same_rotation(q1: np.ndarray, q2: np.ndarray) -> None:
    np.testing.assert_allclose(np.abs(np.einsum("...i,...i", q1, q2)), 1.0, atol=1e-12)


def test_relative_pose_analytic():
    # B at (1, 0, 0) rotated 90 deg about z; A at (1, 1, 0) unrotated: A sits on B's +x axis.
    qb = Rotation.from_euler("z", 90, degrees=True).as_quat()
    position, quaternion = relative_pose([1.0, 1.0, 0.0], [0, 0, 0, 1.0], [1.0, 0.0, 0.0], qb)
    np.testing.assert_allclose(position, [1.0, 0.0, 0.0], atol=1e-15)
    same_rotation(quaternion, Rotation.from_euler("z", -90, degrees=True).as_quat())


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1))
def test_relative_pose_matches_matrices_and_round_trips(seed):
    pa, qa = random_poses(8, seed)
    pb, qb = random_poses(8, seed + 1)
    position, quaternion = relative_pose(pa, qa, pb, qb)
    expected = np.linalg.inv(pose_to_matrix(pb, qb)) @ pose_to_matrix(pa, qa)
    np.testing.assert_allclose(pose_to_matrix(position, quaternion), expected, atol=1e-12)
    back_p, back_q = compose_poses(pb, qb, position, quaternion)
    np.testing.assert_allclose(back_p, pa, atol=1e-12)
    same_rotation(back_q, qa)
    # Invariance: moving the whole world by the same rigid motion leaves relative poses unchanged.
    gp, gq = random_poses(1, seed + 2)
    moved = relative_pose(
        *compose_poses(gp[0], gq[0], pa, qa), *compose_poses(gp[0], gq[0], pb, qb)
    )
    np.testing.assert_allclose(moved[0], position, atol=1e-12)
    same_rotation(moved[1], quaternion)


def test_missing_samples_propagate_as_nan_only_where_missing():
    pa, qa = random_poses(6, 0)
    pb, qb = random_poses(6, 1)
    pa[1] = np.nan
    qb[3] = 0.0
    qa[4, 2] = np.inf
    np.testing.assert_array_equal(pose_is_valid(pa, qa), [True, False, True, True, False, True])
    position, quaternion = relative_pose(pa, qa, pb, qb)
    missing = np.array([False, True, False, True, True, False])
    assert np.isnan(position[missing]).all() and np.isnan(quaternion[missing]).all()
    assert np.isfinite(position[~missing]).all() and np.isfinite(quaternion[~missing]).all()
    clean = relative_pose(pa[~missing], qa[~missing], pb[~missing], qb[~missing])
    np.testing.assert_allclose(position[~missing], clean[0], atol=1e-15)
    points = transform_points(pa, qa, np.zeros((2, 3)))
    assert np.isnan(points[1]).all() and np.isfinite(points[0]).all()
    assert np.isnan(transform_directions(pa, qa, [1.0, 0.0, 0.0])[4]).all()
    assert np.isnan(pose_to_matrix(pa, qa)[1]).all()


def test_single_poses_broadcast_against_batches():
    pa, qa = random_poses(5, 2)
    pb, qb = random_poses(1, 3)
    batch = relative_pose(pa, qa, pb[0], qb[0])
    assert batch[0].shape == (5, 3) and batch[1].shape == (5, 4)
    single = relative_pose(pa[2], qa[2], pb[0], qb[0])
    assert single[0].shape == (3,) and single[1].shape == (4,)
    np.testing.assert_allclose(single[0], batch[0][2], atol=1e-15)
    with pytest.raises(ValueError, match="broadcast"):
        relative_pose(pa, qa, pa[:2], qa[:2])
    with pytest.raises(ValueError):
        relative_pose(pa, qa[:, :3], pb, qb)


def test_point_and_direction_transforms_round_trip_and_preserve_geometry():
    pa, qa = random_poses(4, 5)
    body_points = np.random.default_rng(6).normal(size=(7, 3))
    world = transform_points(pa, qa, body_points)
    assert world.shape == (4, 7, 3)
    np.testing.assert_allclose(
        transform_points(pa, qa, world, inverse=True),
        np.broadcast_to(body_points, (4, 7, 3)),
        atol=1e-12,
    )
    # Rigid: pairwise distances are preserved.
    distances = np.linalg.norm(body_points[:, None] - body_points[None], axis=-1)
    np.testing.assert_allclose(
        np.linalg.norm(world[2][:, None] - world[2][None], axis=-1), distances, atol=1e-12
    )
    # Directions rotate without translating, and agree with differences of points.
    directions = transform_directions(pa, qa, body_points[1] - body_points[0])
    np.testing.assert_allclose(directions, world[:, 1] - world[:, 0], atol=1e-12)
    np.testing.assert_allclose(
        transform_directions(pa, qa, directions[:, None, :], inverse=True)[:, 0],
        np.broadcast_to(body_points[1] - body_points[0], (4, 3)),
        atol=1e-12,
    )
    # Paired per-sample points (T, N, 3).
    paired = transform_points(pa, qa, world[:, :1, :], inverse=True)
    np.testing.assert_allclose(paired[:, 0], np.broadcast_to(body_points[0], (4, 3)), atol=1e-12)
    # A single pose keeps the points' shape.
    assert transform_points(pa[0], qa[0], body_points.reshape(7, 1, 3)).shape == (7, 1, 3)
    with pytest.raises(ValueError):
        transform_points(pa, qa, np.zeros((3, 7, 3)))


def test_empty_series_give_empty_results():
    empty_p, empty_q = np.zeros((0, 3)), np.zeros((0, 4))
    position, quaternion = relative_pose(empty_p, empty_q, empty_p, empty_q)
    assert position.shape == (0, 3) and quaternion.shape == (0, 4)
    assert transform_points(empty_p, empty_q, np.zeros((2, 3))).shape == (0, 2, 3)
    assert continuous_quaternions(empty_q).shape == (0, 4)


def test_inverse_pose_composes_to_identity():
    pa, qa = random_poses(5, 8)
    inverse = invert_pose(pa, qa)
    position, quaternion = compose_poses(pa, qa, *inverse)
    np.testing.assert_allclose(position, 0.0, atol=1e-12)
    same_rotation(quaternion, np.tile([0, 0, 0, 1.0], (5, 1)))


def test_continuous_quaternions_removes_sign_flips_and_skips_gaps():
    rotations = Rotation.from_euler("z", np.linspace(0, 300, 12)[:, None], degrees=True).as_quat()
    flipped = rotations * np.where(np.arange(12) % 3 == 0, -1.0, 1.0)[:, None]
    flipped[5] = np.nan
    smooth = continuous_quaternions(flipped)
    present = np.flatnonzero(~np.isnan(smooth[:, 0]))
    assert np.all(np.einsum("ij,ij->i", smooth[present[1:]], smooth[present[:-1]]) >= 0)
    np.testing.assert_array_equal(smooth[present[0]], flipped[present[0]])
    same_rotation(smooth[present], flipped[present])
    assert np.isnan(smooth[5]).all()
    assert continuous_quaternions(np.full((1, 4), np.nan)).shape == (1, 4)


def test_pose_matrix_is_pose_to_matrix_of_one_pose():
    rng = np.random.default_rng(4)
    for _ in range(50):
        position, quaternion = rng.normal(size=3), Rotation.random(rng=rng).as_quat()
        single = pose_matrix(position, quaternion)
        np.testing.assert_allclose(single, pose_to_matrix(position, quaternion), atol=1e-15)
        np.testing.assert_array_equal(single[3], [0, 0, 0, 1])
