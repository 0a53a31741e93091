"""Squared nearest-point distances between the point sets of two pools, in BLAS blocks, made exact.

The squared distances of all pairs of points of two blocks are one matrix product of the augmented
points, ``[x, ‖x‖², 1] · [-2y, 1, ‖y‖²]ᵀ = ‖x - y‖²`` (the expansion used by
``sklearn.metrics.pairwise.euclidean_distances``), reduced to the nearest point of every set with
``np.minimum.reduceat`` and to the farthest of those with ``np.maximum.reduceat``: the directed
Hausdorff distance :math:`d_h(X, Y)^2 = \\max_x \\min_y \\|x - y\\|^2` (Eq. 1 of Lin & Sun 2015) of
every pair of sets in the two blocks, in both directions.

The expansion loses digits to cancellation; with the points centred on their common mean its error
is at most :math:`\\gamma\\,(\\|x\\|^2 + \\|y\\|^2)` with :math:`\\gamma` a small multiple of
:math:`D\\,\\epsilon` (Higham 2002, Section 3.1, the error of an inner product). A directed distance
is attained by a point whose approximate nearest distance is within twice that error of the
approximate maximum, so the points within it (usually one or two per pair) are the only candidates:
their nearest distances are computed again from the differences, summed over the coordinates in
order, the arithmetic of ``scipy.spatial.distance.directed_hausdorff``, whose values are found
exactly.

References
----------
N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM, 2002, Section 3.1.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from joblib import Parallel, delayed, effective_n_jobs

from .trajectories import PooledTrajectories, _ragged_rows

__all__ = [
    "BlockMinima",
    "Blocks",
    "block_minima",
    "common_origin",
    "exact_hausdorff_squares",
    "exact_pair_squares",
]

# points per block: one block pair's product (BLOCK_POINTS**2 float64) stays within a core's L2/L3 cache
BLOCK_POINTS = 1024
# the rounding error of the expanded squared distance, in units of (D + 2) * eps * (‖x‖² + ‖y‖²):
# 3 covers the inner product and the squared norms (Higham 2002, Eq. 3.5), the rest is margin
_ERROR_FACTOR = 8.0


def _partition(pool: PooledTrajectories, block_points: int) -> np.ndarray:
    """First set of every block of whole sets of about ``block_points`` points (and ``n_sets`` last):
    a block ends after the last set that ends within ``block_points`` of its first point."""
    ends = pool.starts + pool.lengths
    first_set = [0]
    while first_set[-1] < pool.n_sets:
        start = pool.starts[first_set[-1]]
        last = int(np.searchsorted(ends, start + block_points, side="right"))
        first_set.append(max(last, first_set[-1] + 1))
    return np.array(first_set)


@dataclass(frozen=True)
class Blocks:
    """A pool of point sets, centred, augmented for the product, and cut into blocks of whole sets.

    Attributes
    ----------
    pool : PooledTrajectories
        The sets, in their own coordinates (used by the exact recomputation).
    left, right : ndarray of shape (N, D + 2)
        ``[x, ‖x‖², 1]`` and ``[-2x, 1, ‖x‖²]`` of the centred points: ``left_a · right_b = ‖a - b‖²``.
    norm : ndarray of shape (n_sets,)
        Largest squared norm of a centred point of each set (the scale of the rounding error).
    first_set : ndarray of shape (n_blocks + 1,)
        The sets of block ``b`` are ``first_set[b]:first_set[b + 1]``.
    """

    pool: PooledTrajectories
    left: np.ndarray
    right: np.ndarray
    norm: np.ndarray
    first_set: np.ndarray

    @classmethod
    def of(cls, pool: PooledTrajectories, origin: np.ndarray, block_points: int) -> Blocks:
        """Centre ``pool`` on ``origin`` and cut it into blocks of about ``block_points`` points."""
        return cls._augmented(pool, origin, _partition(pool, block_points))

    @classmethod
    def of_sets(cls, pool: PooledTrajectories, origin: np.ndarray, sets: np.ndarray) -> Blocks:
        """The sets ``sets`` of ``pool`` (in that order, repeats allowed) as one block, centred on
        ``origin``: only their points are gathered and augmented."""
        lengths = pool.lengths[sets]
        rows = _ragged_rows(pool.starts[sets], lengths)
        owner = np.repeat(np.arange(len(sets)), lengths)
        chosen = PooledTrajectories(pool.points[rows], np.cumsum(lengths) - lengths, lengths, owner)
        return cls._augmented(chosen, origin, np.array([0, len(sets)]))

    @classmethod
    def _augmented(
        cls, pool: PooledTrajectories, origin: np.ndarray, first_set: np.ndarray
    ) -> Blocks:
        n, dims = pool.points.shape
        left, right = np.empty((n, dims + 2)), np.empty((n, dims + 2))
        centred = np.subtract(pool.points, origin, out=left[:, :dims])
        squares = np.einsum("ij,ij->i", centred, centred)
        np.multiply(centred, -2.0, out=right[:, :dims])
        left[:, dims], left[:, dims + 1] = squares, 1.0
        right[:, dims], right[:, dims + 1] = 1.0, squares
        norm = np.maximum.reduceat(squares, pool.starts)
        return cls(pool, left, right, norm, first_set)

    @property
    def n_blocks(self) -> int:
        return len(self.first_set) - 1

    def sets(self, block: int) -> slice:
        return slice(int(self.first_set[block]), int(self.first_set[block + 1]))

    def rows(self, block: int) -> slice:
        """Points of ``block``, as a slice of the pool."""
        sets = self.sets(block)
        start = int(self.pool.starts[sets.start])
        last = sets.stop - 1
        return slice(start, int(self.pool.starts[last] + self.pool.lengths[last]))

    def offsets(self, block: int) -> np.ndarray:
        """First point of every set of ``block``, counted from the block's first point."""
        sets = self.sets(block)
        return self.pool.starts[sets] - self.pool.starts[sets.start]


def common_origin(*pools: PooledTrajectories) -> np.ndarray:
    """Mean of all points of the pools: centred there, the points have the smallest norms on average."""
    total = sum(pool.points.sum(axis=0) for pool in pools)
    return total / sum(len(pool.points) for pool in pools)


@dataclass(frozen=True)
class BlockMinima:
    """Approximate squared distances between the points of one pair of blocks, reduced per set.

    Attributes
    ----------
    rows, cols : slice
        The sets of the row block (of ``x``) and of the column block (of ``y``).
    products : ndarray of shape (n_row_points, n_col_points)
        Squared distances of all pairs of points, from the expansion.
    forward : ndarray of shape (n_row_points, n_col_sets)
        Smallest of them from each row point to each column set.
    backward : ndarray of shape (n_row_sets, n_col_points) or None
        From each column point to each row set (None when not asked for).
    error : ndarray of shape (n_row_sets, n_col_sets)
        Bound on the difference between the expanded squared distances and the exact ones, per
        pair of sets.
    """

    rows: slice
    cols: slice
    products: np.ndarray
    forward: np.ndarray
    backward: np.ndarray | None
    error: np.ndarray


def block_minima(x: Blocks, y: Blocks, row: int, col: int, *, backward: bool = True) -> BlockMinima:
    """The squared nearest distances between the sets of row block ``row`` of ``x`` and column block
    ``col`` of ``y`` (both centred on one origin), from one product of their augmented points."""
    products = x.left[x.rows(row)] @ y.right[y.rows(col)].T
    forward = np.minimum.reduceat(products, y.offsets(col), axis=1)
    back = None
    if backward:  # contiguous row slices: far faster than reduceat along the first axis
        edges = np.append(x.offsets(row), len(products))
        back = np.stack([products[a:b].min(axis=0) for a, b in zip(edges[:-1], edges[1:])])
    error = (_ERROR_FACTOR * x.left.shape[1] * np.finfo(float).eps) * np.add.outer(
        x.norm[x.sets(row)], y.norm[y.sets(col)]
    )
    return BlockMinima(x.sets(row), y.sets(col), products, forward, back, error)


def _squares_in_order(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``Σ_k (a_k - b_k)²`` row by row, summed in coordinate order as
    ``scipy.spatial.distance.directed_hausdorff`` sums it, so that the values are the same numbers."""
    difference = a - b
    difference *= difference
    squares = difference[:, 0].copy()
    for column in difference.T[1:]:
        squares += column
    return squares


class _Refinement(NamedTuple):
    """The point pairs that can attain the directed distances of some pairs of sets.

    ``x_point[n]`` and ``y_point[n]`` are pools' point indices; the pairs of one candidate point are
    consecutive, ``partners`` of them per candidate, and candidate ``c`` bounds ``out[row[c], col[c]]``.
    """

    x_point: np.ndarray
    y_point: np.ndarray
    partners: np.ndarray
    row: np.ndarray
    col: np.ndarray


def _near_minima(
    values: np.ndarray,
    minima: np.ndarray,
    slack: np.ndarray,
    starts: np.ndarray,
    lengths: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """For each candidate ``c``, the positions ``starts[c] + i`` (``i < lengths[c]``) where
    ``values`` is within ``slack[c]`` of ``minima[c]``, and their number per candidate."""
    owner = np.repeat(np.arange(len(minima)), lengths)
    positions = _ragged_rows(starts, lengths)
    keep = values(owner, positions) <= (minima + slack)[owner]
    return positions[keep], np.bincount(owner[keep], minlength=len(minima))


def _refinement(
    block: BlockMinima,
    x: Blocks,
    y: Blocks,
    row: int,
    col: int,
    forward_bound: np.ndarray,
    backward_bound: np.ndarray | None,
    transposed: bool,
) -> _Refinement:
    """The candidates of one block pair: points whose approximate nearest distance reaches the
    bound of their pair of sets minus twice the rounding error, with the near-nearest points of the
    other set (within twice the error of the nearest)."""
    row_offsets, col_offsets = x.offsets(row), y.offsets(col)
    row_lengths = x.pool.lengths[block.rows]
    col_lengths = y.pool.lengths[block.cols]
    row0, col0 = x.rows(row).start, y.rows(col).start
    slack = 2.0 * block.error
    parts = []
    point, target = np.nonzero(
        block.forward >= np.repeat(forward_bound - slack, row_lengths, axis=0)
    )
    source = np.searchsorted(row_offsets, point, side="right") - 1
    partner, count = _near_minima(
        lambda owner, columns: block.products[point[owner], columns],
        block.forward[point, target],
        slack[source, target],
        col_offsets[target],
        col_lengths[target],
    )
    parts.append(
        (
            np.repeat(row0 + point, count),
            col0 + partner,
            count,
            block.rows.start + source,
            block.cols.start + target,
        )
    )
    if backward_bound is not None:
        source, point = np.nonzero(
            block.backward >= np.repeat(backward_bound - slack, col_lengths, axis=1)
        )
        target = np.searchsorted(col_offsets, point, side="right") - 1
        partner, count = _near_minima(
            lambda owner, rows: block.products[rows, point[owner]],
            block.backward[source, point],
            slack[source, target],
            row_offsets[source],
            row_lengths[source],
        )
        rows, cols = block.rows.start + source, block.cols.start + target
        parts.append(
            (
                row0 + partner,
                np.repeat(col0 + point, count),
                count,
                cols if transposed else rows,
                rows if transposed else cols,
            )
        )
    return _Refinement(*(np.concatenate(column) for column in zip(*parts)))


def _block_pairs(x: Blocks, y: Blocks, same: bool) -> list[tuple[int, int]]:
    return [
        (row, col) for row in range(x.n_blocks) for col in range(row if same else 0, y.n_blocks)
    ]


def exact_hausdorff_squares(
    x: Blocks, y: Blocks, *, same: bool, symmetric: bool, n_jobs: int | None = None
) -> np.ndarray:
    """Exact squared Hausdorff distances between every set of ``x`` and every set of ``y``.

    Parameters
    ----------
    x, y : Blocks
        Centred on one origin; ``y`` is ``x`` when ``same``.
    same : bool
        ``x`` against itself: only the block pairs on and above the diagonal are computed, each
        giving both directions, and the diagonal is zero.
    symmetric : bool
        :math:`\\max(d_h(X_i, Y_j), d_h(Y_j, X_i))^2` (Eq. 3), else :math:`d_h(X_i, Y_j)^2` (Eq. 1).
    n_jobs : int, optional
        Threads sharing the block pairs (joblib convention); the values do not depend on it.

    Returns
    -------
    ndarray of shape (x.pool.n_sets, y.pool.n_sets)
    """
    backward = symmetric or same

    def refine(row: int, col: int) -> _Refinement:
        block = block_minima(x, y, row, col, backward=backward)
        row_offsets, col_offsets = x.offsets(row), y.offsets(col)
        forward = np.maximum.reduceat(block.forward, row_offsets, axis=0)
        back = np.maximum.reduceat(block.backward, col_offsets, axis=1) if backward else None
        if symmetric:
            forward = back = np.maximum(forward, back)
        if same and row == col:  # each pair once, above the diagonal
            below = np.tril(np.ones(forward.shape, dtype=bool))
            forward, back = np.where(below, np.inf, forward), np.where(below, np.inf, back)
        return _refinement(block, x, y, row, col, forward, back, same and not symmetric)

    n_workers = max(1, effective_n_jobs(n_jobs))
    if n_workers == 1:
        found = [refine(row, col) for row, col in _block_pairs(x, y, same)]
    else:
        found = Parallel(n_jobs=n_workers, prefer="threads")(
            delayed(refine)(row, col) for row, col in _block_pairs(x, y, same)
        )
    pairs = _Refinement(*(np.concatenate(column) for column in zip(*found)))
    squares = _squares_in_order(x.pool.points[pairs.x_point], y.pool.points[pairs.y_point])
    nearest = np.minimum.reduceat(squares, np.cumsum(pairs.partners) - pairs.partners)
    out = np.zeros((x.pool.n_sets, y.pool.n_sets))
    np.maximum.at(out, (pairs.row, pairs.col), nearest)
    if same:
        if symmetric:
            out = np.maximum(out, out.T)
        np.fill_diagonal(out, 0.0)
    return out


def exact_pair_squares(
    x: PooledTrajectories,
    y: PooledTrajectories,
    origin: np.ndarray,
    rows: np.ndarray,
    cols: np.ndarray,
) -> np.ndarray:
    """Exact squared Hausdorff distances (Eq. 3) of the pairs of sets ``(rows[n], cols[n])``.

    Each set of ``x`` named is one block, measured against one block of all the sets of ``y`` it is
    paired with (:meth:`Blocks.of_sets`, both centred on ``origin``): a single wide product whose
    reductions run along long rows and columns. Only the points of the sets named are augmented.
    """
    out = np.empty(len(rows))
    order = np.argsort(rows, kind="stable")
    starts = np.flatnonzero(np.diff(rows[order], prepend=-1))
    for chosen in np.split(order, starts[1:]) if len(rows) else []:
        source = Blocks.of_sets(x, origin, rows[chosen[:1]])
        targets = Blocks.of_sets(y, origin, cols[chosen])
        out[chosen] = exact_hausdorff_squares(source, targets, same=False, symmetric=True)[0]
    return out
