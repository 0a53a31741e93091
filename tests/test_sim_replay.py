"""Planner rows set again (replay), table clearance of a hand, rigid bodies of a demonstration."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.geometry import make_object
from workbench.sim import (
    BARRETT_BH8,
    UNCONSTRAINED,
    GraspWorld,
    SearchGrid,
    SimObject,
    thumb_constrained_search,
)
from workbench.sim.demonstration import body_prefix, placement_errors
from workbench.sim.replay import planned_grasp, record_configuration, replay_grasps
from workbench.sim.scoring import thumb_offset
from workbench.sim.table_clearance import table_clearance

H = BARRETT_BH8


@pytest.fixture(scope="module")
def sphere() -> SimObject:
    return SimObject.from_rigid(make_object("sphere", radius=0.04))


@pytest.fixture(scope="module")
def search(sphere):
    return thumb_constrained_search(
        sphere, "precision", [0.04, 0.0, 0.0], [0.0, 0.0, 1.0], grid=SearchGrid(step_deg=30.0)
    )


def test_record_configuration_round_trip(search):
    record = search.best
    wrist, spread, thetas = record_configuration(record, H)
    assert np.allclose(wrist[:3, 3], record[["x_m", "y_m", "z_m"]].to_numpy(float))
    assert np.allclose(
        Rotation.from_matrix(wrist[:3, :3]).as_quat(),
        record[["qx", "qy", "qz", "qw"]].to_numpy(float),
    )
    assert np.isclose(np.degrees(spread), record["spread_deg"])
    assert all(np.isclose(np.degrees(thetas[f]), record[f"theta_{f}_deg"]) for f in H.finger_names)


def test_record_configuration_rejects_missing_and_nan(search):
    record = search.best.drop("qw")
    with pytest.raises(ValueError, match="lacks"):
        record_configuration(record, H)
    bad = search.best.copy()
    bad["x_m"] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        record_configuration(bad, H)


def test_replay_gives_the_searched_contacts(sphere, search):
    valid = search.candidates[search.candidates["status"] == "ok"].head(5)
    closed = replay_grasps(sphere, [r for _, r in valid.iterrows()])
    for (_, record), grasp in zip(valid.iterrows(), closed):
        assert len(grasp.contacts) == record["n_contacts"]
        assert grasp.palm_contact == record["palm_contact"]
        point = record[["px_m", "py_m", "pz_m"]].to_numpy(float)
        assert np.isclose(thumb_offset(grasp, H.thumb, point), record["thumb_offset_m"], atol=1e-6)
    assert replay_grasps(sphere, []) == []


def test_planned_grasp_with_and_without_placement(search):
    plan = planned_grasp(search.best, "precision")
    assert np.allclose(plan.thumb_point, search.best[["px_m", "py_m", "pz_m"]].to_numpy(float))
    plan = planned_grasp(search.best.drop(["px_m", "py_m", "pz_m"]), UNCONSTRAINED)
    assert np.all(np.isnan(plan.thumb_point)) and plan.gtype is UNCONSTRAINED


def _pose(rotation: Rotation, translation) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = rotation.as_matrix()
    out[:3, 3] = translation
    return out


def test_clearance_of_a_palm_down_hand():
    # Palm normal straight down above the box: the open fingers hang below the palm's far face, and the
    # whole hand stays above the table.
    box = SimObject.from_rigid(make_object("box"))
    top = box.mesh.vertices[:, 2].max()
    wrist = _pose(Rotation.from_matrix(np.diag([1.0, -1.0, -1.0])), [0.0, 0.0, top + 0.2])
    open_hand = table_clearance(box, wrist, spread=0.0, thetas={})
    table = box.mesh.vertices[:, 2].min()
    assert open_hand < top + 0.2 - H.palm_height - table
    assert open_hand > 0


@settings(deadline=None, max_examples=15)
@given(
    rotvec=st.lists(st.floats(-3, 3), min_size=3, max_size=3),
    lift=st.floats(0.0, 0.2),
    turn=st.floats(-np.pi, np.pi),
    theta=st.floats(0.0, np.radians(140)),
)
def test_clearance_moves_with_height_and_ignores_turns(rotvec, lift, turn, theta):
    obj = SimObject.from_rigid(make_object("sphere", radius=0.04))
    wrist = _pose(Rotation.from_rotvec(rotvec), [0.02, -0.01, 0.15])
    thetas = {f: theta for f in H.finger_names}
    base = table_clearance(obj, wrist, spread=0.3, thetas=thetas)
    raised = wrist.copy()
    raised[2, 3] += lift
    assert np.isclose(table_clearance(obj, raised, spread=0.3, thetas=thetas), base + lift)
    turned = _pose(Rotation.from_euler("z", turn), [0.0, 0.0, 0.0]) @ wrist
    assert np.isclose(table_clearance(obj, turned, spread=0.3, thetas=thetas), base)


@pytest.mark.parametrize(
    "rotvec", [(0.0, 0.0, 0.0), (np.pi, 0.0, 0.0), (np.pi / 2, 0.0, 0.0), (0.4, 1.1, -0.3)]
)
def test_clearance_matches_the_engine(rotvec):
    # The plane of the table as the top face of a wide slab: pybullet's distance from the hand to the slab.
    sphere = SimObject.from_rigid(make_object("sphere", radius=0.04))
    table = sphere.mesh.vertices[:, 2].min()
    slab = SimObject.from_rigid(make_object("box", extents=(2.0, 2.0, 0.02)))
    slab = SimObject(
        slab.name,
        slab.mesh.copy().apply_translation([0, 0, table - 0.01]),
        slab.mass,
        slab.center_mass + [0, 0, table - 0.01],
        slab.principal_inertia,
        slab.principal_axes,
        tuple(p.copy().apply_translation([0, 0, table - 0.01]) for p in slab.pieces),
    )
    wrist = _pose(Rotation.from_rotvec(rotvec), [0.0, 0.0, 0.3])
    thetas = {"F1": 0.6, "F2": 0.9, "F3": 0.3}
    expected = table_clearance(sphere, wrist, spread=0.4, thetas=thetas)
    assert expected > 0
    with GraspWorld(H, slab) as world:
        world.hand.set_pose(wrist)
        world.hand.set_configuration(0.4, thetas)
        measured = world.distance(1.0)
    assert np.isclose(measured, expected, atol=1e-3)


def test_body_prefix_from_the_capture_names():
    names = {
        "thumb": {"name": "Thumb", "type": "Rigid Body"},
        "cup": {"name": "Object", "type": "Rigid Body"},
        "thumb_marker1": {"name": "Thumb:Marker1", "type": "Marker"},
    }
    recording = SimpleNamespace(meta=SimpleNamespace(extra={"names": names}))
    assert body_prefix(recording, "object") == "cup" and body_prefix(recording, "THUMB") == "thumb"
    with pytest.raises(ValueError, match="rigid bodies: \\['Object', 'Thumb'\\]"):
        body_prefix(recording, "Thumb:Marker1")


def test_placement_errors_are_distances_and_angles():
    true_point = np.array([[0.0, 0.0, 0.04], [0.03, 0.0, 0.0]])
    measured = true_point + [[0.0, 0.0, 0.01], [0.003, 0.004, 0.0]]
    on_surface = true_point + [[0.002, 0.0, 0.0], [0.0, 0.0, 0.0]]
    true_direction = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    direction = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0 + 1e-12]])  # rounding past 1 is clipped
    measured_mm, surface_mm, angle_deg = placement_errors(
        measured, on_surface, direction, true_point, true_direction
    )
    assert np.allclose(measured_mm, [10.0, 5.0]) and np.allclose(surface_mm, [2.0, 0.0])
    assert np.allclose(angle_deg, [90.0, 0.0])
