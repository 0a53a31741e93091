"""Task wrenches from haptic logs: gravity and inertia compensation, the weighted disturbance sample."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from workbench.geometry.rigid_motion import GRAVITY
from workbench.grasp.disturbance import contact_wrenches
from workbench.io import read_recording
from workbench.synth import haptic_default

T = np.arange(400) * 0.01
MASS, COM, INERTIA = 0.6, np.array([0.0, 0.0, 0.25]), np.diag([4e-3, 4e-3, 5e-4])


def _free_motion():
    """A tool swung without contact, with its exact load on the hand (analytic derivatives)."""
    angle = 0.6 * np.sin(2.0 * T)
    rate, accel = 1.2 * np.cos(2.0 * T), -2.4 * np.sin(2.0 * T)
    axis = np.array([0.0, 1.0, 0.0])
    rotation = Rotation.from_rotvec(np.outer(angle, axis))
    positions = np.column_stack([0.1 * np.sin(T), np.zeros_like(T), 0.3 + 0.05 * T**2])
    acc_origin = np.column_stack([-0.1 * np.sin(T), np.zeros_like(T), np.full_like(T, 0.1)])
    omega, alpha = np.outer(rate, axis), np.outer(accel, axis)
    r = rotation.apply(COM)
    acc_com = acc_origin + np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))
    inertia_world = rotation.as_matrix() @ INERTIA @ rotation.as_matrix().transpose(0, 2, 1)
    force_world = MASS * GRAVITY - MASS * acc_com  # the tool's load on the hand
    torque_world = -(
        np.einsum("tij,tj->ti", inertia_world, alpha)
        + np.cross(omega, np.einsum("tij,tj->ti", inertia_world, omega))
    )
    logged = np.hstack([rotation.inv().apply(force_world), rotation.inv().apply(torque_world)])
    return positions, rotation.as_quat(), logged


def test_a_tool_moved_without_contact_gives_zero_task_wrench():
    positions, quats, logged = _free_motion()
    w = contact_wrenches(
        T,
        positions,
        quats,
        logged,
        wrench_frame="tool",
        wrench_point_m=COM,
        mass_kg=MASS,
        center_of_mass_m=COM,
        inertia_kgm2=INERTIA,
        include_inertia=True,
    )
    scale = np.abs(logged).max(axis=0)
    assert np.abs(w[10:-10]).max(axis=0).max() < 1e-3 * scale.max()
    gravity_only = contact_wrenches(
        T,
        positions,
        quats,
        logged,
        wrench_frame="tool",
        wrench_point_m=COM,
        mass_kg=MASS,
        center_of_mass_m=COM,
    )
    assert np.abs(gravity_only[:, :3]).max() > 10 * np.abs(w[10:-10, :3]).max()  # inertia left in


def test_static_tool_world_frame_and_offset_reference_point():
    n = 50
    t = T[:n]
    quat = Rotation.from_euler("x", 0.7).as_quat()
    quats = np.tile(quat, (n, 1))
    contact = np.array([1.0, -2.0, 3.0, 0.1, 0.2, -0.3])  # tool axes, about the COM
    point = np.array([0.0, 0.0, 0.0])  # logged about the tool origin
    rot = Rotation.from_quat(quat)
    force_tool = contact[:3] + rot.inv().apply(MASS * GRAVITY)
    torque_com = contact[3:]
    torque_origin = torque_com + np.cross(COM - point, force_tool)
    logged_world = np.tile(np.hstack([rot.apply(force_tool), rot.apply(torque_origin)]), (n, 1))
    w = contact_wrenches(
        t,
        np.zeros((n, 3)),
        quats,
        logged_world,
        wrench_frame="world",
        wrench_point_m=point,
        mass_kg=MASS,
        center_of_mass_m=COM,
    )
    np.testing.assert_allclose(w, np.tile(contact, (n, 1)), atol=1e-12)
    with pytest.raises(ValueError, match="wrench_frame"):
        contact_wrenches(
            t,
            np.zeros((n, 3)),
            quats,
            logged_world,
            wrench_frame="hand",
            wrench_point_m=point,
            mass_kg=MASS,
            center_of_mass_m=COM,
        )


def test_compensating_a_synthetic_log_recovers_its_contact_wrench(tmp_path):
    haptic_default.generate(
        tmp_path, 3, 1, None, subjects=("s01",), tasks=("cutting",), trials=(1,)
    )
    truth = json.loads((tmp_path / "ground_truth.json").read_text())["files"]
    table = pd.read_parquet(tmp_path / "ground_truth.parquet")
    name = next(iter(truth))
    recording = read_recording(tmp_path / name, "haptic")
    s, extra = recording.samples, recording.meta.extra
    w = contact_wrenches(
        s.time_s.to_numpy(),
        s[["tool.x_m", "tool.y_m", "tool.z_m"]].to_numpy(),
        s[["tool.qx", "tool.qy", "tool.qz", "tool.qw"]].to_numpy(),
        s[["fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"]].to_numpy(),
        wrench_frame=extra["wrench_frame"],
        wrench_point_m=extra["wrench_point_m"],
        mass_kg=extra["tool"]["mass_kg"],
        center_of_mass_m=extra["tool"]["com_m"],
        inertia_kgm2=np.array(truth[name]["tool_inertia_kg_m2"]),
        include_inertia=True,
    )
    expected = table[table["file"] == name][
        [f"contact_{c}" for c in ("fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm")]
    ].to_numpy()
    error = np.abs(w - expected)[10:-10]
    assert np.median(error[:, :3]) < 0.05  # N, over a cutting force of several newtons
