"""Exact membership of many points in a scaled convex hull, by walking its central fan.

When the origin is strictly inside a full-dimensional hull ``W``, the cones
from the origin over its boundary simplices (its triangulated facets) cover
the space: every point ``x`` lies in the cone of some simplex ``s`` with vertices
``v_1 ... v_d``, that is ``x = V_s beta`` with ``beta >= 0``. Such a ``beta`` is a
certificate of membership that needs no other facet: by convexity (the origin
and the ``v_j`` are in ``W``), ``x`` lies in ``(sum_j beta_j) W``. A violated facet
hyperplane is a certificate of the opposite. Locating the cone of each point is
a visibility walk in the fan: from the simplex of the previous point, step
across the ridge opposite the most negative ``beta_j`` until ``beta >= 0``. Points
taken in an order in which nearby directions follow each other (see
:class:`~workbench.grasp.task.TaskWrenchSet`) are usually located where the
walk starts, so a point costs a few dozen multiply-adds instead of one dot
product per facet.

Rounding is accounted for in both certificates, and the answer is the same as
the float64 test of every facet (:meth:`WrenchHull.contains`):

- inside: the residual ``r = x - V_s beta`` of the computed coefficients,
  bounded per simplex by ``||I - V_s V_s^-1||_F`` and the rounding of the
  product, is covered by the inscribed ball of radius ``eps`` (the distance
  from the origin to the nearest facet), so ``x`` is in
  ``(sum beta + ||r|| / eps) W``; a point is declared inside only when that
  factor is below ``k (1 - 1e-9)``;
- outside: the facet's value must exceed its limit (the limit of
  :meth:`WrenchHull.limits`) by ``1e-9 (||x|| + k R)`` (``R`` the largest vertex
  norm), far above the rounding of either computation;
- points left undecided by the margins, and points whose walk is longer
  than ``max_steps``, are returned as undecided for the caller's exact test.

The facets that wrench sets are full of are triangulated (by
:mod:`~workbench.grasp.quickhull` or by Qhull), and a triangulation can contain
simplices of zero volume; the walk leaves such a simplex across a
ridge chosen by a seeded pseudo-random step, which also breaks the cycles a
deterministic walk can fall into in a triangulation that is not Delaunay.

References
----------
.. [1] O. Devillers, S. Pion, M. Teillaud, "Walking in a triangulation",
   Int. J. Found. Comput. Sci. 13(2), 2002 (visibility walk).
.. [2] C. B. Barber, D. P. Dobkin, H. Huhdanpaa, "The Quickhull algorithm for
   convex hulls", ACM TOMS 22(4), 1996 (triangulated output, option ``Qt``).
"""

from __future__ import annotations

import numpy as np
from numba.core.types import boolean, float64, int8, int64

from .halfspaces import facet_limits
from .kernels import array, kernel
from .quickhull import gauss_jordan

__all__ = ["CentralFan"]

_MARGIN = 1e-9
"""Relative margin of both certificates; points nearer the boundary are left to the exact test."""

_DEGENERATE = 1e-12
"""A simplex is degenerate when ``|det V| <= 1e-12 prod_j ||v_j||`` (Hadamard's bound)."""

INSIDE, OUTSIDE, UNDECIDED = 1, 0, -1
"""States returned by :meth:`CentralFan.locate`."""


@kernel(
    array(float64, 2, True),
    array(float64, 1, True),
    float64,
    array(float64, 3, True),
    array(float64, 1, True),
    array(boolean, 1, True),
    array(int64, 2, True),
    array(float64, 2, True),
    array(float64, 1, True),
    float64,
    float64,
    float64,
    int64,
    array(int8, 1),
)
def _walk(
    x,
    norms,
    ball,
    inverses,
    residual,
    degenerate,
    neighbors,
    normals,
    limits,
    eps,
    k,
    slack,
    max_steps,
    state,
):  # pragma: no cover - compiled
    """Walk every point of ``x`` in turn from where the previous one was located; fill ``state``.

    ``ball``: norms at most this are inside (the inscribed ball of ``k W``);
    ``limits``: facet limits of ``k W`` per simplex; ``slack``: the absolute
    part of the outside margin; the other arrays as in :class:`CentralFan`.
    """
    dim = x.shape[1]
    beta = np.empty(dim)
    simplex = 0
    seed = 1
    for i in range(x.shape[0]):
        if norms[i] <= ball:
            state[i] = 1
            continue
        state[i] = -1
        margin = _MARGIN * norms[i] + slack
        for _ in range(max_steps):
            value = 0.0
            for c in range(dim):
                value += normals[simplex, c] * x[i, c]
            if value - limits[simplex] > margin:
                state[i] = 0
                break
            if degenerate[simplex]:
                # a zero-volume cone holds no point: leave it across a random ridge
                seed = (seed * 6364136223846793005 + 1442695040888963407) & 0x7FFFFFFFFFFFFFFF
                simplex = neighbors[simplex, (seed >> 33) % dim]
                continue
            lowest, opposite = np.inf, 0
            for j in range(dim):
                b = 0.0
                for c in range(dim):
                    b += inverses[simplex, j, c] * x[i, c]
                beta[j] = b
                if b < lowest:
                    lowest, opposite = b, j
            if lowest >= 0.0:
                total = 0.0
                for j in range(dim):
                    total += beta[j]
                if total + residual[simplex] * norms[i] / eps <= k * (1.0 - _MARGIN):
                    state[i] = 1
                break
            simplex = neighbors[simplex, opposite]


@kernel(array(float64, 3, True), array(float64, 3), array(boolean, 1), array(float64, 1))
def _invert(vertices, inverses, degenerate, residual):  # pragma: no cover - compiled
    """Gauss-Jordan inverses with partial pivoting of many small matrices, with error bounds.

    LAPACK (``numpy.linalg.inv``) spends about 2 microseconds of call overhead on
    each 6 x 6 matrix, seven times the arithmetic; a hull has about a thousand.
    A matrix is degenerate when ``|det| = prod |pivots|`` is at most
    ``_DEGENERATE`` times the product of its column norms (Hadamard's bound),
    or has a zero pivot. ``residual`` bounds ``||x - V (V^-1 x)|| / ||x||`` for
    the computed inverse: twice ``||I - V V^-1||_F`` plus ``d`` unit roundoffs
    of ``||V||_F ||V^-1||_F`` for the product.
    """
    count, dim = vertices.shape[0], vertices.shape[1]
    work = np.empty((dim, 2 * dim))
    unit = np.finfo(np.float64).eps
    for s in range(count):
        size = 1.0
        for j in range(dim):
            column = 0.0
            for c in range(dim):
                column += vertices[s, c, j] ** 2
            size *= np.sqrt(column)
        for r in range(dim):
            for c in range(dim):
                work[r, c] = vertices[s, r, c]
                work[r, dim + c] = 1.0 if r == c else 0.0
        determinant = gauss_jordan(work, dim)
        degenerate[s] = determinant <= _DEGENERATE * size
        if degenerate[s]:
            inverses[s] = 0.0
            residual[s] = np.inf
            continue
        error, norm_v, norm_inv = 0.0, 0.0, 0.0
        for r in range(dim):
            for c in range(dim):
                inverses[s, r, c] = work[r, dim + c]
                norm_v += vertices[s, r, c] ** 2
                norm_inv += work[r, dim + c] ** 2
        for r in range(dim):
            for c in range(dim):
                product = 1.0 if r == c else 0.0
                for q in range(dim):
                    product -= vertices[s, r, q] * inverses[s, q, c]
                error += product * product
        residual[s] = 2.0 * (np.sqrt(error) + dim * unit * np.sqrt(norm_v * norm_inv))


class CentralFan:
    """The cones from the origin over the boundary simplices of a hull containing it.

    Parameters
    ----------
    vertices : numpy.ndarray, shape (m, d, d)
        Vertex coordinates of each boundary simplex, one vertex per column.
    neighbors : numpy.ndarray of int, shape (m, d)
        ``neighbors[s, j]``: the simplex across the ridge opposite vertex ``j``
        of ``s`` (Qhull's convention for ``neighbors``).
    normals, offsets : numpy.ndarray, shapes (m, d) and (m,)
        Hyperplane of each simplex, ``normals @ x <= offsets`` on the hull, unit
        normals, ``offsets > 0``.
    eps : float
        Distance from the origin to the nearest facet hyperplane, > 0.
    tol : float
        Boundary tolerance of the hull's membership test (:attr:`WrenchHull.tol`).

    Notes
    -----
    Build it with :attr:`WrenchHull.central_fan`, which also guarantees the
    preconditions (full dimension, origin strictly inside).
    """

    def __init__(
        self,
        vertices: np.ndarray,
        neighbors: np.ndarray,
        normals: np.ndarray,
        offsets: np.ndarray,
        eps: float,
        tol: float,
    ):
        self.vertices = np.ascontiguousarray(vertices, dtype=float)
        self.neighbors = np.ascontiguousarray(neighbors, dtype=np.int64)
        self.normals = np.ascontiguousarray(normals, dtype=float)
        self.offsets = np.ascontiguousarray(offsets, dtype=float)
        self.eps, self.tol = float(eps), float(tol)
        self.radius = float(np.max(np.linalg.norm(self.vertices, axis=1)))
        count = len(self.vertices)
        self.inverses = np.empty_like(self.vertices)
        self.degenerate = np.empty(count, dtype=np.bool_)
        self.residual = np.empty(count)
        _invert(self.vertices, self.inverses, self.degenerate, self.residual)

    def locate(
        self, x: np.ndarray, norms: np.ndarray, k: float, *, max_steps: int = 64
    ) -> np.ndarray:
        """Whether each row of ``x`` is in ``k W``: 1 inside, 0 outside, -1 undecided.

        Parameters
        ----------
        x : numpy.ndarray, shape (n, d)
            Points, best in an order in which nearby directions follow each other.
        norms : numpy.ndarray, shape (n,)
            Their Euclidean norms.
        k : float
            Scale, > 0.
        max_steps : int, default 64
            Longest walk per point before it is left undecided.

        Returns
        -------
        numpy.ndarray of int8, shape (n,)
        """
        limits = facet_limits(self.offsets, self.tol, k)
        state = np.empty(len(x), dtype=np.int8)
        ball = k * self.eps * (1.0 - _MARGIN)
        _walk(
            np.ascontiguousarray(x, dtype=float),
            np.ascontiguousarray(norms, dtype=float),
            ball,
            self.inverses,
            self.residual,
            self.degenerate,
            self.neighbors,
            self.normals,
            limits,
            self.eps,
            float(k),
            _MARGIN * k * self.radius,
            int(max_steps),
            state,
        )
        return state
