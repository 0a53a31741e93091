"""Distances between trajectories taken as point sets: Hausdorff (Eq. 1-3 of Lin & Sun 2015) and variants.

Time is ignored: a trajectory is the set of its samples, so two demonstrations of one grasp at different
speeds are at distance zero when they pass through the same postures.

:func:`pairwise_hausdorff` computes a whole distance matrix exactly, by early-break scans that
start from lower bounds given by a few pivot trajectories (:mod:`~workbench.recognition.early_break`);
the values are those of ``scipy.spatial.distance.directed_hausdorff``. :func:`hausdorff_neighbors`
finds the nearest trajectories without most of the matrix, from bounds given by a few landmark
samples of every trajectory.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from joblib import Parallel, delayed, effective_n_jobs
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

from .anchor_bounds import anchor_profiles, choose_anchors, pair_profile_bounds, profile_bounds
from .early_break import BOUND_MARGIN, all_pair_squares, pair_squares, scan_ordered
from .trajectories import PooledTrajectories, check_trajectories, pool_trajectories

__all__ = [
    "METRICS",
    "directed_hausdorff",
    "hausdorff_distance",
    "hausdorff_neighbors",
    "mean_pairwise_distance",
    "modified_hausdorff_distance",
    "pairwise_hausdorff",
    "pooled_hausdorff_neighbors",
]

Metric = Literal["hausdorff", "directed_hausdorff", "modified_hausdorff", "mean_pairwise"]
METRICS: tuple[str, ...] = (
    "hausdorff",
    "directed_hausdorff",
    "modified_hausdorff",
    "mean_pairwise",
)

# anchor points whose distances bound the Hausdorff distances of hausdorff_neighbors from below
_ANCHORS = 32
# anchors whose profiles screen all pairs before the other anchors' profiles bound the survivors
_SCREEN_ANCHORS = 4
# queries whose bounds are held at once (one row of float64 per reference each)
_QUERY_CHUNK = 512
# largest number of float64 values held by one temporary array of the mean pairwise distance
_BLOCK_VALUES = 1 << 21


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
        cost :math:`O(N_X \\log T_Y)` and :math:`O(N_X T_Y)` per target.
    n_jobs : int, optional
        Threads sharing the pairs of the Hausdorff metrics (joblib convention: ``None`` is one,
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
    xs = check_trajectories(X, name="X")
    ys = None if Y is None else check_trajectories(Y, name="Y", n_features=xs[0].shape[1])
    return _pairwise(xs, ys, metric, n_jobs)


def _pairwise(
    xs: list[np.ndarray], ys: list[np.ndarray] | None, metric: str, n_jobs: int | None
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
    scan_x = scan_ordered(pool_x)
    scan_y = scan_x if same else scan_ordered(pool_y)
    if metric == "hausdorff":
        return np.sqrt(all_pair_squares(scan_x, None if same else scan_y, n_jobs=n_jobs))
    rows, cols = (index.ravel() for index in np.indices((pool_x.n_sets, pool_y.n_sets)))
    squares = pair_squares(scan_x, scan_y, rows, cols, symmetric=False, n_jobs=n_jobs)
    return np.sqrt(squares.reshape(pool_x.n_sets, pool_y.n_sets))


def hausdorff_neighbors(
    X, Y, k: int = 5, *, n_anchors: int = _ANCHORS, n_jobs: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` trajectories of ``Y`` nearest to each trajectory of ``X`` under the Hausdorff distance.

    Exactly what sorting the full matrix ``pairwise_hausdorff(X, Y)`` would give (equal distances
    ordered by index in ``Y``), computed without most of it. Every trajectory is profiled by its
    nearest and farthest distances to a few anchor points spread over ``Y``; the largest difference
    of two profiles is a lower bound of their Hausdorff distance
    (:mod:`~workbench.recognition.anchor_bounds`). The profiles of the first few anchors screen
    every pair; each query's ``k`` most promising references by that bound are measured exactly;
    their ``k``-th distance bounds the answer from above, and only the references whose bounds from
    the screening anchors and then from all anchors do not exceed it are measured too. Every scan
    starts at its pair's bound, and the scans of the latter stop once they exceed the ``k``-th
    distance (:func:`~workbench.recognition.early_break.pair_squares`).

    Parameters
    ----------
    X : sequence of array-like of shape (T_i, D)
        Query trajectories.
    Y : sequence of array-like of shape (T_j, D)
        Reference trajectories.
    k : int, default 5
        Clipped to ``len(Y)``.
    n_anchors : int, default 32
        Anchor points of the profiles; it changes the speed, never the result.
    n_jobs : int, optional
        Threads sharing chunks of queries (joblib convention); the result does not depend on it.

    Returns
    -------
    distances, indices : ndarray of shape (len(X), min(k, len(Y)))
        Nearest first.

    References
    ----------
    Y. Lin and Y. Sun, IJRR 2015, Section 3, Eqs. (1)-(3) and the kNN rule; M. L. Micó, J. Oncina and
    E. Vidal, Pattern Recognition Letters 15(1), 1994 (eliminating candidates by lower bounds).
    """
    xs = check_trajectories(X, name="X")
    ys = check_trajectories(Y, name="Y", n_features=xs[0].shape[1])
    return pooled_hausdorff_neighbors(
        pool_trajectories(xs), pool_trajectories(ys), k, n_anchors=n_anchors, n_jobs=n_jobs
    )


def pooled_hausdorff_neighbors(
    pool_x: PooledTrajectories,
    pool_y: PooledTrajectories,
    k: int,
    *,
    n_anchors: int = _ANCHORS,
    n_jobs: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`hausdorff_neighbors` of pooled trajectories (validated ones, see
    :func:`~workbench.recognition.check_trajectories`), for a caller that keeps its references pooled."""
    if not isinstance(k, (int, np.integer)) or isinstance(k, bool) or k < 1:
        raise ValueError(f"k must be a positive integer; got {k!r}")
    if not isinstance(n_anchors, (int, np.integer)) or n_anchors < 1:
        raise ValueError(f"n_anchors must be a positive integer; got {n_anchors!r}")
    k = min(int(k), pool_y.n_sets)
    anchors = choose_anchors(pool_y.points, int(n_anchors))
    profile_x = anchor_profiles(pool_x, anchors)
    profile_y = anchor_profiles(pool_y, anchors)
    # the samples in their own (time) order: each query is measured against few references, and a
    # k-d order of every reference cost more than it saved on trajectories (sets stored in random
    # order are scanned more slowly, with the same results)
    scan_x, scan_y = scan_ordered(pool_x, spatial=False), scan_ordered(pool_y, spatial=False)
    n_features = pool_x.points.shape[1]
    n_references = pool_y.n_sets

    # the profiles of the first anchors (the most spread out) screen all pairs, all profiles the rest
    screen = np.arange(min(_SCREEN_ANCHORS, len(anchors)))
    screen = np.concatenate([screen, len(anchors) + screen])

    def search(queries: slice) -> tuple[np.ndarray, np.ndarray]:
        bounds = profile_bounds(profile_x[queries][:, screen], profile_y[:, screen], n_features)
        # the k most promising references of every query, measured, bound the k-th distance above
        if k < n_references:
            promising = np.argpartition(bounds, k - 1, axis=1)[:, :k]
        else:
            promising = np.broadcast_to(np.arange(n_references), bounds.shape)
        rows = np.repeat(np.arange(len(bounds)), k)
        cols = promising.ravel()
        values = pair_squares(
            scan_x, scan_y, queries.start + rows, cols, floors=_floors(bounds[rows, cols])
        )
        kth_squared = values.reshape(promising.shape).max(axis=1)
        kth = np.sqrt(kth_squared)
        candidate = bounds <= kth[:, None]
        candidate[rows, cols] = False
        more_rows, more_cols = np.nonzero(candidate)
        fine = pair_profile_bounds(
            profile_x, profile_y, (queries.start + more_rows, more_cols), n_features
        )
        kept = fine <= kth[more_rows]
        more_rows, more_cols = more_rows[kept], more_cols[kept]
        # a reference farther than the k-th distance is never chosen: its scan may stop there
        more = pair_squares(
            scan_x,
            scan_y,
            queries.start + more_rows,
            more_cols,
            floors=_floors(fine[kept]),
            ceilings=kth_squared[more_rows],
        )
        rows = np.concatenate([rows, more_rows])
        cols = np.concatenate([cols, more_cols])
        values = np.sqrt(np.concatenate([values, more]))
        # per query: by distance, then by index; the k first
        ranked = np.lexsort((cols, values, rows))
        take = (
            np.searchsorted(rows[ranked], np.arange(len(bounds)))[:, None] + np.arange(k)
        ).ravel()
        chosen = ranked[take]
        return values[chosen].reshape(-1, k), cols[chosen].reshape(-1, k)

    chunks = range(0, pool_x.n_sets, _QUERY_CHUNK)
    n_workers = max(1, min(effective_n_jobs(n_jobs), len(chunks)))
    found = Parallel(n_jobs=n_workers, prefer="threads")(
        delayed(search)(slice(start, start + _QUERY_CHUNK)) for start in chunks
    )
    distances = np.concatenate([d for d, _ in found])
    indices = np.concatenate([i for _, i in found])
    return distances, indices


def _floors(bounds: np.ndarray) -> np.ndarray:
    """Squared lower bounds of distances, lowered by the margin of
    :data:`~workbench.recognition.early_break.BOUND_MARGIN`, for the scans to start at."""
    return np.square(np.maximum(bounds, 0.0) * (1.0 - BOUND_MARGIN))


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
