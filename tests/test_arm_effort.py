"""Manipulator efficiency: kinematics, inverse dynamics and Q_e of paper 001 on the xArm6."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from workbench.sim.arm_effort import (
    GRAVITY,
    Arm,
    Payload,
    end_effector_trajectory,
    manipulator_effort,
    payload_wrench,
)


@pytest.fixture(scope="module")
def arm():
    with Arm() as arm:
        yield arm


def _static_tool(arm, q, n=101, dt=0.01):
    position, quaternion = arm.end_effector_pose(q)
    t = np.arange(n) * dt
    return t, np.tile(position, (n, 1)), np.tile(quaternion, (n, 1))


def test_forward_and_inverse_kinematics_agree(arm):
    q = np.array([0.3, -0.4, -0.8, 0.2, 0.9, -0.5])
    position, quaternion = arm.end_effector_pose(q)
    solved, p_err, o_err = arm.inverse_kinematics(position, quaternion, q + 0.05, iterations=500)
    assert p_err < 1e-4 and o_err < 1e-3
    np.testing.assert_allclose(arm.end_effector_pose(solved)[0], position, atol=1e-4)


def test_static_pose_effort_is_gravity_torque_squared_times_duration(arm):
    q = np.array([0.0, -0.3, -0.6, 0.0, 0.8, 0.0])
    t, p, quat = _static_tool(arm, q)
    effort = manipulator_effort(arm, t, p, quat, np.zeros(3), np.array([0, 0, 0, 1.0]), initial_q=q)
    assert effort.feasible, effort.reason
    gravity = arm.joint_torques(effort.q[0], np.zeros(6), np.zeros(6), p[0], np.zeros(6))
    assert np.abs(gravity).max() > 1.0
    np.testing.assert_allclose(effort.tau, np.tile(gravity, (len(t), 1)), atol=1e-6)
    assert effort.q_e == pytest.approx(float(gravity @ gravity) * (t[-1] - t[0]), rel=1e-9)


def test_a_static_payload_adds_its_weight_through_the_jacobian(arm):
    q = np.array([0.0, -0.3, -0.6, 0.0, 0.8, 0.0])
    t, p, quat = _static_tool(arm, q)
    payload = Payload(
        mass_kg=0.5, center_of_mass_m=np.array([0.0, 0.0, 0.1]), inertia_kgm2=np.eye(3) * 1e-3
    )
    com, wrench = payload_wrench(t, p, quat, payload)
    np.testing.assert_allclose(
        wrench[:, :3], np.tile(-payload.mass_kg * GRAVITY, (len(t), 1)), atol=1e-9
    )
    np.testing.assert_allclose(wrench[:, 3:], 0.0, atol=1e-9)
    loaded = manipulator_effort(
        arm, t, p, quat, np.zeros(3), np.array([0, 0, 0, 1.0]), payload=payload, initial_q=q
    )
    bare = manipulator_effort(arm, t, p, quat, np.zeros(3), np.array([0, 0, 0, 1.0]), initial_q=q)
    assert loaded.q_e > bare.q_e


def test_a_task_force_that_balances_the_payload_weight_cancels_it(arm):
    q = np.array([0.0, -0.3, -0.6, 0.0, 0.8, 0.0])
    t, p, quat = _static_tool(arm, q)
    payload = Payload(mass_kg=0.5)
    up_in_tool = Rotation.from_quat(quat).inv().apply(-payload.mass_kg * GRAVITY)
    task = np.hstack([up_in_tool, np.zeros((len(t), 3))])
    _, wrench = payload_wrench(t, p, quat, payload, task)
    np.testing.assert_allclose(wrench, 0.0, atol=1e-9)


def test_payload_wrench_of_a_spinning_tool():
    t = np.arange(200) * 0.01
    rate = 2.0  # rad/s about z
    quat = Rotation.from_rotvec(np.outer(rate * t, [0, 0, 1])).as_quat()
    inertia = np.diag([1e-3, 2e-3, 3e-3])
    payload = Payload(mass_kg=0.0, inertia_kgm2=inertia)
    _, wrench = payload_wrench(t, np.zeros((len(t), 3)), quat, payload)
    # constant rotation about a principal axis: no torque needed
    np.testing.assert_allclose(wrench[10:-10, 3:], 0.0, atol=1e-6)


def test_unreachable_motion_is_rejected(arm):
    t = np.arange(20) * 0.01
    far = np.tile([3.0, 0.0, 0.5], (len(t), 1))
    effort = manipulator_effort(
        arm, t, far, np.tile([0, 0, 0, 1.0], (len(t), 1)), np.zeros(3), np.array([0, 0, 0, 1.0])
    )
    assert not effort.feasible and "sample 0" in effort.reason and "unreachable" in effort.reason
    assert np.isnan(effort.q_e)


def test_end_effector_trajectory_inverts_the_grasp():
    tool_q = Rotation.from_euler("xyz", [0.1, 0.2, 0.3]).as_quat()[None]
    grasp_p, grasp_q = np.array([0.0, 0.02, 0.1]), Rotation.from_euler("z", 0.5).as_quat()
    ee_p, ee_q = end_effector_trajectory(np.array([[0.4, 0.1, 0.2]]), tool_q, grasp_p, grasp_q)
    # composing the end effector with the grasp gives the tool back
    tool_again = Rotation.from_quat(ee_q) * Rotation.from_quat(grasp_q)
    np.testing.assert_allclose(
        (tool_again * Rotation.from_quat(tool_q).inv()).magnitude(), 0.0, atol=1e-12
    )
    np.testing.assert_allclose(
        ee_p + Rotation.from_quat(ee_q).apply(grasp_p), [[0.4, 0.1, 0.2]], atol=1e-12
    )
