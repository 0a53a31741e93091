"""Thumb-constrained search, grasp types, baseline planner and robustness studies."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from workbench.data.grasp_types import HUMAN_TO_ROBOT
from workbench.geometry import make_object
from workbench.grasp import ContactModel
from workbench.sim import (
    BARRETT_BH8,
    GRASP_TYPES,
    GraspType,
    GraspWorld,
    PlannedGrasp,
    QualitySettings,
    SearchGrid,
    SearchResult,
    SimObject,
    closes_same_fingers,
    grasp_quality,
    grasp_type,
    search_placement,
    size_robustness,
    thumb_constrained_search,
    thumb_position_robustness,
    unconstrained_search,
    with_palm_rule,
    wrist_from_thumb,
)
from workbench.sim.kinematics import finger_frames

H = BARRETT_BH8
RADIUS = 0.04
POINT, DIRECTION = np.array([RADIUS, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])


@pytest.fixture(scope="module")
def sphere():
    return SimObject.from_rigid(make_object("sphere", radius=RADIUS))


@pytest.fixture(scope="module")
def precision(sphere):
    return thumb_constrained_search(sphere, "precision", POINT, DIRECTION)


def test_grid_of_five_degree_steps(precision):
    pitches, flexions = 19, 29  # 0-90 and 0-140 degrees
    assert precision.n_evaluated == pitches * flexions
    surface = precision.surface()
    assert surface.shape == (pitches, flexions)
    np.testing.assert_allclose(np.diff(surface.index), 5.0)
    np.testing.assert_allclose(np.diff(surface.columns), 5.0)
    assert surface.max().max() == pytest.approx(precision.best["epsilon"])


def test_the_thumb_contact_stays_at_the_placement(precision, sphere):
    c = precision.candidates
    valid = c[c["status"] == "ok"]
    assert len(valid) > 50
    # Wherever the thumb touches, it touches at the placement (Fig. 7 of paper 003) ...
    touching = valid["thumb_offset_m"].notna()
    assert touching.mean() > 0.99
    assert valid.loc[touching, "thumb_offset_m"].max() < 1e-3
    # ... and the fingertip centre is on the placement's normal for every candidate, valid or not.
    for _, row in c.sample(30, random_state=0).iterrows():
        wrist = wrist_from_thumb(
            H,
            POINT,
            POINT / RADIUS,
            DIRECTION,
            theta33=np.radians(row["theta33_deg"]),
            theta3=np.radians(row["theta3_deg"]),
        )
        np.testing.assert_allclose(wrist[:3, 3], [row["x_m"], row["y_m"], row["z_m"]], atol=1e-9)
        tip = wrist @ finger_frames(H, "F3", theta=np.radians(row["theta3_deg"])).tip
        np.testing.assert_allclose(tip[:3, 3], POINT * (1 + H.link_radius / RADIUS), atol=1e-6)


def test_antipodal_precision_grasp_of_a_sphere_is_stable(precision):
    best = precision.best
    assert best["epsilon"] >= 0.1 and best["stable"] and best["force_closure"]
    assert not best["palm_contact"]
    assert best["theta_F1_deg"] == pytest.approx(best["theta_F2_deg"], abs=0.5)
    assert precision.candidates["stable"].sum() > 10


def test_summary_is_the_search_in_one_row(precision):
    summary, best = precision.summary(), precision.best
    assert summary["n_evaluated"] == precision.n_evaluated
    assert summary["n_valid"] == int((precision.candidates["status"] == "ok").sum())
    assert summary["n_stable"] == int(precision.candidates["stable"].sum())
    assert summary["search_s"] == precision.elapsed_s
    assert summary["best_epsilon"] == best["epsilon"] and summary["best_stable"]
    assert summary["thumb_offset_mm"] == pytest.approx(1e3 * best["thumb_offset_m"])
    none_valid = SearchResult(
        precision.candidates.assign(status="rejected"), "precision", precision.elapsed_s
    ).summary()
    assert none_valid["n_valid"] == 0 and not none_valid["best_stable"]
    assert np.isnan(none_valid["best_epsilon"]) and np.isnan(none_valid["thumb_offset_mm"])


def test_ranking_and_palm_rules(precision, sphere):
    c = precision.candidates
    valid = c[c["status"] == "ok"]
    assert valid.index.max() < c[c["status"] != "ok"].index.min()
    assert np.all(np.diff(valid["epsilon"].to_numpy()) <= 0)
    np.testing.assert_array_equal(valid["rank"], np.arange(1, len(valid) + 1))
    assert not valid["palm_contact"].any()
    assert (c["status"] == "penetration").any()
    grid = SearchGrid(step_deg=15.0)
    power = thumb_constrained_search(sphere, "power", POINT, DIRECTION, grid=grid).candidates
    assert power[power["status"] == "ok"]["palm_contact"].all()
    assert (power["status"] == "palm_required").any()


def test_sphere_types_search_the_spread_in_a_second_stage(sphere):
    grid = SearchGrid(step_deg=15.0, n_spread_seeds=2)
    result = thumb_constrained_search(sphere, "precision_sphere", POINT, DIRECTION, grid=grid)
    c = result.candidates
    first, second = c[c["stage"] == 1], c[c["stage"] == 2]
    np.testing.assert_allclose(first["spread_deg"], 60.0)
    assert len(second) == 2 * 6  # two seeds x spreads 0, 15, 30, 45, 75, 90
    assert set(second["spread_deg"].round()) == {0, 15, 30, 45, 75, 90}
    seeds = first[first["status"] == "ok"].sort_values("epsilon", ascending=False).head(2)
    pairs = set(zip(second["theta33_deg"].round(6), second["theta3_deg"].round(6)))
    assert pairs == set(zip(seeds["theta33_deg"].round(6), seeds["theta3_deg"].round(6)))


def test_lateral_pinch_uses_f1_as_the_thumb(sphere):
    pinch = grasp_type("lateral_pinch")
    assert pinch.thumb_finger(H) == "F1" and pinch.closing_fingers(H) == ("F2",)
    with GraspWorld(H, sphere) as world:
        c = search_placement(
            world, pinch, POINT, POINT / RADIUS, DIRECTION, grid=SearchGrid(step_deg=20.0)
        )
    np.testing.assert_allclose(c["spread_deg"], 90.0)
    assert (c["theta_F3_deg"] == 0.0).all()
    valid = c[c["status"] == "ok"]
    assert valid["thumb_offset_m"].dropna().max() < 1e-3


def test_placement_sets_and_parallel_runs_agree(sphere):
    points = np.array([[RADIUS, 0, 0], [0, RADIUS, 0], [0.05, 0.05, 0.0]])
    grid = SearchGrid(step_deg=30.0)
    serial = thumb_constrained_search(sphere, "precision", points, DIRECTION, grid=grid)
    parallel = thumb_constrained_search(sphere, "precision", points, DIRECTION, grid=grid, n_jobs=2)
    pd.testing.assert_frame_equal(serial.candidates, parallel.candidates)
    assert set(serial.candidates["placement"]) == {0, 1, 2}
    # Placements are moved onto the surface.
    np.testing.assert_allclose(
        np.linalg.norm(serial.candidates[["px_m", "py_m", "pz_m"]], axis=1), RADIUS, rtol=5e-3
    )


def test_bad_arguments():
    sphere = SimObject.from_rigid(make_object("sphere"))
    with pytest.raises(ValueError, match="unknown grasp type"):
        grasp_type("hook")
    with pytest.raises(ValueError, match="parallel"):
        thumb_constrained_search(sphere, "precision", POINT, [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="step_deg"):
        SearchGrid(step_deg=0.0)
    assert set(HUMAN_TO_ROBOT.values()) == set(GRASP_TYPES)


def test_extra_scores_plug_into_the_candidates(sphere):
    def n_contacts(points, normals):
        return float(len(points))

    result = thumb_constrained_search(
        sphere,
        "precision",
        POINT,
        DIRECTION,
        grid=SearchGrid(step_deg=30.0),
        extra_scores={"task": n_contacts},
    )
    c = result.candidates
    valid = c["status"] == "ok"
    np.testing.assert_array_equal(c.loc[valid, "task"], c.loc[valid, "n_contacts"])
    assert c.loc[~valid, "task"].isna().all()


def test_quality_of_degenerate_contact_sets(sphere):
    settings = QualitySettings()
    assert grasp_quality(np.empty((0, 3)), np.empty((0, 3)), sphere, settings) == (0.0, 0.0, False)
    assert grasp_quality([[RADIUS, 0, 0]], [[-1, 0, 0]], sphere, settings) == (0.0, 0.0, False)
    # Two antipodal hard contacts have no 6-D interior.
    assert (
        grasp_quality([[RADIUS, 0, 0], [-RADIUS, 0, 0]], [[-1, 0, 0], [1, 0, 0]], sphere, settings)[
            2
        ]
        is False
    )


def test_baseline_planner_reports_candidates_and_thumb_distance(sphere):
    result = unconstrained_search(sphere, n_directions=6, n_rolls=2, thumb_point=POINT)
    c = result.candidates
    assert 0 < result.n_evaluated <= 12
    assert result.best["epsilon"] > 0
    offsets = c["thumb_offset_m"].dropna()
    assert len(offsets) and (offsets >= 0).all() and (offsets <= 2 * RADIUS + 1e-3).all()


@pytest.mark.parametrize("name", ["power", "precision"])
@pytest.mark.parametrize(
    "grid",
    [{"standoffs_m": (0.01, 0.0)}, {"standoffs_m": (0.0,), "min_table_clearance_m": 0.005}],
    ids=["standoffs", "table"],
)
def test_the_baseline_under_a_palm_rule_is_the_baseline_searched_with_that_type(sphere, name, grid):
    grid = {"n_directions": 6, "n_rolls": 3, **grid}
    unconstrained = unconstrained_search(sphere, **grid)
    judged = with_palm_rule(unconstrained, name)
    searched = unconstrained_search(sphere, gtype=name, **grid)
    assert judged.grasp_type == name
    # the valid candidates in the same ranks, ties in the search's order; the rest as the search rejects them
    ok = judged.candidates["status"] == "ok"
    n_valid = int(ok.sum())
    pd.testing.assert_frame_equal(judged.candidates[:n_valid], searched.candidates[:n_valid])
    keys = ["direction", "roll_deg", "spread_deg", "standoff_m"]
    pd.testing.assert_frame_equal(
        judged.candidates.sort_values(keys, ignore_index=True),
        searched.candidates.sort_values(keys, ignore_index=True),
    )
    # the rule rejects some of the unconstrained baseline's valid grasps, and only those
    rejected = judged.candidates["status"] == GRASP_TYPES[name].palm_rejection
    assert 0 < rejected.sum() < (unconstrained.candidates["status"] == "ok").sum()
    assert (judged.candidates.loc[rejected, "epsilon"] == 0).all()
    with pytest.raises(ValueError, match="judges an unconstrained search"):
        with_palm_rule(judged, name)


def test_types_closing_every_finger_against_the_thumb_close_the_same_fingers():
    assert {name for name in GRASP_TYPES if closes_same_fingers(name)} == {
        "power",
        "power_sphere",
        "precision",
        "precision_sphere",
    }
    assert closes_same_fingers(GraspType("a", palm="any", thumb=H.thumb, closing=("F2", "F1")))
    assert not closes_same_fingers(GraspType("b", palm="any", closing=("F1",)))
    assert not closes_same_fingers(GraspType("c", palm="any", thumb="F1", closing=("F2", "F3")))
    assert GraspType("d", palm="any").palm_rejection is None


def test_robustness_at_zero_error_reproduces_the_plan(precision, sphere):
    best = precision.best
    plan = PlannedGrasp.from_record(best, "precision", H)
    size = size_robustness(sphere, plan, [0.0, 0.05, 0.1])
    assert size.loc[0.0, "epsilon"] == pytest.approx(best["epsilon"], rel=1e-4)
    assert (size["epsilon"] >= 0.1).all()  # paper 003 Fig. 18: the sphere stays stable
    thumb = thumb_position_robustness(
        sphere, "precision", best, POINT, DIRECTION, [0.0, 0.005, 0.01]
    )
    assert thumb.loc[0.0, "epsilon"] == pytest.approx(best["epsilon"], rel=1e-4)
    # A tangent step of e projected back onto the sphere moves the point by the chord 2R sin(atan(e/R)/2).
    errors = np.array([0.0, 0.005, 0.01])
    np.testing.assert_allclose(
        thumb["shift_m"], 2 * RADIUS * np.sin(np.arctan(errors / RADIUS) / 2), atol=1e-4
    )
    # On a sphere a shift of the placement is a rotation of the whole grasp: epsilon barely moves.
    np.testing.assert_allclose(thumb["epsilon"], best["epsilon"], rtol=0.1)


def test_planned_grasp_round_trips_a_candidate(precision):
    best = precision.best
    plan = PlannedGrasp.from_record(best, "precision", H)
    np.testing.assert_allclose(plan.wrist[:3, 3], best[["x_m", "y_m", "z_m"]].to_numpy(dtype=float))
    np.testing.assert_allclose(plan.thumb_point, POINT, atol=1e-9)
    dynamic = plan.dynamic(H, open_margin=np.radians(20))
    assert dynamic.closing == ("F3", "F1", "F2")
    assert dynamic.preshape["F3"] == pytest.approx(np.radians(best["theta_F3_deg"]))
    assert dynamic.preshape["F1"] == pytest.approx(max(0.0, np.radians(best["theta_F1_deg"] - 20)))


def test_power_grasps_touch_with_the_palm_within_its_tolerance():
    cylinder = SimObject.from_rigid(make_object("cylinder"))
    result = thumb_constrained_search(cylinder, "power", [0.05, 0, 0], DIRECTION)
    valid = result.candidates[result.candidates["status"] == "ok"]
    assert len(valid) and valid["palm_contact"].all()
    assert result.best["epsilon"] >= 0.1
    strict = thumb_constrained_search(
        cylinder, "power", [0.05, 0, 0], DIRECTION, settings=QualitySettings(palm_tol=1e-4)
    )
    assert (strict.candidates["status"] == "ok").sum() < len(valid)


def test_two_finger_pinch_needs_soft_contacts_for_force_closure():
    box = SimObject.from_rigid(make_object("box"))
    grid = SearchGrid(step_deg=10.0)
    hard = thumb_constrained_search(
        box, "lateral_pinch", [0.05, 0, 0], DIRECTION, grid=grid
    ).candidates
    soft = thumb_constrained_search(
        box,
        "lateral_pinch",
        [0.05, 0, 0],
        DIRECTION,
        grid=grid,
        settings=QualitySettings(
            contact=ContactModel(0.9, 8, soft_finger=True, torsional_friction=0.005)
        ),
    ).candidates
    two = hard["status"].eq("ok") & hard["n_contacts"].eq(2)
    assert two.any() and (hard.loc[two, "epsilon"] == 0).all()
    assert soft["epsilon"].max() > 0


def test_a_direction_along_the_normal_names_the_placement(sphere):
    with pytest.raises(ValueError, match=r"placements \[1\]"):
        thumb_constrained_search(sphere, "precision", [[RADIUS, 0, 0], [0, 0, RADIUS]], DIRECTION)
