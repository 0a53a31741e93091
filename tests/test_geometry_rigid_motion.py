"""Rigid-body motion from sampled poses: derivatives, angular velocity, Newton-Euler wrench."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from workbench.geometry.rigid_motion import (
    GRAVITY,
    angular_velocity,
    inertial_wrench,
    time_derivative,
)

T = np.arange(300) * 0.01


def test_derivatives_of_a_polynomial_are_exact():
    x = np.column_stack([T**2, 3 * T**3])
    np.testing.assert_allclose(
        time_derivative(x, 0.01, 1), np.column_stack([2 * T, 9 * T**2]), atol=1e-9
    )
    np.testing.assert_allclose(
        time_derivative(x, 0.01, 2), np.column_stack([np.full_like(T, 2), 18 * T]), atol=1e-7
    )
    assert time_derivative(np.array([[1.0]]), 0.01, 1).shape == (1, 1)


@pytest.mark.parametrize("axis", [[0, 0, 1], [1, 1, 0], [0.3, -0.5, 0.8]])
def test_angular_velocity_of_a_steady_spin_about_any_axis(axis):
    axis = np.array(axis) / np.linalg.norm(axis)
    start = Rotation.from_euler("xyz", [0.4, -0.2, 1.0])
    rotation = Rotation.from_rotvec(np.outer(1.5 * T, axis)) * start
    np.testing.assert_allclose(
        angular_velocity(rotation, 0.01), np.tile(1.5 * axis, (len(T), 1)), atol=1e-9
    )


def test_a_body_at_rest_needs_its_weight_and_a_thrown_body_needs_nothing():
    still = inertial_wrench(
        T, np.zeros((len(T), 3)), np.tile([0, 0, 0, 1.0], (len(T), 1)), 2.0, np.zeros(3), np.eye(3)
    )
    np.testing.assert_allclose(
        still[1], np.tile([0, 0, 2.0 * 9.81, 0, 0, 0], (len(T), 1)), atol=1e-9
    )
    falling = np.outer(0.5 * T**2, GRAVITY) + np.outer(T, [1.0, 0.0, 2.0])
    _, wrench = inertial_wrench(
        T, falling, np.tile([0, 0, 0, 1.0], (len(T), 1)), 2.0, np.zeros(3), np.eye(3)
    )
    np.testing.assert_allclose(wrench, 0.0, atol=1e-8)


def test_an_offset_centre_of_mass_and_a_tilted_spin_need_a_gyroscopic_torque():
    inertia = np.diag([1e-3, 2e-3, 4e-3])
    axis = np.array([1.0, 0.0, 1.0]) / np.sqrt(2)  # not a principal axis: N = ω × I ω ≠ 0
    rotation = Rotation.from_rotvec(np.outer(3.0 * T, axis))
    com, wrench = inertial_wrench(
        T, np.zeros((len(T), 3)), rotation.as_quat(), 0.0, np.array([0.1, 0, 0]), inertia
    )
    np.testing.assert_allclose(np.linalg.norm(com, axis=1), 0.1)
    omega = 3.0 * axis
    inertia_world = rotation.as_matrix() @ inertia @ rotation.as_matrix().transpose(0, 2, 1)
    expected = np.cross(omega, np.einsum("tij,j->ti", inertia_world, omega))
    np.testing.assert_allclose(wrench[10:-10, 3:], expected[10:-10], atol=1e-6)
    quasi_static = inertial_wrench(
        T,
        np.zeros((len(T), 3)),
        rotation.as_quat(),
        1.0,
        np.zeros(3),
        inertia,
        include_inertia=False,
    )[1]
    np.testing.assert_allclose(quasi_static, np.tile([0, 0, 9.81, 0, 0, 0], (len(T), 1)))
