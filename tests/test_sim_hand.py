"""The hand description: forward kinematics, URDF, thumb chain and couplings in simulation."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pybullet as p
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from workbench.geometry import make_object, pose_matrix
from workbench.sim import (
    BARRETT_BH8,
    CoupledDriver,
    FingerSpec,
    GraspWorld,
    HandSpec,
    SimObject,
    finger_frames,
    hand_link_poses,
    hand_urdf,
    hand_urdf_path,
    placement_frame,
    wrist_from_thumb,
)
from workbench.sim.dynamics import disable_default_motors
from workbench.sim.world import HandBody

H = BARRETT_BH8
L1, L2, DW, A1, R = 0.070, 0.050, 0.084, 0.050, H.link_radius
PHI3 = np.radians(42.0)


@pytest.fixture()
def client():
    cid = p.connect(p.DIRECT)
    yield cid
    p.disconnect(cid)


def test_thumb_tip_open_and_at_ninety_degrees_by_hand():
    # theta = 0: proximal flat along -y from the knuckle (0, -A1, Dw); distal bent 42 deg up.
    tip = finger_frames(H, "F3", theta=0.0).tip[:3, 3]
    np.testing.assert_allclose(
        tip, [0.0, -(A1 + L1 + L2 * np.cos(PHI3)), DW + L2 * np.sin(PHI3)], atol=1e-12
    )
    # theta = 90 deg: proximal straight up, distal at 42 + 30 deg from the vertical towards the palm centre (+y).
    up = finger_frames(H, "F3", theta=np.pi / 2)
    distal = PHI3 + np.pi / 6
    np.testing.assert_allclose(up.distal[:3, 3], [0.0, -A1, DW + L1], atol=1e-12)
    np.testing.assert_allclose(
        up.tip[:3, 3], [0.0, -A1 + L2 * np.sin(distal), DW + L1 + L2 * np.cos(distal)], atol=1e-12
    )


def test_spread_moves_f1_and_f2_apart_symmetrically():
    quarter = finger_frames(H, "F1", spread=np.pi / 2).knuckle[:3, 3]
    np.testing.assert_allclose(quarter, [-0.025 - A1, 0.0, DW], atol=1e-12)
    f2 = finger_frames(H, "F2", spread=np.pi / 2).knuckle[:3, 3]
    np.testing.assert_allclose(f2, [0.025 + A1, 0.0, DW], atol=1e-12)
    # 180 degrees: both beside the thumb, opening the same way (-y).
    side = finger_frames(H, "F1", spread=np.pi).knuckle
    np.testing.assert_allclose(side[:3, 3], [-0.025, -A1, DW], atol=1e-12)
    np.testing.assert_allclose(side[:3, 0], [0.0, -1.0, 0.0], atol=1e-12)


def test_joint_limits_and_spec_validation():
    with pytest.raises(ValueError, match="outside"):
        finger_frames(H, "F1", theta=np.radians(141))
    with pytest.raises(ValueError, match="outside"):
        finger_frames(H, "F1", spread=-0.1)
    with pytest.raises(ValueError, match="no finger"):
        H.finger("F4")
    with pytest.raises(ValueError, match="thumb"):
        replace(H, thumb="F9")
    with pytest.raises(ValueError, match="coupling"):
        replace(H, coupling=(0.0, 1.0))
    with pytest.raises(ValueError, match="spread_sign"):
        FingerSpec("X", (0, 0, 0), 0.0, 2, 0.01, 0.05, 0.05)


@settings(deadline=None, max_examples=15)
@given(
    spread=st.floats(0.0, np.pi),
    thetas=st.lists(st.floats(0.0, np.radians(140)), min_size=3, max_size=3),
)
def test_urdf_in_pybullet_matches_numpy_kinematics(spread, thetas):
    cid = p.connect(p.DIRECT)
    try:
        hand = HandBody(cid, H)
        wrist = np.eye(4)
        wrist[:3, :3] = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
        wrist[:3, 3] = [0.1, -0.2, 0.3]
        hand.set_pose(wrist)
        config = dict(zip(H.finger_names, thetas))
        hand.set_configuration(spread, config)
        np.testing.assert_allclose(hand.pose(), wrist, atol=1e-6)
        poses = hand_link_poses(H, wrist, spread=spread, thetas=config)
        for finger in H.finger_names:
            frames = finger_frames(H, finger, spread=spread, theta=config[finger])
            for part, expected in (("proximal", frames.proximal), ("distal", frames.distal)):
                state = p.getLinkState(
                    hand.id,
                    hand.joints[finger, part],
                    computeForwardKinematics=True,
                    physicsClientId=cid,
                )
                np.testing.assert_allclose(
                    pose_matrix(state[4], state[5]), wrist @ expected, atol=1e-6
                )
                np.testing.assert_allclose(poses[f"{finger}_{part}"], wrist @ expected, atol=1e-12)
    finally:
        p.disconnect(cid)


def test_urdf_is_a_pure_function_of_the_spec_and_cached_by_hash():
    assert hand_urdf(H) == hand_urdf(H)
    assert "<mimic" not in hand_urdf(H)
    path = hand_urdf_path(H)
    assert path.read_text() == hand_urdf(H)
    other = replace(H, link_radius=0.011)
    assert hand_urdf_path(other) != path


def test_another_hand_is_data_only(client):
    gripper = HandSpec(
        name="two_finger",
        thumb="A",
        palm_radius=0.03,
        palm_height=0.05,
        link_radius=0.008,
        coupling=(1.0, 0.5),
        theta_limits=(0.0, 1.5),
        spread_limits=(0.0, 1.0),
        proximal_offset=-np.pi / 2,
        fingers=(
            FingerSpec("A", (0.0, 0.0, 0.05), 0.0, 0, 0.02, 0.04, 0.03),
            FingerSpec("B", (0.0, 0.0, 0.05), np.pi, 0, 0.02, 0.04, 0.03),
        ),
    )
    hand = HandBody(client, gripper)
    hand.set_configuration(0.0, {"A": 0.7, "B": 1.1})
    for finger, theta in (("A", 0.7), ("B", 1.1)):
        state = p.getLinkState(
            hand.id,
            hand.joints[finger, "distal"],
            computeForwardKinematics=True,
            physicsClientId=client,
        )
        expected = finger_frames(gripper, finger, theta=theta).distal
        np.testing.assert_allclose(pose_matrix(state[4], state[5]), expected, atol=1e-6)


@settings(deadline=None, max_examples=40)
@given(
    theta33=st.floats(0.0, np.pi / 2),
    theta3=st.floats(0.0, np.radians(140)),
    normal=st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.2),
    point=st.tuples(*[st.floats(-0.1, 0.1)] * 3),
)
def test_thumb_chain_keeps_the_fingertip_on_the_placement(theta33, theta3, normal, point):
    n = np.asarray(normal) / np.linalg.norm(normal)
    d = np.cross(n, [0.3, 0.5, 0.8])
    if np.linalg.norm(d) < 1e-3:
        return
    wrist = wrist_from_thumb(H, point, n, d, theta33=theta33, theta3=theta3)
    tip = wrist @ finger_frames(H, "F3", theta=theta3).tip
    np.testing.assert_allclose(tip[:3, 3], np.asarray(point) + R * n, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(wrist[:3, :3]), 1.0, atol=1e-12)
    # The pitch turns about the thumb's flexion axis d x n (paper 003, z33).
    np.testing.assert_allclose(tip[:3, 1], np.cross(d / np.linalg.norm(d), n), atol=1e-9)
    # The distal link leaves the surface at the pitch angle from the normal.
    np.testing.assert_allclose(-tip[:3, 2] @ n, np.cos(theta33), atol=1e-9)


def test_placement_frame_rejects_a_direction_along_the_normal():
    with pytest.raises(ValueError, match="parallel"):
        placement_frame([0, 0, 0], [0, 0, 1], [0, 0, 2], 0.3, 0.01)


def test_coupling_holds_while_moving_and_at_rest(client):
    hand = HandBody(client, H)
    hand.set_configuration(0.0, {})
    disable_default_motors(hand)
    driver = CoupledDriver(
        hand, {f: 0.0 for f in H.finger_names}, np.radians(40), 1 / 240, np.radians(1)
    )
    driver.goal.update({"F1": 2.0, "F2": 1.2, "F3": 0.8})
    a, b = H.coupling
    for step in range(480):
        driver.step()
        p.stepSimulation(physicsClientId=client)
        if step in (60, 120):
            for finger in H.finger_names:
                proximal = hand.joint_state(finger, "proximal")
                assert abs(hand.joint_state(finger, "distal") - b / a * proximal) < np.radians(1.5)
    for finger, goal in (("F1", 2.0), ("F2", 1.2), ("F3", 0.8)):
        assert hand.theta(finger) == pytest.approx(goal, abs=1e-3)
        assert hand.joint_state(finger, "distal") == pytest.approx(b * goal, abs=1e-3)
    # F1 and F2 spread together.
    assert hand.joint_state("F1", "spread") == pytest.approx(np.radians(40), abs=1e-3)
    assert hand.joint_state("F2", "spread") == pytest.approx(np.radians(40), abs=1e-3)


def test_world_is_disconnected_on_exit():
    world = GraspWorld(H, SimObject.from_rigid(make_object("box")))
    with world:
        cid = world.client
        assert p.isConnected(cid)
    assert world.client is None and not p.isConnected(cid)
