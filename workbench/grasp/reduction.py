"""Exact reduction of contact sets before building a wrench hull.

For a fixed cone edge ``e`` the primitive wrench ``[e ; lambda (p - c) x e]`` is
an affine function of the contact point ``p``. Contacts that share the same
normal (and tangent basis, hence the same edges) therefore contribute, for each
edge, the affine image of their positions, and the convex hull of an affine
image is the image of the convex hull. Only the vertices of the hull of their
positions can be vertices of the grasp wrench space: the others may be dropped
without changing the hull, its facets or its volume. Tactels on one flat face
of a shell all share a normal, so a contact region on a face reduces to the
corners of its outline. The rule holds for the sum-of-forces (L1) space only.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_contacts, as_points
from .hull import distinct_rows, hull_vertices


def hull_contacts(points, normals, tangents=None, *, method: str | None = None) -> np.ndarray:
    """Indices of the contacts that can reach the L1 grasp wrench space.

    Contacts are grouped by identical normal rows (and identical tangent rows
    when ``tangents`` is given); within each group only the vertices of the
    convex hull of the positions are kept (computed in the group's affine span,
    see :func:`~workbench.grasp.hull.hull_vertices`).

    Parameters
    ----------
    points, normals : array_like, shape (n, 3)
    tangents : array_like, shape (n, 3), optional
    method : {"quickhull", "qhull"}, optional
        Hull builder (:func:`~workbench.grasp.hull.hull_method`).

    Returns
    -------
    numpy.ndarray of int
        Sorted indices into ``points``.
    """
    p, n = as_contacts(points, normals)
    key = n if tangents is None else np.column_stack([n, as_points(tangents, "tangents")])
    if len(p) == 0:
        return np.empty(0, dtype=int)
    _, group = distinct_rows(key)
    order = np.argsort(group, kind="stable")
    bounds = np.flatnonzero(np.diff(group[order])) + 1
    kept = []
    for members in np.split(order, bounds):
        if len(members) <= 2:
            kept.append(members)
        else:
            kept.append(members[hull_vertices(p[members], method=method)])
    return np.sort(np.concatenate(kept))
