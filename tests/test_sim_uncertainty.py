"""Dynamic grasp simulation under planar pose uncertainty (paper 002)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from workbench.geometry import PlanarPoseDistribution, make_object
from workbench.sim import (
    BARRETT_BH8,
    DynamicGrasp,
    DynamicsSettings,
    SimObject,
    Thresholds,
    pose_uncertainty,
    simulate_grasp,
)
from workbench.sim.uncertainty import planar_pose

H = BARRETT_BH8
FAST = DynamicsSettings(settle_s=0.2, lift_height_m=0.06, hold_s=0.1)


@pytest.fixture(scope="module")
def cylinder():
    return SimObject.from_rigid(make_object("cylinder"))


@pytest.fixture(scope="module")
def top_grasp(cylinder):
    """A power grasp from above: palm facing down onto the cylinder's top, F1/F2 opposite F3."""
    wrist = np.eye(4)
    wrist[:3, :3] = np.diag([1.0, -1.0, -1.0])
    wrist[2, 3] = cylinder.mesh.vertices[:, 2].max() + H.palm_height + 0.005
    return DynamicGrasp(wrist)


def test_nominal_grasp_lifts_the_object_in_force_closure(cylinder, top_grasp):
    sample = simulate_grasp((0.0, 0.0, 0.0), hand=H, obj=cylinder, grasp=top_grasp, settings=FAST)
    assert sample["lifted"] and sample["force_closure"]
    assert sample["q1"] > 0.05
    assert sample["n_contacts"] >= 3
    # The palm normal points down the cylinder's axis: aligned, so no skewness (Eq. 10).
    assert sample["skewness"] < np.radians(10)
    assert 0.0 <= sample["score_p"] <= 1.0 and 0.0 <= sample["score_o"] <= 1.0


def test_recorder_sees_the_lift_on_a_time_line(cylinder, top_grasp):
    frames = []
    simulate_grasp(
        (0.0, 0.0, 0.0),
        hand=H,
        obj=cylinder,
        grasp=top_grasp,
        settings=FAST,
        recorder=lambda t, world: frames.append(
            (t, world.hand.pose()[2, 3], world.object.pose()[2, 3])
        ),
    )
    times, hand_z, object_z = np.array(frames).T
    assert np.all(np.diff(times) > 0)
    np.testing.assert_allclose(np.diff(times), 8 * FAST.time_step_s)
    assert hand_z[-1] - hand_z.min() == pytest.approx(FAST.lift_height_m, abs=0.01)
    assert object_z[-1] - object_z[0] > 0.5 * FAST.lift_height_m


def test_an_object_out_of_reach_is_not_grasped(cylinder, top_grasp):
    sample = simulate_grasp((0.4, 0.0, 0.0), hand=H, obj=cylinder, grasp=top_grasp, settings=FAST)
    assert not sample["lifted"] and not sample["force_closure"] and not sample["success"]
    assert sample["n_contacts"] == 0 and sample["q1"] == 0.0


def test_sweep_is_repeatable_for_a_seed(cylinder, top_grasp):
    errors = PlanarPoseDistribution.from_std(0.005, 0.005, np.radians(5))
    first = pose_uncertainty(cylinder, top_grasp, errors, 3, seed=11, settings=FAST)
    again = pose_uncertainty(cylinder, top_grasp, errors, 3, seed=11, settings=FAST, n_jobs=2)
    pd.testing.assert_frame_equal(first.samples, again.samples)
    other = pose_uncertainty(cylinder, top_grasp, errors, 3, seed=12, settings=FAST)
    assert not np.allclose(first.samples["x_m"], other.samples["x_m"])
    summary = first.summary()
    assert summary["n_samples"] == 3
    for key in ("p_force_closure", "lift_rate", "success_rate"):
        assert 0.0 <= summary[key] <= 1.0
    assert summary["success_rate"] <= summary["p_force_closure"]


def test_zero_spread_distribution_gives_the_nominal_pose(cylinder, top_grasp):
    exact = PlanarPoseDistribution.from_std(0.0, 0.0, 0.0)
    result = pose_uncertainty(cylinder, top_grasp, exact, 2, seed=0, settings=FAST)
    np.testing.assert_array_equal(result.samples[["x_m", "y_m", "phi_rad"]].to_numpy(), 0.0)
    nominal = simulate_grasp((0.0, 0.0, 0.0), hand=H, obj=cylinder, grasp=top_grasp, settings=FAST)
    assert result.samples.iloc[0].to_dict() == pytest.approx(nominal)


def test_planar_pose_and_thresholds():
    pose = planar_pose(0.1, -0.2, np.pi / 2)
    np.testing.assert_allclose(pose @ [1.0, 0.0, 0.3, 1.0], [0.1, 0.8, 0.3, 1.0], atol=1e-12)
    assert Thresholds().score_min == 0.5
    with pytest.raises(ValueError):
        DynamicsSettings(time_step_s=0.0)
