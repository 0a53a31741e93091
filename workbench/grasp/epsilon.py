"""Q1 (epsilon quality) and force closure without the whole convex hull.

A contact region of many tactels gives a wrench set whose hull has tens of
thousands of facets, yet Q1 depends only on the facet nearest the origin.
:func:`epsilon_quality` finds that facet by a cutting-plane (support point)
iteration on a growing subset ``S`` of the wrenches ``W``:

1. ``S`` starts as the extreme points of ``W`` along the coordinate axes and
   the principal axes of ``W`` (both signs), completed, if needed, by the
   points farthest from the affine span of ``S`` until ``S`` is full-rank.
   Nothing is random, so the result is a function of the input alone.
2. :func:`~workbench.grasp.quickhull.quickhull` (or Qhull, should it refuse
   the set) builds ``conv(S)`` (small). Its facets ``a_f . x <= b_f`` with the
   lowest offsets are checked against the support function of the full set,
   ``h_W(a_f) = max_i a_f . w_i`` (one small matrix product); every point that
   lies beyond one of these facets by more than ``1e-12`` of the largest point
   norm joins ``S``.
3. The iteration stops when the facet of ``conv(S)`` with the lowest offset
   ``b*`` is supported by ``W``: ``h_W(a*) <= b* + 1e-12 max ||w||``.

Exactness. ``conv(S)`` is inside ``conv(W)``, so ``h_S <= h_W`` everywhere.
When ``b* > 0`` the origin is inside ``conv(S)`` and ``b* = min_u h_S(u)``
over unit ``u`` (the distance from the origin to the boundary of ``conv(S)``),
hence ``Q1(W) = min_u h_W(u) >= b*``; and ``Q1(W) <= h_W(a*) <= b* +`` the
support tolerance. The hyperplane of ``a*`` holds ``d`` affinely independent
points of ``S`` and supports ``W``, so it is the nearest facet of ``conv(W)``
and ``b*`` is the offset that the full hull would report, up to rounding.
When ``b* <= tol``, either the origin is outside ``conv(W)`` or
``min_u h_W(u) <= h_W(a*) <= tol`` up to the same tolerance: either way the
full hull's rule (:class:`~workbench.grasp.hull.WrenchHull`, rule 5) says "not
force closure", and so does this one. Each round adds a point of ``W`` that is
not yet in ``S`` (it lies beyond a facet of ``conv(S)``), so the iteration ends
after at most ``|W|`` rounds, with ``S = W`` in the worst case.

Degenerate sets follow :class:`~workbench.grasp.hull.WrenchHull` exactly: the
same duplicate removal and rank test (rank below the dimension: Q1 = 0, not
force closure), and, should Qhull fail on a subset or make no progress, the
answer of the full :class:`WrenchHull`.

References
----------
.. [1] Paper 004, Eq. 2 (Q1); paper 002, Eq. 9 (``eps_GWS``).
.. [2] C. Ferrari, J. Canny, "Planning optimal grasps", ICRA 1992 (Q1 as the
   distance from the origin to the boundary of the wrench space).
.. [3] J. E. Kelley, "The cutting-plane method for solving convex programs",
   J. SIAM 8(4), 1960.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from .hull import AffineSpan, WrenchHull, affine_span, check_point_set, hull_method
from .quickhull import quickhull

SUPPORT_RTOL = 1e-12
"""Support tolerance relative to the largest point norm (step 3 of the iteration)."""

FACETS_PER_ROUND = 32
"""Facets of ``conv(S)`` with the lowest offsets checked against ``W`` per round."""


@dataclass(frozen=True)
class EpsilonQuality:
    """Q1 and force closure of a wrench set, with the facet that decides them.

    Attributes
    ----------
    q1 : float
        Distance from the origin to the boundary of ``conv(W)``; 0 when the
        origin is not strictly inside.
    force_closure : bool
        Origin strictly inside (farther than ``tol`` from every facet).
    normal : numpy.ndarray, shape (d,)
        Unit outward normal of the facet of ``conv(W)`` that decides: in force
        closure the facet nearest the origin, i.e. the wrench direction the
        grasp resists least; otherwise a facet that leaves the origin outside
        or on the boundary (not necessarily the most violated one). NaN when
        ``conv(W)`` has no interior.
    offset : float
        Signed distance from the origin to that facet's hyperplane (> 0 on the
        inner side): Q1 in force closure, at most ``tol`` otherwise, ``-inf``
        without interior.
    subset : numpy.ndarray of int
        Sorted indices of the wrenches whose hull settled the answer.
    """

    q1: float
    force_closure: bool
    normal: np.ndarray
    offset: float
    subset: np.ndarray


def epsilon_quality(
    wrenches, *, rtol: float = 1e-9, tol: float | None = None, method: str | None = None
) -> EpsilonQuality:
    """Q1 and force closure of ``conv(wrenches)`` by a cutting-plane iteration.

    Gives the values of ``WrenchHull(wrenches).q1`` and ``.force_closure``
    (see the module docstring for the proof) while building only the hull of a
    small subset; the cost depends on the facets near the origin, not on the
    size of the whole hull.

    Parameters
    ----------
    wrenches : array_like, shape (n, d)
        Points, e.g. primitive wrenches ``[f ; lambda tau]`` (d = 6).
    rtol : float, default 1e-9
        Relative tolerance of the rank test and of the default ``tol``.
    tol : float, optional
        Distance below which the origin counts as on the boundary; default
        ``rtol * max ||w||`` (as :class:`WrenchHull`).
    method : {"quickhull", "qhull"}, optional
        Builder of the subsets' hulls (:func:`~workbench.grasp.hull.hull_method`).

    Returns
    -------
    EpsilonQuality

    References
    ----------
    .. [1] Paper 004, Eq. 2; paper 002, Eq. 9.
    """
    x, radius, limit = check_point_set(wrenches, rtol, tol, "wrenches")
    method = hull_method(method)
    dim = x.shape[1]
    if len(x) == 0:
        return _without_interior(dim, np.empty(0, dtype=int))
    span = affine_span(x, rtol)
    if span.rank < dim:
        return _without_interior(dim, np.sort(span.first))
    if dim < 2:
        return _from_full_hull(x, rtol, limit, method)
    found = _cutting_planes(span, rtol, SUPPORT_RTOL * radius, method)
    if found is None:
        return _from_full_hull(x, rtol, limit, method)
    subset, normal, offset = found
    closure = offset > limit
    return EpsilonQuality(
        q1=offset if closure else 0.0,
        force_closure=closure,
        normal=normal,
        offset=offset,
        subset=np.sort(span.first[subset]),
    )


def _without_interior(dim: int, subset: np.ndarray) -> EpsilonQuality:
    """The answer for a set without a ``d``-dimensional interior."""
    return EpsilonQuality(
        q1=0.0, force_closure=False, normal=np.full(dim, np.nan), offset=-np.inf, subset=subset
    )


def _from_full_hull(x: np.ndarray, rtol: float, tol: float, method: str) -> EpsilonQuality:
    """The answer read from the whole :class:`WrenchHull` (fallback and d = 1)."""
    hull = WrenchHull(x, rtol=rtol, tol=tol, method=method)
    if not hull.is_full_dimensional:
        return _without_interior(x.shape[1], hull.vertices)
    nearest = int(np.argmin(hull.offsets))
    return EpsilonQuality(
        q1=hull.q1,
        force_closure=hull.force_closure,
        normal=hull.normals[nearest],
        offset=hull.min_offset,
        subset=hull.vertices,
    )


def _spanning_subset(span: AffineSpan, rtol: float) -> np.ndarray | None:
    """Step 1: extreme points along the axes and principal axes, completed to full rank.

    The rank of the subset is tested against ``rtol`` times the largest
    singular value of the whole set. Returns indices into ``span.centred``, or
    None if no full-rank subset was found.
    """
    c, dim = span.centred, span.centred.shape[1]
    directions = np.vstack([np.eye(dim), span.basis])
    projections = c @ directions.T
    subset = np.unique(np.concatenate([projections.argmax(axis=0), projections.argmin(axis=0)]))
    floor = rtol * span.singular_values[0]
    for _ in range(dim + 1):
        sub = c[subset] - c[subset].mean(axis=0)
        padded = np.vstack([sub, np.zeros((max(0, dim - len(sub)), dim))])
        _, s, vt = np.linalg.svd(padded, full_matrices=False)
        rank = int(np.sum(s > floor))
        if rank == dim:
            return subset
        residual = np.linalg.norm((c - c[subset].mean(axis=0)) @ vt[rank:].T, axis=1)
        farthest = int(np.argmax(residual))
        if farthest in subset:
            return None
        subset = np.union1d(subset, farthest)
    return None


def _facet_planes(points: np.ndarray, method: str) -> tuple[np.ndarray, np.ndarray] | None:
    """Facet hyperplanes ``normals @ x <= offsets`` of a full-rank set; None if no hull is found.

    The compiled :func:`~workbench.grasp.quickhull.quickhull` (on the set
    centred on its mean) first, Qhull if it refuses the set: on the subsets of
    a few hundred wrenches of many contacts Qhull spends tens of milliseconds
    merging coplanar facets, each round. With ``method="qhull"`` Qhull alone.
    """
    center = points.mean(axis=0)
    built = quickhull(points - center) if method == "quickhull" else None
    if built is not None:
        return built.normals, built.offsets + built.normals @ center
    try:
        hull = ConvexHull(points)
    except QhullError:
        return None
    return hull.equations[:, :-1], -hull.equations[:, -1]


def _cutting_planes(span: AffineSpan, rtol: float, support_tol: float, method: str):
    """Steps 2-3: grow ``S`` until its nearest facet supports the whole set.

    Returns (indices into ``span.centred``, unit normal, offset about the
    original origin), or None when Qhull fails or the iteration stalls.
    """
    c = span.centred
    subset = _spanning_subset(span, rtol)
    if subset is None:
        return None
    while True:
        planes = _facet_planes(c[subset], method)
        if planes is None:
            return None
        normals, centred_offsets = planes
        offsets = centred_offsets + normals @ span.center
        count = min(FACETS_PER_ROUND, len(offsets))
        lowest = np.argpartition(offsets, count - 1)[:count]
        lowest = lowest[np.argsort(offsets[lowest], kind="stable")]
        values = normals[lowest] @ c.T
        beyond = values.argmax(axis=1)
        excess = values[np.arange(count), beyond] - centred_offsets[lowest]
        if excess[0] <= support_tol:
            nearest = lowest[0]
            return subset, normals[nearest], float(offsets[nearest])
        new = np.setdiff1d(beyond[excess > support_tol], subset)
        if len(new) == 0:
            return None
        subset = np.union1d(subset, new)
