"""WrenchHull: facets, volume, force closure, membership and gauge, degenerate sets."""

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from workbench.grasp import ContactModel, WrenchHull, primitive_wrenches


def cube(d, half=1.0, centre=0.0):
    return np.array(list(itertools.product([-half, half], repeat=d))) + centre


def lp_force_closure(w):
    """Origin strictly inside conv(w): rank 6 and a combination with all weights >= 1 is 0."""
    if np.linalg.matrix_rank(w, tol=1e-9) < w.shape[1]:
        return False
    res = linprog(
        np.zeros(len(w)),
        A_eq=w.T,
        b_eq=np.zeros(w.shape[1]),
        bounds=[(1.0, None)] * len(w),
        method="highs",
    )
    return res.status == 0


def lp_ray_exit(w, u):
    """Largest t with t u in conv(w)."""
    n = len(w)
    c = np.zeros(n + 1)
    c[-1] = -1.0
    a_eq = np.zeros((w.shape[1] + 1, n + 1))
    a_eq[:-1, :n], a_eq[:-1, -1], a_eq[-1, :n] = w.T, -u, 1.0
    b_eq = np.zeros(w.shape[1] + 1)
    b_eq[-1] = 1.0
    res = linprog(c, A_eq=a_eq, b_eq=b_eq, bounds=[(0, None)] * n + [(None, None)], method="highs")
    return res.x[-1]


def random_grasp(rng, n, mu=0.5):
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return primitive_wrenches(u, -u, ContactModel(mu, torque_scale=1.0), center_of_mass=np.zeros(3))


@pytest.mark.parametrize("d", [1, 2, 3, 6])
def test_cube_volume_q1_gauge(d):
    h = WrenchHull(cube(d, 0.5, 0.1))
    assert h.affine_rank == d
    assert h.volume == pytest.approx(1.0)
    assert h.force_closure
    assert h.q1 == pytest.approx(0.4)
    assert len(h.normals) == 2 * d
    x = np.random.default_rng(0).normal(size=(200, d))
    # gauge of the cube [-0.4, 0.6]^d: max over coordinates of x / 0.6 or -x / 0.4
    expected = np.maximum(np.max(x / 0.6, axis=1), np.max(-x / 0.4, axis=1))
    np.testing.assert_allclose(h.gauge(x), expected, rtol=1e-8)
    assert np.array_equal(h.contains(x, 2.0), expected <= 2.0)
    np.testing.assert_allclose(h.support(np.eye(d)), 0.6)


def test_duplicates_change_nothing():
    points = cube(3)
    h = WrenchHull(np.concatenate([points, points, points[:3]]))
    assert h.volume == pytest.approx(8.0)
    assert len(h.vertices) == 8


def test_flat_square_in_space_is_described_exactly():
    square = np.column_stack([cube(2), np.full(4, 0.3)])
    h = WrenchHull(square)
    assert h.affine_rank == 2 and h.volume == 0.0
    assert not h.force_closure and h.q1 == 0.0
    assert sorted(h.vertices) == [0, 1, 2, 3]
    assert h.contains([[0.5, -0.5, 0.3], [0.0, 0.0, 0.3]]).all()
    assert not h.contains([[0.0, 0.0, 0.31], [1.2, 0.0, 0.3]]).any()
    # k W is the square of half-width k at height 0.3 k
    assert h.contains([[1.0, 1.0, 0.6]], 2.0)[0]
    np.testing.assert_allclose(
        h.gauge([[0.0, 0.0, 0.6], [0.5, 0.0, 0.3], [0, 0, 0.0]]), [2.0, 1.0, 0.0]
    )
    assert np.isinf(h.gauge([[0.0, 0.0, -0.3], [0.1, 0.0, 0.0]])).all()


def test_segment_point_and_empty():
    seg = WrenchHull([[0.0, 0, 0], [1.0, 1.0, 1.0], [0.5, 0.5, 0.5]])
    assert seg.affine_rank == 1 and sorted(seg.vertices) == [0, 1]
    assert seg.contains([[0.2, 0.2, 0.2]])[0] and not seg.contains([[0.2, 0.2, 0.3]])[0]
    point = WrenchHull([[1.0, 2.0], [1.0, 2.0]])
    assert point.affine_rank == 0 and list(point.vertices) == [0]
    assert point.contains([[1.0, 2.0]])[0] and not point.contains([[1.0, 2.1]])[0]
    np.testing.assert_allclose(point.gauge([[2.0, 4.0]]), [2.0])
    empty = WrenchHull(np.empty((0, 6)))
    assert empty.affine_rank == -1 and empty.volume == 0 and not empty.force_closure
    assert not empty.contains(np.zeros((1, 6)))[0] and np.isinf(empty.gauge(np.zeros(6)))[0]


def test_origin_on_a_facet_is_not_force_closure():
    h = WrenchHull(cube(6, 0.5, 0.5))
    assert h.volume == pytest.approx(1.0)
    assert not h.force_closure and h.q1 == 0.0
    assert h.contains(np.zeros(6))[0]


def test_two_hard_contacts_have_rank_five_and_no_volume():
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    w = primitive_wrenches(p, -p / 0.05, ContactModel(0.8), center_of_mass=np.zeros(3))
    h = WrenchHull(w)
    assert h.affine_rank == 5
    assert h.volume == 0.0 and h.q1 == 0.0 and not h.force_closure
    assert h.qhull_options is None


def test_bad_arguments():
    with pytest.raises(ValueError):
        WrenchHull(np.zeros(6))
    with pytest.raises(ValueError):
        WrenchHull([[np.nan, 0.0]])
    h = WrenchHull(cube(2))
    with pytest.raises(ValueError):
        h.contains([[0.0, 0.0, 0.0]])
    with pytest.raises(ValueError):
        h.contains([[0.0, 0.0]], -1.0)


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 6), mu=st.floats(0.1, 1.0))
def test_force_closure_agrees_with_lp(seed, n, mu):
    w = random_grasp(np.random.default_rng(seed), n, mu)
    h = WrenchHull(w)
    assume(not h.is_full_dimensional or abs(h.min_offset) > 1e-7)
    assert h.force_closure == lp_force_closure(w)


@settings(deadline=None, max_examples=10)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 6))
def test_q1_is_the_smallest_ray_exit_and_support(seed, n):
    rng = np.random.default_rng(seed)
    w = random_grasp(rng, n, 0.6)
    h = WrenchHull(w)
    assume(h.force_closure and h.q1 > 1e-6)
    nearest = h.normals[np.argmin(h.offsets)]
    assert lp_ray_exit(w, nearest) == pytest.approx(h.q1, rel=1e-7)
    assert h.support(nearest[None])[0] == pytest.approx(h.q1, rel=1e-9)
    u = rng.normal(size=(200, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    assert np.all(h.support(u) >= h.q1 * (1 - 1e-9))
    for direction in u[:5]:
        assert lp_ray_exit(w, direction) >= h.q1 * (1 - 1e-7)


@settings(deadline=None, max_examples=20)
@given(seed=st.integers(0, 2**32 - 1))
def test_gauge_and_contains_agree(seed):
    rng = np.random.default_rng(seed)
    h = WrenchHull(random_grasp(rng, 4, 0.7))
    x = rng.normal(size=(100, 6))
    g = h.gauge(x)
    for k in [0.5, 1.0, 3.0]:
        inside = h.contains(x, k)
        if h.contains(np.zeros(6))[0]:
            assert np.array_equal(inside, g <= k * (1 + 1e-12))
        else:
            assert not np.any(inside & (g > k))
    # the vertices are on the boundary
    if h.force_closure:
        np.testing.assert_allclose(h.gauge(h.points[h.vertices]), 1.0, rtol=1e-6)


def test_sliver_below_rank_tolerance_has_no_volume():
    sliver = cube(6) * np.array([1, 1, 1, 1, 1, 1e-13])
    h = WrenchHull(sliver)
    assert h.affine_rank == 5 and h.volume == 0.0 and not h.force_closure
    assert h.contains(np.zeros(6))[0]


def test_qhull_precision_errors_are_retried_with_joggle_then_treated_as_flat(monkeypatch):
    import workbench.grasp.hull as hull_module

    real, calls = hull_module.ConvexHull, []
    monkeypatch.setattr(hull_module, "quickhull", lambda points: None)

    def failing_once(points, qhull_options=None):
        calls.append(qhull_options)
        if qhull_options is None:
            raise hull_module.QhullError("QH6271 precision error")
        return real(points, qhull_options=qhull_options)

    monkeypatch.setattr(hull_module, "ConvexHull", failing_once)
    h = WrenchHull(cube(6))
    assert calls == [None, "QJ"] and h.qhull_options == "QJ"
    assert h.volume == pytest.approx(64.0, rel=1e-8) and h.q1 == pytest.approx(1.0, rel=1e-8)

    def always_failing(points, qhull_options=None):
        raise hull_module.QhullError("QH6271 precision error")

    monkeypatch.setattr(hull_module, "ConvexHull", always_failing)
    flat = WrenchHull(cube(3))
    assert flat.affine_rank == 2 and flat.volume == 0.0 and not flat.force_closure


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 40), st.integers(1, 4), st.integers(0, 2**32 - 1))
def test_distinct_rows_is_numpy_unique_by_rows(n, d, seed):
    from workbench.grasp.hull import distinct_rows

    rng = np.random.default_rng(seed)
    x = rng.integers(-2, 3, size=(n, d)) * 0.5
    x[rng.random(n) < 0.2] *= -0.0  # -0.0 and 0.0 are the same number
    first, inverse = distinct_rows(x)
    if n == 0:
        assert len(first) == 0 and len(inverse) == 0
        return
    _, index, reference = np.unique(x, axis=0, return_index=True, return_inverse=True)
    assert list(first) == list(index)
    assert list(inverse) == list(reference.ravel())
    np.testing.assert_array_equal(x[first][inverse], x)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 4), st.integers(0, 4), st.integers(1, 30), st.integers(0, 2**32 - 1))
def test_hull_vertices_are_the_wrench_hull_vertices_for_every_rank(d, rank, n, seed):
    from workbench.grasp.hull import hull_vertices

    rng = np.random.default_rng(seed)
    rank = min(rank, d)
    basis = np.linalg.qr(rng.normal(size=(d, d)))[0][:rank]
    x = rng.normal(size=(n, rank)) @ basis + rng.normal(size=d)
    x = np.vstack([x, x[: n // 3]])  # duplicates change nothing
    assert list(hull_vertices(x)) == list(WrenchHull(x).vertices)
