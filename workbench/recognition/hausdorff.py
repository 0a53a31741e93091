"""Distances between trajectories taken as point sets: Hausdorff (Eq. 1-3 of Lin & Sun 2015) and variants.

Time is ignored: a trajectory is the set of its samples, so two demonstrations of one grasp at different
speeds are at distance zero when they pass through the same postures.

:func:`pairwise_hausdorff` computes a whole distance matrix exactly. For each target set it builds one
k-d tree (scipy's ``cKDTree``) and queries it with all source sets at once, pruned by a cover of every
source set: nested blocks of 4, 16, 64, ... consecutive samples, each with a landmark (its middle
sample) and a radius bounding the distance from the landmark to the block's samples. By the triangle
inequality a block cannot hold a point farther than ``d(landmark, target) + radius`` from the target,
and every landmark distance is a lower bound of the directed distance, so the descent only opens the
few blocks that can still raise the maximum. For the symmetric distance the directed distance already
known in the other direction raises the bound further. Blocks of consecutive samples are small balls
because trajectories are continuous; for point sets in no particular order the values stay exact and
only the pruning weakens. The values are the nearest-neighbour distances returned by the tree, equal to
those of ``scipy.spatial.distance.directed_hausdorff``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from joblib import Parallel, delayed, effective_n_jobs
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from .trajectories import PooledTrajectories, _ragged_rows, check_trajectories, pool_trajectories

__all__ = [
    "METRICS",
    "directed_hausdorff",
    "hausdorff_distance",
    "hausdorff_neighbors",
    "mean_pairwise_distance",
    "modified_hausdorff_distance",
    "pairwise_hausdorff",
]

Metric = Literal["hausdorff", "directed_hausdorff", "modified_hausdorff", "mean_pairwise"]
METRICS: tuple[str, ...] = (
    "hausdorff",
    "directed_hausdorff",
    "modified_hausdorff",
    "mean_pairwise",
)

# relative slack on the block bounds, far above the rounding error of the distances that form them
_BOUND_SLACK = 1e-12
# points per leaf of the target k-d trees (queries of small trees are fastest around this size)
_LEAF_SIZE = 32
# blocks of the source cover split into this many blocks one level down
_BRANCHING = 4
# samples per block whose middle samples bound the Hausdorff distance from below in hausdorff_neighbors
_BOUND_BLOCK = 16
# largest number of float64 values held by one temporary array of the mean pairwise distance
_BLOCK_VALUES = 1 << 21


@dataclass(frozen=True)
class _Level:
    """One level of the cover hierarchy: blocks of consecutive samples of every set."""

    # (n_nodes, D) the middle sample of each block: its distance to a target is exact
    landmarks: np.ndarray
    radius: np.ndarray  # (n_nodes,) largest distance from the landmark to a sample of the block
    owner: np.ndarray  # (n_nodes,) set of each block
    # (n_nodes,) first child block in the next level (first sample for the last level)
    child_start: np.ndarray
    child_count: np.ndarray  # (n_nodes,)


@dataclass(frozen=True)
class _Cover:
    """Every point set of a pool covered by nested blocks of consecutive samples."""

    n_sets: int
    levels: list[_Level]
    points: np.ndarray  # (N, D) the pool's points
    owner: np.ndarray  # (N,) set of each point


def _block_sizes(t_max: int, branching: int) -> list[int]:
    """Samples per block at each level, coarsest first: powers of ``branching`` up to ``t_max / 2``."""
    sizes = [branching]
    while sizes[-1] * branching <= t_max // 2:
        sizes.append(sizes[-1] * branching)
    return sizes[::-1]


def _blocks(pool: PooledTrajectories, size: int) -> tuple[np.ndarray, ...]:
    """Blocks of ``size`` consecutive samples of every set: owner, first sample, length, rank in the
    set (per block) and index of each set's first block (per set)."""
    n_blocks = -(-pool.lengths // size)
    first_block = np.concatenate([[0], np.cumsum(n_blocks)[:-1]])
    owner = np.repeat(np.arange(pool.n_sets), n_blocks)
    index_in_set = np.arange(len(owner)) - first_block[owner]
    start = pool.starts[owner] + index_in_set * size
    length = np.minimum(size, pool.starts[owner] + pool.lengths[owner] - start)
    return owner, start, length, index_in_set, first_block


def _cover(pool: PooledTrajectories, branching: int) -> _Cover:
    """Cover each set of ``pool`` by nested blocks of ``branching**l`` consecutive samples.

    Consecutive samples of a trajectory are close, so the blocks are small balls; the bounds hold for
    any order of the points, which only changes how much they prune. The radii of the finest blocks
    are measured on their samples; a coarser block's radius is bounded through its children,
    ``max(‖l - l_child‖ + r_child)``, which needs no pass over the samples.
    """
    sizes = _block_sizes(int(pool.lengths.max()), branching)
    structure = [_blocks(pool, size) for size in sizes]
    owner, start, length, _, _ = structure[-1]
    landmark = pool.points[start + length // 2]
    offset = pool.points - np.repeat(landmark, length, axis=0)
    radius = np.sqrt(np.maximum.reduceat(np.einsum("ij,ij->i", offset, offset), start))
    levels = [_Level(landmark, radius, owner, start, length)]
    for depth in range(len(sizes) - 2, -1, -1):
        owner, start, length, index_in_set, first_block = structure[depth]
        child = levels[0]
        ratio = sizes[depth] // sizes[depth + 1]
        child_first = structure[depth + 1][4]
        child_start = child_first[owner] + index_in_set * ratio
        child_count = -(-length // sizes[depth + 1])
        landmark = pool.points[start + length // 2]
        reach = (
            np.linalg.norm(child.landmarks - np.repeat(landmark, child_count, axis=0), axis=1)
            + child.radius
        )
        radius = np.maximum.reduceat(reach, child_start)
        levels.insert(0, _Level(landmark, radius, owner, child_start, child_count))
    return _Cover(pool.n_sets, levels, pool.points, pool.owner)


def _directed_to(
    tree: cKDTree, cover: _Cover, floor: np.ndarray, top: np.ndarray | None = None
) -> np.ndarray:
    """Directed Hausdorff distance from every covered set to the tree's set.

    The cover is descended level by level: a node is opened only if its landmark distance plus its
    radius exceeds the best bound known for its set. The result is exact wherever it exceeds ``floor``;
    elsewhere the true value is at most ``floor``. ``top`` may hold the distances of the coarsest
    landmarks to the tree's set, if already queried.
    """
    first = cover.levels[0]
    distance = tree.query(first.landmarks)[0] if top is None else top
    value = np.full(len(floor), -np.inf)
    np.maximum.at(value, first.owner, distance)
    nodes = np.arange(len(first.radius))
    for depth, level in enumerate(cover.levels):
        bound = np.maximum(value, floor)
        upper = (distance + level.radius[nodes]) * (1.0 + _BOUND_SLACK)
        nodes = nodes[upper > bound[level.owner[nodes]]]
        below = _ragged_rows(level.child_start[nodes], level.child_count[nodes])
        if depth + 1 < len(cover.levels):
            child = cover.levels[depth + 1]
            distance = tree.query(child.landmarks[below])[0] if below.size else np.empty(0)
            np.maximum.at(value, child.owner[below], distance)
            nodes = below
        elif below.size:
            np.maximum.at(value, cover.owner[below], tree.query(cover.points[below])[0])
    return value


def _trees(sets: list[np.ndarray]) -> list[cKDTree]:
    return [cKDTree(points, leafsize=_LEAF_SIZE) for points in sets]


def _top_distances(sources: _Cover, trees: list[cKDTree]) -> tuple[np.ndarray, np.ndarray]:
    """Distances of the coarsest landmarks of the sources to every tree's set, shape (n_landmarks, n_trees),
    and the lower bounds of the directed distances they give: the farthest landmark of each source set."""
    top = sources.levels[0]
    distances = np.column_stack([tree.query(top.landmarks)[0] for tree in trees])
    bounds = np.full((sources.n_sets, len(trees)), -np.inf)
    np.maximum.at(bounds, top.owner, distances)
    return distances, bounds


def _directed_matrix(
    sources: _Cover,
    trees: list[cKDTree],
    floor: np.ndarray | None,
    out: np.ndarray,
    n_jobs: int | None,
    top: np.ndarray | None = None,
) -> np.ndarray:
    """Fill ``out[a, b]`` with the directed distance from source ``a`` to tree ``b`` (exact above ``floor``).

    ``floor`` may be a view of ``out`` itself: each column of it is read once, before the matching
    column of ``out`` is written. Every value it can hold (a lower bound of the other direction, or a
    finished entry) stays below the final symmetric distance, so the threads sharing the targets change
    only how much is pruned, never the result. ``top`` holds the coarsest landmark distances from
    :func:`_top_distances`, if already queried.
    """

    def fill(columns: range) -> None:
        for b in columns:
            column_floor = (
                np.full(sources.n_sets, -np.inf) if floor is None else np.array(floor[:, b])
            )
            out[:, b] = _directed_to(
                trees[b], sources, column_floor, None if top is None else top[:, b]
            )

    n_workers = max(1, min(effective_n_jobs(n_jobs), len(trees)))
    Parallel(n_jobs=n_workers, prefer="threads")(
        delayed(fill)(range(worker, len(trees), n_workers)) for worker in range(n_workers)
    )
    return out


def _mean_to_targets(
    pool: PooledTrajectories, targets: list[np.ndarray], *, nearest: bool
) -> np.ndarray:
    """Mean over each source set's points of the nearest (or the mean) distance to each target set."""
    out = np.empty((pool.n_sets, len(targets)))
    for b, target in enumerate(targets):
        if nearest:
            per_point = cKDTree(target).query(pool.points)[0]
        else:
            rows = max(1, _BLOCK_VALUES // len(target))
            per_point = np.concatenate(
                [
                    cdist(pool.points[i : i + rows], target).mean(axis=1)
                    for i in range(0, len(pool.points), rows)
                ]
            )
        out[:, b] = np.bincount(pool.owner, weights=per_point, minlength=pool.n_sets) / pool.lengths
    return out


def pairwise_hausdorff(
    X,
    Y=None,
    *,
    metric: Metric = "hausdorff",
    branching: int = _BRANCHING,
    n_jobs: int | None = None,
) -> np.ndarray:
    """Distances between every trajectory of ``X`` and every trajectory of ``Y``, as point sets.

    Parameters
    ----------
    X : sequence of array-like of shape (T_i, D)
        Trajectories (any lengths, one ``D``); see :func:`~workbench.recognition.check_trajectories`.
    Y : sequence of array-like of shape (T_j, D), optional
        Second collection; ``X`` against itself when omitted (the diagonal is then zero).
    metric : {"hausdorff", "directed_hausdorff", "modified_hausdorff", "mean_pairwise"}
        ``"hausdorff"``: symmetric Hausdorff distance :math:`D_H(X, Y) = \\max(d_h(X, Y), d_h(Y, X))`
        (Eq. 3 of [1]_). ``"directed_hausdorff"``: :math:`d_h(X, Y) = \\max_{x} \\min_{y} \\|x - y\\|`
        (Eq. 1). ``"modified_hausdorff"``: the larger of the two mean nearest-neighbour distances,
        the modified Hausdorff distance of [2]_. ``"mean_pairwise"``: the mean distance over all pairs of
        points, the alternative mentioned in Section 3 of [1]_. The last two look at every point and
        cost :math:`O(N_X \\log T_Y)` and :math:`O(N_X T_Y)` per target, the Hausdorff ones far less.
    branching : int, default 4
        Branching factor of the block hierarchy that prunes the exact Hausdorff computation; it
        changes the speed, never the values.
    n_jobs : int, optional
        Threads sharing the target sets of the Hausdorff metrics (joblib convention: ``None`` is one,
        ``-1`` all cores). The values do not depend on it.

    Returns
    -------
    ndarray of shape (len(X), len(Y))

    References
    ----------
    .. [1] Y. Lin and Y. Sun, "Robot grasp planning based on demonstrated grasp strategies",
       Int. J. Robotics Research, 2015, Section 3, Eqs. (1)-(3).
    .. [2] M.-P. Dubuisson and A. K. Jain, "A modified Hausdorff distance for object matching",
       Proc. 12th ICPR, 1994.
    """
    if metric not in METRICS:
        raise ValueError(f"metric must be one of {METRICS}; got {metric!r}")
    if not isinstance(branching, (int, np.integer)) or branching < 2:
        raise ValueError(f"branching must be an integer of at least 2; got {branching!r}")
    xs = check_trajectories(X, name="X")
    ys = None if Y is None else check_trajectories(Y, name="Y", n_features=xs[0].shape[1])
    return _pairwise(xs, ys, metric, branching, n_jobs)


def _pairwise(
    xs: list[np.ndarray],
    ys: list[np.ndarray] | None,
    metric: str,
    branching: int,
    n_jobs: int | None,
) -> np.ndarray:
    """:func:`pairwise_hausdorff` on validated trajectories (``ys=None``: ``xs`` against itself)."""
    same = ys is None
    ys = xs if same else ys
    pool_x = pool_trajectories(xs)
    pool_y = pool_x if same else pool_trajectories(ys)
    if metric == "mean_pairwise":
        return _mean_to_targets(pool_x, ys, nearest=False)
    if metric == "modified_hausdorff":
        forward = _mean_to_targets(pool_x, ys, nearest=True)
        backward = forward if same else _mean_to_targets(pool_y, xs, nearest=True)
        return np.maximum(forward, backward.T)
    cover_x = _cover(pool_x, branching)
    trees_y = _trees(ys)
    if metric == "directed_hausdorff":
        return _directed_matrix(cover_x, trees_y, None, np.empty((len(xs), len(ys))), n_jobs)
    # every pair is gated from the start by a cheap bound of its other direction, then by its exact value
    if same:
        top, forward = _top_distances(cover_x, trees_y)
        _directed_matrix(cover_x, trees_y, forward.T, forward, n_jobs, top)
        return np.maximum(forward, forward.T)
    cover_y, trees_x = _cover(pool_y, branching), _trees(xs)
    top, bounds = _top_distances(cover_y, trees_x)
    forward = _directed_matrix(cover_x, trees_y, bounds.T, np.empty((len(xs), len(ys))), n_jobs)
    backward = _directed_matrix(
        cover_y, trees_x, forward.T, np.empty((len(ys), len(xs))), n_jobs, top
    )
    return np.maximum(forward, backward.T)


def hausdorff_neighbors(
    X, Y, k: int = 5, *, n_jobs: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` trajectories of ``Y`` nearest to each trajectory of ``X`` under the Hausdorff distance.

    Exactly what sorting the full matrix ``pairwise_hausdorff(X, Y)`` would give (equal distances
    ordered by index in ``Y``), computed without most of it: the distance from any sample of
    :math:`Y_j` to :math:`X_i` is a lower bound of :math:`D_H(X_i, Y_j)` (Eqs. 2-3), and the largest
    over a few landmark samples of every trajectory of ``Y`` costs one k-d tree per trajectory of
    ``X``. The symmetric distance is then computed in the order of the bounds, ``k`` trajectories at a
    time, until every remaining bound exceeds the ``k``-th smallest distance found; the k-d trees of
    the trajectories of ``Y`` are built once and shared by all queries.

    Parameters
    ----------
    X : sequence of array-like of shape (T_i, D)
        Query trajectories.
    Y : sequence of array-like of shape (T_j, D)
        Reference trajectories.
    k : int, default 5
        Clipped to ``len(Y)``.
    n_jobs : int, optional
        Threads sharing the query trajectories (joblib convention); the result does not depend on it.

    Returns
    -------
    distances, indices : ndarray of shape (len(X), min(k, len(Y)))
        Nearest first.

    References
    ----------
    Y. Lin and Y. Sun, IJRR 2015, Section 3, Eqs. (1)-(3) and the kNN rule.
    """
    if not isinstance(k, (int, np.integer)) or isinstance(k, bool) or k < 1:
        raise ValueError(f"k must be a positive integer; got {k!r}")
    xs = check_trajectories(X, name="X")
    ys = check_trajectories(Y, name="Y", n_features=xs[0].shape[1])
    k = min(int(k), len(ys))
    pool = pool_trajectories(ys)
    owner, start, length, _, _ = _blocks(pool, _BOUND_BLOCK)
    landmarks = pool.points[start + length // 2]
    reference_trees: dict[int, cKDTree] = {}

    def tree_of(j: int) -> cKDTree:
        if j not in reference_trees:  # threads may both build one: the trees are equal
            reference_trees[j] = cKDTree(ys[j], leafsize=_LEAF_SIZE)
        return reference_trees[j]

    def exact(query: np.ndarray, query_tree: cKDTree, candidates: np.ndarray) -> np.ndarray:
        lengths = pool.lengths[candidates]
        samples = pool.points[_ragged_rows(pool.starts[candidates], lengths)]
        offsets = np.cumsum(lengths) - lengths
        backward = np.maximum.reduceat(query_tree.query(samples)[0], offsets)
        forward = np.array([tree_of(j).query(query)[0].max() for j in candidates])
        return np.maximum(forward, backward)

    def nearest(query: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        query_tree = cKDTree(query, leafsize=_LEAF_SIZE)
        lower = np.full(len(ys), -np.inf)
        np.maximum.at(lower, owner, query_tree.query(landmarks)[0])
        order = np.argsort(lower, kind="stable")
        candidates, distance = order[:0], np.empty(0)
        # exact distances in batches of k, in the order of the bounds, until no bound is below the k-th
        for first in range(0, len(order), k):
            batch = order[first : first + k]
            if len(distance) >= k:
                batch = batch[lower[batch] <= np.partition(distance, k - 1)[k - 1]]
                if not batch.size:
                    break
            candidates = np.concatenate([candidates, batch])
            distance = np.concatenate([distance, exact(query, query_tree, batch)])
        chosen = np.lexsort((candidates, distance))[:k]
        return distance[chosen], candidates[chosen]

    n_workers = max(1, min(effective_n_jobs(n_jobs), len(xs)))
    found = Parallel(n_jobs=n_workers, prefer="threads")(delayed(nearest)(query) for query in xs)
    return np.stack([d for d, _ in found]), np.stack([i for _, i in found])


def _single_pair(X, Y, metric: Metric) -> float:
    return float(pairwise_hausdorff([np.asarray(X)], [np.asarray(Y)], metric=metric)[0, 0])


def directed_hausdorff(X, Y) -> float:
    """Directed Hausdorff distance :math:`d_h(X, Y) = \\max_{x \\in X} \\min_{y \\in Y} \\|x - y\\|`.

    Parameters
    ----------
    X, Y : array-like of shape (T_x, D) and (T_y, D)

    Returns
    -------
    float

    References
    ----------
    Lin & Sun 2015 (IJRR), Eq. (1).
    """
    return _single_pair(X, Y, "directed_hausdorff")


def hausdorff_distance(X, Y) -> float:
    """Symmetric Hausdorff distance :math:`D_H(X, Y) = \\max(d_h(X, Y), d_h(Y, X))`.

    Parameters
    ----------
    X, Y : array-like of shape (T_x, D) and (T_y, D)

    Returns
    -------
    float

    References
    ----------
    Lin & Sun 2015 (IJRR), Eqs. (1)-(3).
    """
    return _single_pair(X, Y, "hausdorff")


def modified_hausdorff_distance(X, Y) -> float:
    """Modified Hausdorff distance: the larger of the two mean nearest-neighbour distances.

    Parameters
    ----------
    X, Y : array-like of shape (T_x, D) and (T_y, D)

    Returns
    -------
    float

    References
    ----------
    Dubuisson & Jain 1994 (the modified Hausdorff distance); an option named in Lin & Sun 2015, Section 3.
    """
    return _single_pair(X, Y, "modified_hausdorff")


def mean_pairwise_distance(X, Y) -> float:
    """Mean Euclidean distance over all pairs of a point of ``X`` and a point of ``Y``.

    Parameters
    ----------
    X, Y : array-like of shape (T_x, D) and (T_y, D)

    Returns
    -------
    float

    References
    ----------
    Lin & Sun 2015 (IJRR), Section 3 ("mean pairwise distance").
    """
    return _single_pair(X, Y, "mean_pairwise")
