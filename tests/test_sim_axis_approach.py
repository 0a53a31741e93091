"""Approaches along the object's principal axes, and the cone they let the hand lift from the table."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.geometry import make_object
from workbench.sim import (
    BARRETT_BH8,
    UNCONSTRAINED,
    SimObject,
    simulate_grasp,
    unconstrained_search,
)
from workbench.sim.baseline import approach_directions, principal_directions
from workbench.sim.replay import planned_grasp
from workbench.sim.uncertainty import Thresholds, object_skewness


@pytest.fixture(scope="module")
def cone() -> SimObject:
    # the cone of the pose-uncertainty study: base on the table, apex up
    return SimObject.from_rigid(make_object("cone", radius=0.04, height=0.10))


def test_principal_directions_are_both_senses_of_each_axis():
    box = SimObject.from_rigid(make_object("box", extents=[0.04, 0.06, 0.10]))
    directions = principal_directions(box)
    assert directions.shape == (6, 3)
    assert np.allclose(directions[0::2], -directions[1::2])
    assert np.allclose(np.abs(directions @ directions.T), np.kron(np.eye(3), np.ones((2, 2))))
    # a box's principal axes are its edges
    assert np.allclose(np.sort(np.abs(directions), axis=0)[-2:], 1.0)


def test_along_axes_adds_the_axis_directions_after_the_lattice(cone):
    lattice = unconstrained_search(cone, n_directions=4, n_rolls=2).candidates
    both = unconstrained_search(cone, n_directions=4, n_rolls=2, along_axes=True).candidates
    assert set(lattice.direction) <= set(range(4))
    assert set(both.direction) - set(range(4)) <= set(range(4, 10))
    assert len(both) > len(lattice)
    # the lattice's candidates are unchanged by the added directions
    same = both[both.direction < 4].reset_index(drop=True)
    assert np.allclose(same.epsilon.sort_values(), lattice.epsilon.sort_values())
    # no lattice direction of 26 is the cone's axis, the skewness-free palm normal of paper 002 Eq. 10
    axis = np.array([0.0, 0.0, 1.0])
    assert np.abs(approach_directions(26) @ axis).max() < np.cos(np.radians(10))
    assert min(object_skewness(cone, d) for d in principal_directions(cone)) == pytest.approx(0.0)


@pytest.mark.slow
def test_a_cone_on_the_table_is_lifted_from_above_by_three_fingers_around_its_slope(cone):
    plan = unconstrained_search(
        cone,
        n_directions=1,
        n_rolls=2,
        spreads_deg=(30.0,),
        standoffs_m=(0.02,),
        min_table_clearance_m=0.002,
        along_axes=True,
    ).candidates
    directions = np.vstack([approach_directions(1), principal_directions(cone)])
    down = int(np.argmin(directions[:, 2]))
    assert directions[down] == pytest.approx([0.0, 0.0, -1.0])
    from_above = plan[(plan.direction == down) & plan.force_closure]
    assert len(from_above) and (from_above.status == "ok").all()
    best = from_above.iloc[0]
    assert best.epsilon >= Thresholds().q1_min
    outcome = simulate_grasp(
        (0.0, 0.0, 0.0),
        hand=BARRETT_BH8,
        obj=cone,
        grasp=planned_grasp(best, UNCONSTRAINED).dynamic(BARRETT_BH8, np.radians(20.0)),
    )
    assert outcome["lifted"] and outcome["force_closure"]
    assert outcome["success"] and outcome["q1"] >= Thresholds().q1_min
