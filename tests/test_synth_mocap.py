"""The mocap-default generator: placements on the surface, recovery through thumb_placement, gaps, determinism."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.geometry import make_object
from workbench.geometry.body_frames import thumb_placement
from workbench.io import read_recording
from workbench.synth import mocap_default
from workbench.synth.mocap_demonstration import (
    UP,
    ThumbBody,
    demonstrate,
    occlusion_mask,
    rest_rotation,
    sample_placement,
    solve_body_poses,
    thumb_rotation,
)

POSITION = ["x_m", "y_m", "z_m"]
QUATERNION = ["qx", "qy", "qz", "qw"]


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> tuple[Path, pd.DataFrame, dict]:
    raw = tmp_path_factory.mktemp("mocap")
    manifest = mocap_default.generate(raw, 11, 1, None, subjects=("s02",), trials=(2,))
    return raw, manifest, json.loads((raw / "ground_truth.json").read_text())


def _angle_deg(a, b) -> float:
    return float(
        np.degrees(np.arccos(np.clip(np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))
    )


def test_manifest_covers_every_object_and_grasp(generated):
    raw, manifest, truth = generated
    expected = {(o, g) for o, (_, _, grasps) in mocap_default.OBJECTS.items() for g in grasps}
    assert set(zip(manifest["object"], manifest["grasp_type"])) == expected
    assert set(truth["files"]) == set(manifest["file"])
    assert (manifest["trial"] == 2).all() and (manifest["subject"] == "s02").all()


def test_placements_lie_on_the_object_surface_with_a_tangent_thumb(generated):
    _, _, truth = generated
    for entry in truth["files"].values():
        obj = make_object(entry["object"], **entry["object_dimensions"])
        point = np.array(entry["placement_point_m"])
        _, distance, _ = obj.mesh.nearest.on_surface(point[None])
        assert distance[0] < 1e-9
        normal, direction = np.array(entry["surface_normal"]), np.array(entry["thumb_direction"])
        assert abs(normal @ direction) < 1e-9 and np.linalg.norm(direction) == pytest.approx(1.0)
        # The normal points out of the object into the open: a point just outside is outside,
        # and a ray along the normal escapes (no placement inside a hollow part such as the bulb's globe).
        assert not obj.mesh.contains((point + 2e-3 * normal)[None])[0]
        assert not obj.mesh.ray.intersects_any((point + 1e-5 * normal)[None], normal[None])[0]
        markers = np.array(entry["object_markers_m"])
        assert not obj.mesh.contains(markers).any()
        if "thumb_region" in obj.features:
            assert obj.in_region("thumb_region", point)


def test_thumb_placement_recovers_the_ground_truth_within_marker_noise(generated):
    raw, manifest, truth = generated
    for name in manifest["file"]:
        entry = truth["files"][name]
        recording = read_recording(raw / name, "mocap")
        found = thumb_placement(
            recording,
            "thumb",
            "object",
            contact_offset_m=entry["contact_offset_m"],
            thumb_axis=entry["thumb_axis"],
        )
        error = np.linalg.norm(found.point_m - entry["placement_point_m"])
        # A 0.2-0.5 mm marker error moves a three-marker, ~10 mm cluster by about
        # noise / 10 mm rad; over the 2-6 cm lever arms to the pad this is a few
        # noise lengths; 15 sigma bounds it with a wide margin.
        assert error < 15 * entry["marker_noise_m"], name
        assert _angle_deg(found.direction, entry["thumb_direction"]) < 6.0, name
        assert found.time_s > entry["lift_start_s"]


def test_noise_free_demonstration_places_the_pad_exactly():
    obj = make_object("cylinder")
    rng = np.random.default_rng(5)
    rest = rest_rotation(np.array([0.0, 0.0, 1.0]), 0.7)
    body = ThumbBody.for_thumb(0.023, mocap_default.THUMB_CLUSTER_M)
    placement = sample_placement(obj, "medium_wrap", rest, rng)
    demo = demonstrate(placement, body, rest, np.array([0.1, 0.8, -0.1]), rng)
    pad = demo.thumb_position + demo.thumb_rotation.apply(body.contact_offset_m)
    in_object = demo.object_rotation.inv().apply(pad - demo.object_position)
    held = demo.time_s >= demo.contact_start_s
    np.testing.assert_allclose(
        in_object[held], np.tile(placement.point_m, (held.sum(), 1)), atol=1e-12
    )
    pad_normal = demo.object_rotation.inv().apply(demo.thumb_rotation.apply(body.pad_normal))
    np.testing.assert_allclose(
        pad_normal[held], np.tile(-placement.normal, (held.sum(), 1)), atol=1e-12
    )
    # Before contact the pad is away from the object; after the lift both have risen.
    assert np.linalg.norm(in_object[0] - placement.point_m) > 0.1
    assert demo.object_position[-1] @ UP - demo.object_position[0] @ UP > 0.07


def test_thumb_rotation_lays_the_pad_against_the_surface():
    body = ThumbBody.for_thumb(0.02, mocap_default.THUMB_CLUSTER_M)
    normal = np.array([0.0, 0.6, 0.8])
    direction = np.array([1.0, 0.0, 0.0])
    rotation = thumb_rotation(normal, direction, body)
    np.testing.assert_allclose(rotation.apply(body.pad_normal), -normal, atol=1e-12)
    np.testing.assert_allclose(rotation.apply(body.thumb_axis), direction, atol=1e-12)


def test_objects_start_resting_on_the_table(generated):
    raw, manifest, truth = generated
    for name in manifest["file"]:
        entry = truth["files"][name]
        samples = read_recording(raw / name, "mocap").samples
        first = samples[samples["object.x_m"].notna()].iloc[0]
        assert first["time_s"] < entry["contact_start_s"]
        rotation = Rotation.from_quat(
            first[[f"object.{q}" for q in QUATERNION]].to_numpy(dtype=float)
        )
        position = first[[f"object.{p}" for p in POSITION]].to_numpy(dtype=float)
        obj = make_object(entry["object"], **entry["object_dimensions"])
        lowest = (rotation.apply(obj.mesh.vertices) + position)[:, 1].min()
        assert lowest == pytest.approx(mocap_default.TABLE_HEIGHT_M, abs=3e-3), name
        up_axis = np.array(mocap_default.OBJECTS[entry["object"]][1])
        assert _angle_deg(rotation.apply(up_axis), UP) < 3.0, (
            name
        )  # marker noise tilts a fit by ~1 deg


def test_occluded_samples_are_nan_never_zero(generated):
    raw, manifest, _ = generated
    gaps = 0
    for name in manifest["file"]:
        recording = read_recording(raw / name, "mocap")
        samples = recording.samples.drop(columns="time_s")
        cells = pd.read_csv(raw / name, skiprows=7, header=None).iloc[:, 2:]
        np.testing.assert_array_equal(samples.isna().to_numpy(), cells.isna().to_numpy())
        assert not (samples[[c for c in samples if c.endswith(("_m", "qw"))]] == 0.0).any().any()
        gaps += int(samples.isna().to_numpy().sum())
        for body, count in (("thumb", 3), ("object", 4)):
            visible = np.column_stack(
                [samples[f"{body}_marker{k}.x_m"].notna() for k in range(1, count + 1)]
            ).sum(axis=1)
            np.testing.assert_array_equal(samples[f"{body}.x_m"].isna().to_numpy(), visible < 3)
    assert gaps > 0


def test_files_are_motive_csv_in_millimetres(generated):
    raw, manifest, _ = generated
    recording = read_recording(raw / manifest["file"][0], "mocap")
    assert recording.meta.format == "motive-csv"
    assert recording.meta.extra["length_units"] == "Millimeters"
    assert recording.meta.sample_rate_hz == 120.0
    assert recording.meta.extra["bodies"] == ["thumb", "object"]
    # Positions read back in metres: the table top is 0.74 m up.
    assert 0.7 < np.nanmin(recording.samples["object.y_m"]) < 0.8


def test_same_seed_same_bytes_whatever_the_workers_other_seed_differs(tmp_path):
    runs = {}
    for label, seed, n_jobs in (("a", 2, 1), ("b", 2, 2), ("c", 3, 1)):
        folder = tmp_path / label
        folder.mkdir()
        mocap_default.generate(
            folder,
            seed,
            n_jobs,
            None,
            subjects=("s01",),
            object_names=("sphere", "hammer"),
            trials=(1,),
        )
        runs[label] = {p.name: p.read_bytes() for p in sorted(folder.iterdir())}
    assert runs["a"] == runs["b"]
    assert all(runs["a"][k] != runs["c"][k] for k in runs["a"])


def test_a_file_does_not_depend_on_the_others_made(tmp_path):
    one, many = tmp_path / "one", tmp_path / "many"
    one.mkdir(), many.mkdir()
    mocap_default.generate(one, 2, 1, None, subjects=("s03",), object_names=("torus",), trials=(3,))
    mocap_default.generate(
        many, 2, 1, None, subjects=("s01", "s03"), object_names=("cone", "torus"), trials=(3,)
    )
    for path in one.glob("*.csv"):
        assert path.read_bytes() == (many / path.name).read_bytes()


def test_unknown_object_is_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown objects"):
        mocap_default.generate(tmp_path, 0, 1, None, object_names=("teapot",))


def test_solve_body_poses_matches_scipy_and_needs_three_markers():
    rng = np.random.default_rng(0)
    model = rng.normal(size=(4, 3)) * 0.02
    rotation = Rotation.random(30, random_state=1)
    shift = rng.normal(size=(30, 3))
    true = np.einsum("tij,kj->tki", rotation.as_matrix(), model) + shift[:, None]
    observed = true + 3e-4 * rng.normal(size=(30, 4, 3))
    observed[3, 1] = np.nan
    observed[5, :2] = np.nan
    position, quaternion, error = solve_body_poses(observed, model)
    for frame in (0, 3, 7):
        seen = np.isfinite(observed[frame]).all(axis=1)
        a, b = observed[frame, seen], model[seen]
        expected, _ = Rotation.align_vectors(a - a.mean(axis=0), b - b.mean(axis=0))
        assert (Rotation.from_quat(quaternion[frame]) * expected.inv()).magnitude() < 1e-9
    assert np.isnan(position[5]).all() and np.isnan(quaternion[5]).all() and np.isnan(error[5])
    assert np.all(error[np.isfinite(error)] < 2e-3)
    exact, exact_quaternion, exact_error = solve_body_poses(true, model)
    np.testing.assert_allclose(exact, shift, atol=1e-12)
    assert (Rotation.from_quat(exact_quaternion) * rotation.inv()).magnitude().max() < 1e-9
    np.testing.assert_allclose(exact_error, 0.0, atol=1e-12)


@settings(deadline=None, max_examples=30)
@given(st.floats(0.0, 0.05), st.floats(1.0, 30.0), st.integers(0, 2**32 - 1))
def test_occlusion_bursts(onset, mean_burst, seed):
    frames = 2000
    hidden = occlusion_mask(frames, np.full(frames, onset), mean_burst, np.random.default_rng(seed))
    assert hidden.shape == (frames,) and hidden.dtype == bool
    if onset == 0.0:
        assert not hidden.any()
    starts = np.flatnonzero(np.diff(np.concatenate([[0], hidden.astype(int)])) == 1)
    # Bursts merge but never exceed what the onsets could cover.
    assert len(starts) <= max(1, int(5 * onset * frames + 10))


def test_empty_selection_gives_an_empty_manifest(tmp_path):
    manifest = mocap_default.generate(tmp_path, 0, 1, None, subjects=())
    assert manifest.empty and list(manifest.columns) == [
        "file",
        "subject",
        "object",
        "grasp_type",
        "trial",
    ]
    assert json.loads((tmp_path / "ground_truth.json").read_text())["files"] == {}


def test_occlusion_bursts_need_a_length_of_a_frame():
    with pytest.raises(ValueError, match="mean_burst_frames"):
        occlusion_mask(10, np.full(10, 0.1), 0.5, np.random.default_rng(0))


def test_grasp_types_are_the_taxonomy_ids():
    from workbench.data.grasp_types import HUMAN_GRASP_TYPES
    from workbench.synth.mocap_demonstration import GRASP_THUMB_ANGLE_DEG

    assert set(GRASP_THUMB_ANGLE_DEG) == set(HUMAN_GRASP_TYPES)
    assert {g for _, _, grasps in mocap_default.OBJECTS.values() for g in grasps} <= set(
        HUMAN_GRASP_TYPES
    )
