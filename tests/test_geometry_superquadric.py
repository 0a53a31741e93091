"""Superquadrics (paper 002, Eq. 1-3): surface, inside-outside function, normals, meshes."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.geometry.superquadric import Superquadric

SHAPES = [(1.0, 1.0), (0.1, 1.0), (0.1, 0.1), (2.0, 2.0), (0.5, 1.5), (1.5, 0.3)]
POSE = dict(
    position=[0.1, -0.2, 0.3], quaternion=Rotation.from_euler("xyz", [0.3, -0.5, 1.1]).as_quat()
)

exponents = st.floats(0.1, 2.0)
axes = st.tuples(*[st.floats(0.005, 0.2)] * 3)


@settings(deadline=None, max_examples=30)
@given(semi_axes=axes, beta1=exponents, beta2=exponents, seed=st.integers(0, 2**32 - 1))
def test_parametric_surface_satisfies_the_implicit_equation(semi_axes, beta1, beta2, seed):
    shape = Superquadric(semi_axes, beta1, beta2, **POSE)
    rng = np.random.default_rng(seed)
    v = rng.uniform(-np.pi / 2, np.pi / 2, 200)
    u = rng.uniform(-np.pi, np.pi, 200)
    np.testing.assert_allclose(shape.inside_outside(shape.surface(v, u)), 1.0, atol=1e-9)


@pytest.mark.parametrize("beta1, beta2", SHAPES)
def test_inside_outside_orders_points_and_is_homogeneous(beta1, beta2):
    shape = Superquadric([0.03, 0.02, 0.05], beta1, beta2, **POSE)
    surface = shape.surface(np.linspace(-1.5, 1.5, 11)[:, None], np.linspace(-3.1, 3.1, 13))
    centre = shape.position
    for s in (0.5, 0.9, 1.1, 2.0):
        scaled = centre + s * (surface - centre)
        np.testing.assert_allclose(shape.inside_outside(scaled), s ** (2 / beta1), rtol=1e-9)
    assert shape.inside_outside(centre) == 0.0
    assert shape.inside_outside(centre + 1e200) > 1
    assert np.isnan(shape.inside_outside([np.nan, 0.0, 0.0]))


def test_known_shapes():
    sphere = Superquadric([0.05, 0.05, 0.05], 1.0, 1.0)
    p = np.array([0.01, -0.02, 0.03])
    assert sphere.inside_outside(p) == pytest.approx(p @ p / 0.05**2)
    assert sphere.volume == pytest.approx(4 / 3 * np.pi * 0.05**3)
    np.testing.assert_allclose(sphere.normals(p), p / np.linalg.norm(p))
    assert Superquadric([1, 2, 3], 1e-6, 1e-6).volume == pytest.approx(8 * 6, rel=1e-4)
    assert Superquadric([1, 1, 2], 1e-6, 1.0).volume == pytest.approx(np.pi * 1 * 4, rel=1e-4)
    # Eq. 1 at the poles and along the axes.
    shape = Superquadric([1.0, 2.0, 3.0], 0.3, 0.7)
    np.testing.assert_allclose(shape.surface(np.pi / 2, 0.7), [0, 0, 3], atol=1e-15)
    along_axes = shape.surface(0.0, [0.0, np.pi / 2, np.pi])
    np.testing.assert_allclose(along_axes, [[1, 0, 0], [0, 2, 0], [-1, 0, 0]], atol=1e-15)


@pytest.mark.parametrize("beta1, beta2", SHAPES)
def test_normals_are_the_normalised_gradient(beta1, beta2):
    shape = Superquadric([0.03, 0.02, 0.05], beta1, beta2, **POSE)
    points, normals = shape.sample_surface(300, seed=1)
    h = 1e-7
    gradient = np.stack(
        [
            (shape.inside_outside(points + h * e) - shape.inside_outside(points - h * e)) / (2 * h)
            for e in np.eye(3)
        ],
        axis=-1,
    )
    gradient /= np.linalg.norm(gradient, axis=1, keepdims=True)
    np.testing.assert_allclose(normals, gradient, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-12)
    # Outward: a small step along the normal leaves the solid.
    assert np.all(shape.inside_outside(points + 1e-4 * normals) > 1)
    # Constant along rays from the centre.
    np.testing.assert_allclose(
        shape.normals(shape.position + 3 * (points - shape.position)), normals, atol=1e-12
    )
    assert np.isnan(shape.normals(shape.position)).all()


@pytest.mark.parametrize("beta1, beta2", SHAPES)
def test_samples_lie_on_the_surface_and_are_seeded(beta1, beta2):
    shape = Superquadric([0.03, 0.02, 0.05], beta1, beta2, **POSE)
    points, _ = shape.sample_surface(1000, seed=7)
    np.testing.assert_allclose(shape.inside_outside(points), 1.0, atol=1e-12)
    again, _ = shape.sample_surface(1000, seed=7)
    np.testing.assert_array_equal(points, again)
    assert not np.array_equal(points, shape.sample_surface(1000, seed=8)[0])
    assert shape.sample_surface(0, seed=7)[0].shape == (0, 3)


def test_sampling_is_roughly_area_uniform():
    # A flat-faced box: each face should get a share of samples proportional to its area.
    shape = Superquadric([0.01, 0.02, 0.04], 0.1, 0.1)
    points, _ = shape.sample_surface(20000, seed=3)
    face = np.argmax(np.abs(points) / shape.semi_axes, axis=1)
    share = np.bincount(face, minlength=3) / len(points)
    a = shape.semi_axes
    area = np.array([a[1] * a[2], a[0] * a[2], a[0] * a[1]])
    np.testing.assert_allclose(share, area / area.sum(), atol=0.02)


@pytest.mark.parametrize("beta1, beta2", SHAPES)
def test_mesh_is_watertight_with_the_analytic_volume(beta1, beta2):
    shape = Superquadric([0.03, 0.02, 0.05], beta1, beta2, **POSE)
    mesh = shape.mesh()
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume == pytest.approx(shape.volume, rel=3e-3)
    np.testing.assert_allclose(mesh.center_mass, shape.position, atol=1e-5)
    np.testing.assert_allclose(shape.inside_outside(mesh.vertices), 1.0, atol=1e-9)


def test_pose_round_trip_and_rotation_invariance():
    shape = Superquadric([0.03, 0.02, 0.05], 0.6, 1.3, **POSE)
    at_origin = Superquadric([0.03, 0.02, 0.05], 0.6, 1.3)
    local = np.random.default_rng(0).normal(scale=0.04, size=(50, 3))
    world = shape.to_world(local)
    np.testing.assert_allclose(shape.to_model(world), local, atol=1e-15)
    np.testing.assert_allclose(
        shape.inside_outside(world), at_origin.inside_outside(local), rtol=1e-12
    )
    np.testing.assert_allclose(
        shape.normals(world), shape.rotation.apply(at_origin.normals(local)), atol=1e-12
    )
    np.testing.assert_allclose(shape.inside_outside(shape.project(world)), 1.0, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(semi_axes=[0.0, 1.0, 1.0], beta1=1.0, beta2=1.0),
        dict(semi_axes=[1.0, 1.0], beta1=1.0, beta2=1.0),
        dict(semi_axes=[1.0, 1.0, 1.0], beta1=0.0, beta2=1.0),
        dict(semi_axes=[1.0, 1.0, 1.0], beta1=1.0, beta2=2.5),
        dict(semi_axes=[1.0, 1.0, 1.0], beta1=1.0, beta2=1.0, quaternion=[0, 0, 0, 0]),
        dict(semi_axes=[1.0, 1.0, 1.0], beta1=1.0, beta2=1.0, position=[np.nan, 0, 0]),
    ],
)
def test_bad_parameters_raise(kwargs):
    with pytest.raises(ValueError):
        Superquadric(**kwargs)
