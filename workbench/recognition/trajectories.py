"""Validation and pooling of trajectories given as lists of point sets.

A trajectory is a ``(T, D)`` array: ``T`` samples (any number, at least one) of ``D`` values, in time
order. A collection of trajectories is a sequence of such arrays sharing ``D``; a 3-D array
``(n, T, D)`` is read as ``n`` trajectories of equal length and a 2-D array ``(n, D)`` as ``n``
trajectories of one sample each (so that a plain feature matrix is a valid input too).
:class:`TrajectorySet` validates and pools a collection once, for estimators refitted fold after fold.
"""

from __future__ import annotations

import numbers
import threading
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass

import numpy as np
from sklearn.utils import check_array
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import column_or_1d

__all__ = [
    "PooledTrajectories",
    "TrajectorySet",
    "check_labels",
    "check_trajectories",
    "pool_trajectories",
]


def check_trajectories(
    X, *, name: str = "X", n_features: int | None = None, estimator: str = "the model"
) -> list[np.ndarray]:
    """Validate a collection of trajectories.

    Parameters
    ----------
    X : sequence of array-like of shape (T_i, D), or array-like of shape (n, T, D) or (n, D)
        The trajectories. Each must be finite and hold at least one sample. A 2-D array-like (also a
        sequence of equal-length 1-D rows) is ``n`` trajectories of one sample.
    name : str
        Name used in error messages.
    n_features : int, optional
        Required number of values per sample ``D``.
    estimator : str
        Name of the estimator expecting ``n_features``, for the error message.

    Returns
    -------
    list of ndarray of shape (T_i, D), dtype float64, C-contiguous

    Raises
    ------
    ValueError
        If the collection is empty, a trajectory is empty, not finite, not 2-D, or the ``D`` differ.
    """
    if isinstance(X, TrajectorySet):  # validated when it was made
        items = list(X)
        if n_features is not None and X.n_features != n_features:
            raise ValueError(
                f"{name} has {X.n_features} features, but {estimator} is expecting {n_features} features as input"
            )
        return items
    if isinstance(X, Sequence) and not isinstance(X, str) and len(X) and np.ndim(X[0]) == 1:
        X = np.asarray(X)  # rows of a matrix
    elif (
        not isinstance(X, (Sequence, np.ndarray))
        and hasattr(X, "__array__")
        and not hasattr(X, "columns")
    ):
        X = np.asarray(X)
    if getattr(X, "ndim", None) == 2:  # a matrix (ndarray or DataFrame): one-sample trajectories
        X = check_array(X, dtype=np.float64, input_name=name)
        items = list(X[:, None, :])
    elif isinstance(X, np.ndarray) and X.ndim == 3:
        items = list(X)
    elif isinstance(X, np.ndarray):
        check_array(X, input_name=name)  # raises scikit-learn's message for the wrong dimension
        raise ValueError(f"{name} must have 2 or 3 dimensions; got {X.ndim}")
    elif isinstance(X, Sequence) and not isinstance(X, str):
        items = list(X)
    else:
        raise ValueError(
            f"{name} must be a sequence of (T, D) arrays or an array of shape (n, T, D) or (n, D); "
            f"got {type(X).__name__}"
        )
    if not items:
        raise ValueError(f"{name} holds no trajectories")
    out = []
    for i, item in enumerate(items):
        arr = np.asarray(item)
        if arr.ndim != 2:
            raise ValueError(f"{name}[{i}] must be a 2-D (T, D) array; got shape {arr.shape}")
        if arr.shape[0] == 0 or arr.shape[1] == 0:
            raise ValueError(f"{name}[{i}] holds no samples; got shape {arr.shape}")
        if arr.dtype.kind not in "fiub":  # let scikit-learn reject or convert the unusual dtypes
            arr = check_array(arr, dtype=np.float64, input_name=f"{name}[{i}]")
        arr = np.ascontiguousarray(arr, dtype=np.float64)
        if not np.isfinite(arr).all():
            raise ValueError(f"{name}[{i}] contains NaN or infinity")
        out.append(arr)
    dims = {a.shape[1] for a in out}
    if len(dims) > 1:
        raise ValueError(
            f"the trajectories in {name} differ in their number of values per sample: {sorted(dims)}"
        )
    (dim,) = dims
    if n_features is not None and dim != n_features:
        raise ValueError(
            f"{name} has {dim} features, but {estimator} is expecting {n_features} features as input"
        )
    return out


def check_labels(y, n_trajectories: int) -> np.ndarray:
    """Validate the class labels of a collection of trajectories.

    Parameters
    ----------
    y : array-like of shape (n_trajectories,)
    n_trajectories : int

    Returns
    -------
    ndarray of shape (n_trajectories,)

    Raises
    ------
    ValueError
        If ``y`` is not 1-D class labels (scikit-learn's checks) or has another length.
    """
    y = column_or_1d(y, warn=True)
    check_classification_targets(y)
    if len(y) != n_trajectories:
        raise ValueError(f"X holds {n_trajectories} trajectories but y has {len(y)} labels")
    return y


@dataclass(frozen=True)
class PooledTrajectories:
    """All samples of a collection of trajectories in one array.

    Attributes
    ----------
    points : ndarray of shape (N, D)
        The samples of all trajectories, trajectory after trajectory.
    starts : ndarray of shape (n,)
        Index in ``points`` of each trajectory's first sample.
    lengths : ndarray of shape (n,)
        Number of samples of each trajectory.
    owner : ndarray of shape (N,)
        Trajectory index of each sample.
    """

    points: np.ndarray
    starts: np.ndarray
    lengths: np.ndarray
    owner: np.ndarray

    @property
    def n_sets(self) -> int:
        return len(self.lengths)

    def split(self, values: np.ndarray) -> list[np.ndarray]:
        """Cut an array aligned with ``points`` back into one array per trajectory."""
        return np.split(values, self.starts[1:])


def pool_trajectories(trajectories: Sequence[np.ndarray]) -> PooledTrajectories:
    """Pool validated trajectories (time ignored) into one point array with an owner index.

    Parameters
    ----------
    trajectories : list of ndarray of shape (T_i, D)
        Output of :func:`check_trajectories`.

    Returns
    -------
    PooledTrajectories
    """
    lengths = np.array([len(t) for t in trajectories], dtype=np.intp)
    starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.intp)
    owner = np.repeat(np.arange(len(lengths), dtype=np.intp), lengths)
    return PooledTrajectories(np.concatenate(trajectories, axis=0), starts, lengths, owner)


_DERIVED = threading.RLock()
"""Held while a :meth:`TrajectorySet.per_trajectory` array is looked up or computed (a module lock,
so that the sets stay picklable; reentrant, as one array may be computed from another)."""


def _ragged_rows(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Concatenation of ``arange(s, s + n)`` for every pair of ``starts`` and ``lengths``."""
    offsets = np.cumsum(lengths) - lengths
    return np.repeat(starts - offsets, lengths) + np.arange(lengths.sum())


class TrajectorySet(Sequence):
    """Validated trajectories pooled once, with the sample moments of each trajectory.

    A drop-in for the list of trajectories given to the classifiers and to scikit-learn's splitters:
    indexing with an array of positions (what ``cross_val_predict`` does for every fold) returns a
    subset that shares the pool instead of copying arrays, and the per-sensor mean and variance of any
    subset are combined from the moments of its own trajectories. A trajectory's moments depend on that
    trajectory alone, so a training subset learns nothing from the trajectories it leaves out. Other
    such per-trajectory arrays (:meth:`per_trajectory`) are computed once for the whole pool and shared
    by every subset too.

    Parameters
    ----------
    trajectories : sequence of array-like of shape (T_i, D)
        See :func:`check_trajectories`.
    """

    def __init__(self, trajectories):
        pool = pool_trajectories(check_trajectories(trajectories))
        means = np.add.reduceat(pool.points, pool.starts) / pool.lengths[:, None]
        deviation = pool.points - np.repeat(means, pool.lengths, axis=0)
        self._pool = pool
        self._means = means
        self._squares = np.add.reduceat(deviation**2, pool.starts)
        self._index = np.arange(pool.n_sets)
        self._derived: dict[Hashable, np.ndarray] = {}

    @property
    def n_features(self) -> int:
        """Values per sample ``D``."""
        return self._pool.points.shape[1]

    @property
    def shape(self) -> tuple[int]:
        """``(number of trajectories,)``, so that scikit-learn indexes the set rather than copying it."""
        return (len(self._index),)

    def __len__(self) -> int:
        return len(self._index)

    def __getitem__(self, key):
        if isinstance(key, tuple):  # scikit-learn indexes arrays as X[key, ...]
            if len(key) != 2 or key[1] is not Ellipsis:
                raise IndexError(f"a TrajectorySet is indexed by one key; got {key!r}")
            key = key[0]
        if isinstance(key, numbers.Integral):
            i = self._index[key]
            start = self._pool.starts[i]
            return self._pool.points[start : start + self._pool.lengths[i]]
        index = self._index[key]
        if index.ndim != 1 or not len(index):
            raise IndexError(f"a TrajectorySet subset needs a non-empty 1-D key; got {key!r}")
        return self._of_pool(index)

    def _of_pool(self, index: np.ndarray) -> TrajectorySet:
        """The trajectories ``index`` of the pool, sharing it (and its per-trajectory arrays)."""
        subset = object.__new__(TrajectorySet)
        subset._pool, subset._means, subset._squares = self._pool, self._means, self._squares
        subset._derived, subset._index = self._derived, index
        return subset

    def pooled(self) -> PooledTrajectories:
        """The samples of the trajectories of this set, pooled."""
        if len(self._index) == self._pool.n_sets and np.array_equal(
            self._index, np.arange(self._pool.n_sets)
        ):
            return self._pool
        lengths = self._pool.lengths[self._index]
        points = self._pool.points[_ragged_rows(self._pool.starts[self._index], lengths)]
        starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.intp)
        owner = np.repeat(np.arange(len(lengths), dtype=np.intp), lengths)
        return PooledTrajectories(points, starts, lengths, owner)

    def per_trajectory(
        self, key: Hashable, compute: Callable[[TrajectorySet], np.ndarray]
    ) -> np.ndarray:
        """``compute`` of the trajectories of this set, from one call on every trajectory of the pool.

        Parameters
        ----------
        key : hashable
            Names what ``compute`` computes: the pool's result is kept under it, shared by every
            subset of the set (and by threads), and computed once.
        compute : callable
            Maps the set of all the pool's trajectories to an array with one item per trajectory
            along its first axis, each item a function of its trajectory alone (so that the items of
            a subset are those ``compute`` gives for the subset itself). It may ask that set for
            other per-trajectory arrays.

        Returns
        -------
        ndarray
            The items of this set's trajectories, in its order.
        """
        with _DERIVED:
            if key not in self._derived:
                self._derived[key] = compute(self._of_pool(np.arange(self._pool.n_sets)))
        return self._derived[key][self._index]

    def sample_moments(self) -> tuple[np.ndarray, np.ndarray]:
        """Per-sensor mean and (population) variance of all samples of the set.

        Returns
        -------
        mean, variance : ndarray of shape (D,)

        References
        ----------
        T. F. Chan, G. H. Golub and R. J. LeVeque, "Updating formulae and a pairwise algorithm for
        computing sample variances", 1979 (combining the moments of parts).
        """
        counts = self._pool.lengths[self._index].astype(float)[:, None]
        means = self._means[self._index]
        mean = (counts * means).sum(axis=0) / counts.sum()
        squares = self._squares[self._index].sum(axis=0) + (counts * (means - mean) ** 2).sum(
            axis=0
        )
        return mean, squares / counts.sum()
