"""Planning worlds shared by the work items of a process: found by content, searched as new ones."""

from __future__ import annotations

import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from workbench.geometry import make_object
from workbench.sim import BARRETT_BH8, GraspWorld, SearchGrid, SimObject
from workbench.sim.baseline import unconstrained_search
from workbench.sim.surface import surface_points_normals
from workbench.sim.thumb_search import search_placement
from workbench.sim.world import OPEN_WORLDS_KEPT, close_planning_worlds, planning_world

GRID = SearchGrid(step_deg=10.0)


@pytest.fixture
def no_open_worlds():
    close_planning_worlds()
    yield
    close_planning_worlds()


@pytest.fixture(scope="module")
def torus():
    return SimObject.from_rigid(make_object("torus"))


def test_a_copy_of_the_object_finds_the_same_open_world(no_open_worlds, torus):
    world = planning_world(BARRETT_BH8, torus)
    copy = pickle.loads(pickle.dumps(torus))
    assert copy is not torus and copy.fingerprint == torus.fingerprint
    assert planning_world(BARRETT_BH8, copy) is world
    assert world.client is not None
    assert planning_world(BARRETT_BH8, torus, table_height=-0.02) is not world
    assert planning_world(BARRETT_BH8, torus.scaled(1.05)) is not world


def test_the_least_recently_used_worlds_are_closed(no_open_worlds, torus):
    assert OPEN_WORLDS_KEPT == 4
    a, b, c, d = (planning_world(BARRETT_BH8, torus, table_height=-0.1 * i) for i in range(4))
    assert (
        planning_world(BARRETT_BH8, torus, table_height=0.0) is a
    )  # a used again: b is the oldest
    e = planning_world(BARRETT_BH8, torus, table_height=-0.5)
    assert b.client is None
    assert all(w.client is not None for w in (a, c, d, e))
    # a world asked for after it was closed is built anew
    again = planning_world(BARRETT_BH8, torus, table_height=-0.1)
    assert again is not b and again.client is not None
    close_planning_worlds()
    assert all(w.client is None for w in (a, c, d, e, again))


def test_a_world_closed_by_its_user_is_built_anew(no_open_worlds, torus):
    world = planning_world(BARRETT_BH8, torus)
    world.close()
    again = planning_world(BARRETT_BH8, torus)
    assert again is not world and again.client is not None


def test_each_thread_has_worlds_of_its_own(no_open_worlds, torus):
    here = planning_world(BARRETT_BH8, torus)
    with ThreadPoolExecutor(1) as pool:
        there = pool.submit(planning_world, BARRETT_BH8, torus).result()
    assert there is not here and here.client is not None
    there.close()


@pytest.mark.parametrize(
    "name, gtype", [("torus", "power"), ("hammer", "precision"), ("sphere", "power_sphere")]
)
def test_a_search_in_a_shared_world_equals_one_in_a_new_world(no_open_worlds, name, gtype):
    obj = SimObject.from_rigid(make_object(name))
    rng = np.random.default_rng(5)
    points = obj.mesh.vertices[rng.choice(len(obj.mesh.vertices), 2, replace=False)] * 1.01
    points, normals = surface_points_normals(obj.mesh, points)
    directions = np.cross(normals, [0.3, 0.2, 1.0])
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    fresh = []
    for point, normal, direction in zip(points, normals, directions):
        with GraspWorld(BARRETT_BH8, obj) as world:
            fresh.append(search_placement(world, gtype, point, normal, direction, grid=GRID))
    shared = planning_world(BARRETT_BH8, obj)
    # both placements, then the first again: each search starts where another left the hand
    later = [
        search_placement(shared, gtype, points[i], normals[i], directions[i], grid=GRID)
        for i in (0, 1, 0)
    ]
    for new, reused in zip((*fresh, fresh[0]), later):
        assert new.equals(reused)


@pytest.mark.parametrize("clearance", [None, 0.01])
def test_a_baseline_in_a_shared_world_equals_one_in_new_worlds(no_open_worlds, clearance):
    obj = SimObject.from_rigid(make_object("hammer"))
    search = dict(n_directions=6, n_rolls=2, min_table_clearance_m=clearance, n_jobs=1)
    first = unconstrained_search(obj, **search).candidates
    # the same search again, every item in the world the first one left open
    again = unconstrained_search(obj, **search).candidates
    close_planning_worlds()
    planning_world(BARRETT_BH8, obj).close()  # a closed world in the cache: built anew
    fresh = unconstrained_search(obj, **search).candidates
    assert first.equals(again) and first.equals(fresh)
