"""A compiled, triangulating Quickhull against Qhull on tactile-region wrench sets.

Run from the repository root::

    python benchmarks/bench_triangulated_hull.py [--regions N] [--seed S]

Why. Q2 of a 150-tactel contact region needs the whole 6-D hull of its wrenches;
after the shared-normal reduction (:mod:`workbench.grasp.reduction`) about 224
wrenches remain, every one a vertex, with about 17,000 distinct facet
hyperplanes (28,000 simplices). Qhull (``scipy.spatial.ConvexHull``, what
:class:`~workbench.grasp.hull.WrenchHull` uses) takes most of its time merging
coplanar facets: the eight wrenches of one linearised friction cone lie in a
2-plane. This script measures an alternative that needs no merging, kept here,
outside the package, until it passes the robustness work listed at the end of
its output; it prints its time beside Qhull's on the same sets, in one process,
with the largest differences in volume and in Q1 (distance from the origin to
the nearest facet) and the number of sets on which its checks refused the
result (a caller would then use Qhull).

The algorithm:

1. Start from a simplex of ``d + 1`` points chosen greedily (each one the
   farthest from the affine span of the previous ones) and give every other
   point to the facet it lies farthest above (its *outside set*).
2. Repeatedly take the pending facet whose farthest outside point ``p`` is
   farthest, find the facets visible from ``p`` (those it lies more than
   ``tol`` above) by a search from that facet, and replace them by the cone
   from ``p`` over the horizon: one simplex per horizon ridge. A point within
   ``tol`` of a facet's hyperplane does not see it, so coplanar points give
   simplices in the same hyperplane (a placing triangulation) instead of
   slivers.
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
   above; the others are inside the new hull (a point that sees a deleted
   facet and is outside the new hull sees a new facet, by the combination in
   step 3) and are dropped.

Checks that refuse the result: a sub-ridge shared by more than two new
simplices or by one, new simplices that are not connected (a hidden island in
the visible region), a new hyperplane that leaves the interior point outside;
on the finished hull, a neighbour that is not reciprocal, a vertex off its
hyperplane or a neighbour's far vertex above it, and any input point above any
hyperplane, by more than ``CHECK_FACTOR * tol``.

References
----------
.. [1] C. B. Barber, D. P. Dobkin, H. Huhdanpaa, "The Quickhull algorithm for
   convex hulls", ACM TOMS 22(4), 1996.
.. [2] H. Edelsbrunner, "Algorithms in Combinatorial Geometry", Springer 1987,
   Ch. 8 (beneath-beyond; the horizon and the cone over it).
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit, prange
from scipy.spatial import ConvexHull

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_grasp_quality import MU, shell_region, timed  # noqa: E402

from workbench.grasp import primitive_wrenches  # noqa: E402
from workbench.grasp.reduction import hull_contacts  # noqa: E402

PLANE_RTOL = 1e-11
"""Distance, relative to the largest centred point norm, below which a point does not see a facet."""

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
        Unit outward normals, ``normals @ x <= offsets`` on the hull.
    offsets : numpy.ndarray, shape (m,)
    vertices : numpy.ndarray of int
        Sorted indices of the points that are vertices of some simplex.
    volume : float
        ``d``-dimensional volume: the signed sum of the cones over the simplices
        from an interior point (see :func:`_finish`).
    """

    simplices: np.ndarray
    neighbors: np.ndarray
    normals: np.ndarray
    offsets: np.ndarray
    vertices: np.ndarray
    volume: float


def quickhull(points: np.ndarray, tol: float | None = None) -> Triangulation | None:
    """Triangulated convex hull of a full-rank point set (steps 1-4 of the module docstring).

    Parameters
    ----------
    points : numpy.ndarray, shape (n, d), d >= 2, n > d
        Distinct points whose affine span is the whole space, best centred.
    tol : float, optional
        Visibility tolerance; default ``PLANE_RTOL`` times the largest point
        norm.

    Returns
    -------
    Triangulation or None
        None when the initial simplex is too flat, the hull needs more than
        ``MAX_FACETS`` facet slots, vertex indices do not fit the sub-ridge
        keys, or a consistency check fails.
    """
    x = np.ascontiguousarray(points, dtype=float)
    n, dim = x.shape
    bits = max(1, int(n - 1).bit_length())
    if dim < 2 or n <= dim or (dim - 2) * bits > 62:
        return None
    limit = PLANE_RTOL * float(np.max(np.linalg.norm(x, axis=1))) if tol is None else tol
    start = _initial_simplex(x)
    interior = x[start].mean(axis=0)
    normals, offsets = _simplex_facets(x[start])
    if np.max(normals @ interior - offsets) >= -limit:
        return None
    status, verts, nbrs, plane, alive, count = _build(x, start, normals, offsets, interior,
                                                     limit, bits, MAX_FACETS)
    if status != _OK:
        return None
    simplices, neighbors, normals, offsets, is_vertex, volume, ok = _finish(
        x, verts, nbrs, plane, alive, count, interior, CHECK_FACTOR * limit)
    if not ok or _highest(x, normals, offsets) > CHECK_FACTOR * limit:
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


@njit(cache=False, nogil=True)
def _grown(a, size):
    """A copy of ``a`` with ``size`` rows, the first ``len(a)`` copied."""
    out = np.empty((size,) + a.shape[1:], a.dtype)
    out[:a.shape[0]] = a
    return out


@njit(cache=False, nogil=True)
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


@njit(cache=False, nogil=True)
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


@njit(cache=False, nogil=True)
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
        if _det(work) < 0.0:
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


@njit(cache=False, nogil=True)
def _det(work):
    """``det work`` by Gaussian elimination with partial pivoting (overwrites ``work``)."""
    d = work.shape[0]
    det = 1.0
    for c in range(d):
        pivot = c
        for r in range(c + 1, d):
            if abs(work[r, c]) > abs(work[pivot, c]):
                pivot = r
        if work[pivot, c] == 0.0:
            return 0.0
        if pivot != c:
            det = -det
            for q in range(c, d):
                work[c, q], work[pivot, q] = work[pivot, q], work[c, q]
        det *= work[c, c]
        for r in range(c + 1, d):
            factor = work[r, c] / work[c, c]
            for q in range(c + 1, d):
                work[r, q] -= factor * work[c, q]
    return det


@njit(cache=False, nogil=True)
def _locally_convex(x, simplices, neighbors, normals, offsets, tol, s):
    """Checks of simplex ``s``: reciprocal neighbours, its vertices on its hyperplane and
    each neighbour's far vertex below it, within ``tol``."""
    d = simplices.shape[1]
    for j in range(d):
        value = -offsets[s]
        for c in range(d):
            value += normals[s, c] * x[simplices[s, j], c]
        if abs(value) > tol:
            return False
        g, back = neighbors[s, j], -1
        if g < 0:
            return False
        for k in range(d):
            if neighbors[g, k] == s:
                back = k
        if back < 0:
            return False
        value = -offsets[s]
        for c in range(d):
            value += normals[s, c] * x[simplices[g, back], c]
        if value > tol:
            return False
    return True


@njit(cache=False, nogil=True, parallel=True)
def _finish(x, verts, nbrs, plane, alive, count, apex, tol):
    """The live simplices renumbered, checked (:func:`_locally_convex`), their cone volumes summed.

    Returns ``(simplices, neighbors, normals, offsets, is_vertex, volume, ok)``.
    The volume is the sum of the signed ``det(v_j - apex) / d!``: the vertex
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
    good = np.ones(m, np.bool_)
    cones = np.zeros(m)
    chunks = 8
    for chunk in prange(chunks):
        work = np.empty((d, d))
        for s in range(chunk * m // chunks, (chunk + 1) * m // chunks):
            good[s] = _locally_convex(x, simplices, neighbors, normals, offsets, tol, s)
            for r in range(d):
                for c in range(d):
                    work[r, c] = x[simplices[s, r], c] - apex[c]
            cones[s] = _det(work)
    volume = cones.sum()
    for k in range(2, d + 1):
        volume /= k
    return simplices, neighbors, normals, offsets, is_vertex, volume, good.all()


@njit(cache=False, nogil=True, parallel=True)
def _highest(x, normals, offsets):
    """Largest ``normals @ x - offsets`` over every point and simplex (the global check)."""
    m, d = normals.shape
    out = np.full(x.shape[0], -np.inf)
    for q in prange(x.shape[0]):
        best = -np.inf
        for s in range(m):
            value = -offsets[s]
            for c in range(d):
                value += normals[s, c] * x[q, c]
            best = max(best, value)
        out[q] = best
    return out.max()


def region_sets(rng, count):
    """(label, distinct wrenches) of tactile regions of 50-200 tactels, with and without reduction.

    The first region has 150 tactels, the issue's case.
    """
    sets = []
    for i in range(count):
        p, n = shell_region(rng, int(rng.integers(50, 201)) if i else 150)
        for reduce in (True, False):
            keep = hull_contacts(p, n) if reduce else np.arange(len(p))
            w = np.unique(primitive_wrenches(p[keep], n[keep], mu=MU, center_of_mass=np.zeros(3)),
                          axis=0)
            sets.append((f"{len(p)} tactels{' reduced' if reduce else ''}", w))
    return sets


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--regions", type=int, default=6)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    sets = region_sets(np.random.default_rng(args.seed), args.regions)
    start = time.perf_counter()
    quickhull(sets[0][1] - sets[0][1].mean(axis=0))
    print(f"compilation {time.perf_counter() - start:.1f} s")
    print(f"{'set':>22} {'wrenches':>8} {'simplices':>9} {'ours ms':>8} {'Qhull ms':>9} "
          f"{'ratio':>6} {'|dV|/V':>8} {'|dQ1|/Q1':>9}")
    refused = 0
    for label, w in sets:
        centred = w - w.mean(axis=0)
        ours_t, ours = timed(quickhull, centred, repeat=3)
        qhull_t, reference = timed(ConvexHull, centred, repeat=3)
        if ours is None:
            refused += 1
            print(f"{label:>22} {len(w):>8} refused by the checks; Qhull {1e3 * qhull_t:.1f} ms")
            continue
        q1 = np.min(ours.offsets + ours.normals @ w.mean(axis=0))
        q1_ref = np.min(-reference.equations[:, -1] + reference.equations[:, :-1] @ w.mean(axis=0))
        print(f"{label:>22} {len(w):>8} {len(ours.simplices):>9} {1e3 * ours_t:>8.1f} "
              f"{1e3 * qhull_t:>9.1f} {qhull_t / ours_t:>6.1f} "
              f"{abs(ours.volume - reference.volume) / reference.volume:>8.1e} "
              f"{abs(q1 - q1_ref) / abs(q1_ref):>9.1e}")
    print(f"refused: {refused} of {len(sets)}")
    print("Before this can replace Qhull in WrenchHull: tests against Qhull (hypothesis, d = 2-6, "
          "degenerate sets), a bound on how far the combined hyperplanes drift, and the time of "
          "the global check (every point against every simplex) brought down.")


if __name__ == "__main__":
    main()
