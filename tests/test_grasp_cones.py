"""Friction cones, primitive wrenches, grasp matrix and torque scale."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.grasp import (
    ContactModel,
    default_torque_scale,
    friction_cone_edges,
    grasp_matrix,
    primitive_wrenches,
    scale_torques,
    tangent_basis,
)


def random_unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1), mu=st.floats(0.0, 2.0), m=st.integers(1, 16))
def test_edges_have_unit_normal_component_and_mu_tangential(seed, mu, m):
    n = random_unit(np.random.default_rng(seed), 5)
    edges = friction_cone_edges(n, mu, m)
    assert edges.shape == (5, m, 3)
    normal_part = np.einsum("imk,ik->im", edges, n)
    np.testing.assert_allclose(normal_part, 1.0, atol=1e-12)
    tangential = edges - normal_part[..., None] * n[:, None, :]
    np.testing.assert_allclose(np.linalg.norm(tangential, axis=2), mu, atol=1e-12)
    unit = friction_cone_edges(n, mu, m, unit_edges=True)
    np.testing.assert_allclose(np.linalg.norm(unit, axis=2), 1.0, atol=1e-12)
    np.testing.assert_allclose(unit * np.sqrt(1 + mu**2), edges, atol=1e-12)


def test_edges_are_equally_spaced_from_t1_towards_t2():
    n = np.array([[0.0, 0.0, 1.0]])
    t1, t2 = tangent_basis(n)
    edges = friction_cone_edges(n, 0.5, 4)[0]
    expected = [n[0] + 0.5 * t1[0], n[0] + 0.5 * t2[0], n[0] - 0.5 * t1[0], n[0] - 0.5 * t2[0]]
    np.testing.assert_allclose(edges, expected, atol=1e-15)


def test_tangent_basis_is_orthonormal_right_handed_and_deterministic():
    n = random_unit(np.random.default_rng(1), 50)
    t1, t2 = tangent_basis(n)
    for a, b in [(t1, t2), (t1, n), (t2, n)]:
        np.testing.assert_allclose(np.sum(a * b, axis=1), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(t1, axis=1), 1.0)
    np.testing.assert_allclose(np.cross(t1, t2), n, atol=1e-12)
    again = tangent_basis(n)
    np.testing.assert_array_equal(again[0], t1)


def test_tangent_basis_follows_given_tangents():
    n = np.array([[0.0, 0.0, 1.0]])
    t1, t2 = tangent_basis(n, tangents=[[1.0, 1.0, 5.0]])
    np.testing.assert_allclose(t1, [[1 / np.sqrt(2), 1 / np.sqrt(2), 0.0]])
    with pytest.raises(ValueError):
        tangent_basis(n, tangents=[[0.0, 0.0, 2.0]])


@pytest.mark.parametrize(
    "kwargs", [dict(mu=-0.1), dict(mu=0.5, n_edges=0), dict(mu=0.5, n_edges=2.5)]
)
def test_bad_cone_arguments(kwargs):
    with pytest.raises(ValueError):
        friction_cone_edges([[0, 0, 1.0]], **kwargs)
    with pytest.raises(ValueError):
        friction_cone_edges([[0, 0, 0.0]], 0.5)


def test_primitive_wrenches_are_force_and_scaled_moment():
    rng = np.random.default_rng(2)
    p, n, c = rng.normal(size=(3, 3)), random_unit(rng, 3), rng.normal(size=3)
    w = primitive_wrenches(p, n, ContactModel(0.3, n_edges=6, torque_scale=2.5), center_of_mass=c)
    edges = friction_cone_edges(n, 0.3, 6).reshape(-1, 3)
    np.testing.assert_allclose(w[:, :3], edges)
    np.testing.assert_allclose(w[:, 3:], 2.5 * np.cross(np.repeat(p - c, 6, axis=0), edges))


def test_default_torque_scale_prefers_surface_and_handles_degenerate():
    c = np.zeros(3)
    assert default_torque_scale(c, points=[[0.1, 0, 0], [0, -0.2, 0]]) == pytest.approx(5.0)
    assert default_torque_scale(c, points=[[0.1, 0, 0]], surface_points=[[0, 0, 0.5]]) == 2.0
    assert default_torque_scale(c, points=[[0.0, 0, 0]]) == 1.0
    with pytest.raises(ValueError):
        default_torque_scale(c)
    w = primitive_wrenches(
        [[0.1, 0, 0], [0, -0.2, 0]],
        [[-1.0, 0, 0], [0, 1.0, 0]],
        ContactModel(0.5),
        center_of_mass=c,
    )
    expected = primitive_wrenches(
        [[0.1, 0, 0], [0, -0.2, 0]],
        [[-1.0, 0, 0], [0, 1.0, 0]],
        ContactModel(0.5, torque_scale=5.0),
        center_of_mass=c,
    )
    np.testing.assert_allclose(w, expected)


def test_soft_finger_adds_torsion_about_the_normal():
    p, n = np.array([[0.0, 0.0, 0.0]]), np.array([[0.0, 0.0, 1.0]])
    hard = primitive_wrenches(
        p, n, ContactModel(0.5, n_edges=4, torque_scale=1.0), center_of_mass=np.zeros(3)
    )
    soft = primitive_wrenches(
        p,
        n,
        ContactModel(0.5, n_edges=4, torque_scale=1.0, soft_finger=True, torsional_friction=0.01),
        center_of_mass=np.zeros(3),
    )
    assert soft.shape == (8, 6)
    np.testing.assert_allclose(soft[:4, :3], hard[:, :3])
    np.testing.assert_allclose(soft[:4, 5], 0.01)
    np.testing.assert_allclose(soft[4:, 5], -0.01)
    with pytest.raises(ValueError):
        primitive_wrenches(p, n, ContactModel(0.5, soft_finger=True), center_of_mass=np.zeros(3))


def test_grasp_matrix_maps_contact_forces_to_the_sum_of_wrenches():
    rng = np.random.default_rng(3)
    p, c, f = rng.normal(size=(4, 3)), rng.normal(size=3), rng.normal(size=(4, 3))
    g = grasp_matrix(p, center_of_mass=c, torque_scale=0.7)
    assert g.shape == (6, 12)
    expected = np.concatenate([f.sum(axis=0), 0.7 * np.cross(p - c, f).sum(axis=0)])
    np.testing.assert_allclose(g @ f.ravel(), expected, atol=1e-12)


def test_wrenches_rotate_with_the_grasp_when_tangents_do():
    rng = np.random.default_rng(4)
    p, n, t = rng.normal(size=(3, 3)), random_unit(rng, 3), rng.normal(size=(3, 3))
    r = Rotation.random(random_state=5)
    w = primitive_wrenches(
        p, n, ContactModel(0.4, torque_scale=1.0), center_of_mass=np.zeros(3), tangents=t
    )
    wr = primitive_wrenches(
        r.apply(p),
        r.apply(n),
        ContactModel(0.4, torque_scale=1.0),
        center_of_mass=np.zeros(3),
        tangents=r.apply(t),
    )
    np.testing.assert_allclose(wr[:, :3], r.apply(w[:, :3]), atol=1e-12)
    np.testing.assert_allclose(wr[:, 3:], r.apply(w[:, 3:]), atol=1e-12)


def test_scale_torques():
    w = scale_torques([[1.0, 2, 3, 4, 5, 6]], 0.5)
    np.testing.assert_allclose(w, [[1, 2, 3, 2, 2.5, 3]])
    with pytest.raises(ValueError):
        scale_torques([[1.0, 2, 3, 4, 5, 6]], 0.0)
