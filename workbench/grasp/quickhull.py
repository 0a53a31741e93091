"""Triangulated convex hulls by a compiled Quickhull that never merges facets.

:class:`~workbench.grasp.hull.WrenchHull` builds its hulls with :func:`quickhull`
and falls back on Qhull when this function refuses a point set. Wrench sets
are full of coplanar points (the ``m`` edges of a linearised friction cone lie
in a 2-plane, so each contact gives a flat ``m``-gon in wrench space); Qhull
spends most of its time merging the facets such points create, whereas a
*placing* triangulation needs no merging at all. On the wrenches of a
150-tactel contact region (224 after the shared-normal reduction, 28,000
boundary simplices) this is 11-13 times faster than Qhull, and 8-13 times on
the region sets of ``benchmarks/bench_triangulated_hull.py``.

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
   hyperplane as accurate as its parents'. When ``p`` is coplanar with ``G``
   (``|d_G| <= tol``) the new simplex takes ``G``'s hyperplane unchanged: a flat
   facet keeps the one hyperplane of its first simplex, where the combination
   would tilt each added simplex by up to ``tol`` over its width (enough to
   move the distance from the origin to the nearest facet, Q1, by 1e-12
   relative on tactile-region wrench sets). The neighbour across ``r`` is
   ``G``. Two new simplices over two horizon ridges of one visible facet are
   neighbours across the ridge through the apex and the ridges' common
   ``d - 3`` face; the other neighbours are matched in a hash table by the
   key of their ``d - 2`` shared vertices other than the apex: the sum of
   random 64-bit vertex keys (:func:`vertex_keys`), which needs neither
   sorting nor a bound on the number of points. Two different vertex sets
   with one key would be met four times, which the build refuses (below), so
   a wrong match cannot pass.
4. The outside points of the deleted facets go to the first new facet they lie
   above; the others are inside the new hull and are dropped.
5. The volume is the signed sum of the cones from an interior point over the
   simplices (:func:`_finish`).

Steps 2-4 (:func:`_place`) and the checks and volume of step 5 (:func:`_check`)
are :class:`~workbench.grasp.kernels.Kernel` s: one compiled signature each,
whatever the dimension. Step 1 (:func:`_initial_simplex`) is numpy: compiled,
it took microseconds instead of 0.1-0.2 ms, but its compilation was a third
of the first call's.

Checks that make :func:`quickhull` refuse the set (return None). While it
builds: a sub-ridge key met more than twice in one step or only once, and new
simplices that are not connected (a hidden island in the visible region).
On the finished hull, each with the allowance ``CHECK_FACTOR * tol``: a
neighbour that is not live or does not list the simplex back; a hyperplane
that leaves the interior point outside; two neighbouring simplices either of
whose far vertex lies above the other's hyperplane (local convexity); and a
point that is not a vertex above any hyperplane. A simplex's own vertices lie
on its hyperplane by construction (step 3). Vertices are not tested against
every simplex: a closed hypersurface that is convex across every ridge bounds
a convex body (van Heijenoort's theorem [3]_), so the local test covers them.
Geometric checks are left to the finished hull because it alone is the
answer: a point that a faulty intermediate facet dropped too early is caught
by the last test.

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

import functools
import math
from dataclasses import dataclass

import numpy as np
from numba.core.types import boolean, float64, int32, int64, uint64

from .kernels import array, helper, kernel

__all__ = ["PLANE_RTOL", "Triangulation", "gauss_jordan", "partial_pivot", "quickhull"]

PLANE_RTOL = 1e-11
"""Distance, relative to the largest point norm, below which a point does not see a facet."""

CHECK_FACTOR = 100.0
"""The consistency checks allow ``CHECK_FACTOR`` times the visibility tolerance."""

_OK, _FULL, _BROKEN, _TABLE = 0, 1, 2, 3
"""Status of :func:`_place`: done, out of facet slots, inconsistent (refused), out of table rows."""

MAX_FACETS = 1 << 23
"""Facet slots (live and recycled) beyond which :func:`quickhull` gives up (about 1 GB in 6-D).

The sub-ridge hash table of a build adds a quarter of that, of which only the
rows its largest horizon needs are ever touched.
"""

SLOTS_PER_POINT = 128
"""Facet slots per point of the first attempt (the 224-wrench region set uses about 125)."""

KEY_SEED = 0x5EED
"""Seed of the random vertex keys whose sums identify sub-ridges (:func:`vertex_keys`)."""


@dataclass(frozen=True)
class Triangulation:
    """Boundary simplices of a convex hull, in Qhull's conventions.

    Attributes
    ----------
    simplices : numpy.ndarray of int32, shape (m, d)
        Point indices of each boundary simplex.
    neighbors : numpy.ndarray of int32, shape (m, d)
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
    """Triangulated convex hull of a full-rank point set (steps 1-5 of the module docstring).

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
        ``MAX_FACETS`` facet slots, or a check fails; the caller then needs
        another method.
    """
    x = np.ascontiguousarray(points, dtype=float)
    n, dim = x.shape
    if dim < 2 or n <= dim:
        return None
    limit = PLANE_RTOL * float(np.max(np.linalg.norm(x, axis=1))) if tol is None else float(tol)
    start, normals, offsets, interior, ok = _initial_simplex(x, limit)
    if not ok:
        return None
    keys, capacity = vertex_keys(n), min(SLOTS_PER_POINT * n + 1024, MAX_FACETS)
    while True:
        status, topo, geo, alive, count = _build(
            x, start, normals, offsets, interior, limit, keys, capacity
        )
        if status != _FULL or capacity == MAX_FACETS:
            break
        capacity = min(4 * capacity, MAX_FACETS)
    if status != _OK:
        return None
    simplices, neighbors, normals, offsets, is_vertex, volume, ok = _finish(
        x, topo, geo, alive, count, interior, CHECK_FACTOR * limit
    )
    if not ok:
        return None
    return Triangulation(
        simplices, neighbors, normals, offsets, np.flatnonzero(is_vertex), float(volume)
    )


def vertex_keys(n: int) -> np.ndarray:
    """Random 64-bit keys of ``n`` points, fixed by ``KEY_SEED``.

    The key of a vertex set is the sum of its vertices' keys modulo ``2**64``
    (Zobrist hashing): it does not depend on the order of the vertices, and
    the key of a set with one vertex left out is one subtraction away.
    """
    return _key_table(max(10, int(n - 1).bit_length()))[:n]


@functools.cache
def _key_table(bits: int) -> np.ndarray:
    """``2**bits`` vertex keys (one table per size class, so a call costs no generator)."""
    keys = np.random.default_rng(KEY_SEED).integers(0, 2**64, size=1 << bits, dtype=np.uint64)
    keys.setflags(write=False)
    return keys


_POINTS = array(float64, 2, readonly=True)
"""Type of the point array the kernels read (C-contiguous float64, read-only or not)."""


def _initial_simplex(x, tol):
    """Step 1: ``d + 1`` points, each the farthest from the affine span of the previous ones.

    Returns ``(start, normals, offsets, interior, ok)``: the points' indices,
    the outward unit normals and offsets of the simplex's facets (facet ``i``
    omits corner ``i``), its centroid, and False if the simplex is too flat
    (its centroid within ``tol`` of a facet, or a zero pivot). Column ``i`` of
    the inverse of ``[corners, 1]`` is the affine function that is 1 at corner
    ``i`` and 0 at the others (a barycentric coordinate); its gradient is the
    inward normal of facet ``i``. The inverse is by Gauss-Jordan elimination
    (:func:`_gauss_jordan_rows`).

    numpy, not compiled: compiling it cost about a third of the first
    call's compilation. Each sum adds its terms one at a time from 0.0, in
    the order of a loop over the points and then the coordinates
    (:func:`_running_sums`; ``np.add.reduce`` along the rows, which the
    numpy documentation says is plain addition, for the mean and the
    centroid), so every value is rounded exactly as by such loops.
    """
    n, d = x.shape
    start = np.zeros(d + 1, np.int64)
    flat = (start, np.zeros((d + 1, d)), np.zeros(d + 1), np.zeros(d), False)
    mean = np.add.reduce(x / n, axis=0, initial=0.0)
    centred = x - mean
    start[0] = max(_first_largest(_running_sums(centred * centred), -1.0)[0], 0)
    residual = x - x[start[0]]
    for k in range(1, d + 1):
        q, best = _first_largest(_running_sums(residual * residual), -1.0)
        start[k] = max(q, 0)
        if best <= 0.0:  # every point in the span so far (or overflow: not a number)
            return flat
        direction = residual[q] / math.sqrt(best)
        along = _running_sums(residual * direction)
        residual -= along[:, None] * direction
    size = d + 1
    work = np.zeros((size, 2 * size))
    work[:, :d] = x[start]
    work[:, d] = 1.0
    work[:, size:] = np.eye(size)
    interior = np.add.reduce(x[start] / size, axis=0, initial=0.0)
    rows = work.tolist()
    if _gauss_jordan_rows(rows, size) == 0.0:
        return flat
    work = np.array(rows)
    gradients = np.ascontiguousarray(work[:d, size:].T)  # row i: column i of the inverse
    scale = np.sqrt(_running_sums(gradients * gradients))
    normals = -gradients / scale[:, None]
    offsets = work[d, size:] / scale
    height = _running_sums(normals * interior) - offsets
    ok = bool(np.all(np.isfinite(height) & (height < -tol)))
    return start, normals, offsets, interior, ok


def _running_sums(terms):
    """``0.0 + terms[q, 0] + terms[q, 1] + ...`` for each row ``q``, added left to right.

    A reduction along the rows of a C-ordered array, which numpy does by
    plain addition, one row after another (pairwise summation is only ever
    used along the contiguous axis).
    """
    return np.add.reduce(np.ascontiguousarray(terms.T), axis=0, initial=0.0)


def _first_largest(values, floor):
    """``(index, value)`` of the first largest of ``values`` above ``floor``, ``(-1, floor)`` if none.

    What a loop that keeps the running maximum with ``>`` finds (NaN never wins).
    """
    best = np.fmax.reduce(values, initial=floor)
    if not best > floor:
        return -1, floor
    return int(np.argmax(values == best)), float(best)


def _gauss_jordan_rows(work, rows):
    """:func:`gauss_jordan` on Python floats: the same pivots, operations and roundings.

    The compiled :func:`gauss_jordan` serves compiled callers, this one
    :func:`_initial_simplex`, which would otherwise need it compiled (on
    a matrix of 7 rows, lists of floats are faster than numpy's row
    operations). ``work`` is a list of rows, reduced in place.
    """
    determinant = 1.0
    for c in range(rows):
        pivot, largest = c, abs(work[c][c])
        for r in range(c + 1, rows):
            if abs(work[r][c]) > largest:
                pivot, largest = r, abs(work[r][c])
        work[c], work[pivot] = work[pivot], work[c]  # their columns before c are 0
        value = work[c][c]
        if value == 0.0:
            return 0.0
        determinant *= abs(value)
        work[c] = [entry / value for entry in work[c]]
        for r in range(rows):
            factor = work[r][c]
            if r != c and factor != 0.0:
                work[r] = [entry - factor * top for entry, top in zip(work[r], work[c])]
    return determinant


@helper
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


@helper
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


def _build(x, start, normals0, offsets0, interior, tol, keys, capacity):
    """Steps 1-4 of the module docstring in ``capacity`` facet slots.

    A facet slot is one row of ``geo`` (unit normal, offset, and the step that
    last classified it, negated if it was hidden then) and one row of ``topo``
    (int32: the ``d`` vertices; the ``d`` neighbours, neighbour ``j`` across
    the ridge opposite vertex ``j``; the first outside point; the farthest
    one; the step that last reached it in the connectivity search; one column
    of padding), plus the farthest outside point's distance ``far`` and
    ``alive``. In 6-D either row is 64 bytes, one cache line: the visibility
    search reads the ``geo`` rows of neighbours in no particular order, one
    line each, and the ``topo`` rows only of the facets found visible. The
    arrays are allocated here, uninitialised, and filled by the compiled
    :func:`_place`, which allocates nothing (every numpy allocation a kernel
    makes, and a reshape, is a compilation of its own, with its own machine
    code); a slot is written in full when it is created, so only the memory of
    the slots in use is ever touched (each fresh page costs a page fault;
    zeroing the whole capacity cost about a sixth of the time on the
    224-wrench region set). When the slots (or the heap of pending facets, as
    long) run out the build stops with ``_FULL`` and :func:`quickhull` starts
    again with more: the arrays never grow, which keeps this function one
    compilation (growing them compiled a copy routine per array type). The
    sub-ridge hash table has as many rows as there are slots, rounded up to
    a power of 2 (zeros, so its pages too are touched only when used; each
    step uses as many as it needs); a step that needs more (none of the test
    sets' did) stops the build with ``_TABLE``, and it starts again here
    with as many as that step needed. The table's size does not change which
    ridges are matched, only where they are stored.

    ``keys`` are the points' :func:`vertex_keys` (``uint64``). A failed
    combinatorial check (module docstring) returns ``_BROKEN``; the geometric
    ones are :func:`_finish`'s.

    Returns ``(status, topo, geo, alive, count)``; slots ``< count`` with
    ``alive`` set are the hull's simplices.
    """
    n, d = x.shape
    rows = _table_rows(capacity)
    corner = np.zeros(n, np.bool_)
    corner[start] = True
    while True:
        topo = np.empty((capacity, 2 * d + 4), np.int32)
        geo = np.empty((capacity, d + 2))
        alive = np.empty(capacity, np.bool_)
        lists = np.empty((5, capacity), np.int64)  # free, queue, visible, created, heap items
        values = np.empty((2, capacity))  # far, heap keys
        following = np.full(n, -1, np.int64)  # next point in the same outside set
        table = np.zeros((rows, 4), np.int64)  # step, key, facet, position
        status, count = _place(
            x,
            start,
            normals0,
            offsets0,
            interior,
            tol,
            keys,
            topo,
            geo,
            alive,
            lists,
            values,
            following,
            corner,
            table,
            np.empty(d, np.int64),
            np.empty((d, d)),
        )
        if status != _TABLE:
            return status, topo, geo, alive, count
        rows = count  # the rows the step needed


def _table_rows(capacity: int) -> int:
    """Rows of the first sub-ridge hash table of a build with ``capacity`` facet slots."""
    return 1 << (capacity - 1).bit_length()


@kernel(
    _POINTS,
    array(int64, 1, True),
    array(float64, 2, True),
    array(float64, 1, True),
    array(float64, 1, True),
    float64,
    array(uint64, 1, True),
    array(int32, 2),
    array(float64, 2),
    array(boolean, 1),
    array(int64, 2),
    array(float64, 2),
    array(int64, 1),
    array(boolean, 1, True),
    array(int64, 2),
    array(int64, 1),
    array(float64, 2),
)
def _place(
    x,
    start,
    normals0,
    offsets0,
    interior,
    tol,
    keys,
    topo,
    geo,
    alive,
    lists,
    values,
    following,
    corner,
    table,
    own,
    work,
):  # pragma: no cover - compiled
    """The loop of :func:`_build` in the arrays it allocated; returns ``(status, count)``.

    ``own`` holds the new simplex over each ridge of a facet, ``work`` is
    ``d x d`` scratch, ``corner`` marks the initial simplex's points,
    ``table`` (zeros) is the hash table of sub-ridges: a step with ``r``
    horizon ridges uses its first ``2 r d`` rows, rounded up to a power of 2,
    and when they are more than it has the build stops with ``_TABLE`` and
    that number in place of ``count``.
    """
    n, d = x.shape
    capacity = len(topo)
    head, farthest, reach = 2 * d, 2 * d + 1, 2 * d + 2
    free, queue, visible, created, heap_items = lists[0], lists[1], lists[2], lists[3], lists[4]
    far, heap_keys = values[0], values[1]
    n_free, count = 0, d + 1
    n_heap = np.int64(0)  # not a literal: one compilation of _push, _pop
    for i in range(d + 1):
        k = 0
        for j in range(d + 1):
            if j != i:
                topo[i, k], topo[i, d + k] = start[j], j
                k += 1
        for c in range(d):
            geo[i, c] = normals0[i, c]
        geo[i, d], geo[i, d + 1] = offsets0[i], 0.0
        topo[i, head], topo[i, farthest], topo[i, reach], far[i], alive[i] = -1, -1, 0, 0.0, True
        if _cone(x, topo, i, interior, work, d) < 0.0:
            topo[i, 0], topo[i, 1] = topo[i, 1], topo[i, 0]
            topo[i, d], topo[i, d + 1] = topo[i, d + 1], topo[i, d]
    for q in range(n):
        if corner[q]:
            continue
        best, owner = tol, -1
        for f in range(d + 1):
            value = _height(geo, f, x[q], d)
            if value > best:
                best, owner = value, f
        if owner >= 0:
            following[q], topo[owner, head] = topo[owner, head], q
            if best > far[owner]:
                far[owner], topo[owner, farthest] = best, q
    for f in range(d + 1):
        if topo[f, head] >= 0:
            n_heap = _push(heap_keys, heap_items, n_heap, far[f], f)
    step = 0
    while n_heap > 0:
        top = heap_items[0]
        n_heap = _pop(heap_keys, heap_items, n_heap)
        if not alive[top] or topo[top, head] < 0:
            continue
        step += 1
        apex = topo[top, farthest]
        point = x[apex]
        # the facets visible from the apex, searched from the one that owns it
        n_visible, n_queue, n_horizon = 0, 1, 0
        queue[0], geo[top, d + 1] = top, step
        while n_queue > 0:
            n_queue -= 1
            f = queue[n_queue]
            visible[n_visible] = f
            n_visible += 1
            for j in range(d):
                g = np.int64(topo[f, d + j])  # one compilation of _height
                mark = geo[g, d + 1]
                if mark != step and mark != -step:
                    mark = step if _height(geo, g, point, d) > tol else -step
                    geo[g, d + 1] = mark
                    if mark == step:
                        queue[n_queue] = g
                        n_queue += 1
                if mark == -step:
                    n_horizon += 1
        if count + n_horizon > capacity:
            return _FULL, count
        size = 1
        while size < 2 * n_horizon * d:
            size *= 2
        if size > len(table):
            return _TABLE, size
        # the cone from the apex over the horizon
        n_created = 0
        for a in range(n_visible):
            f = visible[a]
            above = _height(geo, f, point, d)
            total = np.uint64(0)  # key of f's vertex set
            for c in range(d):
                total += keys[topo[f, c]]
            for j in range(d):
                g = np.int64(topo[f, d + j])
                if geo[g, d + 1] == step:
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
                topo[h, head], topo[h, farthest], topo[h, reach], far[h] = -1, -1, 0, 0.0
                for c in range(d):
                    topo[h, c], topo[h, d + c] = topo[f, c], -1
                topo[h, j], topo[h, d + j] = apex, g
                below = _height(geo, g, point, d)
                if below >= -tol:
                    for c in range(d + 1):
                        geo[h, c] = geo[g, c]
                else:
                    norm = 0.0
                    for c in range(d + 1):
                        geo[h, c] = above * geo[g, c] - below * geo[f, c]
                    for c in range(d):
                        norm += geo[h, c] * geo[h, c]
                    norm = math.sqrt(norm)
                    for c in range(d + 1):
                        geo[h, c] /= norm
                geo[h, d + 1] = -step
                for c in range(d):
                    if topo[g, d + c] == f:
                        topo[g, d + c] = h
                        break
                own[j] = h
                for i in range(d):
                    if i == j:
                        continue
                    if geo[topo[f, d + i], d + 1] == -step:
                        # ridge i of f is on the horizon too: its cone is the neighbour
                        if i < j:
                            topo[h, d + i], topo[own[i], d + j] = own[i], h
                        continue
                    # f's vertices but j and i: what h shares with its neighbour across i
                    key = np.int64(total - keys[topo[f, j]] - keys[topo[f, i]])
                    slot = key & (size - 1)
                    while True:
                        if table[slot, 0] != step:
                            table[slot, 0], table[slot, 1] = step, key
                            table[slot, 2], table[slot, 3] = h, i
                            break
                        if table[slot, 1] == key:
                            other, at = table[slot, 2], table[slot, 3]
                            if other < 0:
                                return _BROKEN, count
                            topo[h, d + i], topo[other, d + at] = other, h
                            table[slot, 2] = -1
                            break
                        slot = (slot + 1) & (size - 1)
        for a in range(n_created):
            for c in range(d):
                if topo[created[a], d + c] < 0:
                    return _BROKEN, count
        # one horizon: the new facets are connected (a hidden island would leave two)
        topo[created[0], reach], queue[0], n_queue, n_reached = step, created[0], 1, 1
        while n_queue > 0:
            n_queue -= 1
            h = queue[n_queue]
            for c in range(d):
                g = topo[h, d + c]
                if topo[h, c] != apex and topo[g, reach] != step:
                    topo[g, reach] = step
                    queue[n_queue] = g
                    n_queue += 1
                    n_reached += 1
        if n_reached != n_created:
            return _BROKEN, count
        # the outside points of the deleted facets go to the first new facet they see
        for a in range(n_visible):
            f = visible[a]
            alive[f] = False
            q = topo[f, head]
            while q >= 0:
                after = following[q]
                if q != apex:
                    for b in range(n_created):
                        h = created[b]
                        value = _height(geo, h, x[q], d)
                        if value > tol:
                            following[q], topo[h, head] = topo[h, head], q
                            if value > far[h]:
                                far[h], topo[h, farthest] = value, q
                            break
                q = after
            topo[f, head] = -1
            free[n_free] = f
            n_free += 1
        for b in range(n_created):
            h = created[b]
            if topo[h, head] >= 0:
                if n_heap == capacity:
                    return _FULL, count
                n_heap = _push(heap_keys, heap_items, n_heap, far[h], h)
    return _OK, count


@helper
def partial_pivot(work, c, rows, columns):
    """Swap into row ``c`` of ``work`` the row ``c .. rows - 1`` of largest ``|work[r, c]|``.

    Only columns ``c .. columns - 1`` are swapped: in elimination the earlier
    ones are zero in those rows. Returns the index of the row swapped in
    (``c`` if none was).
    """
    pivot, largest = c, abs(work[c, c])
    for r in range(c + 1, rows):
        if abs(work[r, c]) > largest:
            pivot, largest = r, abs(work[r, c])
    if pivot != c:
        for q in range(c, columns):
            work[c, q], work[pivot, q] = work[pivot, q], work[c, q]
    return pivot


@helper
def gauss_jordan(work, rows):
    """Reduce ``[A, B]`` (``work``, ``A`` square of ``rows`` rows) in place to ``[I, A^-1 B]``.

    Gauss-Jordan elimination with partial pivoting. Returns ``|det A|``, the
    product of the pivots' magnitudes, or 0 at the first zero pivot (``work``
    is then left half reduced).
    """
    columns = work.shape[1]
    determinant = 1.0
    for c in range(rows):
        partial_pivot(work, c, rows, columns)
        if work[c, c] == 0.0:
            return 0.0
        value = work[c, c]
        determinant *= abs(value)
        for q in range(columns):
            work[c, q] /= value
        for r in range(rows):
            if r != c and work[r, c] != 0.0:
                factor = work[r, c]
                for q in range(columns):
                    work[r, q] -= factor * work[c, q]
    return determinant


@helper
def _det(work, d):
    """``det work`` (``d x d``) by Gaussian elimination with partial pivoting (overwrites it)."""
    det = 1.0
    for c in range(d):
        if partial_pivot(work, c, d, d) != c:
            det = -det
        if work[c, c] == 0.0:
            return 0.0
        det *= work[c, c]
        inverse = 1.0 / work[c, c]
        for r in range(c + 1, d):
            factor = work[r, c] * inverse
            for q in range(c + 1, d):
                work[r, q] -= factor * work[c, q]
    return det


@helper
def _cone(x, simplices, s, interior, work, d):
    """``det(x[simplices[s]] - interior)``: ``d!`` times a cone's signed volume (uses ``work``)."""
    for r in range(d):
        corner = simplices[s, r]
        for c in range(d):
            work[r, c] = x[corner, c] - interior[c]
    return _det(work, d)


@helper
def _height(planes, s, point, d):
    """Signed distance of ``point`` above hyperplane ``s`` (row: unit normal, then offset)."""
    value = -planes[s, d]
    for c in range(d):
        value += planes[s, c] * point[c]
    return value


def _finish(x, topo, geo, alive, count, interior, check_tol):
    """The live simplices renumbered, checked, and their cone volumes summed (step 5).

    Returns ``(simplices, neighbors, normals, offsets, is_vertex, volume,
    ok)``, the first two as ``int32`` like Qhull's. ``ok`` is False if a
    neighbour is not live or does not list the simplex back, a hyperplane
    leaves ``interior`` outside, two neighbouring simplices are not locally
    convex (the vertex of either that is off their shared ridge more than
    ``check_tol`` above the other's hyperplane), or a point that is not a
    vertex lies more than ``check_tol`` above a hyperplane. The volume is the
    sum of the signed ``det(v_j - interior) / d!``: the vertex order keeps the
    orientation of the initial simplex's facets (a new simplex takes its
    visible parent's order with the apex in place of the vertex off the
    horizon ridge), so simplices folded over one another inside a flat facet,
    which inconsistent coplanarity decisions can leave, cancel out.

    The arrays are allocated here and filled by the compiled :func:`_check`.
    It is serial: as a parallel loop its threads spin-waited for
    cores that other processes held, which made the hull of a 2-contact
    grasp a hundred times slower on a busy machine
    (``benchmarks/bench_under_load.py`` measures the ratio).
    """
    n, d = x.shape
    live = np.flatnonzero(alive[:count])
    slot = np.full(count, -1, np.int64)
    slot[live] = np.arange(len(live))
    simplices = np.empty((len(live), d), np.int32)
    neighbors = np.empty((len(live), d), np.int32)
    normals = np.empty((len(live), d))
    offsets = np.empty(len(live))
    is_vertex = np.zeros(n, np.bool_)
    volume, ok = _check(
        x,
        topo,
        geo,
        live,
        slot,
        interior,
        check_tol,
        simplices,
        neighbors,
        normals,
        offsets,
        is_vertex,
        np.empty((d, d)),
    )
    return simplices, neighbors, normals, offsets, is_vertex, volume, ok


@kernel(
    _POINTS,
    array(int32, 2, True),
    array(float64, 2),
    array(int64, 1, True),
    array(int64, 1, True),
    array(float64, 1, True),
    float64,
    array(int32, 2),
    array(int32, 2),
    array(float64, 2),
    array(float64, 1),
    array(boolean, 1),
    array(float64, 2),
)
def _check(
    x,
    topo,
    geo,
    live,
    slot,
    interior,
    check_tol,
    simplices,
    neighbors,
    normals,
    offsets,
    is_vertex,
    work,
):  # pragma: no cover - compiled
    """Fill the arrays :func:`_finish` allocated; returns ``(volume, ok)``.

    ``live`` are the slots of the live simplices in order, ``slot`` their new
    numbers (-1 for a dead slot), ``work`` is ``d x d`` scratch.
    """
    n, d = x.shape
    m = len(live)
    for s in range(m):
        f = live[s]
        for c in range(d):
            normals[s, c] = geo[f, c]
        offsets[s] = geo[f, d]
        for j in range(d):
            simplices[s, j], neighbors[s, j] = topo[f, j], slot[topo[f, d + j]]
            if neighbors[s, j] < 0:
                return 0.0, False
            is_vertex[simplices[s, j]] = True
    volume, carry = 0.0, 0.0  # Neumaier's compensated sum
    for s in range(m):
        f = live[s]
        if _height(geo, f, interior, d) >= 0.0:
            return 0.0, False
        for j in range(d):
            t = neighbors[s, j]
            at = 0
            while at < d - 1 and neighbors[t, at] != s:
                at += 1
            if neighbors[t, at] != s or _height(geo, f, x[simplices[t, at]], d) > check_tol:
                return 0.0, False
        cone = _cone(x, simplices, s, interior, work, d)
        total = volume + cone
        if abs(volume) >= abs(cone):
            carry += (volume - total) + cone
        else:
            carry += (cone - total) + volume
        volume = total
    volume += carry
    for q in range(n):
        if not is_vertex[q]:
            for s in range(m):
                if _height(geo, live[s], x[q], d) > check_tol:
                    return 0.0, False
    for k in range(2, d + 1):
        volume /= k
    return volume, True
