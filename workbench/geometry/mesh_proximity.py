"""Closest points on a triangle mesh, for many small queries against one mesh.

:func:`trimesh.proximity.closest_point` answers a query in three steps: the
distance to the nearest vertex (a k-d tree of the vertices) bounds the
distance to the surface, the triangles' r-tree gives the faces within that
bound of each point, and the nearest of those faces wins, near-ties broken by
the faces' normals. It builds the k-d tree again on every call (1.2 ms for the
5,500 vertices of the light bulb) and spends about 0.7 ms on small arrays,
while reading the contacts of a closing back on the object's mesh asks about
a handful of points thousands of times per search.

:class:`MeshProximity` keeps the r-tree and the triangles of one mesh and a
k-d tree of points on its surface (the vertices that faces use and random
points on the faces), whose nearest point to a query bounds the query's
distance to the surface more tightly than the nearest vertex (the long faces
of a tool's handle have vertices only at its ends, so the vertex bound makes
most faces of the handle candidates: 1,224 for 8 points on the hammer). It
answers with the same numbers as trimesh:

* the candidates of a point are the faces whose bounding boxes meet the box
  of half-width ``sqrt(b**2 + 2 m) + m`` around it, ``b`` the bound and ``m``
  trimesh's margin (``tol.merge``, 1e-8): they include every face whose
  squared distance is below ``b**2 + 2 m``, hence trimesh's nearest face and,
  whenever trimesh's tie test could fire, its runner-up;
* trimesh replaces its nearest face by the runner-up's (by their normals)
  when the two squared distances differ by less than ``m`` and both exceed
  ``m``; where that test cannot fire and the nearest face is unique, the face,
  its closest point and its distance are taken here, from the same arithmetic
  (:func:`trimesh.triangles.closest_point` and the row dot products give every
  row the same bits whatever the rest of the batch);
* every other point (a tie, or a face that could be replaced) is passed to
  :func:`trimesh.proximity.closest_point`, whose rule then decides.

References
----------
.. [1] C. Ericson, "Real-Time Collision Detection", Morgan Kaufmann, 2005,
   Sec. 5.1.5 (closest point on a triangle).
"""

from __future__ import annotations

import numpy as np
import trimesh
from scipy.spatial import cKDTree
from trimesh.constants import tol as trimesh_tol

__all__ = ["MeshProximity"]

#: Squared-distance margin (m^2) beyond the squared bound within which faces are candidates:
#: twice trimesh's tie margin, so that a runner-up within that margin is always one.
TIE_MARGIN = 2 * trimesh_tol.merge


class MeshProximity:
    """Closest-point queries on one mesh, its search trees built once.

    Parameters
    ----------
    mesh
        The mesh (not changed afterwards).
    spacing
        Mean spacing of the points on the surface (the vertices and one random point per
        ``spacing**2`` of area, at most 20 per face) whose nearest to a query bounds its
        distance to the surface, m.

    Notes
    -----
    The r-tree is the mesh's own (``mesh.triangles_tree``), which does not
    survive pickling; build a :class:`MeshProximity` where it is used.
    """

    def __init__(self, mesh: trimesh.Trimesh, spacing: float = 2e-3):
        self.mesh = mesh
        self.triangles = np.array(mesh.triangles)
        self.face_normals = np.array(mesh.face_normals)
        self._faces = mesh.triangles_tree
        # at most 20 points per face: a larger object gets a looser bound, not a larger tree
        count = min(int(np.ceil(mesh.area / spacing**2)), 20 * len(mesh.faces))
        samples = trimesh.sample.sample_surface(mesh, count, seed=0)[0]
        # only points on the surface bound the distance to it: not a vertex that no face uses
        self._samples = cKDTree(np.concatenate([mesh.vertices[mesh.referenced_vertices], samples]))

    def faces_near(
        self, points: np.ndarray, reach: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Faces whose bounding boxes meet a box around each point, and their closest points to it.

        Parameters
        ----------
        points
            ``(n, 3)`` query points, m.
        reach
            ``(n,)`` half-widths of the boxes, m.

        Returns
        -------
        faces : numpy.ndarray of int
            Face indices, point after point, each point's in the r-tree's order.
        starts : numpy.ndarray of int
            ``(n + 1,)`` offsets: point ``i``'s faces are ``faces[starts[i]:starts[i + 1]]``.
        closest : numpy.ndarray
            ``(len(faces), 3)`` the closest point of each face to its query point.
        """
        points = np.asarray(points, dtype=np.float64)
        half = np.asarray(reach, dtype=np.float64).reshape(-1, 1)
        faces, counts = self._faces.intersection_v(points - half, points + half)
        faces, counts = np.asarray(faces, dtype=np.int64), np.asarray(counts, dtype=np.int64)
        starts = np.concatenate([[0], np.cumsum(counts)])
        owner = np.repeat(np.arange(len(points)), counts)
        closest = trimesh.triangles.closest_point(self.triangles[faces], points[owner])
        return faces, starts, closest

    def closest(self, points) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Closest points on the mesh, distances and faces, as :func:`trimesh.proximity.closest_point` gives them.

        Parameters
        ----------
        points
            ``(n, 3)`` query points, m.

        Returns
        -------
        closest : numpy.ndarray
            ``(n, 3)`` closest points on the surface, m.
        distance : numpy.ndarray
            ``(n,)`` unsigned distances, m.
        face : numpy.ndarray of int
            ``(n,)`` the face of each closest point.
        """
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        if len(points) == 0:
            return np.empty((0, 3)), np.empty(0), np.empty(0, dtype=np.int64)
        # every face nearer than the bound plus the margin is a candidate (module docstring)
        bound = np.sqrt(self._samples.query(points)[0] ** 2 + TIE_MARGIN) + trimesh_tol.merge
        faces, starts, on_face = self.faces_near(points, bound)
        if np.any(np.diff(starts) == 0):  # no candidate: not a bound (a surface point off its face)
            return trimesh.proximity.closest_point(self.mesh, points)
        owner = np.repeat(np.arange(len(points)), np.diff(starts))
        offset = points[owner] - on_face
        squared = trimesh.util.diagonal_dot(offset, offset)
        lowest = np.minimum.reduceat(squared, starts[:-1])
        nearest = squared == lowest[owner]
        second = np.minimum.reduceat(np.where(nearest, np.inf, squared), starts[:-1])
        # trimesh breaks a near-tie of its two nearest faces by their normals, where both
        # distances exceed its margin; the candidates hold every face that could be the second
        tied = (np.add.reduceat(nearest, starts[:-1]) > 1) | (
            (lowest > trimesh_tol.merge) & (second - lowest < trimesh_tol.merge)
        )
        pick = np.flatnonzero(nearest & ~tied[owner])
        closest = np.empty_like(points)
        distance = np.empty(len(points))
        face = np.empty(len(points), dtype=np.int64)
        clear = ~tied
        closest[clear], face[clear] = on_face[pick], faces[pick]
        distance[clear] = squared[pick] ** 0.5
        if tied.any():
            closest[tied], distance[tied], face[tied] = trimesh.proximity.closest_point(
                self.mesh, points[tied]
            )
        return closest, distance, face
