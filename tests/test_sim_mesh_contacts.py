"""Contacts on decomposed objects: penetrations reported, normals in the mesh's normal cone, one per patch."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from workbench.geometry import make_object, pose_matrix
from workbench.geometry.mesh_proximity import MeshProximity
from workbench.sim import BARRETT_BH8, GraspWorld, SimObject
from workbench.sim.closing import penetration_depth
from workbench.sim.engine import pybullet as p
from workbench.sim.mesh_contacts import (
    MERGE_ANGLE_DEG,
    MERGE_TOL,
    cone_normals,
    contacts_on_mesh,
    merged_rows,
)
from workbench.sim.replay import record_configuration, replay_grasps

H = BARRETT_BH8
MAJOR, MINOR = 0.05, 0.015

# Candidates of the unconstrained search on the torus (26 directions x 8 rolls) that were valid while
# the pieces were one compound shape: F1's distal link lies through the tube (24.6 mm deep), and F3's
# distal link presses 10.8 mm into it.
THROUGH_THE_TUBE = {
    "x_m": -0.0201663,
    "y_m": 0.101707,
    "z_m": 0.0896021,
    "qx": 0.621174,
    "qy": 0.664128,
    "qz": -0.242762,
    "qw": 0.337851,
    "spread_deg": 0.0,
    "theta_F1_deg": 86.8243,
    "theta_F2_deg": 114.358,
    "theta_F3_deg": 49.3687,
}
PRESSED_IN = {
    "x_m": 0.0765801,
    "y_m": -0.115065,
    "z_m": -0.00532006,
    "qx": -0.611203,
    "qy": 0.327414,
    "qz": 0.635181,
    "qw": 0.340259,
    "spread_deg": 0.0,
    "theta_F1_deg": 71.2579,
    "theta_F2_deg": 66.9348,
    "theta_F3_deg": 65.8259,
}


@pytest.fixture(scope="module")
def torus() -> SimObject:
    return SimObject.from_rigid(make_object("torus", major_radius=MAJOR, minor_radius=MINOR))


def torus_normals(points: np.ndarray) -> np.ndarray:
    """Analytic outward normals of the torus at points on (or near) its surface."""
    radial = points * [1.0, 1.0, 0.0]
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    out = points - MAJOR * radial
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def capsule_depth(world: GraspWorld, finger: str, mesh: trimesh.Trimesh) -> float:
    """How deep a finger's distal capsule reaches into the mesh, m, from points on its axis."""
    link = world.hand.joints[finger, "distal"]
    shape = p.getCollisionShapeData(world.hand.id, link, physicsClientId=world.client)[0]
    state = p.getLinkState(world.hand.id, link, physicsClientId=world.client)
    capsule = pose_matrix(state[0], state[1]) @ pose_matrix(shape[5], shape[6])
    half, radius = shape[3][0] / 2, shape[3][1]
    points = capsule[:3, 3] + np.linspace(-half, half, 21)[:, None] * capsule[:3, 2]
    return float(trimesh.proximity.signed_distance(mesh, points).max() + radius)


@pytest.mark.parametrize(
    ("record", "finger", "depth_mm"), [(THROUGH_THE_TUBE, "F1", 20.0), (PRESSED_IN, "F3", 8.0)]
)
def test_a_finger_inside_a_decomposed_torus_is_a_penetration(torus, record, finger, depth_mm):
    wrist, spread, thetas = record_configuration(record, H)
    with GraspWorld(H, torus) as world:
        world.hand.set_pose(wrist)
        world.hand.set_configuration(spread, thetas)
        true_depth = capsule_depth(world, finger, torus.mesh)
        reported = penetration_depth(world)
    # the capsule reaches that deep into the mesh; the engine reports the depth into one piece, the same
    # order (with the pieces as one compound shape it reported none)
    assert true_depth > depth_mm * 1e-3
    assert reported > 0.5 * true_depth


# The unconstrained search's best grasp of the torus: with the engine's closest points F1's proximal
# link and the palm touch across seams of the sector pieces (two contacts each), and the palm's
# normals are up to 21 degrees from the torus's.
ACROSS_SEAMS = {
    "x_m": -0.0979947,
    "y_m": 0.102631,
    "z_m": 0.039669,
    "qx": 0.732417,
    "qy": -0.313338,
    "qz": 0.555749,
    "qw": 0.237757,
    "spread_deg": 0.0,
    "theta_F1_deg": 68.1735,
    "theta_F2_deg": 60.2002,
    "theta_F3_deg": 56.4546,
}


def test_contacts_on_a_decomposed_torus_have_its_normals_once_per_patch(torus):
    contacts = replay_grasps(torus, [ACROSS_SEAMS])[0].contacts
    assert len(contacts) >= 6
    # the 64 x 32 mesh's faces are within 3 degrees of the torus; the pieces add their chords
    angle = np.degrees(
        np.arccos(
            np.clip(np.sum(-contacts.normals * torus_normals(contacts.points), axis=1), -1, 1)
        )
    )
    assert angle.max() < 7.0
    links = np.array(contacts.links)
    for name in set(contacts.links):
        points, normals = contacts.points[links == name], contacts.normals[links == name]
        for i in range(len(points)):
            for j in range(i):
                assert np.linalg.norm(points[i] - points[j]) > MERGE_TOL or normals[i] @ normals[
                    j
                ] < np.cos(np.radians(MERGE_ANGLE_DEG))


BOX = trimesh.creation.box(extents=(0.1, 0.1, 0.1))


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


@pytest.mark.parametrize(
    ("point", "inward", "expected"),
    [
        # on a face, tilted 30 degrees: the face's normal
        ((0.01, 0.0, 0.05), (np.sin(0.5236), 0.0, -np.cos(0.5236)), (0, 0, -1)),
        # on an edge, between its two faces: kept
        ((0.05, 0.0, 0.05), _unit((-1, 0, -1)), _unit((-1, 0, -1))),
        ((0.05, 0.0, 0.05), _unit((-1, 0, -3)), _unit((-1, 0, -3))),
        # on an edge, beyond one face: clipped to that face's normal
        ((0.05, 0.0, 0.05), _unit((-1, 0, 0.5)), (-1, 0, 0)),
        # on a corner, inside its cone: kept
        ((0.05, 0.05, 0.05), _unit((-1, -2, -3)), _unit((-1, -2, -3))),
        # pointing out of the object: the face's normal
        ((0.0, 0.02, 0.05), (0, 0, 1), (0, 0, -1)),
    ],
)
def test_normals_are_projected_onto_the_normal_cone_of_a_box(point, inward, expected):
    points, normals = np.array([point], float), np.array([inward], float)
    _, depth, face = trimesh.proximity.closest_point(BOX, points)
    out = cone_normals(MeshProximity(BOX), points, normals, (depth, face))
    np.testing.assert_allclose(out[0], expected, atol=1e-9)


def test_near_coincident_contacts_of_one_link_become_the_nearest():
    points = np.array(
        [
            [0.000, 0, 0],
            [0.002, 0, 0],
            [0.004, 0, 0],  # a chain of 2 mm steps: one contact
            [0.030, 0, 0],  # far from the chain: its own contact
            [0.002, 0, 0],  # another link
            [0.0, 0.1, 0],
            [0.001, 0.1, 0],  # close, but normals 45 degrees apart
        ]
    )
    normals = np.array([[0, 0, -1]] * 6 + [_unit([1, 0, -1])], float)
    links = ("a", "a", "a", "a", "b", "c", "c")
    distances = np.array([3e-4, 1e-4, 2e-4, 5e-4, 9e-4, 1e-4, 2e-4])
    np.testing.assert_array_equal(merged_rows(points, normals, links, distances), [1, 3, 4, 5, 6])


def test_a_closest_point_on_an_internal_face_lowers_its_distance_by_its_depth(torus):
    # a point on the cut face between two sector pieces (phi = -90 deg), 6.3 mm inside the tube
    point = np.array([[0.0, -0.0422, -0.0039]])
    depth = MINOR - np.hypot(MAJOR - 0.0422, 0.0039)
    _, _, _, distances = contacts_on_mesh(
        torus, point, np.array([[0.0, 1.0, 0.0]]), ("F1_distal",), np.array([2.8e-4])
    )
    assert distances[0] == pytest.approx(2.8e-4 - depth, abs=2e-4)


def test_a_convex_object_keeps_the_engine_contacts():
    sphere = SimObject.from_rigid(make_object("sphere", radius=0.04))
    points, normals = np.array([[0.04, 0.0, 0.0]]), np.array([[-0.6, 0.8, 0.0]])
    distances = np.array([1e-4])
    out = contacts_on_mesh(sphere, points, normals, ("palm",), distances)
    assert out[0] is points and out[1] is normals and out[3] is distances


def test_a_closest_point_outside_the_mesh_keeps_its_distance(torus):
    # 2 mm outside the tube's top (a piece of a coarser decomposition could stand off that far)
    point = np.array([[0.0, -MAJOR, MINOR + 0.002]])
    _, _, _, distances = contacts_on_mesh(
        torus, point, np.array([[0.0, 0.0, -1.0]]), ("F1_distal",), np.array([2.8e-4])
    )
    assert distances[0] == 2.8e-4


def test_normals_of_a_batch_are_the_normals_of_each_point_alone():
    torus = make_object("torus").mesh
    proximity = MeshProximity(torus)
    rng = np.random.default_rng(7)
    points = torus.sample(12, seed=7) + rng.normal(size=(12, 3)) * 3e-4
    normals = rng.normal(size=(12, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    _, depth, face = proximity.closest(points)
    batch = cone_normals(proximity, points, normals, (depth, face))
    for i in range(len(points)):
        alone = cone_normals(
            proximity, points[i : i + 1], normals[i : i + 1], (depth[i : i + 1], face[i : i + 1])
        )
        np.testing.assert_array_equal(batch[i], alone[0])
