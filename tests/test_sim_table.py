"""The unconstrained planner with the table the object rests on (paper 002 Sec. 3.2 and Fig. 7)."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from workbench.geometry import make_object
from workbench.sim import BARRETT_BH8, DynamicWorld, SimObject, unconstrained_search
from workbench.sim.replay import record_configuration
from workbench.sim.table_clearance import table_clearance

H = BARRETT_BH8
CLEARANCE = 0.002
GRID = {"n_directions": 10, "n_rolls": 4}


@pytest.fixture(scope="module")
def sphere() -> SimObject:
    return SimObject.from_rigid(make_object("sphere", radius=0.04))


@pytest.fixture(scope="module")
def on_table(sphere):
    return unconstrained_search(sphere, min_table_clearance_m=CLEARANCE, **GRID).candidates


def _clearance(obj: SimObject, record) -> float:
    wrist, spread, thetas = record_configuration(record, H)
    return table_clearance(obj, wrist, spread=spread, thetas=thetas)


def test_planned_grasp_of_a_sphere_on_the_table_clears_the_table(sphere, on_table):
    best = on_table.iloc[0]
    assert best["status"] == "ok" and best["force_closure"] and best["epsilon"] > 0.05
    assert best["table_clearance_m"] >= CLEARANCE
    assert np.isclose(_clearance(sphere, best), best["table_clearance_m"])
    # The same hand in the dynamic world: the sphere resting on the table top, the hand at the grasp above it.
    wrist, spread, thetas = record_configuration(best, H)
    with DynamicWorld(H, sphere) as world:
        world.object.set_pose(world.resting_pose())
        world.hand.set_pose(world.resting_pose() @ wrist)
        world.hand.set_configuration(spread, thetas)
        gap = min(
            row[8]
            for row in p.getClosestPoints(
                world.hand.id, world.table, 0.5, physicsClientId=world.client
            )
        )
    assert gap == pytest.approx(best["table_clearance_m"], abs=1e-3)
    assert gap > CLEARANCE - 1e-3


def test_candidates_below_the_table_are_rejected(sphere, on_table):
    clearance = np.array([_clearance(sphere, r) for _, r in on_table.iterrows()])
    assert np.allclose(clearance, on_table["table_clearance_m"])
    below = on_table["status"] == "table"
    assert below.any() and (on_table.loc[below, "table_clearance_m"] < CLEARANCE).all()
    assert (on_table.loc[below, "epsilon"] == 0).all() and not on_table.loc[
        below, "force_closure"
    ].any()
    assert (on_table.loc[~below, "table_clearance_m"] >= CLEARANCE).all()
    assert on_table.loc[below, "rank"].isna().all()


def test_planning_on_the_object_alone_goes_through_the_table(sphere, on_table):
    alone = unconstrained_search(sphere, **GRID).candidates
    closure = alone[(alone["status"] == "ok") & alone["force_closure"]]
    assert len(closure) > 0 and "table_clearance_m" not in alone
    assert max(_clearance(sphere, r) for _, r in closure.iterrows()) < 0
    # Approaches from below the table are not tried with it, so fewer poses reach the sphere.
    assert len(on_table) < len(alone)


def test_standoffs_back_the_hand_off_along_the_approach(sphere):
    c = unconstrained_search(sphere, n_directions=4, n_rolls=2, standoffs_m=(0.0, 0.02)).candidates
    assert set(c["standoff_m"]) == {0.0, 0.02}
    touching = c[c["standoff_m"] == 0.0]
    assert len(touching) == len(c) / 2
    for _, row in touching.iterrows():
        wrist, _, _ = record_configuration(row, H)
        other = c[
            (c["direction"] == row["direction"])
            & (c["roll_deg"] == row["roll_deg"])
            & (c["standoff_m"] == 0.02)
        ]
        moved = other[["x_m", "y_m", "z_m"]].to_numpy(float)[0] - wrist[:3, 3]
        assert np.allclose(moved, -0.02 * wrist[:3, 2], atol=1e-9)


@pytest.mark.parametrize(
    "bad", [{"standoffs_m": ()}, {"standoffs_m": (-0.01,)}, {"min_table_clearance_m": np.nan}]
)
def test_bad_arguments_are_refused(sphere, bad):
    with pytest.raises(ValueError):
        unconstrained_search(sphere, n_directions=2, n_rolls=1, **bad)
