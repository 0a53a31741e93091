"""Membership of points in the scaled polytope ``{x : normals @ x <= k limits}`` of facet inequalities.

The tests behind :meth:`WrenchHull.contains <workbench.grasp.hull.WrenchHull.contains>`,
:meth:`~workbench.grasp.hull.WrenchHull.scale_interval` and the fan walk of
:mod:`workbench.grasp.fan`: the widened facet limits, the largest facet
violation of each point, and the interval of scales ``k`` whose polytope holds
a point. Matrices of (facets x points) are evaluated in blocks of about a
million elements.
"""

from __future__ import annotations

import numpy as np

_CHUNK_ELEMENTS = 1 << 20
"""Largest (facets x points) block evaluated at once."""
RELATIVE_SLACK = 1e-12
"""Relative widening of the facet limits in membership tests (see :func:`facet_limits`)."""


def facet_limits(offsets: np.ndarray, tol: float, scale: float) -> np.ndarray:
    """Limits ``scale (b + tol)`` of facets with offsets ``b``, widened by ``RELATIVE_SLACK``."""
    limits = scale * (offsets + tol)
    return limits + RELATIVE_SLACK * np.abs(limits)


def scale_interval(values: np.ndarray, limits: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Interval of ``k >= 0`` with ``values[i, j] <= k limits[i]`` for every row ``i``.

    Parameters
    ----------
    values : numpy.ndarray, shape (F, k)
        ``a_i . x_j`` (or a support value) per facet ``i`` and query ``j``.
    limits : numpy.ndarray, shape (F,)
        Facet offsets ``b_i``.

    Returns
    -------
    lo, hi : numpy.ndarray, shape (k,)
        Empty intervals, and every query when there are no facets, are
        ``(inf, inf)``.
    """
    count = values.shape[1]
    if len(limits) == 0:
        return np.full(count, np.inf), np.full(count, np.inf)
    positive, negative, zero = limits > 0.0, limits < 0.0, limits == 0.0
    inverse = np.where(limits != 0.0, 1.0 / np.where(limits != 0.0, limits, 1.0), 0.0)
    ratio = values * inverse[:, None]
    lo = np.max(np.where(positive[:, None], ratio, 0.0), axis=0, initial=0.0)
    hi = np.min(np.where(negative[:, None], ratio, np.inf), axis=0, initial=np.inf)
    empty = lo > hi
    if zero.any():
        empty |= np.max(np.where(zero[:, None], values, -np.inf), axis=0) > 0.0
    lo[empty] = np.inf
    hi[empty] = np.inf
    return lo, hi


def violation(normals: np.ndarray, limits: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Largest ``normals @ x - limits`` over the facets for each row of ``x`` (chunked).

    ``+inf`` for every row when there are no facets (empty set).
    """
    out = np.empty(len(x))
    if len(normals) == 0:
        out[:] = np.inf
        return out
    step = chunk_rows(len(normals))
    for start in range(0, len(x), step):
        block = normals @ x[start : start + step].T
        block -= limits[:, None]
        np.max(block, axis=0, out=out[start : start + step])
    return out


def chunk_rows(n_facets: int) -> int:
    """Points per block so that a (facets x points) block stays near 1e6 elements."""
    return max(64, _CHUNK_ELEMENTS // max(n_facets, 1))
