"""Manipulator effort Q_e for one grasp and a 5-s tool motion at 100 Hz (target: at most 1 s).

Prints the time of :func:`workbench.sim.arm_effort.manipulator_effort` (inverse
kinematics per sample, smoothed differences, inverse dynamics with payload and
task wrench) on the xArm6, against the time of the same samples' inverse
dynamics alone, side by side, so the share of each stage shows.

Run: ``python benchmarks/bench_arm_effort.py``.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.spatial.transform import Rotation

from workbench.sim.arm_effort import Arm, Payload, manipulator_effort


def main() -> None:
    with Arm() as arm:
        q0 = np.array([0.0, -0.3, -0.6, 0.0, 0.8, 0.0])
        p0, quat0 = arm.end_effector_pose(q0)
        t = np.arange(500) * 0.01  # 5 s at 100 Hz
        positions = p0 + np.outer(np.sin(2 * np.pi * 0.4 * t), [0.06, 0.04, 0.03])
        rotations = Rotation.from_rotvec(
            np.outer(0.4 * np.sin(2 * np.pi * 0.3 * t), [0, 0, 1])
        ) * Rotation.from_quat(quat0)
        payload = Payload(0.3, np.array([0.0, 0.0, 0.05]), np.diag([2e-4, 2e-4, 5e-5]))
        task = np.column_stack(
            [np.zeros((len(t), 2)), -2.0 * np.ones(len(t)), np.zeros((len(t), 3))]
        )
        runs = []
        for _ in range(3):
            start = time.perf_counter()
            effort = manipulator_effort(
                arm,
                t,
                positions,
                rotations.as_quat(),
                np.zeros(3),
                np.array([0, 0, 0, 1.0]),
                payload=payload,
                task_wrench_tool=task,
                initial_q=q0,
            )
            runs.append(time.perf_counter() - start)
        assert effort.feasible, effort.reason
        start = time.perf_counter()
        for i in range(len(t)):
            arm.joint_torques(effort.q[i], effort.qd[i], effort.qdd[i], positions[i], np.zeros(6))
        dynamics = time.perf_counter() - start
    print(
        f"Q_e of one grasp, 5 s at 100 Hz: {min(runs):.3f} s (best of 3; target 1 s), Q_e = {effort.q_e:.1f} N^2 m^2 s"
    )
    print(
        f"  of which inverse dynamics + Jacobian alone: {dynamics:.3f} s ({dynamics / min(runs):.0%})"
    )


if __name__ == "__main__":
    main()
