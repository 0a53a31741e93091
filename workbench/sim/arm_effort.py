"""Manipulator efficiency: the effort a 6-DOF arm spends to move a grasped tool (paper 001, Sec. II-C).

Given a grasp (the tool's pose in the end-effector frame) and the tool's motion,
the arm must follow the end-effector trajectory ``T_ee(t) = T_tool(t) T_grasp⁻¹``.
Per sample, inverse kinematics gives the joint angles (seeded with the previous
solution; a pose the solver does not reach within tolerance, or a solution
outside the joint limits, makes the motion infeasible); joint velocities and
accelerations come from Savitzky-Golay smoothed differences; the joint torques
are Eq. 3 of paper 001,

    τ = M(q) q̈ + C(q, q̇) q̇ + G(q) + J(q)ᵀ f,

with the arm's own dynamics from pybullet's inverse dynamics, and ``f`` the
wrench the end effector applies to the tool at the tool's centre of mass:
Newton-Euler for the tool as payload (:func:`workbench.geometry.rigid_motion.inertial_wrench`)
less the task wrench, ``F = m (a - g) - F_task`` and ``N = I α + ω × I ω - N_task``, where
``(F_task, N_task)`` is the task wrench the environment applies to the tool (about its centre
of mass). The efficiency is Eq. 4, ``Q_e = ∫ τᵀ τ dt`` (trapezoidal rule).

The arm is pybullet_data's xArm6 (``xarm/xarm6_robot.urdf``), a 6-DOF stand-in
for the paper's FANUC LR Mate 200iC; any fixed-base URDF with a serial chain of
revolute joints works. pybullet's inverse dynamics and Jacobian crash on numpy
arrays, so every call passes Python lists.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pybullet_data
from scipy.spatial.transform import Rotation

from workbench.geometry.rigid_motion import GRAVITY, inertial_wrench, time_derivative
from workbench.sim.engine import pybullet
from workbench.sim.world import PybulletClient


@dataclass(frozen=True)
class Payload:
    """The grasped tool as a rigid payload.

    Parameters
    ----------
    mass_kg
        Tool mass.
    center_of_mass_m
        Centre of mass in the tool frame.
    inertia_kgm2
        Inertia tensor about the centre of mass, in the tool frame (3 x 3).
    """

    mass_kg: float = 0.0
    center_of_mass_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia_kgm2: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))


@dataclass(frozen=True)
class ArmEffort:
    """Joint trajectory, torques and effort of one grasp and motion.

    Attributes
    ----------
    feasible
        Every sample was reached within tolerance and inside the joint limits.
    reason
        Why not, naming the first failing sample ("" when feasible).
    q_e
        ``∫ τᵀ τ dt`` in N²·m²·s (NaN when infeasible).
    time_s, q, qd, qdd, tau
        The samples, joint angles (rad), velocities, accelerations and torques (N·m).
    """

    feasible: bool
    reason: str
    q_e: float
    time_s: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray


class Arm(PybulletClient):
    """A fixed-base arm in its own pybullet DIRECT client.

    Parameters
    ----------
    urdf
        Arm description (a path, or a file in pybullet_data).
    end_effector_link
        Index of the link the hand is mounted on (default: the last link).
    position_tolerance_m, orientation_tolerance_rad
        How close inverse kinematics must come to a target pose.

    Connected on construction; use as a context manager, or call :meth:`close`.
    """

    def __init__(
        self,
        urdf: str = "xarm/xarm6_robot.urdf",
        *,
        end_effector_link: int | None = None,
        position_tolerance_m: float = 1e-3,
        orientation_tolerance_rad: float = np.deg2rad(1.0),
    ) -> None:
        self.urdf = urdf
        self._end_effector_link = end_effector_link
        self.position_tolerance_m = position_tolerance_m
        self.orientation_tolerance_rad = orientation_tolerance_rad
        # ranks pose errors: 1 rad of orientation error weighs as much as 0.1 m of position error
        self._length_scale = 0.1
        self.open()

    def _build(self) -> None:
        pybullet.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        pybullet.setGravity(*GRAVITY, physicsClientId=self.client)
        self.body = pybullet.loadURDF(self.urdf, useFixedBase=True, physicsClientId=self.client)
        n_joints = pybullet.getNumJoints(self.body, physicsClientId=self.client)
        joints = [
            pybullet.getJointInfo(self.body, j, physicsClientId=self.client)
            for j in range(n_joints)
        ]
        self.joints = [info[0] for info in joints if info[2] == pybullet.JOINT_REVOLUTE]
        self.lower = np.array([joints[j][8] for j in self.joints])
        self.upper = np.array([joints[j][9] for j in self.joints])
        self.end_effector = (
            self.joints[-1] if self._end_effector_link is None else self._end_effector_link
        )

    # -- kinematics -------------------------------------------------------------
    def set_joints(self, q: np.ndarray) -> None:
        """Put the arm at joint angles ``q`` (no dynamics)."""
        for joint, angle in zip(self.joints, q):
            pybullet.resetJointState(self.body, joint, float(angle), physicsClientId=self.client)

    def end_effector_pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Forward kinematics: end-effector link frame position and scalar-last quaternion."""
        self.set_joints(q)
        state = pybullet.getLinkState(
            self.body, self.end_effector, computeForwardKinematics=True, physicsClientId=self.client
        )
        return np.array(state[4]), np.array(state[5])

    def inverse_kinematics(
        self,
        position: np.ndarray,
        quaternion: np.ndarray,
        seed_q: np.ndarray,
        iterations: int = 200,
        restarts: int = 4,
    ) -> tuple[np.ndarray, float, float]:
        """Joint angles reaching a pose, starting from ``seed_q``.

        A seed that already reaches the pose (within 1 µm and 1 µrad) is kept,
        so a held pose gives constant joints rather than solver jitter.
        pybullet's damped solver can stall a few millimetres short; up to
        ``restarts`` solves each start from the best answer so far, stopping
        once it is within the arm's tolerances.

        Returns
        -------
        q, position_error_m, orientation_error_rad
        """
        seed_q = np.asarray(seed_q, dtype=float)
        p_err, o_err = self._pose_error(seed_q, position, quaternion)
        if p_err < 1e-6 and o_err < 1e-6:
            return seed_q.copy(), p_err, o_err
        best = (seed_q.copy(), p_err, o_err)
        for _ in range(restarts):
            self.set_joints(best[0])  # pybullet's solver starts from the current joint state
            q = np.array(
                pybullet.calculateInverseKinematics(
                    self.body,
                    self.end_effector,
                    [float(v) for v in position],
                    [float(v) for v in quaternion],
                    lowerLimits=self.lower.tolist(),
                    upperLimits=self.upper.tolist(),
                    jointRanges=(self.upper - self.lower).tolist(),
                    restPoses=[float(v) for v in seed_q],
                    maxNumIterations=iterations,
                    residualThreshold=1e-6,
                    physicsClientId=self.client,
                )
            )
            candidate = (q, *self._pose_error(q, position, quaternion))
            if (
                candidate[1] + candidate[2] * self._length_scale
                < best[1] + best[2] * self._length_scale
            ):
                best = candidate
            if best[1] <= self.position_tolerance_m and best[2] <= self.orientation_tolerance_rad:
                break
        return best

    def _pose_error(
        self, q: np.ndarray, position: np.ndarray, quaternion: np.ndarray
    ) -> tuple[float, float]:
        reached_p, reached_q = self.end_effector_pose(q)
        angle = (Rotation.from_quat(reached_q) * Rotation.from_quat(quaternion).inv()).magnitude()
        return float(np.linalg.norm(reached_p - np.asarray(position))), float(angle)

    # -- dynamics ---------------------------------------------------------------
    def joint_torques(
        self,
        q: np.ndarray,
        qd: np.ndarray,
        qdd: np.ndarray,
        point_m: np.ndarray,
        wrench: np.ndarray,
    ) -> np.ndarray:
        """τ = ID(q, q̇, q̈) + Jᵀ f for a wrench ``f = [F, N]`` applied by the end effector at a world point."""
        self.set_joints(q)
        tau = np.array(
            pybullet.calculateInverseDynamics(
                self.body, q.tolist(), qd.tolist(), qdd.tolist(), physicsClientId=self.client
            )
        )
        state = pybullet.getLinkState(
            self.body, self.end_effector, computeForwardKinematics=True, physicsClientId=self.client
        )
        local = Rotation.from_quat(state[5]).inv().apply(np.asarray(point_m) - np.array(state[4]))
        zeros = [0.0] * len(self.joints)
        linear, angular = pybullet.calculateJacobian(
            self.body,
            self.end_effector,
            local.tolist(),
            q.tolist(),
            zeros,
            zeros,
            physicsClientId=self.client,
        )
        jacobian = np.vstack([np.array(linear), np.array(angular)])
        return tau + jacobian.T @ wrench


def end_effector_trajectory(
    tool_positions: np.ndarray,
    tool_quaternions: np.ndarray,
    grasp_position: np.ndarray,
    grasp_quaternion: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """``T_ee = T_tool T_grasp⁻¹``: end-effector poses that hold the tool at the grasp.

    ``grasp_position``/``grasp_quaternion`` are the tool's pose in the end-effector frame.
    """
    tool = Rotation.from_quat(tool_quaternions)
    grasp = Rotation.from_quat(grasp_quaternion)
    ee = tool * grasp.inv()
    positions = np.asarray(tool_positions) - ee.apply(np.asarray(grasp_position))
    return positions, ee.as_quat()


def payload_wrench(
    time_s: np.ndarray,
    tool_positions: np.ndarray,
    tool_quaternions: np.ndarray,
    payload: Payload,
    task_wrench_tool: np.ndarray | None = None,
    *,
    window: int = 9,
) -> tuple[np.ndarray, np.ndarray]:
    """The wrench the hand applies to the tool at its centre of mass, in the world frame (Newton-Euler).

    Parameters
    ----------
    time_s
        Uniformly spaced sample times.
    tool_positions, tool_quaternions
        Tool frame pose over time (world), (T, 3) and (T, 4).
    payload
        Tool mass, centre of mass and inertia.
    task_wrench_tool
        Wrench the environment applies to the tool, about its centre of mass, in
        the tool frame, (T, 6); none if omitted.
    window
        Savitzky-Golay window (samples) for the derivatives.

    Returns
    -------
    com_world, wrench
        Centre-of-mass positions (T, 3) and the wrenches ``[F, N]`` (T, 6).
    """
    com, wrench = inertial_wrench(
        time_s,
        tool_positions,
        tool_quaternions,
        payload.mass_kg,
        payload.center_of_mass_m,
        payload.inertia_kgm2,
        window=window,
    )
    if task_wrench_tool is not None:
        rotation = Rotation.from_quat(tool_quaternions)
        task = np.asarray(task_wrench_tool, dtype=float)
        wrench = wrench - np.hstack([rotation.apply(task[:, :3]), rotation.apply(task[:, 3:])])
    return com, wrench


def manipulator_effort(
    arm: Arm,
    time_s: np.ndarray,
    tool_positions: np.ndarray,
    tool_quaternions: np.ndarray,
    grasp_position: np.ndarray,
    grasp_quaternion: np.ndarray,
    *,
    payload: Payload = Payload(),
    task_wrench_tool: np.ndarray | None = None,
    initial_q: np.ndarray | None = None,
    window: int = 9,
) -> ArmEffort:
    """Q_e of paper 001 (Eq. 3-4) for one grasp and one tool motion.

    Parameters
    ----------
    arm
        The arm (its base at the world origin).
    time_s
        Uniformly spaced sample times, (T,).
    tool_positions, tool_quaternions
        The tool's motion in the arm's base frame.
    grasp_position, grasp_quaternion
        The tool's pose in the end-effector frame (the grasp).
    payload, task_wrench_tool
        See :func:`payload_wrench`.
    initial_q
        Seed of the first inverse-kinematics solve (default: mid-range joints).
    window
        Savitzky-Golay window for joint velocities and accelerations.

    Returns
    -------
    ArmEffort
    """
    time_s = np.asarray(time_s, dtype=float)
    ee_p, ee_q = end_effector_trajectory(
        tool_positions, tool_quaternions, grasp_position, grasp_quaternion
    )
    q = np.empty((len(time_s), len(arm.joints)))
    seed = np.clip(
        np.zeros(len(arm.joints)) if initial_q is None else initial_q, arm.lower, arm.upper
    )
    empty = np.empty((0, len(arm.joints)))
    for i, (p, quat) in enumerate(zip(ee_p, ee_q)):
        q[i], p_err, o_err = arm.inverse_kinematics(
            p, quat, seed, iterations=500 if i == 0 else 100
        )
        if p_err > arm.position_tolerance_m or o_err > arm.orientation_tolerance_rad:
            reason = (
                f"sample {i} (t = {time_s[i]:.3f} s) unreachable: "
                f"{p_err * 1e3:.1f} mm, {np.rad2deg(o_err):.1f} deg off"
            )
            return ArmEffort(False, reason, float("nan"), time_s, q[:i], empty, empty, empty)
        outside = (q[i] < arm.lower - 1e-9) | (q[i] > arm.upper + 1e-9)
        if outside.any():
            reason = f"sample {i} (t = {time_s[i]:.3f} s): joint {int(np.argmax(outside)) + 1} outside its limits"
            return ArmEffort(False, reason, float("nan"), time_s, q[: i + 1], empty, empty, empty)
        seed = q[i]
    dt = float(np.mean(np.diff(time_s)))
    qd = time_derivative(q, dt, 1, window)
    qdd = time_derivative(q, dt, 2, window)
    com, wrench = payload_wrench(
        time_s, tool_positions, tool_quaternions, payload, task_wrench_tool, window=window
    )
    tau = np.array(
        [arm.joint_torques(q[i], qd[i], qdd[i], com[i], wrench[i]) for i in range(len(time_s))]
    )
    q_e = float(np.trapezoid(np.sum(tau**2, axis=1), time_s))
    return ArmEffort(True, "", q_e, time_s, q, qd, qdd, tau)
