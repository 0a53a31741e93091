"""Hausdorff distances between trajectories: Eq. 1-3 of Lin & Sun (2015) and the variants."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.distance import cdist
from scipy.spatial.distance import directed_hausdorff as scipy_directed
from scipy.spatial.transform import Rotation

from workbench.recognition import (
    directed_hausdorff,
    hausdorff_distance,
    hausdorff_neighbors,
    mean_pairwise_distance,
    modified_hausdorff_distance,
    nearest_neighbors,
    pairwise_hausdorff,
    pool_trajectories,
)
from workbench.recognition.anchor_bounds import anchor_profiles, choose_anchors, profile_bounds
from workbench.recognition.early_break import BOUND_MARGIN, pair_squares, scan_ordered


def random_sets(rng, n, dim=3, low=1, high=60, walk=False):
    sets = []
    for _ in range(n):
        points = rng.normal(size=(int(rng.integers(low, high + 1)), dim))
        sets.append(np.cumsum(0.1 * points, axis=0) + rng.normal(size=dim) if walk else points)
    return sets


def scipy_matrix(xs, ys):
    return np.array(
        [[max(scipy_directed(a, b)[0], scipy_directed(b, a)[0]) for b in ys] for a in xs]
    )


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2**32 - 1), dim=st.integers(1, 5), walk=st.booleans())
def test_pairwise_equals_scipy_exactly(seed, dim, walk):
    rng = np.random.default_rng(seed)
    xs, ys = random_sets(rng, 6, dim, walk=walk), random_sets(rng, 5, dim, walk=walk)
    np.testing.assert_array_equal(pairwise_hausdorff(xs, ys), scipy_matrix(xs, ys))
    directed = np.array([[scipy_directed(a, b)[0] for b in ys] for a in xs])
    np.testing.assert_array_equal(pairwise_hausdorff(xs, ys, metric="directed_hausdorff"), directed)


def test_self_matrix_on_trajectories_matches_scipy_and_is_symmetric():
    rng = np.random.default_rng(3)
    xs = random_sets(rng, 40, 3, low=50, high=300, walk=True)
    matrix = pairwise_hausdorff(xs)
    np.testing.assert_array_equal(matrix, scipy_matrix(xs, xs))
    np.testing.assert_array_equal(matrix, matrix.T)
    assert np.all(np.diag(matrix) == 0)


def test_values_do_not_depend_on_threads_or_the_matrix_around_them():
    rng = np.random.default_rng(4)
    xs = random_sets(rng, 30, 3, low=20, high=200, walk=True)
    reference = pairwise_hausdorff(xs)
    np.testing.assert_array_equal(pairwise_hausdorff(xs, n_jobs=2), reference)
    np.testing.assert_array_equal(pairwise_hausdorff(xs, xs, n_jobs=2), reference)
    # more threads than cores, each writing both halves of its rows' pairs
    many = random_sets(rng, 90, 3, low=1, high=40, walk=True)
    np.testing.assert_array_equal(pairwise_hausdorff(many, n_jobs=6), scipy_matrix(many, many))
    # other pivots (the bounds every scan starts at) change nothing
    for chosen in (slice(0, 9), slice(3, 30, 2), slice(None, None, -1)):
        np.testing.assert_array_equal(pairwise_hausdorff(xs[chosen]), reference[chosen][:, chosen])


def test_point_order_is_irrelevant_and_rigid_motions_preserve_distances():
    rng = np.random.default_rng(5)
    xs = random_sets(rng, 8, 3, low=5, high=80, walk=True)
    reference = pairwise_hausdorff(xs)
    shuffled = [x[rng.permutation(len(x))] for x in xs]
    np.testing.assert_array_equal(pairwise_hausdorff(shuffled), reference)
    rotation = Rotation.random(random_state=7)
    moved = [rotation.apply(x) + [1.0, -2.0, 0.5] for x in xs]
    np.testing.assert_allclose(pairwise_hausdorff(moved), reference, atol=1e-12)
    np.testing.assert_allclose(
        pairwise_hausdorff([3.0 * x for x in xs]), 3.0 * reference, rtol=1e-12
    )


def test_time_and_speed_invariance():
    """The same path sampled slowly (repeated samples) is at distance zero from itself."""
    t = np.linspace(0, 1, 50)
    path = np.column_stack([t, t**2, np.sin(t)])
    slow = np.repeat(path, 3, axis=0)
    assert hausdorff_distance(path, slow) == 0.0
    assert modified_hausdorff_distance(path, slow) == 0.0


def test_paper_case_1_part_of_a_trajectory():
    """Case 1 of Fig. 3: Y is a part of X, so D_H is the distance between their end poses."""
    t = np.linspace(0.0, 1.0, 101)[:, None]
    x = t * [1.0, 2.0, 2.0]  # straight closing motion, length 3
    y = x[:61]
    assert directed_hausdorff(y, x) == 0.0
    assert hausdorff_distance(x, y) == pytest.approx(np.linalg.norm(x[-1] - y[-1]), rel=1e-12)


def test_single_points_give_euclidean_distance():
    a, b = np.array([[0.0, 0.0]]), np.array([[3.0, 4.0]])
    for func in (
        directed_hausdorff,
        hausdorff_distance,
        modified_hausdorff_distance,
        mean_pairwise_distance,
    ):
        assert func(a, b) == pytest.approx(5.0)


def test_modified_and_mean_pairwise_against_brute_force():
    rng = np.random.default_rng(8)
    xs, ys = random_sets(rng, 4, 2), random_sets(rng, 3, 2)
    for a_index, a in enumerate(xs):
        for b_index, b in enumerate(ys):
            pair = cdist(a, b)
            modified = max(pair.min(axis=1).mean(), pair.min(axis=0).mean())
            assert pairwise_hausdorff(xs, ys, metric="modified_hausdorff")[
                a_index, b_index
            ] == pytest.approx(modified)
            assert pairwise_hausdorff(xs, ys, metric="mean_pairwise")[
                a_index, b_index
            ] == pytest.approx(pair.mean())
    modified = pairwise_hausdorff(xs, metric="modified_hausdorff")
    np.testing.assert_allclose(modified, modified.T)


@settings(deadline=None, max_examples=15)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(1, 12))
def test_hausdorff_neighbors_equal_sorting_the_full_matrix(seed, k):
    rng = np.random.default_rng(seed)
    xs, ys = random_sets(rng, 4, 3, walk=True), random_sets(rng, 10, 3, walk=True)
    ys.append(ys[0].copy())  # an exact tie, broken by index
    full = pairwise_hausdorff(xs, ys)
    distances, indices = hausdorff_neighbors(xs, ys, k)
    expected = nearest_neighbors(full, k)
    np.testing.assert_array_equal(indices, expected)
    np.testing.assert_array_equal(distances, np.take_along_axis(full, expected, axis=1))


@pytest.mark.parametrize(
    ("xs", "ys", "message"),
    [
        ([np.zeros((0, 3))], [np.zeros((2, 3))], "no samples"),
        ([np.zeros((2, 3))], [np.zeros((2, 2))], "2 features"),
        ([np.zeros((2, 3)), np.zeros((2, 2))], None, "differ"),
        ([np.array([[0.0, np.nan]])], None, "NaN"),
        ([], None, "no trajectories"),
        ("abc", None, "sequence"),
    ],
)
def test_bad_input_is_a_clear_value_error(xs, ys, message):
    with pytest.raises(ValueError, match=message):
        pairwise_hausdorff(xs, ys)


def test_bad_arguments():
    sets = [np.zeros((2, 2))]
    with pytest.raises(ValueError, match="metric"):
        pairwise_hausdorff(sets, metric="frechet")
    with pytest.raises(ValueError, match="k must"):
        hausdorff_neighbors(sets, sets, 0)


def test_identical_points_and_constant_sets():
    same = [np.ones((5, 3)), np.ones((1, 3)), np.ones((7, 3)) * 2]
    matrix = pairwise_hausdorff(same)
    expected = np.sqrt(3.0) * np.array([[0, 0, 1], [0, 0, 1], [1, 1, 0]])
    np.testing.assert_allclose(matrix, expected)


def awkward_sets(rng, n, dim):
    """Sets that strain the expanded squared distance: duplicates, single points, identical and
    repeated sets, sets far from the others and sets on very different scales."""
    sets = random_sets(rng, n, dim, low=1, high=40, walk=bool(rng.integers(2)))
    sets.append(sets[0].copy())  # identical to another set
    sets.append(np.repeat(sets[1], 3, axis=0))  # every point three times
    sets.append(sets[2][:1].copy())  # one point of another set
    sets.append(rng.normal(size=(1, dim)))  # one point
    sets.append(1e4 + 1e-3 * rng.normal(size=(int(rng.integers(2, 30)), dim)))  # far, small
    sets.append(1e4 + 1e-3 * rng.normal(size=(int(rng.integers(2, 30)), dim)))
    sets.append(1e-6 * rng.normal(size=(int(rng.integers(2, 30)), dim)))  # tiny
    order = rng.permutation(len(sets))
    return [sets[i] for i in order]


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1), dim=st.integers(1, 14))
def test_awkward_sets_equal_scipy(seed, dim):
    """Exact (the very numbers of scipy) on duplicates, single points and sets far apart in scale,
    where bounds through pivot sets are tight or far from the values."""
    rng = np.random.default_rng(seed)
    xs, ys = awkward_sets(rng, 4, dim), awkward_sets(rng, 3, dim)
    for a, b in ((xs, None), (xs, ys)):
        expected = scipy_matrix(a, a if b is None else b)
        found = pairwise_hausdorff(a, b)
        np.testing.assert_array_equal(found, expected)
        directed = np.array([[scipy_directed(p, q)[0] for q in (a if b is None else b)] for p in a])
        np.testing.assert_array_equal(
            pairwise_hausdorff(a, b, metric="directed_hausdorff"),
            directed,
        )


@settings(deadline=None, max_examples=15)
@given(
    seed=st.integers(0, 2**32 - 1),
    k=st.integers(1, 20),
    n_anchors=st.sampled_from([1, 3, 32]),
)
def test_hausdorff_neighbors_on_awkward_and_clustered_sets(seed, k, n_anchors):
    rng = np.random.default_rng(seed)
    centres = rng.normal(size=(3, 4))
    clustered = [
        centres[int(rng.integers(3))] + 0.05 * rng.normal(size=(int(rng.integers(5, 40)), 4))
        for _ in range(12)
    ]
    xs = awkward_sets(rng, 3, 4) + clustered[:4]
    ys = awkward_sets(rng, 5, 4) + clustered[4:]
    full = pairwise_hausdorff(xs, ys)
    distances, indices = hausdorff_neighbors(xs, ys, k, n_anchors=n_anchors, n_jobs=2)
    expected = nearest_neighbors(full, k)
    np.testing.assert_array_equal(indices, expected)
    np.testing.assert_array_equal(distances, np.take_along_axis(full, expected, axis=1))


@settings(deadline=None, max_examples=20)
@given(seed=st.integers(0, 2**32 - 1), dim=st.integers(1, 6), n_anchors=st.integers(1, 12))
def test_anchor_profiles_bound_the_hausdorff_distance_from_below(seed, dim, n_anchors):
    rng = np.random.default_rng(seed)
    xs, ys = awkward_sets(rng, 4, dim), random_sets(rng, 6, dim, walk=True)
    anchors = choose_anchors(np.concatenate(ys), n_anchors)
    bounds = profile_bounds(
        anchor_profiles(pool_trajectories(xs), anchors),
        anchor_profiles(pool_trajectories(ys), anchors),
        dim,
    )
    full = pairwise_hausdorff(xs, ys)
    assert np.all(bounds <= full)
    # the profiles are the extremes of each set's distances to each anchor
    for trajectory, profile in zip(ys, anchor_profiles(pool_trajectories(ys), anchors)):
        distances = cdist(trajectory, anchors)
        expected = np.concatenate([distances.min(axis=0), distances.max(axis=0)])
        np.testing.assert_allclose(profile, expected, rtol=4 * np.finfo(float).eps, atol=1e-300)
    # one anchor on a single-point set: the bound is the distance itself
    point = rng.normal(size=(1, dim))
    single = profile_bounds(
        anchor_profiles(pool_trajectories([point]), point),
        anchor_profiles(pool_trajectories(ys), point),
        dim,
    )
    np.testing.assert_allclose(single, pairwise_hausdorff([point], ys), rtol=1e-12)


@settings(deadline=None, max_examples=20)
@given(seed=st.integers(0, 2**32 - 1), dim=st.integers(1, 6), spatial=st.booleans())
def test_pair_squares_from_floors_and_below_ceilings_are_exact(seed, dim, spatial):
    rng = np.random.default_rng(seed)
    xs, ys = awkward_sets(rng, 5, dim), random_sets(rng, 9, dim, walk=True)
    scan_x = scan_ordered(pool_trajectories(xs), spatial=spatial)
    scan_y = scan_ordered(pool_trajectories(ys), spatial=spatial)
    # the scan order keeps every set's points, reordered (or in their own order)
    for points, start, length in zip(xs, scan_x.starts, scan_x.lengths):
        stored = scan_x.points[start : start + length]
        if spatial:
            stored, points = np.sort(stored, axis=0), np.sort(points, axis=0)
        np.testing.assert_array_equal(stored, points)
    rows = rng.integers(len(xs), size=60)
    cols = rng.integers(len(ys), size=60)
    expected = pairwise_hausdorff(xs, ys)[rows, cols]
    squares = pair_squares(scan_x, scan_y, rows, cols)
    np.testing.assert_array_equal(np.sqrt(squares), expected)
    directed = np.array([scipy_directed(xs[r], ys[c])[0] for r, c in zip(rows, cols)])
    np.testing.assert_array_equal(
        np.sqrt(pair_squares(scan_x, scan_y, rows, cols, symmetric=False, n_jobs=2)), directed
    )
    # a floor at or below the value changes nothing, one at the value itself included
    for floors in (squares * rng.uniform(0, 1, 60), squares * (1 - BOUND_MARGIN), squares):
        found = pair_squares(scan_x, scan_y, rows, cols, floors=floors)
        np.testing.assert_array_equal(found, squares)
    # below its ceiling a pair is exact; above it, any value in (ceiling, value]
    ceilings = squares * rng.choice([0.5, 1.0, 2.0], 60)
    found = pair_squares(scan_x, scan_y, rows, cols, ceilings=ceilings)
    below = squares <= ceilings
    np.testing.assert_array_equal(found[below], squares[below])
    assert np.all(found[~below] > ceilings[~below])
    assert np.all(found[~below] <= squares[~below])
    assert (~below).any()


def test_neighbors_of_more_than_the_references_and_bad_anchors():
    rng = np.random.default_rng(12)
    xs, ys = random_sets(rng, 3, 2, walk=True), random_sets(rng, 4, 2, walk=True)
    distances, indices = hausdorff_neighbors(xs, ys, 10)
    full = pairwise_hausdorff(xs, ys)
    np.testing.assert_array_equal(indices, nearest_neighbors(full, 4))
    np.testing.assert_array_equal(distances, np.sort(full, axis=1))
    with pytest.raises(ValueError, match="n_anchors"):
        hausdorff_neighbors(xs, ys, 2, n_anchors=0)
