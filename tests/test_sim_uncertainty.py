"""Dynamic grasp simulation under planar pose uncertainty (paper 002)."""

from __future__ import annotations

import pickle

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from workbench.geometry import PlanarPoseDistribution, make_object
from workbench.grasp import ContactModel
from workbench.sim import (
    BARRETT_BH8,
    UNCONSTRAINED,
    DynamicGrasp,
    DynamicsSettings,
    QualitySettings,
    SimObject,
    Thresholds,
    pose_uncertainty,
    pose_uncertainty_sweep,
    simulate_grasp,
)
from workbench.sim.replay import planned_grasp
from workbench.sim.uncertainty import (
    least_inertia_axis,
    object_skewness,
    planar_pose,
)
from workbench.stats import wilson_rate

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
    for key, column in (
        ("p_force_closure", "force_closure"),
        ("lift_rate", "lifted"),
        ("success_rate", "success"),
    ):
        assert (summary[key], summary[f"{key}_low"], summary[f"{key}_high"]) == wilson_rate(
            first.samples[column]
        )
        assert summary[f"{key}_low"] <= summary[key] <= summary[f"{key}_high"]


def test_a_sweep_of_grasps_gives_each_grasp_its_own_samples(cylinder, top_grasp):
    errors = PlanarPoseDistribution.from_std(0.005, 0.005, np.radians(5))
    box = SimObject.from_rigid(make_object("box"))
    over_box = np.eye(4)
    over_box[:3, :3] = np.diag([1.0, -1.0, -1.0])
    over_box[2, 3] = box.mesh.vertices[:, 2].max() + H.palm_height + 0.005
    trials = [(cylinder, top_grasp), (box, DynamicGrasp(over_box)), (cylinder, top_grasp)]
    # the costs send the box's samples out first; the results keep the trials' order
    swept = pose_uncertainty_sweep(
        trials, errors, 2, seeds=[11, 5, 12], settings=FAST, costs=[1, 3, 1], n_jobs=2
    )
    assert len(swept) == 3
    for (obj, grasp), seed, result in zip(trials, [11, 5, 12], swept):
        alone = pose_uncertainty(obj, grasp, errors, 2, seed=seed, settings=FAST)
        pd.testing.assert_frame_equal(result.samples, alone.samples)
        assert result.traces == ()
    # tracing the first samples of each trial keeps every outcome; a trace pickles, and it ends lifted
    # as its sample does
    for n_traced in (1, 3):
        traced = pose_uncertainty_sweep(
            trials, errors, 2, seeds=[11, 5, 12], settings=FAST, n_traced=n_traced, n_jobs=2
        )
        for result, plain in zip(traced, swept):
            pd.testing.assert_frame_equal(result.samples, plain.samples)
            assert len(result.traces) == min(n_traced, 2)
            for sample, trace in enumerate(result.traces):
                heights = [f.object_pose[2, 3] for f in pickle.loads(pickle.dumps(trace)).frames]
                lifted = heights[-1] - heights[0] > 0.5 * FAST.lift_height_m
                assert lifted == result.samples["lifted"][sample]
    with pytest.raises(ValueError, match="one seed per trial"):
        pose_uncertainty_sweep(trials, errors, 2, seeds=[1], settings=FAST)
    with pytest.raises(ValueError, match="one value per trial"):
        pose_uncertainty_sweep(trials, errors, 2, seeds=[1, 2, 3], costs=[1], settings=FAST)
    for bad in ({"n_samples": 0}, {"n_samples": 2.5}, {"n_traced": -1}):
        with pytest.raises(ValueError, match="must be a"):
            pose_uncertainty_sweep(
                trials, errors, **{"n_samples": 2, **bad}, seeds=[1, 2, 3], settings=FAST
            )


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


@pytest.fixture(scope="module")
def sphere():
    return SimObject.from_rigid(make_object("sphere", radius=0.04))


def _box(*extents: float) -> SimObject:
    return SimObject.from_rigid(make_object("box", extents=list(extents)))


def test_the_axis_of_least_inertia_is_the_symmetry_axis_of_elongated_bodies(cylinder):
    # cylinder: I_z = m r^2 / 2 below I_x = I_y = m (3 r^2 + h^2) / 12 (two largest equal: defined)
    np.testing.assert_allclose(np.abs(least_inertia_axis(cylinder)), [0.0, 0.0, 1.0], atol=1e-9)
    # box a x a x b, a < b: the two largest moments are equal, the long axis is unique
    np.testing.assert_allclose(
        np.abs(least_inertia_axis(_box(0.06, 0.06, 0.10))), [0.0, 0.0, 1.0], atol=1e-9
    )


def test_the_axis_is_undefined_for_isotropic_bodies_and_equal_smallest_moments(sphere):
    assert least_inertia_axis(sphere) is None
    # box a x b x b, a < b: I_y = I_z = m (a^2 + b^2) / 12 < I_x, any axis in the y-z plane
    assert least_inertia_axis(_box(0.06, 0.10, 0.10)) is None


def test_the_moment_tolerance_decides_nearly_equal_moments():
    # box 0.06 x 0.0999 x 0.1: I_y - I_z = m (c^2 - b^2) / 12, 0.1 % of I_x = m (b^2 + c^2) / 12
    near = _box(0.06, 0.0999, 0.10)
    gap = (0.10**2 - 0.0999**2) / (0.0999**2 + 0.10**2)
    assert least_inertia_axis(near) is None  # the default 1 %
    assert least_inertia_axis(near, rtol=0.5 * gap) is not None
    assert least_inertia_axis(near, rtol=2 * gap) is None
    assert Thresholds().moment_rtol == 0.01


def test_object_skewness_of_a_palm_normal(cylinder, sphere):
    tilted = Rotation.from_euler("x", 30, degrees=True).apply([0.0, 0.0, -1.0])
    assert object_skewness(cylinder, [0.0, 0.0, -1.0]) == pytest.approx(0.0, abs=1e-7)
    assert object_skewness(cylinder, tilted) == pytest.approx(np.radians(30.0))
    assert object_skewness(cylinder, [1.0, 0.0, 0.0]) == pytest.approx(
        0.0, abs=1e-7
    )  # square to it
    assert np.isnan(object_skewness(sphere, tilted))
    assert np.isnan(object_skewness(_box(0.06, 0.10, 0.10), [0.0, 0.0, 1.0]))


def test_an_undefined_skewness_does_not_fail():
    thresholds = Thresholds()
    assert thresholds.skewness_ok(np.nan) and thresholds.skewness_ok(np.pi / 8)
    assert not thresholds.skewness_ok(np.pi / 8 + 1e-9)


#: A side grasp of the sphere of radius 40 mm planned by the unconstrained planner with the table
#: (approach direction 13 of 26, roll 90 degrees, mu = 0.9), a row of its candidate table.
SPHERE_GRASP = {
    "x_m": 0.0695050,
    "y_m": -0.1044346,
    "z_m": 0.0291366,
    "qx": -0.3274140,
    "qy": -0.6112031,
    "qz": -0.3402586,
    "qw": 0.6351809,
    "spread_deg": 0.0,
    "theta_F1_deg": 83.5745,
    "theta_F2_deg": 140.0,
    "theta_F3_deg": 92.9799,
}


def test_a_sphere_grasp_succeeds_without_a_skewness(sphere):
    grasp = planned_grasp(SPHERE_GRASP, UNCONSTRAINED).dynamic(H, np.radians(20.0))
    quality = QualitySettings(contact=ContactModel(0.9, 8))
    sample = simulate_grasp(
        (0.0, 0.0, 0.0), hand=H, obj=sphere, grasp=grasp, settings=FAST, quality=quality
    )
    assert np.isnan(sample["skewness"])
    assert sample["force_closure"] and sample["lifted"] and sample["q1"] > Thresholds().q1_min
    assert min(sample["score_p"], sample["score_o"]) >= Thresholds().score_min
    assert sample["success"]  # the undefined skewness does not fail it


@pytest.mark.parametrize(
    ("k", "n", "low", "high"),
    [
        # Wilson (1927): (k + z^2/2 +- z sqrt(k (n - k) / n + z^2 / 4)) / (n + z^2), z = 1.959964
        (5, 10, 0.236593, 0.763407),
        (0, 25, 0.0, 3.841459 / 28.841459),
        (25, 25, 25 / 28.841459, 1.0),
    ],
)
def test_wilson_rate(k, n, low, high):
    rate, lo, hi = wilson_rate([True] * k + [False] * (n - k))
    assert rate == k / n
    assert lo == pytest.approx(low, abs=1e-6) and hi == pytest.approx(high, abs=1e-6)
