"""Lower bounds of the Hausdorff distance from the distances of every set to a few anchor points.

For any point :math:`z`, the distance to the nearest point of a set, :math:`d(z, A) = \\min_a
\\|z - a\\|`, and to the farthest, :math:`\\max_a \\|z - a\\|`, change by at most the Hausdorff
distance when :math:`A` is replaced by :math:`B` (both are 1-Lipschitz in the Hausdorff metric, by
the triangle inequality; Rucklidge 1996, Section 2). So the largest difference over a few anchors of
these profiles, an :math:`\\ell_\\infty` distance between short vectors, is a lower bound of
:math:`D_H(A, B)` that costs no look at the points once the profiles are known: the pivot bound of
metric-space search (Micó, Oncina & Vidal 1994).

References
----------
W. J. Rucklidge, *Efficient Visual Recognition Using the Hausdorff Distance*, LNCS 1173, Springer,
1996; M. L. Micó, J. Oncina and E. Vidal, "A new version of the nearest-neighbour approximating and
eliminating search algorithm (AESA) with linear preprocessing time and memory requirements",
Pattern Recognition Letters 15(1), 1994.
"""

from __future__ import annotations

import numpy as np
from numba.core.types import float64, int64
from scipy.spatial.distance import cdist

from workbench.grasp.kernels import array, kernel

from .trajectories import PooledTrajectories

__all__ = ["anchor_profiles", "choose_anchors", "pair_profile_bounds", "profile_bounds"]

# the points of a pool and the anchors; the first point and the length of every set
_POINTS = array(float64, 2, True)
_INDEX = array(int64, 1, True)
# the rounding error of the profiles and of their differences, in units of (D + 2) * eps * scale
_ERROR_FACTOR = 8.0


def choose_anchors(points: np.ndarray, n_anchors: int) -> np.ndarray:
    """``n_anchors`` points spread over ``points``: greedy farthest-point sampling (Gonzalez 1985)
    from the first point, over every ``stride``-th point so that the cost stays near ``64 * n_anchors``
    distances per anchor.

    References
    ----------
    T. F. Gonzalez, "Clustering to minimize the maximum intercluster distance", Theoretical Computer
    Science 38, 1985.
    """
    stride = max(1, len(points) // (64 * n_anchors))
    sample = points[::stride]
    chosen = [0]
    nearest = cdist(sample[:1], sample)[0]
    while len(chosen) < min(n_anchors, len(sample)):
        chosen.append(int(np.argmax(nearest)))
        nearest = np.minimum(nearest, cdist(sample[chosen[-1] : chosen[-1] + 1], sample)[0])
    return sample[chosen]


@kernel(_POINTS, _INDEX, _INDEX, _POINTS, array(float64, 2), array(float64, 2))
def _squared_extremes(points, starts, lengths, anchors, nearest, farthest):  # pragma: no cover
    """``nearest[s, a]`` and ``farthest[s, a]``: the smallest and the largest squared distance from
    anchor ``a`` to a point of set ``s`` (the points ``starts[s]`` to ``starts[s] + lengths[s] - 1``),
    each summed over the coordinates in order."""
    for s in range(starts.shape[0]):
        for a in range(anchors.shape[0]):
            low, high = np.inf, 0.0
            for p in range(starts[s], starts[s] + lengths[s]):
                total = 0.0
                for c in range(points.shape[1]):
                    total += (points[p, c] - anchors[a, c]) ** 2
                low, high = min(low, total), max(high, total)
            nearest[s, a], farthest[s, a] = low, high


def anchor_profiles(pool: PooledTrajectories, anchors: np.ndarray) -> np.ndarray:
    """Distance from every anchor to the nearest and to the farthest point of every set.

    The squared distances of one set's points to one anchor are reduced in one pass over them
    (a compiled loop) and only the extremes are square-rooted: the square root is monotone and
    correctly rounded, so the root of the least square is the least root.

    Returns
    -------
    ndarray of shape (n_sets, 2 * n_anchors)
        Nearest distances, then farthest distances.
    """
    nearest = np.empty((pool.n_sets, len(anchors)))
    farthest = np.empty_like(nearest)
    _squared_extremes(
        np.ascontiguousarray(pool.points, dtype=np.float64),
        pool.starts.astype(np.int64),
        pool.lengths.astype(np.int64),
        np.ascontiguousarray(anchors, dtype=np.float64),
        nearest,
        farthest,
    )
    return np.sqrt(np.hstack([nearest, farthest]))


def _rounding(rows: np.ndarray, cols: np.ndarray, n_features: int) -> float:
    """Bound of the rounding error of a difference of profiles (roots of squared distances summed
    over the coordinates, as :func:`anchor_profiles` computes them)."""
    scale = max(float(rows.max(initial=0.0)), float(cols.max(initial=0.0)))
    return _ERROR_FACTOR * (n_features + 2) * np.finfo(float).eps * scale


def profile_bounds(rows: np.ndarray, cols: np.ndarray, n_features: int) -> np.ndarray:
    """Lower bounds of the Hausdorff distance between the sets of two profile tables, all pairs.

    Parameters
    ----------
    rows, cols : ndarray of shape (n_rows, P) and (n_cols, P)
        Profiles (:func:`anchor_profiles`, or some of their columns) of the two collections.
    n_features : int
        Coordinates per point (the scale of the rounding error).

    Returns
    -------
    ndarray of shape (n_rows, n_cols)
        :math:`\\max_p |r_p - c_p|`, less a bound of its rounding error.
    """
    out = np.zeros((len(rows), len(cols)))
    for column, row in zip(cols.T, rows.T):
        np.maximum(out, np.abs(np.subtract.outer(row, column)), out=out)
    return out - _rounding(rows, cols, n_features)


def pair_profile_bounds(
    rows: np.ndarray, cols: np.ndarray, pairs: tuple[np.ndarray, np.ndarray], n_features: int
) -> np.ndarray:
    """:func:`profile_bounds` of the listed pairs ``(rows[pairs[0][n]], cols[pairs[1][n]])`` only."""
    gap = np.abs(rows[pairs[0]] - cols[pairs[1]]).max(axis=1, initial=0.0)
    return gap - _rounding(rows, cols, n_features)
