"""Triangulated convex hulls by a compiled Quickhull that never merges facets.

:class:`~workbench.grasp.hull.WrenchHull` builds its hulls with :func:`quickhull`
and falls back on Qhull when this function refuses a point set. Wrench sets
are full of coplanar points (the ``m`` edges of a linearised friction cone lie
in a 2-plane, so each contact gives a flat ``m``-gon in wrench space); Qhull
spends most of its time merging the facets such points create, whereas a
*placing* triangulation needs no merging at all. On the wrenches of a
150-tactel contact region (224 after the shared-normal reduction, 28,000
boundary simplices) this is 4-7 times faster than Qhull
(``benchmarks/bench_triangulated_hull.py``).

The algorithm (Quickhull [1]_ with the beneath-beyond cone of [2]_):

1. Start from a simplex of ``d + 1`` points chosen greedily (each one the
   farthest from the affine span of the previous ones) and give every other
   point to the facet it lies farthest above (its *outside set*).
2. Repeatedly take the pending facet whose farthest outside point ``p`` is
   farthest, find the facets visible from ``p`` (those it lies more than
   ``tol`` above) by a search from that facet, and replace them by the cone
   from ``p`` over the horizon: one simplex per horizon ridge. A point within
   ``tol`` of a facet's hyperplane does not see it, so coplanar points give
   simplices in the same hyperplane instead of slivers.
3. Each new simplex ``conv(r, p)`` over the horizon ridge ``r`` between the
   visible facet ``F`` and the hidden facet ``G`` gets the hyperplane
   ``a = -d_G a_F + d_F a_G`` (normalised), with ``d_F > tol >= d_G`` the
   signed distances of ``p``: it holds the ridge (on both hyperplanes) and
   ``p`` exactly, is outward (a positive combination of outward normals), and
   needs no linear solve, so a simplex with a tiny height over its ridge gets a
   hyperplane as accurate as its parents'. Neighbours across the other ridges
   of the new simplices are matched by hashing their ``d - 2`` shared
   vertices; the neighbour across ``r`` is ``G``.
4. The outside points of the deleted facets go to the first new facet they lie
   above; the others are inside the new hull and are dropped.
5. Simplices of one flat facet (neighbours each of whose far vertex lies within
   ``tol`` of the other's hyperplane) get one hyperplane, fitted to all of the
   facet's vertices (:func:`_refit`). Without this step the small terms
   ``d_G a_F`` of step 3 tilt the simplices of a large flat facet by up to
   ``tol`` over its width, which moves the distance from the origin to the
   nearest facet (Q1) by about 1e-12 relative.
6. The volume is the signed sum of the cones from an interior point over the
   simplices (:func:`_finish`).

Checks that make :func:`quickhull` refuse the set (return None): a sub-ridge
shared by more than two new simplices or by one, new simplices that are not
connected (a hidden island in the visible region), a hyperplane that leaves
the interior point outside; on the finished hull, a neighbour that is not
reciprocal, a vertex off its simplex's hyperplane or a neighbour's far vertex
above it (local convexity), and a point that is not a vertex above any
hyperplane, each by more than ``CHECK_FACTOR * tol``. Vertices are not tested
against every simplex: a closed hypersurface that is convex across every
ridge bounds a convex body (van Heijenoort's theorem [3]_), so the local test
covers them.

References
----------
.. [1] C. B. Barber, D. P. Dobkin, H. Huhdanpaa, "The Quickhull algorithm for
   convex hulls", ACM TOMS 22(4), 1996.
.. [2] H. Edelsbrunner, "Algorithms in Combinatorial Geometry", Springer 1987,
   Ch. 8 (beneath-beyond; the horizon and the cone over it).
.. [3] J. van Heijenoort, "On locally convex manifolds", Comm. Pure Appl. Math.
   5(3), 1952.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

__all__ = ["PLANE_RTOL", "Triangulation", "quickhull"]

PLANE_RTOL = 1e-11
"""Distance, relative to the largest point norm, below which a point does not see a facet."""

CHECK_FACTOR = 100.0
"""The checks on the finished hull allow ``CHECK_FACTOR`` times the visibility tolerance."""

_OK, _FULL, _BROKEN = 0, 1, 2
"""Status of :func:`_build`: done, out of facet slots, inconsistent (refused)."""

MAX_FACETS = 1 << 23
"""Facet slots (live and recycled) beyond which :func:`quickhull` gives up (about 1 GB in 6-D)."""

_HASH = 0x5851F42D4C957F2D
"""Odd multiplier of the sub-ridge hash (Knuth's MMIX LCG constant)."""


@dataclass(frozen=True)
class Triangulation:
    """Boundary simplices of a convex hull, in Qhull's conventions.

    Attributes
    ----------
    simplices : numpy.ndarray of int, shape (m, d)
        Point indices of each boundary simplex.
    neighbors : numpy.ndarray of int, shape (m, d)
        ``neighbors[s, j]``: the simplex across the ridge opposite vertex ``j``.
    normals : numpy.ndarray, shape (m, d)
        Unit outward normals, ``normals @ x <= offsets`` on the hull; the
        simplices of one flat facet share their row exactly.
    offsets : numpy.ndarray, shape (m,)
    vertices : numpy.ndarray of int
        Sorted indices of the points that are vertices of some simplex.
    volume : float
        ``d``-dimensional volume.
    """

    simplices: np.ndarray
    neighbors: np.ndarray
    normals: np.ndarray
    offsets: np.ndarray
    vertices: np.ndarray
    volume: float


def quickhull(points, tol: float | None = None) -> Triangulation | None:
    """Triangulated convex hull of a full-rank point set (steps 1-6 of the module docstring).

    Parameters
    ----------
    points : array_like, shape (n, d), d >= 2, n > d
        Distinct points whose affine span is the whole space, best centred
        (:class:`~workbench.grasp.hull.WrenchHull` ensures all three).
    tol : float, optional
        Visibility tolerance; default ``PLANE_RTOL`` times the largest point
        norm.

    Returns
    -------
    Triangulation or None
        None when the initial simplex is too flat, the hull needs more than
        ``MAX_FACETS`` facet slots, vertex indices do not fit the sub-ridge
        keys, or a check fails; the caller then needs another method.
    """
    x = np.ascontiguousarray(points, dtype=float)
    n, dim = x.shape
    bits = max(1, int(n - 1).bit_length())
    if dim < 2 or n <= dim or (dim - 2) * bits > 62:
        return None
    limit = PLANE_RTOL * float(np.max(np.linalg.norm(x, axis=1))) if tol is None else float(tol)
    start = _initial_simplex(x)
    interior = x[start].mean(axis=0)
    try:
        normals, offsets = _simplex_facets(x[start])
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(normals)) or np.max(normals @ interior - offsets) >= -limit:
        return None
    status, verts, nbrs, plane, alive, count = _build(x, start, normals, offsets, interior,
                                                     limit, bits, MAX_FACETS)
    if status != _OK:
        return None
    simplices, neighbors, normals, offsets, is_vertex, volume, ok = _finish(
        x, verts, nbrs, plane, alive, count, interior, limit, CHECK_FACTOR * limit)
    if not ok or _highest(x[~is_vertex], normals, offsets) > CHECK_FACTOR * limit:
        return None
    return Triangulation(simplices, neighbors, normals, offsets, np.flatnonzero(is_vertex),
                         float(volume))


def _initial_simplex(x: np.ndarray) -> np.ndarray:
    """Step 1: ``d + 1`` points, each the farthest from the affine span of the previous ones."""
    chosen = [int(np.argmax(np.linalg.norm(x - x.mean(axis=0), axis=1)))]
    residual = x - x[chosen[0]]
    for _ in range(x.shape[1]):
        chosen.append(int(np.argmax(np.linalg.norm(residual, axis=1))))
        direction = residual[chosen[-1]] / np.linalg.norm(residual[chosen[-1]])
        residual = residual - np.outer(residual @ direction, direction)
    return np.array(chosen, dtype=np.int64)


def _simplex_facets(corners: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Outward unit normals and offsets of the facets of a simplex; facet ``i`` omits corner ``i``.

    Column ``i`` of the inverse of ``[corners, 1]`` is the affine function that
    is 1 at corner ``i`` and 0 at the others (a barycentric coordinate).
    """
    barycentric = np.linalg.inv(np.column_stack([corners, np.ones(len(corners))]))
    gradient, constant = barycentric[:-1].T, barycentric[-1]
    scale = np.linalg.norm(gradient, axis=1)
    return -gradient / scale[:, None], constant / scale


@njit(cache=True, nogil=True)
def _grown(a, size):
    """A copy of ``a`` with ``size`` rows, the first ``len(a)`` copied."""
    out = np.empty((size,) + a.shape[1:], a.dtype)
    out[:a.shape[0]] = a
    return out


@njit(cache=True, nogil=True)
def _push(keys, items, size, key, item):
    """Push onto a binary max-heap; returns the new size."""
    i = size
    keys[i], items[i] = key, item
    while i > 0:
        parent = (i - 1) // 2
        if keys[parent] >= keys[i]:
            break
        keys[parent], keys[i] = keys[i], keys[parent]
        items[parent], items[i] = items[i], items[parent]
        i = parent
    return size + 1


@njit(cache=True, nogil=True)
def _pop(keys, items, size):
    """Remove the top of a binary max-heap; returns the new size."""
    size -= 1
    keys[0], items[0] = keys[size], items[size]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        if child + 1 < size and keys[child + 1] > keys[child]:
            child += 1
        if keys[child] <= keys[i]:
            break
        keys[child], keys[i] = keys[i], keys[child]
        items[child], items[i] = items[i], items[child]
        i = child
    return size


@njit(cache=True, nogil=True)
def _build(x, start, normals0, offsets0, interior, tol, bits, max_facets):
    """Steps 1-4 of the module docstring; the facet arrays grow as needed up to ``max_facets``.

    Per facet slot: ``verts`` and ``nbrs`` (the vertex opposite each ridge and
    the facet across it), ``plane`` (unit normal, then offset), ``alive``,
    ``state`` (the step that last classified it, negated if it was hidden
    then; its first outside point; its farthest one) and ``dist`` (the
    farthest outside point's distance; the current apex's distance).

    Returns ``(status, verts, nbrs, plane, alive, count)``; slots ``< count``
    with ``alive`` set are the hull's simplices.
    """
    n, d = x.shape
    capacity = 64 * n + 1024
    verts = np.empty((capacity, d), np.int64)
    nbrs = np.empty((capacity, d), np.int64)
    plane = np.empty((capacity, d + 1))
    alive = np.zeros(capacity, np.bool_)
    state = np.zeros((capacity, 3), np.int64)
    dist = np.zeros((capacity, 2))
    reach = np.zeros(capacity, np.int64)
    free = np.empty(capacity, np.int64)
    queue = np.empty(capacity, np.int64)
    visible = np.empty(capacity, np.int64)
    created = np.empty(capacity, np.int64)
    heap_keys = np.empty(capacity)
    heap_items = np.empty(capacity, np.int64)
    following = np.full(n, -1, np.int64)         # next point in the same outside set
    table = np.zeros((1 << 12, 4), np.int64)     # step, key, facet, position
    ridge = np.empty(d, np.int64)
    work = np.empty((d, d))
    pivots = np.empty(d, np.int64)
    n_free, n_heap, count = 0, 0, d + 1
    for i in range(d + 1):
        k = 0
        for j in range(d + 1):
            if j != i:
                verts[i, k], nbrs[i, k] = start[j], j
                k += 1
        plane[i, :d], plane[i, d], alive[i] = normals0[i], offsets0[i], True
        state[i, 1], state[i, 2] = -1, -1
        for r in range(d):
            for c in range(d):
                work[r, c] = x[verts[i, r], c] - interior[c]
        if _factor(work, pivots) < 0.0:
            verts[i, 0], verts[i, 1] = verts[i, 1], verts[i, 0]
            nbrs[i, 0], nbrs[i, 1] = nbrs[i, 1], nbrs[i, 0]
    corner = np.zeros(n, np.bool_)
    for j in range(d + 1):
        corner[start[j]] = True
    for q in range(n):
        if corner[q]:
            continue
        best, owner = tol, -1
        for f in range(d + 1):
            value = -plane[f, d]
            for c in range(d):
                value += plane[f, c] * x[q, c]
            if value > best:
                best, owner = value, f
        if owner >= 0:
            following[q], state[owner, 1] = state[owner, 1], q
            if best > dist[owner, 0]:
                dist[owner, 0], state[owner, 2] = best, q
    for f in range(d + 1):
        if state[f, 1] >= 0:
            n_heap = _push(heap_keys, heap_items, n_heap, dist[f, 0], f)
    step = 0
    while n_heap > 0:
        top = heap_items[0]
        n_heap = _pop(heap_keys, heap_items, n_heap)
        if not alive[top] or state[top, 1] < 0:
            continue
        step += 1
        apex = state[top, 2]
        # the facets visible from the apex, searched from the one that owns it
        n_visible, n_queue, n_horizon = 0, 1, 0
        queue[0], state[top, 0], dist[top, 1] = top, step, dist[top, 0]
        while n_queue > 0:
            n_queue -= 1
            f = queue[n_queue]
            visible[n_visible] = f
            n_visible += 1
            for j in range(d):
                g = nbrs[f, j]
                mark = state[g, 0]
                if mark != step and mark != -step:
                    value = -plane[g, d]
                    for c in range(d):
                        value += plane[g, c] * x[apex, c]
                    dist[g, 1] = value
                    mark = step if value > tol else -step
                    state[g, 0] = mark
                    if mark == step:
                        queue[n_queue] = g
                        n_queue += 1
                if mark == -step:
                    n_horizon += 1
        if count + n_horizon > capacity:
            capacity = max(2 * capacity, count + n_horizon)
            if capacity > max_facets:
                return _FULL, verts, nbrs, plane, alive, count
            verts, nbrs, plane, alive = (_grown(verts, capacity), _grown(nbrs, capacity),
                                         _grown(plane, capacity), _grown(alive, capacity))
            state, dist, free, queue = (_grown(state, capacity), _grown(dist, capacity),
                                        _grown(free, capacity), _grown(queue, capacity))
            visible, created = _grown(visible, capacity), _grown(created, capacity)
            reach = _grown(reach, capacity)
            alive[count:], state[count:], reach[count:] = False, 0, 0
        size = 1
        while size < 2 * n_horizon * d:
            size *= 2
        if size > len(table):
            table = np.zeros((size, 4), np.int64)
        # the cone from the apex over the horizon
        n_created = 0
        for a in range(n_visible):
            f = visible[a]
            for j in range(d):
                g = nbrs[f, j]
                if state[g, 0] == step:
                    continue
                if n_free > 0:
                    n_free -= 1
                    h = free[n_free]
                else:
                    h = count
                    count += 1
                created[n_created] = h
                n_created += 1
                alive[h] = True
                state[h, 0], state[h, 1], state[h, 2], dist[h, 0] = -step, -1, -1, 0.0
                for c in range(d):
                    verts[h, c], nbrs[h, c] = verts[f, c], -1
                verts[h, j], nbrs[h, j] = apex, g
                for c in range(d):
                    if nbrs[g, c] == f:
                        nbrs[g, c] = h
                if dist[g, 1] >= -tol:
                    for c in range(d + 1):
                        plane[h, c] = plane[g, c]
                else:
                    alpha, beta = -dist[g, 1], dist[f, 1]
                    norm = 0.0
                    for c in range(d + 1):
                        plane[h, c] = alpha * plane[f, c] + beta * plane[g, c]
                    for c in range(d):
                        norm += plane[h, c] * plane[h, c]
                    norm = np.sqrt(norm)
                    for c in range(d + 1):
                        plane[h, c] /= norm
                side = -plane[h, d]
                for c in range(d):
                    side += plane[h, c] * interior[c]
                if not side < 0.0:
                    return _BROKEN, verts, nbrs, plane, alive, count
                # the ridge's vertices, sorted once; each sub-ridge leaves one out
                m = 0
                for c in range(d):
                    if c != j:
                        ridge[m] = verts[h, c]
                        m += 1
                for r in range(1, m):
                    value_r, s = ridge[r], r - 1
                    while s >= 0 and ridge[s] > value_r:
                        ridge[s + 1] = ridge[s]
                        s -= 1
                    ridge[s + 1] = value_r
                for i in range(d):
                    if i == j:
                        continue
                    left_out, key = verts[h, i], 0
                    for r in range(m):
                        if ridge[r] != left_out:
                            key = (key << bits) | ridge[r]
                    slot = ((key * _HASH) >> 17) & (size - 1)
                    while True:
                        if table[slot, 0] != step:
                            table[slot, 0], table[slot, 1] = step, key
                            table[slot, 2], table[slot, 3] = h, i
                            break
                        if table[slot, 1] == key:
                            other = table[slot, 2]
                            if other < 0:
                                return _BROKEN, verts, nbrs, plane, alive, count
                            nbrs[h, i], nbrs[other, table[slot, 3]] = other, h
                            table[slot, 2] = -1
                            break
                        slot = (slot + 1) & (size - 1)
        for a in range(n_created):
            for c in range(d):
                if nbrs[created[a], c] < 0:
                    return _BROKEN, verts, nbrs, plane, alive, count
        # one horizon: the new facets are connected (a hidden island would leave two)
        reach[created[0]], queue[0], n_queue, n_reached = step, created[0], 1, 1
        while n_queue > 0:
            n_queue -= 1
            h = queue[n_queue]
            for c in range(d):
                g = nbrs[h, c]
                if verts[h, c] != apex and reach[g] != step:
                    reach[g] = step
                    queue[n_queue] = g
                    n_queue += 1
                    n_reached += 1
        if n_reached != n_created:
            return _BROKEN, verts, nbrs, plane, alive, count
        # the outside points of the deleted facets go to the first new facet they see
        for a in range(n_visible):
            f = visible[a]
            alive[f] = False
            q = state[f, 1]
            while q >= 0:
                after = following[q]
                if q != apex:
                    for b in range(n_created):
                        h = created[b]
                        value = -plane[h, d]
                        for c in range(d):
                            value += plane[h, c] * x[q, c]
                        if value > tol:
                            following[q], state[h, 1] = state[h, 1], q
                            if value > dist[h, 0]:
                                dist[h, 0], state[h, 2] = value, q
                            break
                q = after
            state[f, 1] = -1
            free[n_free] = f
            n_free += 1
        for b in range(n_created):
            h = created[b]
            if state[h, 1] >= 0:
                if n_heap == len(heap_keys):
                    heap_keys = _grown(heap_keys, 2 * n_heap)
                    heap_items = _grown(heap_items, 2 * n_heap)
                n_heap = _push(heap_keys, heap_items, n_heap, dist[h, 0], h)
    return _OK, verts, nbrs, plane, alive, count


@njit(cache=True, nogil=True)
def _factor(work, pivots):
    """LU factorisation of ``work`` in place, with partial pivoting; returns ``det work``.

    ``pivots[c]`` is the row swapped with row ``c``; the determinant is 0 (and
    the factorisation incomplete) when a pivot is exactly 0.
    """
    d = work.shape[0]
    det = 1.0
    for c in range(d):
        pivot = c
        for r in range(c + 1, d):
            if abs(work[r, c]) > abs(work[pivot, c]):
                pivot = r
        pivots[c] = pivot
        if work[pivot, c] == 0.0:
            return 0.0
        if pivot != c:
            det = -det
            for q in range(d):
                work[c, q], work[pivot, q] = work[pivot, q], work[c, q]
        det *= work[c, c]
        for r in range(c + 1, d):
            factor = work[r, c] / work[c, c]
            work[r, c] = factor
            for q in range(c + 1, d):
                work[r, q] -= factor * work[c, q]
    return det


@njit(cache=True, nogil=True)
def _height(normals, offsets, s, point):
    """Signed distance of ``point`` above the hyperplane of simplex ``s``."""
    value = -offsets[s]
    for c in range(normals.shape[1]):
        value += normals[s, c] * point[c]
    return value


@njit(cache=True, nogil=True)
def _across(neighbors, s, j):
    """Position in its own rows of ``s`` in the neighbour across ridge ``j`` (-1 if not reciprocal)."""
    g = neighbors[s, j]
    for k in range(neighbors.shape[1]):
        if neighbors[g, k] == s:
            return k
    return -1


@njit(cache=True, nogil=True)
def _locally_convex(x, simplices, neighbors, normals, offsets, interior, tol, s):
    """Checks of simplex ``s``: the interior point below its hyperplane, reciprocal neighbours,
    its vertices on its hyperplane and each neighbour's far vertex below it, within ``tol``."""
    if not _height(normals, offsets, s, interior) < 0.0:
        return False
    for j in range(simplices.shape[1]):
        if abs(_height(normals, offsets, s, x[simplices[s, j]])) > tol:
            return False
        back = _across(neighbors, s, j)
        if back < 0 or _height(normals, offsets, s, x[simplices[neighbors[s, j], back]]) > tol:
            return False
    return True


@njit(cache=True, nogil=True, parallel=True)
def _finish(x, verts, nbrs, plane, alive, count, interior, tol, check_tol):
    """The live simplices renumbered, their flat facets refitted (step 5), checked
    (:func:`_locally_convex`) and their cone volumes summed (step 6).

    Returns ``(simplices, neighbors, normals, offsets, is_vertex, volume, ok)``.
    The volume is the sum of the signed ``det(v_j - interior) / d!``: the vertex
    order keeps the orientation of the initial simplex's facets (a new simplex
    takes its visible parent's order with the apex in place of the vertex off
    the horizon ridge), so simplices folded over one another inside a flat
    facet, which inconsistent coplanarity decisions can leave, cancel out.
    """
    n, d = x.shape
    slot = np.full(count, -1, np.int64)
    m = 0
    for f in range(count):
        if alive[f]:
            slot[f] = m
            m += 1
    simplices = np.empty((m, d), np.int64)
    neighbors = np.empty((m, d), np.int64)
    normals = np.empty((m, d))
    offsets = np.empty(m)
    is_vertex = np.zeros(n, np.bool_)
    for f in range(count):
        s = slot[f]
        if s >= 0:
            offsets[s] = plane[f, d]
            for j in range(d):
                simplices[s, j], neighbors[s, j] = verts[f, j], slot[nbrs[f, j]]
                normals[s, j] = plane[f, j]
                is_vertex[verts[f, j]] = True
    for s in range(m):
        for j in range(d):
            if neighbors[s, j] < 0:
                return simplices, neighbors, normals, offsets, is_vertex, 0.0, False
    good = np.ones(m, np.bool_)
    cones = np.zeros(m)
    chunks = 8
    for chunk in prange(chunks):
        work = np.empty((d, d))
        pivots = np.empty(d, np.int64)
        for s in range(chunk * m // chunks, (chunk + 1) * m // chunks):
            good[s] = _locally_convex(x, simplices, neighbors, normals, offsets, interior,
                                      check_tol, s)
            for r in range(d):
                for c in range(d):
                    work[r, c] = x[simplices[s, r], c] - interior[c]
            cones[s] = _factor(work, pivots)
    volume = cones.sum()
    for k in range(2, d + 1):
        volume /= k
    return simplices, neighbors, normals, offsets, is_vertex, volume, good.all()


@njit(cache=True, nogil=True, parallel=True)
def _highest(x, normals, offsets):
    """Largest ``normals @ x - offsets`` over every row of ``x`` and every simplex (-inf for none)."""
    out = np.full(x.shape[0], -np.inf)
    for q in prange(x.shape[0]):
        best = -np.inf
        for s in range(normals.shape[0]):
            best = max(best, _height(normals, offsets, s, x[q]))
        out[q] = best
    return out.max() if x.shape[0] else -np.inf
