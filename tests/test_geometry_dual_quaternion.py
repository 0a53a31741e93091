"""Planar dual quaternions (paper 002, Sec. 3.2) and the pose-error distribution (Eq. 4)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation
from scipy.special import i0, i1

from workbench.geometry.dual_quaternion import (
    PlanarPoseDistribution,
    dq_apply,
    dq_compose,
    dq_from_planar,
    dq_identity,
    dq_inverse,
    dq_to_planar,
    dq_to_pose3d,
)

lengths = st.floats(-2.0, 2.0)
angles = st.floats(-np.pi + 1e-9, np.pi)


def matrix(x, y, phi):
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s, x], [s, c, y], [0.0, 0.0, 1.0]])


def test_paper_form_of_the_four_values():
    x, y, phi = 0.3, -0.2, 0.8
    c, s = np.cos(phi / 2), np.sin(phi / 2)
    np.testing.assert_allclose(
        dq_from_planar(x, y, phi), [c, s, (c * x + s * y) / 2, (-s * x + c * y) / 2]
    )
    np.testing.assert_array_equal(dq_identity(), [1.0, 0.0, 0.0, 0.0])
    assert dq_identity((2, 3)).shape == (2, 3, 4)


@settings(deadline=None, max_examples=60)
@given(x=lengths, y=lengths, phi=angles)
def test_round_trip_planar_to_dq_and_back(x, y, phi):
    dq = dq_from_planar(x, y, phi)
    assert dq[0] >= 0
    assert np.hypot(dq[0], dq[1]) == pytest.approx(1.0)
    np.testing.assert_allclose(dq_to_planar(dq), (x, y, phi), atol=1e-12)
    # The opposite sign is the same motion.
    np.testing.assert_allclose(dq_to_planar(-dq), (x, y, phi), atol=1e-12)


@settings(deadline=None, max_examples=60)
@given(a=st.tuples(lengths, lengths, angles), b=st.tuples(lengths, lengths, angles))
def test_composition_matches_se2_matrices(a, b):
    composed = dq_compose(dq_from_planar(*a), dq_from_planar(*b))
    np.testing.assert_allclose(matrix(*dq_to_planar(composed)), matrix(*a) @ matrix(*b), atol=1e-12)
    inverse = dq_inverse(dq_from_planar(*a))
    np.testing.assert_allclose(
        matrix(*dq_to_planar(inverse)), np.linalg.inv(matrix(*a)), atol=1e-12
    )
    np.testing.assert_allclose(dq_compose(dq_from_planar(*a), inverse), dq_identity(), atol=1e-12)


def test_vectorised_apply_compose_and_3d_pose():
    rng = np.random.default_rng(4)
    x, y, phi = rng.uniform(-1, 1, (3, 2, 5)) * [[[1.0]], [[1.0]], [[3.0]]]
    dq = dq_from_planar(x, y, phi)
    assert dq.shape == (2, 5, 4)
    points = rng.normal(size=(2, 5, 2))
    moved = dq_apply(dq, points)
    expected = np.einsum(
        "...ij,...j->...i",
        np.array([[matrix(*p) for p in zip(*row)] for row in zip(x, y, phi)]),
        np.concatenate([points, np.ones((2, 5, 1))], axis=-1),
    )[..., :2]
    np.testing.assert_allclose(moved, expected, atol=1e-12)
    assert dq_compose(dq, dq_identity()).shape == (2, 5, 4)
    position, quaternion = dq_to_pose3d(dq, z=0.7)
    np.testing.assert_allclose(
        position, np.stack([x, y, np.full_like(x, 0.7)], axis=-1), atol=1e-12
    )
    rotation = Rotation.from_quat(quaternion.reshape(-1, 4))
    np.testing.assert_allclose(
        rotation.as_rotvec(),
        np.column_stack([0 * phi.ravel(), 0 * phi.ravel(), phi.ravel()]),
        atol=1e-12,
    )
    with pytest.raises(ValueError):
        dq_to_planar(np.zeros(3))
    with pytest.raises(ValueError):
        dq_apply(dq, np.zeros((2, 5, 3)))


def test_zero_real_part_gives_nan():
    assert np.isnan(dq_to_planar(np.zeros(4))).all()


def test_from_std_matches_the_requested_spread():
    sigma_xy, sigma_phi = 0.01, 0.05
    samples = PlanarPoseDistribution.from_std(sigma_xy, sigma_xy, sigma_phi).sample(40000, seed=11)
    x, y, phi = dq_to_planar(samples)
    assert np.std(x) == pytest.approx(sigma_xy, rel=0.03)
    assert np.std(y) == pytest.approx(sigma_xy, rel=0.03)
    assert np.std(phi) == pytest.approx(sigma_phi, rel=0.03)
    assert abs(np.mean(x)) < 4 * sigma_xy / np.sqrt(len(x))
    assert abs(np.corrcoef(x, phi)[0, 1]) < 0.03


def test_sampling_is_seeded_and_degenerate_spreads_are_exact():
    distribution = PlanarPoseDistribution.from_std(0.002, 0.004, 0.01)
    np.testing.assert_array_equal(distribution.sample(10, seed=3), distribution.sample(10, seed=3))
    assert not np.array_equal(distribution.sample(10, seed=3), distribution.sample(10, seed=4))
    exact = PlanarPoseDistribution.from_std(0.0, 0.0, 0.0).sample(5, seed=0)
    np.testing.assert_array_equal(exact, np.tile(dq_identity(), (5, 1)))
    assert PlanarPoseDistribution.from_std(0.01, 0.01, 0.1).sample(0, seed=0).shape == (0, 4)
    with pytest.raises(ValueError):
        PlanarPoseDistribution.from_std(-1.0, 0.0, 0.0)
    with pytest.raises(ValueError):
        PlanarPoseDistribution.from_std(0.0, 0.0, 0.0).parameter_matrix()


def test_parameter_matrix_round_trip():
    rng = np.random.default_rng(5)
    gain = rng.normal(scale=0.01, size=(2, 2))
    cov = np.array([[4e-5, 1e-5], [1e-5, 2e-5]])
    distribution = PlanarPoseDistribution(mean_phi=0.4, kappa=30.0, gain=gain, dual_cov=cov)
    C = distribution.parameter_matrix()
    np.testing.assert_allclose(C, C.T)
    again = PlanarPoseDistribution.from_parameter_matrix(C + np.diag([2.0, 2.0, 0.0, 0.0]))
    assert again.mean_phi == pytest.approx(0.4)
    assert again.kappa == pytest.approx(30.0)
    np.testing.assert_allclose(again.gain, gain, atol=1e-12)
    np.testing.assert_allclose(again.dual_cov, cov, rtol=1e-10)
    with pytest.raises(ValueError, match="negative definite"):
        PlanarPoseDistribution.from_parameter_matrix(np.eye(4))


def test_samples_follow_the_density_of_eq4():
    # Conditional structure of exp(d^T C d): dual part = gain @ real part + Gaussian noise,
    # and phi von Mises with the mode and concentration implied by C.
    gain = np.array([[0.02, -0.01], [0.005, 0.03]])
    cov = np.diag([1e-6, 4e-6])
    distribution = PlanarPoseDistribution(mean_phi=-0.7, kappa=8.0, gain=gain, dual_cov=cov)
    C = distribution.parameter_matrix()
    samples = PlanarPoseDistribution.from_parameter_matrix(C).sample(30000, seed=2)
    real, dual = samples[:, :2], samples[:, 2:]
    fitted, *_ = np.linalg.lstsq(real, dual, rcond=None)
    np.testing.assert_allclose(fitted.T, gain, atol=1e-4)
    np.testing.assert_allclose(np.cov((dual - real @ gain.T).T), cov, rtol=0.05, atol=5e-8)
    phi = 2 * np.arctan2(real[:, 1], real[:, 0])
    assert np.angle(np.mean(np.exp(1j * phi))) == pytest.approx(-0.7, abs=0.02)
    # For a von Mises angle, E[cos(phi - mu)] = I1(kappa) / I0(kappa).
    assert np.mean(np.cos(phi + 0.7)) == pytest.approx(i1(8.0) / i0(8.0), abs=0.01)


def test_perturbing_a_nominal_pose_is_a_world_frame_error():
    nominal = dq_from_planar(0.5, 0.2, 1.0)
    errors = PlanarPoseDistribution.from_std(0.0, 0.0, 0.0).sample(3, seed=0)
    np.testing.assert_allclose(dq_compose(errors, nominal), np.tile(nominal, (3, 1)), atol=1e-15)
    shift = dq_from_planar(0.01, 0.0, 0.0)
    x, y, phi = dq_to_planar(dq_compose(shift, nominal))
    assert (x, y, phi) == pytest.approx((0.51, 0.2, 1.0))
