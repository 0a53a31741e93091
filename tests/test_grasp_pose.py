"""Skewness (paper 002 Eq. 10) and pose-deviation score (Eq. 11-12)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.grasp import (
    deviation_score,
    pose_deviation,
    pose_deviation_score,
    principal_axis,
    skewness,
)


@pytest.mark.parametrize(
    "gamma, expected",
    [
        (0.0, 0.0),
        (0.3, 0.3),
        (np.pi / 4, np.pi / 4),
        (1.2, np.pi / 2 - 1.2),
        (np.pi / 2, 0.0),
        (2.0, 2.0 - np.pi / 2),
        (2.5, np.pi - 2.5),
        (np.pi, 0.0),
    ],
)
def test_skewness_piecewise(gamma, expected):
    axis = [0.0, 0.0, 1.0]
    normal = [np.sin(gamma), 0.0, np.cos(gamma)]
    assert skewness(normal, axis) == pytest.approx(expected, abs=1e-7)


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1))
def test_skewness_ignores_the_axis_sign_and_lies_in_range(seed):
    rng = np.random.default_rng(seed)
    v, u = rng.normal(size=(2, 3))
    q = skewness(v, u)
    assert 0.0 <= q <= np.pi / 4 + 1e-12
    assert skewness(v, -u) == pytest.approx(q, abs=1e-9)
    assert skewness(3 * v, u) == pytest.approx(q, abs=1e-9)


def test_skewness_batch_and_bad_input():
    q = skewness([[0, 0, 1.0], [0, 1.0, 0]], [0, 0, 1.0])
    np.testing.assert_allclose(q, [0.0, 0.0])
    with pytest.raises(ValueError):
        skewness([0, 0, 0.0], [0, 0, 1.0])


def test_principal_axis_of_a_rod_is_its_long_axis():
    # thin rod along (1, 1, 0): smallest moment about its own axis
    axis = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    inertia = np.eye(3) - np.outer(axis, axis)
    found = principal_axis(inertia)
    assert abs(found @ axis) == pytest.approx(1.0)
    with pytest.raises(ValueError):
        principal_axis([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1))
def test_orientation_deviation_is_arccos_of_quaternion_dot(seed):
    rng = np.random.default_rng(seed)
    q_ref, q = Rotation.random(2, random_state=rng.integers(2**31)).as_quat()
    p_ref, p = rng.normal(size=(2, 3))
    dp, do = pose_deviation(p, q, p_ref, q_ref)
    assert dp[0] == pytest.approx(np.linalg.norm(p - p_ref))
    assert do[0] == pytest.approx(np.arccos(min(1.0, abs(q_ref @ q))), abs=1e-7)
    assert 0.0 <= do[0] <= np.pi / 2 + 1e-12
    # q and -q are the same rotation; the measure does not depend on the frame
    assert pose_deviation(p, -q, p_ref, q_ref)[1][0] == pytest.approx(do[0], abs=1e-9)
    frame = Rotation.random(random_state=1)
    moved = pose_deviation(
        p,
        (frame * Rotation.from_quat(q)).as_quat(),
        p_ref,
        (frame * Rotation.from_quat(q_ref)).as_quat(),
    )[1]
    assert moved[0] == pytest.approx(do[0], abs=1e-9)


def test_scores():
    half_turn = Rotation.from_rotvec([0.0, 0.0, 0.4]).as_quat()
    sp, so = pose_deviation_score(
        [[0.01, 0, 0], [0.05, 0, 0]],
        half_turn,
        [0, 0, 0],
        [0, 0, 0, 1.0],
        position_limit=0.02,
        orientation_limit=0.4,
    )
    np.testing.assert_allclose(sp, [0.5, 0.0])
    np.testing.assert_allclose(so, [0.5, 0.5])
    np.testing.assert_allclose(deviation_score([0.0, 1.0, 3.0], 2.0), [1.0, 0.5, 0.0])
    with pytest.raises(ValueError):
        deviation_score([-1.0], 1.0)
    with pytest.raises(ValueError):
        pose_deviation([0, 0, 0], [0, 0, 0, 0], [0, 0, 0], [0, 0, 0, 1])
