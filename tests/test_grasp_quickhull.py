"""The compiled triangulating Quickhull: analytic hulls, agreement with Qhull, its checks."""

import itertools
from math import factorial

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull

from workbench.grasp import ContactModel, WrenchHull, primitive_wrenches
from workbench.grasp.quickhull import quickhull


def cube(d):
    return np.array(list(itertools.product([-1.0, 1.0], repeat=d)))


def cross_polytope(d):
    return np.vstack([np.eye(d), -np.eye(d)])


def distinct_planes(normals, offsets):
    return np.unique(np.round(np.column_stack([normals, offsets]), 9), axis=0)


def assert_consistent(t, points):
    """Reciprocal neighbours, vertices on their hyperplanes, every point inside."""
    m, d = t.simplices.shape
    for s in range(m):
        for j in range(d):
            g = t.neighbors[s, j]
            assert s in t.neighbors[g]
            shared = set(t.simplices[s]) - {t.simplices[s, j]}
            assert shared <= set(t.simplices[g])
    heights = np.einsum("sjc,sc->sj", points[t.simplices], t.normals) - t.offsets[:, None]
    scale = np.max(np.linalg.norm(points, axis=1))
    assert np.max(np.abs(heights)) < 1e-12 * scale
    assert np.max(points @ t.normals.T - t.offsets) < 1e-12 * scale
    np.testing.assert_allclose(np.linalg.norm(t.normals, axis=1), 1.0, rtol=1e-14)


@pytest.mark.parametrize("d", [2, 3, 4, 5, 6])
def test_cube_has_its_volume_corners_and_2d_facets(d):
    t = quickhull(cube(d))
    assert t.volume == pytest.approx(2.0**d, rel=1e-13)
    assert list(t.vertices) == list(range(2**d))
    planes = distinct_planes(t.normals, t.offsets)
    assert len(planes) == 2 * d
    np.testing.assert_allclose(planes[:, -1], 1.0, rtol=1e-14)
    assert_consistent(t, cube(d))


@pytest.mark.parametrize("d", [2, 3, 4, 5, 6])
def test_cross_polytope_volume_and_inradius(d):
    x = cross_polytope(d)
    t = quickhull(x)
    assert t.volume == pytest.approx(2.0**d / factorial(d), rel=1e-13)
    assert len(t.simplices) == 2**d and len(distinct_planes(t.normals, t.offsets)) == 2**d
    np.testing.assert_allclose(t.offsets, 1.0 / np.sqrt(d), rtol=1e-14)
    assert_consistent(t, x)


def test_interior_and_coplanar_points_are_not_vertices():
    grid = np.array(list(itertools.product([-1.0, 0.0, 1.0], repeat=4)))
    t = quickhull(grid)
    corners = np.flatnonzero(np.all(np.abs(grid) == 1.0, axis=1))
    assert list(t.vertices) == list(corners)
    assert t.volume == pytest.approx(16.0, rel=1e-13)
    assert len(distinct_planes(t.normals, t.offsets)) == 8
    assert_consistent(t, grid)


def test_a_set_without_interior_or_too_small_is_refused():
    flat = np.column_stack([cube(3), np.zeros(8)])
    assert quickhull(flat) is None
    assert quickhull(np.eye(3)) is None
    assert quickhull(np.zeros((5, 1))) is None
    assert quickhull(np.vstack([np.zeros(3), np.eye(3) * 1e-20, np.ones(3)]), tol=1.0) is None


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 6), st.integers(0, 40), st.integers(0, 2**32 - 1))
def test_random_sets_agree_with_qhull(d, extra, seed):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(d + 2 + extra, d))
    x -= x.mean(axis=0)
    t, reference = quickhull(x), ConvexHull(x)
    assert t.volume == pytest.approx(reference.volume, rel=1e-11)
    assert list(t.vertices) == sorted(reference.vertices)
    ours = distinct_planes(t.normals, t.offsets)
    theirs = distinct_planes(reference.equations[:, :-1], -reference.equations[:, -1])
    assert len(ours) == len(theirs)
    np.testing.assert_allclose(ours, theirs, atol=1e-8)
    assert_consistent(t, x)


@settings(max_examples=25, deadline=None)
@given(st.integers(3, 9), st.sampled_from([4, 6, 8]), st.integers(0, 2**32 - 1))
def test_friction_cone_wrench_sets_agree_with_qhull(contacts, edges, seed):
    """Each contact's edges lie in a 2-plane: many coplanar points, the case Qhull merges."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(contacts, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    w = primitive_wrenches(p, -p, ContactModel(0.5, n_edges=edges), center_of_mass=np.zeros(3))
    w = np.unique(w, axis=0)
    w -= w.mean(axis=0)
    if np.linalg.matrix_rank(w, tol=1e-9) < 6:
        return
    t, reference = quickhull(w), ConvexHull(w)
    assert t.volume == pytest.approx(reference.volume, rel=1e-10)
    assert list(t.vertices) == sorted(reference.vertices)
    assert np.min(t.offsets) == pytest.approx(-np.max(reference.equations[:, -1]), rel=1e-12)
    theirs = distinct_planes(reference.equations[:, :-1], -reference.equations[:, -1])
    assert len(distinct_planes(t.normals, t.offsets)) == len(theirs)
    assert_consistent(t, w)


def test_hull_is_invariant_under_a_permutation_of_the_points():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(60, 5))
    order = rng.permutation(len(x))
    a, b = quickhull(x), quickhull(x[order])
    assert a.volume == pytest.approx(b.volume, rel=1e-12)
    assert sorted(order[b.vertices]) == list(a.vertices)


def test_wrench_hull_uses_it_and_falls_back_on_qhull(monkeypatch):
    import workbench.grasp.hull as hull_module

    built = WrenchHull(cube(6))
    assert built.qhull_options is None and built.volume == pytest.approx(64.0, rel=1e-13)
    monkeypatch.setattr(hull_module, "quickhull", lambda points: None)
    fallback = WrenchHull(cube(6))
    assert fallback.qhull_options == "default"
    assert fallback.volume == pytest.approx(built.volume, rel=1e-12)
    np.testing.assert_allclose(
        distinct_planes(fallback.normals, fallback.offsets),
        distinct_planes(built.normals, built.offsets),
        atol=1e-12,
    )


def test_a_hull_that_outgrows_its_facet_budget_is_refused(monkeypatch):
    import workbench.grasp.quickhull as quickhull_module

    x = np.random.default_rng(5).normal(size=(80, 6))
    assert quickhull(x) is not None
    monkeypatch.setattr(quickhull_module, "MAX_FACETS", 64)
    assert quickhull(x) is None


def test_sub_ridge_keys_that_collide_are_refused_not_mismatched():
    """All vertex keys equal: every sub-ridge of a step gets one key, met more than twice."""
    import workbench.grasp.quickhull as q

    x = np.random.default_rng(6).normal(size=(40, 6))
    tol = q.PLANE_RTOL * float(np.max(np.linalg.norm(x, axis=1)))
    start, normals, offsets, interior, ok = q._initial_simplex(x, tol)
    assert ok
    equal = np.zeros(len(x), np.uint64)
    equal.setflags(write=False)  # typed like vertex_keys: no second compilation
    for keys, expected in [(q.vertex_keys(len(x)), q._OK), (equal, q._BROKEN)]:
        status, *_ = q._build(x, start, normals, offsets, interior, tol, keys, 128 * len(x) + 1024)
        assert status == expected


def build_cube(d):
    """The internal arrays of a cube's hull, before :func:`_finish` checks them."""
    import workbench.grasp.quickhull as q

    x = cube(d)
    tol = q.PLANE_RTOL * np.sqrt(d)
    start, normals, offsets, interior, ok = q._initial_simplex(x, tol)
    status, topo, geo, alive, count = q._build(
        x, start, normals, offsets, interior, tol, q.vertex_keys(len(x)), 128 * len(x) + 1024
    )
    assert ok and status == q._OK
    return x, topo, geo, alive, count, interior, q.CHECK_FACTOR * tol


@pytest.mark.parametrize("tamper", ["none", "shift", "flip", "link"])
def test_the_finished_hull_checks_refuse_a_tampered_triangulation(tamper):
    from workbench.grasp.quickhull import _finish

    d = 4
    x, topo, geo, alive, count, interior, check_tol = build_cube(d)
    f = int(np.flatnonzero(alive[:count])[0])
    if tamper == "shift":  # its neighbours in the same cube facet now 1e-6 above it
        geo[f, d] -= 1e-6
    elif tamper == "flip":  # the interior point outside
        geo[f, : d + 1] *= -1.0
    elif tamper == "link":  # a neighbour that does not list the simplex back
        g = topo[f, d]
        topo[f, d] = next(h for h in np.flatnonzero(alive[:count]) if h not in (f, g))
    *_, volume, ok = _finish(x, topo, geo, alive, count, interior, check_tol)
    assert ok == (tamper == "none")
    if ok:
        assert volume == pytest.approx(2.0**d, rel=1e-13)


def test_a_build_that_runs_out_of_slots_starts_again_with_more(monkeypatch):
    import workbench.grasp.quickhull as quickhull_module

    x = np.random.default_rng(6).normal(size=(120, 6))
    roomy = quickhull(x)
    monkeypatch.setattr(quickhull_module, "SLOTS_PER_POINT", 1)
    cramped = quickhull(x)
    assert cramped is not None
    assert cramped.volume == roomy.volume
    np.testing.assert_array_equal(cramped.vertices, roomy.vertices)
