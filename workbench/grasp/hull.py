"""Convex hulls of wrench sets (or of any point set), robust to degeneracy.

:class:`WrenchHull` builds the hull with the triangulating Quickhull of
:mod:`workbench.grasp.quickhull`, falls back on Qhull (``scipy.spatial.ConvexHull``)
when that refuses a set, and adds the rules a grasp analysis needs when the
point set is not in general position. ``method="qhull"``, or the environment
variable ``WORKBENCH_HULL=qhull``, builds every hull with Qhull instead, which
rules the compiled code out when results are in doubt (:func:`hull_method`).

Rules
-----
1. Duplicated points are removed before anything else (they change nothing).
2. The affine rank ``r`` of the points is the number of singular values of the
   centred points above ``rtol`` times the largest one. Only when ``r`` equals
   the dimension ``d`` is a hull built; a flat set has zero volume and no
   interior, so it is never force closure and its ``q1`` is 0. This is what
   keeps two hard contacts (wrench rank 5) from reaching Qhull, which would fail
   or, with joggling, invent a sliver of volume.
3. A flat set (``r < d``) is described exactly in its affine span: the hull of
   its projection (recursively, with the same rules) is lifted back to ``d``
   dimensions and completed by the equalities that pin the span, written as
   pairs of opposite inequalities. Membership and gauges are therefore defined
   for every rank.
4. A set of full rank goes to :func:`~workbench.grasp.quickhull.quickhull`
   first (not with the Qhull builder). If its checks refuse the result, or
   with the Qhull builder, Qhull is run with its default options; if Qhull
   reports a precision error, it is retried with joggled input (``QJ``): the
   rank test has shown the volume is real, so joggling can only move it by a
   relative amount of the order of the joggle (about 1e-11). If that fails
   too, the set is treated as flat.
5. The origin counts as strictly inside (force closure) only when every facet
   is farther than ``tol`` from it; ``tol`` defaults to ``rtol`` times the
   largest point norm. An origin on a facet, within ``tol``, is not inside.

The hull is ``{x : normals @ x <= offsets}`` with unit facet normals;
``k W`` is ``{x : normals @ x <= k (offsets + tol)}`` for membership tests,
widened by a relative 1e-12 so that the membership test and the gauge agree
despite rounding.

References
----------
.. [1] Paper 004, Sec. II-B and Eq. 2-3 (force closure, Q1, Q2).
.. [2] Paper 002, Eq. 9 (``eps_GWS``).
.. [3] C. B. Barber, D. P. Dobkin, H. Huhdanpaa, "The Quickhull algorithm for
   convex hulls", ACM TOMS 22(4), 1996.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from .fan import CentralFan
from .halfspaces import chunk_rows, facet_limits, scale_interval, violation
from .quickhull import Triangulation, quickhull

HULL_METHODS = ("quickhull", "qhull")
"""Builders of full-dimensional hulls: the compiled Quickhull (falling back on Qhull) or Qhull alone."""
HULL_ENVIRONMENT = "WORKBENCH_HULL"
"""Environment variable naming the builder used when none is passed (default ``"quickhull"``)."""


def hull_method(method: str | None = None) -> str:
    """The hull builder in use: ``method``, else ``$WORKBENCH_HULL``, else ``"quickhull"``.

    Parameters
    ----------
    method : {"quickhull", "qhull"}, optional
        ``"quickhull"``: the compiled :func:`~workbench.grasp.quickhull.quickhull`,
        with Qhull when it refuses a set (rule 4). ``"qhull"``: Qhull
        (``scipy.spatial.ConvexHull``) for every hull, which rules the compiled
        code out when results are in doubt. None reads the environment
        variable :data:`HULL_ENVIRONMENT`.

    Returns
    -------
    str
        One of :data:`HULL_METHODS`.
    """
    chosen = os.environ.get(HULL_ENVIRONMENT) or "quickhull" if method is None else method
    if chosen not in HULL_METHODS:
        source = f"${HULL_ENVIRONMENT}" if method is None else "method"
        raise ValueError(f"{source} must be one of {HULL_METHODS}, got {chosen!r}")
    return chosen


def check_point_set(
    points, rtol: float, tol: float | None, name: str
) -> tuple[np.ndarray, float, float]:
    """Validate a point set and its tolerances as :class:`WrenchHull` takes them.

    Returns
    -------
    points : numpy.ndarray, shape (n, d)
    radius : float
        Largest point norm (0 for no points).
    tol : float
        ``tol``, or ``rtol * radius`` when it is None.
    """
    x = np.asarray(points, dtype=float)
    if x.ndim != 2 or x.shape[1] < 1:
        raise ValueError(f"{name} must have shape (n, d) with d >= 1, got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name} must be finite")
    if not 0.0 < rtol < 1.0:
        raise ValueError(f"rtol must be in (0, 1), got {rtol}")
    radius = float(np.max(np.linalg.norm(x, axis=1))) if len(x) else 0.0
    limit = rtol * radius if tol is None else float(tol)
    if limit < 0.0 or not np.isfinite(limit):
        raise ValueError(f"tol must be finite and >= 0, got {tol}")
    return x, radius, limit


def distinct_rows(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows of a 2-D array, in lexicographic order.

    The same as ``numpy.unique(points, axis=0, return_index=True,
    return_inverse=True)[1:]`` (rows compare as numbers, so ``-0.0 == 0.0``)
    from one ``numpy.lexsort``, about five times faster on the small arrays of
    contact sets than ``unique``'s sort of structured rows.

    Parameters
    ----------
    points : numpy.ndarray, shape (n, d)

    Returns
    -------
    first : numpy.ndarray of int, shape (u,)
        Index of the first occurrence of each distinct row, in the order of
        the sorted rows.
    inverse : numpy.ndarray of int, shape (n,)
        For each row, the position of its distinct row in ``first``.
    """
    order = np.lexsort(points.T[::-1])
    ranked = points[order]
    new = np.ones(len(order), dtype=bool)
    new[1:] = np.any(ranked[1:] != ranked[:-1], axis=1)
    inverse = np.empty(len(order), dtype=int)
    inverse[order] = np.cumsum(new) - 1
    return order[new], inverse


@dataclass(frozen=True)
class AffineSpan:
    """Distinct points of a set, centred, with the principal axes of their affine span.

    Attributes
    ----------
    first : numpy.ndarray of int
        Index into the input of each distinct point.
    center : numpy.ndarray, shape (d,)
        Mean of the distinct points.
    centred : numpy.ndarray, shape (u, d)
        Distinct points minus ``center``.
    singular_values : numpy.ndarray, shape (d,)
        Of ``centred`` (padded with zero rows to at least ``d``), largest first.
    basis : numpy.ndarray, shape (d, d)
        Right singular vectors (rows): the first ``rank`` span the affine hull's
        directions, the others its normal space.
    rank : int
        Number of singular values above ``rtol`` times the largest (rule 2).
    """

    first: np.ndarray
    center: np.ndarray
    centred: np.ndarray
    singular_values: np.ndarray
    basis: np.ndarray
    rank: int


def affine_span(points: np.ndarray, rtol: float) -> AffineSpan:
    """Rules 1 and 2 of this module: drop duplicates, then measure the affine rank.

    Parameters
    ----------
    points : numpy.ndarray, shape (n, d), n >= 1
    rtol : float
        Relative tolerance of the rank test.

    Returns
    -------
    AffineSpan
    """
    first, _ = distinct_rows(points)
    unique = points[first]
    center = unique.mean(axis=0)
    centred = unique - center
    dim = points.shape[1]
    padded = np.vstack([centred, np.zeros((max(0, dim - len(centred)), dim))])
    _, s, vt = np.linalg.svd(padded, full_matrices=False)
    rank = int(np.sum(s > rtol * s[0])) if s[0] > 0.0 else 0
    return AffineSpan(first, center, centred, s, vt, rank)


def _segment_ends(first: np.ndarray, coordinate: np.ndarray) -> np.ndarray:
    """Sorted indices (into the input, via ``first``) of the two ends of a set on a line."""
    return np.unique(first[[np.argmin(coordinate), np.argmax(coordinate)]])


def hull_vertices(points, rtol: float = 1e-9, *, method: str | None = None) -> np.ndarray:
    """Indices of the vertices of the convex hull of a point set of any affine rank.

    The same as ``WrenchHull(points, rtol=rtol).vertices`` (rules 1-4) without
    the facets: the distinct points are projected once onto their affine span
    and hulled there. About twice as fast on the small sets of
    :func:`~workbench.grasp.reduction.hull_contacts` (tactels on a face).

    Parameters
    ----------
    points : array_like, shape (n, d)
    rtol : float, default 1e-9
        Relative tolerance of the rank test.
    method : {"quickhull", "qhull"}, optional
        Hull builder (:func:`hull_method`).

    Returns
    -------
    numpy.ndarray of int
        Sorted indices into ``points``.
    """
    x, _, _ = check_point_set(points, rtol, None, "points")
    method = hull_method(method)
    if len(x) == 0:
        return np.empty(0, dtype=int)
    span = affine_span(x, rtol)
    if span.rank == 0:
        return span.first[:1]
    inside = span.centred @ span.basis[: span.rank].T
    if span.rank == 1:
        return _segment_ends(span.first, inside[:, 0])
    built = quickhull(inside) if method == "quickhull" else None
    if built is None:
        return WrenchHull(x, rtol=rtol, method=method).vertices
    return np.sort(span.first[built.vertices])


class WrenchHull:
    """Convex hull of a finite point set in ``d`` dimensions (wrenches: d = 6).

    Parameters
    ----------
    points : array_like, shape (n, d)
        The points, e.g. primitive wrenches ``[f ; lambda tau]``.
    rtol : float, default 1e-9
        Relative tolerance of the rank test and of the default ``tol``.
    tol : float, optional
        Absolute distance below which the origin counts as on the boundary;
        default ``rtol * max ||x||``.
    method : {"quickhull", "qhull"}, optional
        Builder of full-dimensional hulls (:func:`hull_method`): the compiled
        Quickhull (default, or ``$WORKBENCH_HULL``) or Qhull alone.

    Attributes
    ----------
    points : numpy.ndarray, shape (n, d)
        The input points.
    dim : int
        ``d``.
    affine_rank : int
        Dimension of the affine span (-1 for no points).
    vertices : numpy.ndarray of int
        Indices into ``points`` of the hull's vertices.
    volume : float
        ``d``-dimensional volume; 0 unless ``affine_rank == d``.
    radius : float
        Largest point norm.
    tol : float
        Boundary tolerance in use.
    method : str
        The builder in use.
    qhull_options : str or None
        Options of the Qhull run that built the hull (None when Qhull was not
        needed in ``d`` dimensions: a flat set, or one that
        :func:`~workbench.grasp.quickhull.quickhull` built).

    References
    ----------
    .. [1] Paper 004, Eq. 2-3; paper 002, Eq. 9.
    """

    def __init__(
        self, points, *, rtol: float = 1e-9, tol: float | None = None, method: str | None = None
    ):
        x, self.radius, self.tol = check_point_set(points, rtol, tol, "points")
        self.method = hull_method(method)
        self.points = x
        self.dim = x.shape[1]
        self.rtol = float(rtol)
        self.qhull_options: str | None = None
        self.volume = 0.0
        self._triangulation: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        if len(x) == 0:
            self.affine_rank = -1
            self.vertices = np.empty(0, dtype=int)
            self._raw = (np.empty((0, self.dim)), np.empty(0))
            return
        span = affine_span(x, self.rtol)
        first, center, centred, vt, rank = (
            span.first,
            span.center,
            span.centred,
            span.basis,
            span.rank,
        )
        if rank == self.dim:
            built = self._full(centred, first)
            if built is None:
                rank = self.dim - 1
            else:
                normals, offsets = built
        if rank < self.dim:
            normals, offsets = self._flat(centred, first, vt, rank)
        self.affine_rank = rank
        self._raw = (normals, offsets + normals @ center)

    def __getstate__(self) -> dict:
        """Pickled without :attr:`central_fan`, which is rebuilt on demand and is larger than the hull."""
        state = self.__dict__.copy()
        state.pop("central_fan", None)
        return state

    def _full(self, centred: np.ndarray, first: np.ndarray):
        """Hull of a full-rank set (rule 4); None if every method fails."""
        if self.dim == 1:
            lo, hi = np.min(centred[:, 0]), np.max(centred[:, 0])
            self.vertices = _segment_ends(first, centred[:, 0])
            self.volume = float(hi - lo)
            return np.array([[1.0], [-1.0]]), np.array([hi, -lo])
        built = quickhull(centred) if self.method == "quickhull" else None
        if built is None:
            built = self._qhull(centred)
        if built is None:
            return None
        self.vertices = np.sort(first[built.vertices])
        self.volume = built.volume
        self._triangulation = (first, built.simplices, built.neighbors)
        return built.normals, built.offsets

    def _qhull(self, centred: np.ndarray) -> Triangulation | None:
        """Qhull's hull of a full-rank set, retried with joggling (rule 4); None if both fail."""
        for options in (None, "QJ"):
            try:
                hull = ConvexHull(centred, qhull_options=options)
            except QhullError:
                continue
            self.qhull_options = "default" if options is None else options
            return Triangulation(
                hull.simplices,
                hull.neighbors,
                hull.equations[:, :-1],
                -hull.equations[:, -1],
                np.sort(hull.vertices),
                float(hull.volume),
            )
        return None

    def _flat(self, centred, first, vt, rank):
        """Exact description of a set whose affine span has dimension ``rank``."""
        span, normal_space = vt[:rank].T, vt[rank:]
        if rank > 0:
            sub = WrenchHull(centred @ span, rtol=self.rtol, tol=0.0, method=self.method)
            self.vertices = np.sort(first[sub.vertices])
            sub_normals, sub_offsets = sub._raw
            lifted = sub_normals @ span.T
        else:
            self.vertices = first[:1]
            lifted, sub_offsets = np.empty((0, self.dim)), np.empty(0)
        equalities = np.concatenate([normal_space, -normal_space])
        return (
            np.concatenate([lifted, equalities]),
            np.concatenate([sub_offsets, np.zeros(len(equalities))]),
        )

    # --- facets -----------------------------------------------------------------
    @cached_property
    def _facets(self) -> tuple[np.ndarray, np.ndarray]:
        normals, offsets = self._raw
        if len(normals) == 0:
            return normals, offsets
        scale = max(self.radius, np.finfo(float).tiny)
        key = np.round(np.column_stack([normals, offsets / scale]), 12)
        keep = np.sort(distinct_rows(key)[0])
        return normals[keep], offsets[keep]

    @property
    def normals(self) -> np.ndarray:
        """Unit outward normals of the distinct facet hyperplanes, shape (F, d)."""
        return self._facets[0]

    @property
    def offsets(self) -> np.ndarray:
        """Offsets ``b`` of the facets, ``normals @ x <= offsets`` on the hull, shape (F,)."""
        return self._facets[1]

    # --- measures ---------------------------------------------------------------
    @property
    def is_full_dimensional(self) -> bool:
        """True when the affine rank equals the dimension."""
        return self.affine_rank == self.dim

    @cached_property
    def min_offset(self) -> float:
        """Signed distance from the origin to the nearest facet hyperplane (> 0 inside).

        ``-inf`` for an empty or flat set, which has no interior.
        """
        if not self.is_full_dimensional:
            return -np.inf
        return float(np.min(self._raw[1]))

    @cached_property
    def central_fan(self) -> CentralFan | None:
        """The cones over the boundary simplices (:class:`~workbench.grasp.fan.CentralFan`).

        None unless the hull was built in full dimension and contains the
        origin strictly (:attr:`force_closure`).
        """
        if self._triangulation is None or not self.force_closure:
            return None
        first, simplices, neighbors = self._triangulation
        normals, offsets = self._raw
        vertices = np.transpose(self.points[first[simplices]], (0, 2, 1))
        return CentralFan(vertices, neighbors, normals, offsets, self.min_offset, self.tol)

    @property
    def force_closure(self) -> bool:
        """Origin strictly inside: full-dimensional and every facet farther than ``tol``."""
        return self.min_offset > self.tol

    @property
    def q1(self) -> float:
        """Largest minimum resisted wrench: distance from the origin to the boundary.

        0 when the origin is not strictly inside (paper 004 Eq. 2, paper 002 Eq. 9).
        """
        return self.min_offset if self.force_closure else 0.0

    # --- queries ----------------------------------------------------------------
    def _check_queries(self, x) -> np.ndarray:
        q = np.asarray(x, dtype=float)
        single = q.ndim == 1
        q = q.reshape(1, -1) if single else q
        if q.ndim != 2 or q.shape[1] != self.dim:
            raise ValueError(f"points must have shape (k, {self.dim}), got {np.shape(x)}")
        if not np.all(np.isfinite(q)):
            raise ValueError("points must be finite")
        return q

    def support(self, directions) -> np.ndarray:
        """Support function ``h(u) = max_j u . x_j`` for each row of ``directions``."""
        u = self._check_queries(directions)
        if len(self.vertices) == 0:
            return np.full(len(u), -np.inf)
        return np.max(u @ self.points[self.vertices].T, axis=1)

    def contains(self, x, scale: float = 1.0) -> np.ndarray:
        """Whether each row of ``x`` lies in ``scale * W`` (boundary included, within tolerance).

        Parameters
        ----------
        x : array_like, shape (k, d) or (d,)
        scale : float, default 1
            ``k >= 0``; ``0 * W`` is the origin.

        Returns
        -------
        numpy.ndarray of bool, shape (k,)
        """
        q = self._check_queries(x)
        if scale < 0 or not np.isfinite(scale):
            raise ValueError(f"scale must be finite and >= 0, got {scale}")
        return violation(self.normals, self.limits(scale), q) <= 0.0

    def limits(self, scale: float = 1.0) -> np.ndarray:
        """Facet limits of the membership test ``normals @ x <= limits`` for ``scale * W``.

        ``scale * (b + tol)`` widened by a relative ``1e-12`` of its magnitude, so
        that a point whose gauge is ``g`` is inside ``g W`` despite rounding.
        """
        return facet_limits(self.offsets, self.tol, scale)

    def scale_interval(self, x) -> tuple[np.ndarray, np.ndarray]:
        """The scales ``k >= 0`` with ``x in k W``, as a closed interval per row of ``x``.

        Returns
        -------
        lo, hi : numpy.ndarray, shape (k,)
            ``x in k W`` exactly for ``lo <= k <= hi`` (``hi = inf`` when the
            origin is in ``W``); rows that no scale covers get ``lo = hi = inf``.
        """
        q = self._check_queries(x)
        lo, hi = np.empty(len(q)), np.empty(len(q))
        step = chunk_rows(len(self.normals))
        for start in range(0, len(q), step):
            block = q[start : start + step]
            lo[start : start + len(block)], hi[start : start + len(block)] = scale_interval(
                self.normals @ block.T, self.offsets + self.tol
            )
        return lo, hi

    def gauge(self, x) -> np.ndarray:
        """Minkowski gauge ``min {k >= 0 : x in k W}`` of each row of ``x``.

        ``inf`` where no scale of the hull contains the point (possible only when
        the origin is outside the hull, or for an empty hull). Consistent with
        :meth:`contains`; when the origin is in ``W``, ``x in k W`` for every
        ``k >= gauge(x)``.

        Returns
        -------
        numpy.ndarray, shape (k,)
        """
        return self.scale_interval(x)[0]
