"""The thumb relative to the object: body_in_frame and thumb_placement."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.data import Recording, RecordingMeta
from workbench.geometry.body_frames import ThumbPlacement, body_in_frame, thumb_placement
from workbench.io import read_recording

SAMPLE = Path(__file__).parents[1] / "datasets" / "samples" / "mocap" / "motive_thumb_mug_mm.csv"
FIELDS = ("qx", "qy", "qz", "qw", "x_m", "y_m", "z_m")


def _recording(time, poses: dict[str, tuple[np.ndarray, Rotation]]) -> Recording:
    columns = {"time_s": np.asarray(time, dtype=float)}
    for name, (position, rotation) in poses.items():
        values = np.column_stack([rotation.as_quat(), position])
        for k, field in enumerate(FIELDS):
            columns[f"{name}.{field}"] = values[:, k]
    samples = pd.DataFrame(columns)
    units = {c: "s" if c == "time_s" else ("m" if c.endswith("_m") else "1") for c in samples}
    return Recording(samples, RecordingMeta(modality="mocap", units=units))


def _still(n: int) -> tuple[np.ndarray, Rotation]:
    """A body at rest at the origin for ``n`` samples."""
    return np.zeros((n, 3)), Rotation.identity(n)


def test_object_at_identity_leaves_the_thumb_pose_unchanged():
    n = 4
    thumb_r = Rotation.from_euler("xyz", np.linspace(0, 1, 3 * n).reshape(n, 3))
    thumb_p = np.arange(3 * n, dtype=float).reshape(n, 3) / 10
    rec = _recording(
        np.arange(n) / 100,
        {"thumb": (thumb_p, thumb_r), "obj": (np.zeros((n, 3)), Rotation.identity(n))},
    )
    relative = body_in_frame(rec, "thumb", "obj")
    assert list(relative.columns) == ["time_s", "x_m", "y_m", "z_m", "qx", "qy", "qz", "qw"]
    np.testing.assert_allclose(relative[["x_m", "y_m", "z_m"]], thumb_p, atol=1e-12)
    dots = np.abs(np.sum(relative[["qx", "qy", "qz", "qw"]].to_numpy() * thumb_r.as_quat(), axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-12)


def test_analytic_offset_and_rotation():
    # object turned 90 degrees about z and moved to (1, 0, 0); thumb at (1, 1, 0) with world orientation
    rec = _recording(
        [0.0],
        {
            "thumb": (np.array([[1.0, 1.0, 0.0]]), Rotation.identity(1)),
            "obj": (np.array([[1.0, 0.0, 0.0]]), Rotation.from_euler("z", [[90]], degrees=True)),
        },
    )
    relative = body_in_frame(rec, "thumb", "obj")
    position = relative.loc[0, ["x_m", "y_m", "z_m"]].to_numpy(dtype=float)
    np.testing.assert_allclose(position, [1.0, 0.0, 0.0], atol=1e-12)
    placement = thumb_placement(
        rec, "thumb", "obj", 0.0, contact_offset_m=(0, 0, -0.01), thumb_axis=(0, 2, 0)
    )
    np.testing.assert_allclose(placement.point_m, [1.0, 0.0, -0.01], atol=1e-12)
    np.testing.assert_allclose(
        placement.direction, [1.0, 0.0, 0.0], atol=1e-12
    )  # world +y is object +x
    assert placement.time_s == 0.0


@settings(deadline=None, max_examples=40)
@given(seed=st.integers(0, 2**32 - 1), shift=st.tuples(*[st.floats(-5, 5)] * 3))
def test_placement_is_invariant_to_moving_the_whole_scene(seed, shift):
    rng = np.random.default_rng(seed)
    n = 6
    thumb = (rng.uniform(-1, 1, (n, 3)), Rotation.random(n, rng=rng))
    obj = (rng.uniform(-1, 1, (n, 3)), Rotation.random(n, rng=rng))
    world = Rotation.random(rng=rng)
    moved = {
        name: (world.apply(p) + np.asarray(shift), world * r)
        for name, (p, r) in (("thumb", thumb), ("obj", obj))
    }
    offset, axis = rng.normal(size=3) / 50, rng.normal(size=3)
    time = np.arange(n) / 10
    model = {"contact_offset_m": offset, "thumb_axis": axis}
    a = thumb_placement(
        _recording(time, {"thumb": thumb, "obj": obj}), "thumb", "obj", 0.25, **model
    )
    b = thumb_placement(_recording(time, moved), "thumb", "obj", 0.25, **model)
    np.testing.assert_allclose(a.point_m, b.point_m, atol=1e-9)
    np.testing.assert_allclose(a.direction, b.direction, atol=1e-9)
    assert np.linalg.norm(a.direction) == pytest.approx(1.0)
    assert a.time_s == b.time_s == pytest.approx(0.2)


def test_nan_propagates_only_to_untracked_samples():
    n = 5
    thumb_p = np.ones((n, 3))
    thumb_p[1] = np.nan
    obj_q = Rotation.identity(n).as_quat()
    obj_q[3] = np.nan
    rec = _recording(
        np.arange(n) / 10, {"thumb": (thumb_p, Rotation.identity(n)), "obj": _still(n)}
    )
    samples = rec.samples.copy()
    samples[["obj.qx", "obj.qy", "obj.qz", "obj.qw"]] = obj_q
    rec = Recording(samples, rec.meta)
    relative = body_in_frame(rec, "thumb", "obj")
    missing = relative.drop(columns="time_s").isna().all(axis=1).tolist()
    assert missing == [False, True, False, True, False]
    assert relative.drop(columns="time_s").notna().all(axis=1).tolist() == [
        True,
        False,
        True,
        False,
        True,
    ]
    # the nearest tracked sample is used: 0.1 is missing, 0.0 and 0.2 are equally near, the first wins
    assert thumb_placement(rec, "thumb", "obj", 0.1).time_s == 0.0
    assert thumb_placement(rec, "thumb", "obj", 0.28).time_s == pytest.approx(0.2)
    assert thumb_placement(rec, "thumb", "obj").time_s == pytest.approx(0.4)


def test_never_tracked_together_gives_nan_placement():
    n = 3
    thumb_p = np.full((n, 3), np.nan)
    rec = _recording(
        np.arange(n) / 10, {"thumb": (thumb_p, Rotation.identity(n)), "obj": _still(n)}
    )
    placement = thumb_placement(rec, "thumb", "obj")
    assert isinstance(placement, ThumbPlacement)
    assert (
        np.isnan(placement.point_m).all()
        and np.isnan(placement.direction).all()
        and np.isnan(placement.time_s)
    )


def test_bad_arguments_raise_value_error():
    rec = _recording([0.0], {"thumb": _still(1), "obj": _still(1)})
    with pytest.raises(ValueError, match="not a rigid body"):
        body_in_frame(rec, "index", "obj")
    with pytest.raises(ValueError, match="thumb_axis"):
        thumb_placement(rec, "thumb", "obj", thumb_axis=(0, 0, 0))
    with pytest.raises(ValueError, match="contact_offset_m"):
        thumb_placement(rec, "thumb", "obj", contact_offset_m=(0, 0))
    with pytest.raises(ValueError, match="at_time_s"):
        thumb_placement(rec, "thumb", "obj", float("nan"))


def test_sample_demonstration_ends_with_the_thumb_on_the_mug():
    rec = read_recording(SAMPLE, "mocap")
    placement = thumb_placement(rec, "thumb", "mug")
    # the take was made with the thumb pad coming to rest at (45, 0, 60) mm on the mug, thumb along the mug's +z
    np.testing.assert_allclose(placement.point_m, [0.045, 0.0, 0.06], atol=1.5e-3)
    np.testing.assert_allclose(placement.direction, [0.0, 0.0, 1.0], atol=1e-3)
    assert placement.time_s == pytest.approx(rec.time_s[-1])
