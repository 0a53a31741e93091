"""Closest points on a mesh: the numbers of trimesh.proximity.closest_point, near-ties included."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.geometry import make_object
from workbench.geometry.mesh_proximity import MeshProximity
from workbench.sim import SimObject

# long handle faces (the hammer), many small faces (the light bulb), a torus, and a box whose
# corners and edges are shared by faces at right angles
MESHES = {
    "hammer": make_object("hammer").mesh,
    "light_bulb": make_object("light_bulb").mesh,
    "torus": make_object("torus").mesh,
    "box": trimesh.creation.box(extents=(0.1, 0.06, 0.04)),
}
PROXIMITY = {name: MeshProximity(mesh) for name, mesh in MESHES.items()}


def _queries(mesh: trimesh.Trimesh, seed: int, kind: str, count: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    if kind == "vertex":  # ties between every face of a vertex
        return mesh.vertices[rng.choice(len(mesh.vertices), count)]
    if kind == "edge":  # ties between the two faces of an edge
        corners = mesh.triangles[rng.choice(len(mesh.faces), count)]
        w = rng.random((count, 1))
        return corners[:, 0] * w + corners[:, 1] * (1 - w)
    points = mesh.sample(count, seed=seed)
    if kind == "surface":
        return points
    # off the surface by 0.01-10 mm, inside and outside: near-ties farther than trimesh's margin
    return points + rng.normal(size=(count, 3)) * 10.0 ** rng.uniform(-5, -2, (count, 1))


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(sorted(MESHES)),
    kind=st.sampled_from(["vertex", "edge", "surface", "off"]),
    count=st.integers(1, 12),
    seed=st.integers(0, 2**31 - 1),
)
def test_closest_points_equal_trimesh(name, kind, count, seed):
    points = _queries(MESHES[name], seed, kind, count)
    expected = trimesh.proximity.closest_point(MESHES[name], points)
    for ours, theirs in zip(PROXIMITY[name].closest(points), expected):
        np.testing.assert_array_equal(ours, theirs)


def test_a_point_far_from_the_mesh_and_no_points():
    mesh, proximity = MESHES["hammer"], PROXIMITY["hammer"]
    far = np.array([[1.0, -2.0, 0.5]])
    for ours, theirs in zip(proximity.closest(far), trimesh.proximity.closest_point(mesh, far)):
        np.testing.assert_array_equal(ours, theirs)
    closest, distance, face = proximity.closest(np.empty((0, 3)))
    assert closest.shape == (0, 3) and distance.shape == (0,) and face.shape == (0,)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_faces_near_are_the_r_tree_s_faces_in_its_order(name):
    mesh, proximity = MESHES[name], PROXIMITY[name]
    points = mesh.sample(20, seed=4)
    reach = np.linspace(1e-4, 5e-3, 20)
    faces, starts, closest = proximity.faces_near(points, reach)
    for i, (point, r) in enumerate(zip(points, reach)):
        expected = list(mesh.triangles_tree.intersection(np.concatenate([point - r, point + r])))
        assert faces[starts[i] : starts[i + 1]].tolist() == expected
        np.testing.assert_array_equal(
            closest[starts[i] : starts[i + 1]],
            trimesh.triangles.closest_point(
                mesh.triangles[expected], np.repeat(point[None], len(expected), 0)
            ),
        )


def test_a_sim_object_pickles_without_its_proximity_and_builds_it_again():
    obj = SimObject.from_rigid(make_object("hammer"))
    points = obj.mesh.sample(5, seed=1)
    before = obj.proximity.closest(points)
    copy = pickle.loads(pickle.dumps(obj))
    assert "proximity" not in copy.__dict__
    for ours, theirs in zip(copy.proximity.closest(points), before):
        np.testing.assert_array_equal(ours, theirs)
