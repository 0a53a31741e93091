"""The haptic-default generator: friction law, gravity/inertia compensation, determinism, ingestion."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

from workbench.geometry import make_object
from workbench.io import read_recording
from workbench.synth import haptic_default
from workbench.synth.haptic_dynamics import (
    GRAVITY_M_S2,
    SPIN_STICK_RAD_S,
    V_STICK_M_S,
    contact_wrench,
    friction_forces,
    non_contact_wrench,
    tool_motion,
)
from workbench.synth.haptic_tasks import TASKS

WRENCH = ["fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"]
CONTACT = [f"contact_{c}" for c in WRENCH]


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> tuple[Path, pd.DataFrame, dict, pd.DataFrame]:
    raw = tmp_path_factory.mktemp("haptic")
    manifest = haptic_default.generate(raw, 7, 1, None, subjects=("s01",), trials=(1,))
    truth = json.loads((raw / "ground_truth.json").read_text())
    table = pd.read_parquet(raw / "ground_truth.parquet")
    return raw, manifest, truth, table


def _compensated(recording, truth_entry) -> np.ndarray:
    """The contact wrench: the logged wrench minus gravity and inertia, computed here from the pose alone."""
    samples = recording.samples
    tool = recording.meta.extra["tool"]
    mass, com = tool["mass_kg"], np.array(tool["com_m"])
    inertia = np.array(truth_entry["tool_inertia_kg_m2"])
    time = samples["time_s"].to_numpy()
    rotation = Rotation.from_quat(samples[["tool.qx", "tool.qy", "tool.qz", "tool.qw"]].to_numpy())
    center = samples[["tool.x_m", "tool.y_m", "tool.z_m"]].to_numpy() + rotation.apply(com)
    acceleration = CubicSpline(time, center, axis=0)(time, 2)
    spline = RotationSpline(time, rotation)
    omega, omega_dot = spline(time, 1), spline(time, 2)
    logged = samples[WRENCH].to_numpy()
    force = (
        logged[:, :3]
        - rotation.inv().apply(mass * GRAVITY_M_S2)
        + mass * rotation.inv().apply(acceleration)
    )
    torque = logged[:, 3:] + omega_dot @ inertia.T + np.cross(omega, omega @ inertia.T)
    return np.hstack([force, torque])


def test_manifest_lists_every_task_with_its_tool(generated):
    raw, manifest, truth, _ = generated
    assert set(manifest["task"]) == set(TASKS)
    assert all(TASKS[task][0] == tool for task, tool in zip(manifest["task"], manifest["object"]))
    assert all((raw / f).exists() for f in manifest["file"])
    assert set(truth["files"]) == set(manifest["file"])


def test_files_ingest_with_detected_format_and_tool_header(generated):
    raw, manifest, truth, _ = generated
    for name in manifest["file"]:
        recording = read_recording(raw / name, "haptic")
        entry = truth["files"][name]
        assert recording.meta.format == "haptic-csv"
        assert recording.meta.sample_rate_hz == 100.0
        assert recording.meta.extra["wrench_frame"] == "tool"
        assert recording.meta.extra["tool"]["name"] == entry["object"]
        assert recording.meta.extra["tool"]["mass_kg"] == pytest.approx(
            make_object(entry["object"]).mass
        )
        np.testing.assert_allclose(recording.meta.extra["wrench_point_m"], entry["tool_com_m"])
        assert np.all(np.diff(recording.time_s) == pytest.approx(0.01))
        assert 4.9 <= recording.time_s[-1] <= 11.0  # 5-10 s demonstrations


def test_removing_gravity_and_inertia_returns_the_contact_wrench(generated):
    raw, manifest, truth, table = generated
    for name in manifest["file"]:
        recording = read_recording(raw / name, "haptic")
        expected = table.loc[table["file"] == name, CONTACT].to_numpy()
        recovered = _compensated(recording, truth["files"][name])
        scale = max(1.0, np.abs(expected).max())
        np.testing.assert_allclose(recovered, expected, atol=1e-6 * scale, err_msg=name)
        # The non-contact part is not negligible: the check above would fail without the compensation.
        assert np.abs(recording.samples[WRENCH].to_numpy() - expected).max() > 1e-3


def test_contact_forces_obey_coulomb_friction(generated):
    raw, manifest, truth, table = generated
    sliding_seen = 0
    for name in manifest["file"]:
        recording = read_recording(raw / name, "haptic")
        rows = table[table["file"] == name]
        mu = truth["files"][name]["mu"]
        rotation = Rotation.from_quat(
            recording.samples[["tool.qx", "tool.qy", "tool.qz", "tool.qw"]].to_numpy()
        )
        force = rotation.apply(_compensated(recording, truth["files"][name])[:, :3])
        normal = rows[[f"normal_{a}" for a in "xyz"]].to_numpy()
        slip = rows[[f"slip_{a}_m_s" for a in "xyz"]].to_numpy()
        touching = rows["contact"].to_numpy()
        assert np.array_equal(touching, recording.samples["contact"].to_numpy() == 1)
        normal_part = np.sum(force * normal, axis=1)
        tangential = force - normal_part[:, None] * normal
        magnitude = np.linalg.norm(tangential, axis=1)
        scale = 1e-6 * max(1.0, np.abs(normal_part).max())
        assert np.all(normal_part[touching] >= -scale)
        assert np.all(magnitude <= mu * np.maximum(normal_part, 0.0) + scale)
        speed = np.linalg.norm(slip, axis=1)
        sliding = touching & (speed > 2 * V_STICK_M_S) & (normal_part > 0.05)
        cosine = np.sum(tangential[sliding] * slip[sliding], axis=1) / (
            magnitude[sliding] * speed[sliding]
        )
        np.testing.assert_allclose(cosine, -1.0, atol=1e-6)
        np.testing.assert_allclose(magnitude[sliding], mu * normal_part[sliding], rtol=1e-6)
        assert np.all(np.abs(force[~touching]) <= 1e-6 * max(1.0, np.abs(force).max()))
        sliding_seen += sliding.sum()
    assert sliding_seen > 100


def test_threads_resist_the_turning(generated):
    raw, manifest, truth, table = generated
    for name in manifest["file"][manifest["task"].isin(["screwing", "bulb"])]:
        rows = table[table["file"] == name]
        recording = read_recording(raw / name, "haptic")
        com = np.array(truth["files"][name]["tool_com_m"])
        wrench = _compensated(recording, truth["files"][name])
        point = rows[[f"point_tool_{a}_m" for a in "xyz"]].to_numpy()
        about_contact = wrench[:, 3:] - np.cross(point - com, wrench[:, :3])
        rotation = Rotation.from_quat(
            recording.samples[["tool.qx", "tool.qy", "tool.qz", "tool.qw"]].to_numpy()
        )
        normal = rows[[f"normal_{a}" for a in "xyz"]].to_numpy()
        torsion = np.sum(rotation.apply(about_contact) * normal, axis=1)
        spin = rows["spin_rad_s"].to_numpy()
        turning = rows["contact"].to_numpy() & (np.abs(spin) > SPIN_STICK_RAD_S)
        assert turning.sum() > 50
        assert np.all(np.sign(torsion[turning]) == -np.sign(spin[turning]))
        np.testing.assert_allclose(torsion, rows["torsion_nm"], atol=1e-7)
        # Screwing in: clockwise seen from above, the tool sinks.
        assert spin[turning].max() < 0
        assert recording.samples["tool.z_m"].iloc[-40] < recording.samples["tool.z_m"].iloc[40]


def test_phases_tile_the_recording_and_name_the_task_steps(generated):
    _, manifest, truth, table = generated
    for name in manifest["file"]:
        runs = truth["files"][name]["phases"]
        time = table.loc[table["file"] == name, "time_s"].to_numpy()
        assert runs[0][1] == 0.0 and runs[-1][2] == pytest.approx(time[-1])
        assert all(b[1] > a[2] for a, b in zip(runs, runs[1:]))
    strikes = [r for r in truth["files"]["s01_striking_t1.csv"]["phases"] if r[0] == "swing"]
    assert 5 <= len(strikes) <= 7


def test_hammer_impacts_are_short_peaks(generated):
    _, _, truth, table = generated
    rows = table[table["file"] == "s01_striking_t1.csv"]
    load = rows["normal_force_n"].to_numpy()
    peaks = np.flatnonzero(load > 40.0)
    # One peak per strike, each at most 30 ms long: no more than three samples above 40 N in a row.
    runs = np.split(peaks, np.flatnonzero(np.diff(peaks) > 1) + 1)
    swings = [r for r in truth["files"]["s01_striking_t1.csv"]["phases"] if r[0] == "swing"]
    assert len(runs) == len(swings) and all(1 <= len(run) <= 3 for run in runs)
    # The peak follows the end of its swing within the pulse width.
    times = rows["time_s"].to_numpy()
    assert all(0 <= times[run[0]] - swing[2] <= 0.04 for run, swing in zip(runs, swings))


def test_same_seed_same_bytes_whatever_the_workers_other_seed_differs(tmp_path):
    runs = {}
    for label, seed, n_jobs in (("a", 3, 1), ("b", 3, 2), ("c", 4, 1)):
        folder = tmp_path / label
        folder.mkdir()
        haptic_default.generate(
            folder, seed, n_jobs, None, subjects=("s02",), tasks=("writing", "bulb"), trials=(1,)
        )
        runs[label] = {p.name: p.read_bytes() for p in sorted(folder.iterdir())}
    assert runs["a"] == runs["b"]
    assert runs["a"].keys() == runs["c"].keys()
    assert all(runs["a"][k] != runs["c"][k] for k in runs["a"] if k.endswith(".csv"))


def test_unknown_task_is_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown tasks"):
        haptic_default.generate(tmp_path, 0, 1, None, tasks=("juggling",))


def test_friction_analytic_cases():
    normal = np.array([[0.0, 0.0, 1.0]] * 3)
    velocity = np.array([[1.0, 0.0, 0.3], [0.5 * V_STICK_M_S, 0.0, 0.0], [0.0, 0.0, -2.0]])
    tangential, slip, spin, torsion = friction_forces(
        normal,
        np.array([2.0, 2.0, 2.0]),
        velocity,
        np.array([[0.0, 0.0, 3.0]] * 3),
        0.5,
        np.array([0.1, 0.1, 0.0]),
    )
    np.testing.assert_allclose(tangential, [[-1.0, 0.0, 0.0], [-0.5, 0.0, 0.0], [0.0, 0.0, 0.0]])
    np.testing.assert_allclose(slip[0], [1.0, 0.0, 0.0])
    np.testing.assert_allclose(spin, 3.0)
    np.testing.assert_allclose(torsion, [-0.1, -0.1, 0.0])


@settings(deadline=None, max_examples=40)
@given(
    st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
    st.floats(0.0, 50.0),
    st.floats(0.05, 1.5),
)
def test_friction_never_leaves_the_cone(velocity, direction, load, mu):
    normal = np.asarray(direction) + [0.0, 0.0, 1.5]
    normal = (normal / np.linalg.norm(normal))[None]
    tangential, slip, _, _ = friction_forces(
        normal, np.array([load]), np.array([velocity]), np.zeros((1, 3)), mu, np.zeros(1)
    )
    assert np.linalg.norm(tangential) <= mu * load * (1 + 1e-12) + 1e-12
    assert abs(float(tangential[0] @ normal[0])) <= 1e-9 * max(1.0, load)
    assert float(tangential[0] @ slip[0]) <= 1e-12


def test_contact_wrench_of_a_force_at_a_point():
    rotation = Rotation.from_euler("z", [90.0], degrees=True)
    point, force = np.array([[0.1, 0.0, 0.0]]), np.array([[0.0, 0.0, 2.0]])
    wrench = contact_wrench(rotation, point, np.zeros(3), force, np.zeros((1, 3)))
    # World +z is tool +z; the force at tool (0.1, 0, 0) turns about tool -y.
    np.testing.assert_allclose(wrench, [[0.0, 0.0, 2.0, 0.0, -0.2, 0.0]], atol=1e-12)


def test_non_contact_wrench_at_rest_is_the_weight_in_tool_axes():
    rotation = Rotation.from_euler("x", [90.0], degrees=True)
    wrench = non_contact_wrench(
        rotation, np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)), 2.0, np.eye(3)
    )
    np.testing.assert_allclose(wrench, [[0.0, -19.62, 0.0, 0.0, 0.0, 0.0]], atol=1e-12)


def test_tool_motion_is_exact_for_constant_acceleration_and_spin():
    time = np.arange(101) / 100.0
    center = np.outer(0.5 * time**2, [1.0, -2.0, 0.5]) + [0.1, 0.2, 0.3]
    start = Rotation.from_euler("xy", [20.0, 10.0], degrees=True)
    rotation = Rotation.from_rotvec(np.outer(time, [0.0, 0.0, 2.0])) * start
    velocity, acceleration, omega, omega_dot = tool_motion(time, center, rotation)
    np.testing.assert_allclose(acceleration, np.tile([1.0, -2.0, 0.5], (101, 1)), atol=1e-9)
    np.testing.assert_allclose(velocity, np.outer(time, [1.0, -2.0, 0.5]), atol=1e-9)
    np.testing.assert_allclose(rotation.apply(omega), np.tile([0.0, 0.0, 2.0], (101, 1)), atol=1e-9)
    np.testing.assert_allclose(omega_dot, 0.0, atol=1e-8)


def test_empty_selection_gives_an_empty_manifest(tmp_path):
    manifest = haptic_default.generate(tmp_path, 0, 1, None, trials=())
    assert manifest.empty and list(manifest.columns) == [
        "file",
        "subject",
        "object",
        "task",
        "trial",
    ]
    assert pd.read_parquet(tmp_path / "ground_truth.parquet").empty
