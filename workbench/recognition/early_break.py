"""Exact Hausdorff distances between point sets by the early-break scan, with bounds from other pairs.

The directed distance :math:`d_h(A, B)^2 = \\max_a \\min_b \\|a - b\\|^2` (Eq. 1 of Lin & Sun 2015)
needs the nearest point of ``B`` only for the points of ``A`` that may raise the running maximum:
the scan over ``B`` for a point stops at the first ``b`` closer than the maximum found so far (the
EARLYBREAK algorithm of Taha & Hanbury 2015, which ``scipy.spatial.distance.directed_hausdorff``
implements). Three things make the scan short here:

* each set's points are kept in an order where neighbours in storage are neighbours in space (the
  leaf order of a k-d tree, ``scipy.spatial.cKDTree``, or a trajectory's own time order), and the
  scan for a point starts at the point that ended the previous point's scan and moves outward from
  it: consecutive points of ``A`` usually stop at the first ``b`` they look at (the local start of
  Zhang et al. 2017);
* the two ends of that order, far apart in space, are visited first, so that the maximum is near
  its final value before the rest are visited in order, two at a time: both are measured against
  the point where the last scan ended, side by side, and scanned only if not closer than the
  maximum;
* the symmetric distance :math:`D_H = \\max(d_h(A, B), d_h(B, A))` (Eq. 3) starts the second
  direction at the first one's value, and every scan may start at a lower bound of :math:`D_H` known
  from elsewhere: the triangle inequality through a few pivot sets whose distances to all sets are
  measured first (:math:`D_H(A, B) \\ge |D_H(P, A) - D_H(P, B)|`, the Hausdorff distance being a
  metric), or the anchor bounds of :mod:`~workbench.recognition.anchor_bounds`. A scan may also stop
  as soon as the maximum exceeds a ceiling, when only distances below it matter.

None of this changes the values: every squared distance is the sum of the squared coordinate
differences in coordinate order, as scipy sums it, and the maximum over ``A`` of the minimum over
``B`` does not depend on the order in which they are visited, nor on a starting value that does not
exceed it. The lower bounds from measured distances are lowered by a relative margin
(:data:`BOUND_MARGIN`) far above their rounding error.

References
----------
A. A. Taha and A. Hanbury, "An efficient algorithm for calculating the exact Hausdorff distance",
IEEE Trans. Pattern Analysis and Machine Intelligence 37(11), 2015; D. Zhang, F. He, S. Han, L. Zou,
Y. Wu and Y. Chen, "An efficient approach to directly compute the exact Hausdorff distance for 3D
point sets", Integrated Computer-Aided Engineering 24(3), 2017; Y. Lin and Y. Sun, "Robot grasp
planning based on demonstrated grasp strategies", Int. J. Robotics Research, 2015.
"""

from __future__ import annotations

import numpy as np
from joblib import Parallel, delayed, effective_n_jobs
from numba.core.types import boolean, float64, int64
from scipy.spatial import cKDTree

from workbench.grasp.kernels import array, helper, kernel

from .trajectories import PooledTrajectories

__all__ = ["BOUND_MARGIN", "all_pair_squares", "pair_squares", "scan_ordered"]

BOUND_MARGIN = 1e-9
"""Relative amount by which a lower bound from measured distances is lowered before a scan starts
at it (their rounding errors are a few units of 1e-16)."""

# pivot sets whose distances to every set bound the other pairs through the triangle inequality
_PIVOTS = 8
# rows of the distance matrix per task shared by the threads
_ROWS_PER_TASK = 16

_POINTS = array(float64, 2, True)
_INDEX = array(int64, 1, True)
_VALUES = array(float64, 1, True)
# a pool as the kernels take it: points, first point and length of every set
_POOL = (_POINTS, _INDEX, _INDEX)


def scan_ordered(pool: PooledTrajectories, *, spatial: bool = True) -> PooledTrajectories:
    """``pool`` with each set's points in the leaf order of a k-d tree of that set.

    The order only changes the speed of the scans of this module, never a distance. With
    ``spatial=False`` each set keeps its own order, which costs nothing and is as good for
    trajectories (consecutive samples are near each other) but not for sets in random order.
    """
    points = pool.points
    if spatial:
        order = np.concatenate(
            [
                start + cKDTree(points[start : start + length], leafsize=8).indices
                for start, length in zip(pool.starts, pool.lengths)
            ]
        )
        points = points[order]
    return PooledTrajectories(
        np.ascontiguousarray(points, dtype=np.float64),
        pool.starts.astype(np.int64),
        pool.lengths.astype(np.int64),
        pool.owner,
    )


@helper
def _offset(start, step, n):  # pragma: no cover
    """The ``step``-th position of a scan outward from ``start`` over ``n`` positions in a ring:
    ``start``, ``start + 1``, ``start - 1``, ``start + 2``, ..."""
    half = (step + 1) // 2
    offset = start + half if step % 2 == 1 else start - half
    if offset < 0:
        return offset + n
    if offset >= n:
        return offset - n
    return offset


@helper
def _nearest_below(xs, i, ys, y0, yn, start, cmax):  # pragma: no cover
    """Scan ``B = ys[y0:y0 + yn]`` outward from ``start`` for point ``i`` of ``xs``: ``(-1.0, j)``
    at the first ``j`` closer than ``cmax`` (squared), else ``(min, j)``, the nearest one.

    The squared distances of two points at a time are summed side by side, two independent
    chains of additions (each in coordinate order), and then looked at in turn. The two chains
    are written out here and in :func:`_directed`: a helper returning both made the scans
    1.4-1.8 times slower."""
    cmin = np.inf
    nearest = start
    for step in range(0, yn, 2):
        first = _offset(start, step, yn)
        second = _offset(start, step + 1, yn) if step + 1 < yn else first
        j, j2 = y0 + first, y0 + second
        d = 0.0
        e = 0.0
        for k in range(xs.shape[1]):
            t = xs[i, k] - ys[j, k]
            u = xs[i, k] - ys[j2, k]
            d += t * t
            e += u * u
        if d < cmax:
            return -1.0, first
        if d < cmin:
            cmin, nearest = d, first
        if e < cmax:
            return -1.0, second
        if e < cmin:
            cmin, nearest = e, second
    return cmin, nearest


@helper
def _directed(xs, x0, xn, ys, y0, yn, floor, ceiling):  # pragma: no cover
    """``max(floor, d_h(A, B)^2)`` for ``A = xs[x0:x0 + xn]`` and ``B = ys[y0:y0 + yn]``, or a value
    above ``ceiling`` (and at most the true one) as soon as one is found.

    The points of ``A`` are visited two at a time, both measured first against the point of ``B``
    where the last scan ended (two independent chains of additions): when both are closer than the
    maximum, neither needs a scan. A point closer than the maximum stays so as the maximum grows."""
    cmax = floor
    start = 0  # where the previous point's scan ended, counted from y0
    for m in range(0, xn, 2):
        # the two ends of the stored order first, then the points in between in order
        i = x0 + (0 if m == 0 else m - 1)
        i2 = x0 + (xn - 1 if m == 0 else m) if m + 1 < xn else i
        j = y0 + start
        d = 0.0
        e = 0.0
        for k in range(xs.shape[1]):
            t = xs[i, k] - ys[j, k]
            u = xs[i2, k] - ys[j, k]
            d += t * t
            e += u * u
        if d < cmax and e < cmax:
            continue
        for point, near in ((i, d), (i2, e)):
            if near < cmax:
                continue
            cmin, start = _nearest_below(xs, point, ys, y0, yn, start, cmax)
            if cmin > cmax:
                cmax = cmin
                if cmax > ceiling:
                    return cmax
    return cmax


@helper
def _pair(
    xs, x_starts, x_lengths, a, ys, y_starts, y_lengths, b, floor, ceiling, symmetric
):  # pragma: no cover
    """The squared distance of set ``a`` of ``xs`` and set ``b`` of ``ys`` (as :func:`_directed`)."""
    x0, xn, y0, yn = x_starts[a], x_lengths[a], y_starts[b], y_lengths[b]
    value = _directed(xs, x0, xn, ys, y0, yn, floor, ceiling)
    if symmetric and value <= ceiling:
        value = _directed(ys, y0, yn, xs, x0, xn, value, ceiling)
    return value


@kernel(*_POOL, *_POOL, _INDEX, _INDEX, _VALUES, _VALUES, boolean, array(float64, 1))
def _listed_pairs(
    xs, x_starts, x_lengths, ys, y_starts, y_lengths, rows, cols, floors, ceilings, symmetric, out
):  # pragma: no cover
    """``out[n]``: the squared distance of the sets ``rows[n]`` of ``xs`` and ``cols[n]`` of ``ys``."""
    for n in range(rows.shape[0]):
        out[n] = _pair(
            xs,
            x_starts,
            x_lengths,
            rows[n],
            ys,
            y_starts,
            y_lengths,
            cols[n],
            floors[n],
            ceilings[n],
            symmetric,
        )


@kernel(*_POOL, *_POOL, _POINTS, _POINTS, _POINTS, _INDEX, boolean, int64, int64, array(float64, 2))
def _seeded_rows(
    xs,
    x_starts,
    x_lengths,
    ys,
    y_starts,
    y_lengths,
    pivot_x,
    pivot_y,
    pivot_squares,
    pivot_of,
    same,
    first,
    last,
    out,
):  # pragma: no cover
    """Rows ``first:last`` of the squared symmetric distances, each pair started at its pivot
    bound: ``max_p |pivot_x[p, a] - pivot_y[p, b]|`` less the margin. The pairs of a pivot (set
    ``b`` of ``ys`` is pivot ``pivot_of[b] >= 0``) are copied from ``pivot_squares[p, a]``, the
    squares of ``pivot_x``. With ``same`` (``ys`` is ``xs``), only the pairs above the diagonal,
    written on both sides."""
    for a in range(first, last):
        for b in range(a + 1 if same else 0, y_starts.shape[0]):
            if pivot_of[b] >= 0:
                value = pivot_squares[pivot_of[b], a]
            elif same and pivot_of[a] >= 0:
                value = pivot_squares[pivot_of[a], b]
            else:
                bound = 0.0
                for p in range(pivot_x.shape[0]):
                    u, v = pivot_x[p, a], pivot_y[p, b]
                    gap = abs(u - v) - BOUND_MARGIN * (u + v)
                    if gap > bound:
                        bound = gap
                value = _pair(
                    xs,
                    x_starts,
                    x_lengths,
                    a,
                    ys,
                    y_starts,
                    y_lengths,
                    b,
                    bound * bound,
                    np.inf,
                    True,
                )
            out[a, b] = value
            if same:
                out[b, a] = value


def _threads(n_tasks: int, n_jobs: int | None) -> int:
    return max(1, min(effective_n_jobs(n_jobs), n_tasks))


def pair_squares(
    x: PooledTrajectories,
    y: PooledTrajectories,
    rows: np.ndarray,
    cols: np.ndarray,
    *,
    symmetric: bool = True,
    floors: np.ndarray | None = None,
    ceilings: np.ndarray | None = None,
    n_jobs: int | None = None,
) -> np.ndarray:
    """Squared Hausdorff distances of the pairs of sets ``(rows[n], cols[n])`` of two scan-ordered pools.

    Parameters
    ----------
    x, y : PooledTrajectories
        From :func:`scan_ordered`.
    rows, cols : ndarray of int
        The pairs.
    symmetric : bool, default True
        :math:`D_H^2` (Eq. 3), else :math:`d_h(X_i, Y_j)^2` (Eq. 1).
    floors : ndarray, optional
        Squared lower bounds of the pairs' distances (each at most the value; negative ones count
        as 0), where the scans start.
    ceilings : ndarray, optional
        A pair whose squared distance exceeds its ceiling may be given any value above it (and at
        most its distance): the scan stops there.
    n_jobs : int, optional
        Threads sharing the pairs (joblib convention); the values do not depend on it.

    Returns
    -------
    ndarray of shape (len(rows),)
    """
    rows = np.asarray(rows, dtype=np.int64)
    cols = np.asarray(cols, dtype=np.int64)
    floors = (
        np.zeros(len(rows)) if floors is None else np.maximum(np.asarray(floors, np.float64), 0.0)
    )
    ceilings = np.full(len(rows), np.inf) if ceilings is None else np.asarray(ceilings, np.float64)
    out = np.empty(len(rows))
    chunks = np.array_split(np.arange(len(rows)), _threads(len(rows) // 64 + 1, n_jobs))

    def measure(chosen: np.ndarray) -> None:
        found = np.empty(len(chosen))
        _listed_pairs(
            x.points,
            x.starts,
            x.lengths,
            y.points,
            y.starts,
            y.lengths,
            rows[chosen],
            cols[chosen],
            floors[chosen],
            ceilings[chosen],
            bool(symmetric),
            found,
        )
        out[chosen] = found

    if len(chunks) == 1:
        measure(chunks[0])
    else:
        Parallel(n_jobs=len(chunks), prefer="threads")(delayed(measure)(c) for c in chunks)
    return out


def all_pair_squares(
    x: PooledTrajectories, y: PooledTrajectories | None = None, *, n_jobs: int | None = None
) -> np.ndarray:
    """Squared symmetric Hausdorff distances (Eq. 3) between every set of ``x`` and every set of ``y``.

    A few pivot sets spread over ``y`` (every ``len(y) / 8``-th) are measured against all sets of both
    pools first; every other pair starts its scan at the pivots' triangle-inequality bound.

    Parameters
    ----------
    x, y : PooledTrajectories
        From :func:`scan_ordered`; ``x`` against itself when ``y`` is None (the diagonal is zero).
    n_jobs : int, optional
        Threads sharing rows of the matrix (joblib convention); the values do not depend on it.

    Returns
    -------
    ndarray of shape (x.n_sets, y.n_sets)
    """
    same = y is None
    y = x if same else y
    pivots = np.unique(np.linspace(0, y.n_sets - 1, min(_PIVOTS, y.n_sets)).astype(np.int64))
    pivot_of = np.full(y.n_sets, -1, dtype=np.int64)
    pivot_of[pivots] = np.arange(len(pivots))

    def to_pivots(pool: PooledTrajectories) -> np.ndarray:
        rows = np.repeat(np.arange(pool.n_sets), len(pivots))
        cols = np.tile(pivots, pool.n_sets)
        squares = pair_squares(pool, y, rows, cols, n_jobs=n_jobs)
        return np.ascontiguousarray(squares.reshape(pool.n_sets, len(pivots)).T)

    squares_x = to_pivots(x)
    pivot_x = np.sqrt(squares_x)
    pivot_y = pivot_x if same else np.sqrt(to_pivots(y))
    out = np.zeros((x.n_sets, y.n_sets))
    tasks = range(0, x.n_sets, _ROWS_PER_TASK)

    def measure(first: int) -> None:
        last = min(first + _ROWS_PER_TASK, x.n_sets)
        _seeded_rows(
            x.points,
            x.starts,
            x.lengths,
            y.points,
            y.starts,
            y.lengths,
            pivot_x,
            pivot_y,
            squares_x,
            pivot_of,
            same,
            first,
            last,
            out,
        )

    Parallel(n_jobs=_threads(len(tasks), n_jobs), prefer="threads")(
        delayed(measure)(first) for first in tasks
    )
    return out
