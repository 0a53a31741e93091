"""Rerun logging of simulated grasps, read back from the .rrd files."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.geometry import make_object
from workbench.sim import (
    BARRETT_BH8,
    DynamicGrasp,
    SearchGrid,
    SimObject,
    hand_link_poses,
    simulate_grasp,
    thumb_constrained_search,
)
from workbench.sim.closing import Contacts
from workbench.sim.replay import record_configuration, replay_grasps
from workbench.sim.trace import SimulationTrace
from workbench.viz.rerun import read_rrd, study_recording
from workbench.viz.sim_rerun import (
    SimulationRecorder,
    cone_strips,
    log_closing,
    log_contacts,
    log_replayed_search,
    log_search,
)

H = BARRETT_BH8


@pytest.fixture(scope="module")
def sphere() -> SimObject:
    return SimObject.from_rigid(make_object("sphere", radius=0.04))


@pytest.fixture(scope="module")
def search(sphere):
    return thumb_constrained_search(
        sphere, "precision", [0.04, 0.0, 0.0], [0.0, 0.0, 1.0], grid=SearchGrid(step_deg=30.0)
    )


def _column(batches, name):
    return [
        value
        for batch in batches
        if name in batch.schema.names
        for value in batch.column(name).to_pylist()
    ]


unit_vectors = (
    st.lists(st.floats(-1, 1), min_size=3, max_size=3)
    .map(np.array)
    .filter(lambda v: np.linalg.norm(v) > 0.1)
    .map(lambda v: v / np.linalg.norm(v))
)


@settings(deadline=None, max_examples=25)
@given(
    normal=unit_vectors,
    mu=st.floats(0.1, 2.0),
    n_edges=st.integers(3, 12),
    height=st.floats(0.005, 0.05),
)
def test_cone_edges_make_the_friction_angle_and_lie_outside(normal, mu, n_edges, height):
    apex = np.array([0.1, -0.2, 0.3])
    strips = cone_strips(apex[None], normal[None], mu, n_edges, height)
    assert len(strips) == 1 + n_edges
    base = strips[0]
    assert base.shape == (n_edges + 1, 3) and np.allclose(base[0], base[-1])
    for edge in strips[1:]:
        assert np.allclose(edge[0], apex)
        along = apex - edge[1]  # the force direction of that edge
        assert np.isclose(along @ normal, height)  # base one cone height outside the surface
        angle = np.arccos(along @ normal / np.linalg.norm(along))
        assert np.isclose(angle, np.arctan(mu))


def test_cone_strips_of_no_contacts_are_empty():
    assert cone_strips(np.empty((0, 3)), np.empty((0, 3)), 0.9) == []


def test_search_round_trip(tmp_path, sphere, search):
    candidates = search.candidates[search.candidates["status"] == "ok"].head(4)
    closed = replay_grasps(sphere, [r for _, r in candidates.iterrows()])
    path = tmp_path / "search.rrd"
    with study_recording("test", path) as stream:
        end = log_search(
            stream, "scene", H, sphere.mesh, candidates, [c.contacts for c in closed], mu=0.9
        )
    assert end == len(candidates)
    chunks = read_rrd(path)
    assert len(_column(chunks["/scene/object/mesh"], "Mesh3D:vertex_positions")[0]) == len(
        sphere.mesh.vertices
    )
    for link in ("palm", "F1_proximal", "F3_distal"):
        assert f"/scene/hand/{link}/geometry" in chunks
        steps = _column(chunks[f"/scene/hand/{link}"], "step")
        translations = _column(chunks[f"/scene/hand/{link}"], "Transform3D:translation")
        assert steps == list(range(len(candidates)))
        for (_, record), logged in zip(candidates.iterrows(), translations):
            wrist, spread, thetas = record_configuration(record, H)
            expected = hand_link_poses(H, wrist, spread=spread, thetas=thetas)[link][:3, 3]
            assert np.allclose(logged[0], expected, atol=1e-6)
    positions = _column(chunks["/scene/hand/contacts"], "Points3D:positions")
    assert [len(p) for p in positions] == [len(c.contacts) for c in closed]
    strips = _column(chunks["/scene/hand/contacts/cones"], "LineStrips3D:strips")
    assert [len(s) for s in strips] == [9 * len(c.contacts) for c in closed]
    epsilon = [v[0] for v in _column(chunks["/series/epsilon"], "Scalars:scalars")]
    assert np.allclose(epsilon, candidates["epsilon"])


def test_replayed_search_logs_the_replayed_contacts(tmp_path, sphere, search):
    candidates = search.candidates[search.candidates["status"] == "ok"].head(3)
    closed = replay_grasps(sphere, [r for _, r in candidates.iterrows()])
    paths = {"given": tmp_path / "given.rrd", "replayed": tmp_path / "replayed.rrd"}
    with study_recording("test", paths["given"]) as stream:
        log_search(
            stream, "scene", H, sphere.mesh, candidates, [c.contacts for c in closed], mu=0.9
        )
    with study_recording("test", paths["replayed"]) as stream:
        end = log_replayed_search(stream, "scene", H, sphere, candidates, mu=0.9)
    assert end == len(candidates)
    given, replayed = (read_rrd(path) for path in paths.values())
    for entity, column in (
        ("/scene/hand/contacts", "Points3D:positions"),
        ("/scene/hand/contacts/cones", "LineStrips3D:strips"),
    ):
        logged = _column(replayed[entity], column)
        assert len(logged) == len(candidates)
        for a, b in zip(_column(given[entity], column), logged):
            assert np.array_equal(np.asarray(a, dtype=object), np.asarray(b, dtype=object))


def test_closing_goes_from_the_open_hand_to_the_planned_grasp(tmp_path, sphere, search):
    record = search.candidates[search.candidates["status"] == "ok"].iloc[0]
    (closed,) = replay_grasps(sphere, [record])
    path = tmp_path / "closing.rrd"
    with study_recording("test", path) as stream:
        log_closing(stream, "scene", H, record, closed.contacts, mu=0.9, n_steps=5)
    chunks = read_rrd(path)
    wrist, spread, thetas = record_configuration(record, H)
    open_hand = {f: H.theta_limits[0] for f in thetas}
    for link in ("F1_distal", "F3_distal"):
        assert _column(chunks[f"/scene/hand/{link}"], "closing") == list(range(5))
        logged = _column(chunks[f"/scene/hand/{link}"], "Transform3D:translation")
        for step, thetas_at in ((0, open_hand), (4, thetas)):
            expected = hand_link_poses(H, wrist, spread=spread, thetas=thetas_at)[link][:3, 3]
            assert np.allclose(logged[step][0], expected, atol=1e-6)
    # the contacts are cleared while closing, and shown once closed
    positions = _column(chunks["/scene/hand/contacts"], "Points3D:positions")
    assert len(positions) == 1 and len(positions[0]) == len(closed.contacts)


def test_log_search_checks_lengths(tmp_path, sphere, search):
    with study_recording("test", tmp_path / "bad.rrd") as stream:
        with pytest.raises(ValueError, match="contact sets"):
            log_search(stream, "scene", H, sphere.mesh, search.candidates.head(2), [], mu=0.9)


def test_contacts_in_a_moved_frame(tmp_path):
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_euler("z", 90, degrees=True).as_matrix()
    pose[:3, 3] = [0.0, 0.0, 0.5]
    contacts = Contacts(
        np.array([[0.01, 0.0, 0.0]]), np.array([[-1.0, 0.0, 0.0]]), ("F1_distal",), np.zeros(1)
    )
    path = tmp_path / "moved.rrd"
    with study_recording("test", path) as stream:
        stream.set_time("time", duration=0.0)
        log_contacts(stream, "scene", contacts, mu=0.5, pose=pose)
        stream.set_time("time", duration=1.0)
        log_contacts(stream, "scene", None, mu=0.5)
    chunks = read_rrd(path)
    positions = _column(chunks["/scene/hand/contacts"], "Points3D:positions")
    assert np.allclose(positions[0][0], [0.0, 0.01, 0.5], atol=1e-7)
    arrows = _column(chunks["/scene/hand/contacts/normals"], "Arrows3D:vectors")
    assert np.allclose(
        np.array(arrows[0][0]) / np.linalg.norm(arrows[0][0]), [0.0, -1.0, 0.0], atol=1e-6
    )
    assert any(
        "Clear" in name for batch in chunks["/scene/hand/contacts"] for name in batch.schema.names
    )


def test_simulation_recorder_logs_the_lift(tmp_path):
    cylinder = SimObject.from_rigid(make_object("cylinder"))
    wrist = np.eye(4)
    wrist[:3, :3] = np.diag([1.0, -1.0, -1.0])
    wrist[2, 3] = cylinder.mesh.vertices[:, 2].max() + H.palm_height + 0.005
    path = tmp_path / "simulation.rrd"
    with study_recording("test", path) as stream:
        recorder = SimulationRecorder(stream, "sim", mu=0.9, time_offset_s=2.0)
        outcome = simulate_grasp(
            (0.0, 0.0, 0.0), hand=H, obj=cylinder, grasp=DynamicGrasp(wrist), recorder=recorder
        )
    chunks = read_rrd(path)
    times = (
        np.array(_column(chunks["/sim/object"], "time"), dtype="timedelta64[ns]").astype(float)
        / 1e9
    )
    assert len(times) == recorder.calls > 10
    assert times[0] >= 2.0 and np.all(np.diff(times) > 0)
    heights = np.array([t[0][2] for t in _column(chunks["/sim/object"], "Transform3D:translation")])
    rest = -cylinder.mesh.vertices[:, 2].min()
    assert np.isclose(heights[0], rest, atol=2e-3)
    assert (heights[-1] - heights[0] > 0.05) == outcome["lifted"]
    assert "/sim/object/mesh" in chunks and "/sim/hand/F3_distal/geometry" in chunks
    assert any(len(p) for p in _column(chunks["/sim/hand/contacts"], "Points3D:positions") if p)


def _timed_rows(batches, name: str) -> list[tuple]:
    """``(time, value)`` of every row that logs ``name``, in time order, read batch by batch."""
    return sorted(
        (time, value)
        for batch in batches
        if name in batch.schema.names and "time" in batch.schema.names
        for time, value in zip(batch.column("time").to_pylist(), batch.column(name).to_pylist())
        if value is not None
    )


def test_a_trace_replayed_logs_what_the_live_recorder_logs(tmp_path):
    cylinder = SimObject.from_rigid(make_object("cylinder"))
    wrist = np.eye(4)
    wrist[:3, :3] = np.diag([1.0, -1.0, -1.0])
    wrist[2, 3] = cylinder.mesh.vertices[:, 2].max() + H.palm_height + 0.005
    grasp, error = DynamicGrasp(wrist), (0.004, -0.003, 0.05)
    live, replayed = tmp_path / "live.rrd", tmp_path / "replayed.rrd"
    with study_recording("test", live) as stream:
        recorder = SimulationRecorder(stream, "sim", mu=0.9)
        outcome = simulate_grasp(error, hand=H, obj=cylinder, grasp=grasp, recorder=recorder)
    trace = SimulationTrace()
    traced = simulate_grasp(error, hand=H, obj=cylinder, grasp=grasp, recorder=trace)
    assert traced == pytest.approx(
        outcome, nan_ok=True
    )  # tracing reads the world, never changes it
    trace = pickle.loads(pickle.dumps(trace))  # as a worker sends it back
    with study_recording("test", replayed) as stream:
        again = SimulationRecorder(stream, "sim", mu=0.9)
        again.replay(trace, H, cylinder.mesh)
    assert again.calls == recorder.calls == len(trace.frames) > 10
    first, second = read_rrd(live), read_rrd(replayed)
    assert set(first) == set(second)
    # rerun may write the same rows in other chunks: compare them in time order
    for entity, name in (
        ("/sim/object", "Transform3D:translation"),
        ("/sim/hand/F1_distal", "Transform3D:translation"),
        ("/sim/hand/contacts", "Points3D:positions"),
    ):
        rows = [_timed_rows(chunks[entity], name) for chunks in (first, second)]
        assert rows[0] == rows[1] and len(rows[0]) > 10
