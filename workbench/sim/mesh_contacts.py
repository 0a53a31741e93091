"""Contacts on a decomposed object, read back on the object's mesh.

A non-convex object is collided as several convex pieces
(:mod:`~workbench.sim.decomposition`), and the engine's closest points are
taken per piece. Where two pieces meet, inside the object, each piece has a
face that is not the object's surface (a sector's cut face, a V-HACD piece's
side). Three errors follow, measured on the planning objects (torus: 32
sector pieces; light bulb: 34):

* a link near a seam gets a closest point on a piece's cut edge or, when it
  presses slightly into the piece, the penetration direction of the cut face:
  normals up to 90 degrees from the surface's (on the torus, 29 % of the
  contacts of the unconstrained search's valid grasps are more than 10 degrees
  from the analytic normal);
* a link that touches one patch of the surface across a seam is counted once
  per piece (up to 21 contacts of one link on the light bulb);
* a link inside the object can be within the contact distance of a cut face
  deep inside it, which hides the penetration.

:func:`contacts_on_mesh` corrects the three: each normal is projected onto the
mesh's normal cone at the contact (the cone spanned by the outward normals of
the faces nearest to the point, so that a contact on an edge or a corner keeps
any normal between its faces' and a contact on a smooth patch gets the
surface's), the contacts of one link that lie within :data:`MERGE_TOL` and
:data:`MERGE_ANGLE_DEG` of each other (directly or through a chain of such
neighbours) become the one nearest to the link, and a point that lies
farther than :data:`INTERNAL_TOL` inside the mesh is on an internal face, its
distance made the penetration it implies. Objects of one piece are returned
unchanged: the engine's closest points on a convex hull are exact.

References
----------
.. [1] C. Ericson, "Real-Time Collision Detection", Morgan Kaufmann, 2005,
   Sec. 5.1 (closest points; the normal cone at a vertex or edge of a polytope).
.. [2] C. L. Lawson, R. J. Hanson, "Solving Least Squares Problems", 1974,
   Ch. 23 (non-negative least squares, the projection onto a polyhedral cone).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import nnls
from scipy.sparse.csgraph import connected_components

from workbench.geometry.mesh_proximity import MeshProximity
from workbench.sim.world import SimObject

__all__ = ["CONE_TOL", "INTERNAL_TOL", "MERGE_ANGLE_DEG", "MERGE_TOL", "contacts_on_mesh"]

#: Faces within this distance of the nearest one span the normal cone, m (above the
#: 0.17 mm by which the sector pieces of the torus stand off its mesh).
CONE_TOL = 2e-4
#: A closest point farther than this inside the mesh lies on a piece's internal face, m.
INTERNAL_TOL = 1e-3
#: Contacts of one link closer than this are one contact, m.
MERGE_TOL = 3e-3
#: ... if their normals also agree within this angle, degrees.
MERGE_ANGLE_DEG = 10.0


def cone_normals(
    proximity: MeshProximity,
    points: np.ndarray,
    normals: np.ndarray,
    nearest: tuple[np.ndarray, np.ndarray],
    tol: float = CONE_TOL,
) -> np.ndarray:
    """Inward normals projected onto the mesh's normal cone at each point.

    The cone at a point is spanned by the outward normals of the faces whose
    distance to the point is within ``tol`` of the nearest face's; the
    projection of the outward normal onto it is a non-negative least-squares
    problem. A normal already inside the cone is returned as it is; one
    pointing away from every face (no projection) gets the nearest face's.

    Parameters
    ----------
    proximity
        Closest-point queries on the closed mesh (m).
    points, normals
        ``(n, 3)`` contact points near the mesh and unit inward normals.
    nearest
        Distance from each point to the mesh, m, and the nearest face
        (:meth:`~workbench.geometry.mesh_proximity.MeshProximity.closest`).
    tol
        m.

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Unit inward normals.
    """
    depth, face = nearest
    faces, starts, closest = proximity.faces_near(points, depth + tol)
    owner = np.repeat(np.arange(len(points)), np.diff(starts))
    gaps = np.linalg.norm(closest - points[owner], axis=1)
    out = np.empty_like(normals)
    for i, normal in enumerate(normals):
        gap, candidates = gaps[starts[i] : starts[i + 1]], faces[starts[i] : starts[i + 1]]
        span = proximity.face_normals[candidates[gap <= gap.min() + tol]].T
        weights, _ = nnls(span, -normal)
        projected = span @ weights
        length = np.linalg.norm(projected)
        out[i] = -projected / length if length > 1e-9 else -proximity.face_normals[face[i]]
    return out


def merged_rows(
    points: np.ndarray,
    normals: np.ndarray,
    links: tuple[str, ...],
    distances: np.ndarray,
    tol: float = MERGE_TOL,
    angle_deg: float = MERGE_ANGLE_DEG,
) -> np.ndarray:
    """Indices of the contacts kept when each link's near-coincident contacts become one.

    Two contacts of one link are neighbours when their points are within
    ``tol`` and their normals within ``angle_deg``; every connected group of
    neighbours keeps its contact of smallest distance.

    Returns
    -------
    numpy.ndarray of int
        Sorted row indices.
    """
    names = np.asarray(links)
    keep = []
    for name in dict.fromkeys(links):
        rows = np.flatnonzero(names == name)
        near = (np.linalg.norm(points[rows, None] - points[None, rows], axis=2) <= tol) & (
            normals[rows] @ normals[rows].T >= np.cos(np.radians(angle_deg))
        )
        if not (near & ~np.eye(len(rows), dtype=bool)).any():  # no contact has a neighbour
            keep.extend(rows)
            continue
        _, group = connected_components(near, directed=False)
        for g in np.unique(group):
            members = rows[group == g]
            keep.append(members[np.argmin(distances[members])])
    return np.sort(np.array(keep, dtype=int))


def contacts_on_mesh(
    obj: SimObject,
    points: np.ndarray,
    normals: np.ndarray,
    links: tuple[str, ...],
    distances: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray]:
    """The engine's closest points on a decomposed object, corrected on its mesh (module docstring).

    Parameters
    ----------
    obj
        The object; its mesh is in the frame of ``points``.
    points, normals
        ``(n, 3)`` closest points on the pieces, m, and unit inward normals.
    links
        ``(n,)`` hand link names.
    distances
        ``(n,)`` signed distances, m (negative: penetration).

    Returns
    -------
    points, normals, links, distances
        The contacts kept: normals in the mesh's normal cone, one contact per
        touching patch of a link, and the distance of a point on an internal
        face lowered by its depth in the object.
    """
    if len(obj.pieces) == 1 or len(points) == 0:
        return points, normals, links, distances
    surface, depth, face = obj.proximity.closest(points)
    inside = np.sum((points - surface) * obj.proximity.face_normals[face], axis=1) < 0
    distances = np.where(inside & (depth > INTERNAL_TOL), distances - depth, distances)
    normals = cone_normals(obj.proximity, points, normals, (depth, face))
    keep = merged_rows(points, normals, links, distances)
    return points[keep], normals[keep], tuple(links[i] for i in keep), distances[keep]
