"""Linearised Coulomb friction cones.

A point contact with friction (hard finger) transmits any force inside the cone
``|f_t| <= mu f_n`` around the inward contact normal ``n``. The cone is replaced
by the pyramid spanned by ``m`` edges

    e_j = n + mu (cos(theta_j) t1 + sin(theta_j) t2),   theta_j = 2 pi j / m,

the convention of GraspIt! and Dex-Net, in which every edge has a unit normal
component; ``unit_edges=True`` divides the edges by ``sqrt(1 + mu**2)`` so that
each has unit length, as in paper 004 Eq. 1 (unit force along each edge).

References
----------
.. [1] Paper 004, Sec. II-A and Eq. 1 (linearised friction cone).
.. [2] Paper 002, Eq. 6 (friction cone of opening angle 2 arctan(mu)).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_points, check_positive, unit_rows


def tangent_basis(normals, tangents=None) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal tangent vectors (t1, t2) for each contact normal.

    Parameters
    ----------
    normals : array_like, shape (n, 3)
        Contact normals; they are normalised.
    tangents : array_like, shape (n, 3), optional
        Preferred direction of ``t1`` for each contact; its component along the
        normal is removed. Without it, ``t1`` is ``n x a`` normalised, where
        ``a`` is the coordinate axis along which ``|n|`` is smallest (the
        first such axis on ties), so the choice is deterministic.

    Returns
    -------
    t1, t2 : numpy.ndarray, shape (n, 3)
        Unit tangents with ``t2 = n x t1``, so (t1, t2, n) is right-handed.

    Notes
    -----
    The default basis does not turn with the grasp: a rotated grasp can get
    its cone edges at other angles about the normal. Pass ``tangents`` rotated
    with the grasp when rotation invariance of a linearised measure matters.
    """
    n = unit_rows(as_points(normals, "normals"), "normals")
    if tangents is None:
        axes = np.eye(3)[np.argmin(np.abs(n), axis=1)]
        t1 = np.cross(n, axes)
    else:
        t = as_points(tangents, "tangents")
        if t.shape != n.shape:
            raise ValueError(f"tangents must have shape {n.shape}, got {t.shape}")
        t1 = t - np.sum(t * n, axis=1, keepdims=True) * n
        scale = np.linalg.norm(t, axis=1)
        if np.any(np.linalg.norm(t1, axis=1) <= 1e-9 * np.maximum(scale, 1e-300)):
            raise ValueError("tangents must not be parallel to the normals")
    t1 = unit_rows(t1, "tangents")
    return t1, np.cross(n, t1)


def friction_cone_edges(
    normals, mu: float, n_edges: int = 8, unit_edges: bool = False, *, tangents=None
) -> np.ndarray:
    """Edges of the linearised friction cone at each contact.

    Parameters
    ----------
    normals : array_like, shape (n, 3)
        Inward contact normals (the direction of the normal force the finger
        applies to the object); they are normalised.
    mu : float
        Coulomb friction coefficient, ``mu >= 0``.
    n_edges : int, default 8
        Number of pyramid edges ``m`` (at least 1; ``mu = 0`` gives ``m``
        copies of the normal).
    unit_edges : bool, default False
        False: edges have a unit normal component (length ``sqrt(1 + mu**2)``).
        True: edges are scaled to unit length.
    tangents : array_like, shape (n, 3), optional
        Direction of the first edge's tangential part, see :func:`tangent_basis`.

    Returns
    -------
    numpy.ndarray, shape (n, m, 3)
        ``edges[i, j]`` is the j-th edge at contact i, at angle ``2 pi j / m``
        from ``t1`` towards ``t2``.

    References
    ----------
    .. [1] Paper 004, Eq. 1; paper 002, Eq. 6.
    """
    mu = check_positive(mu, "mu", allow_zero=True)
    if int(n_edges) != n_edges or n_edges < 1:
        raise ValueError(f"n_edges must be a positive integer, got {n_edges}")
    n = unit_rows(as_points(normals, "normals"), "normals")
    if len(n) == 0:
        return np.empty((0, int(n_edges), 3))
    t1, t2 = tangent_basis(n, tangents)
    theta = 2.0 * np.pi * np.arange(int(n_edges)) / int(n_edges)
    radial = (
        np.cos(theta)[None, :, None] * t1[:, None, :]
        + np.sin(theta)[None, :, None] * t2[:, None, :]
    )
    edges = n[:, None, :] + mu * radial
    if unit_edges:
        edges /= np.sqrt(1.0 + mu * mu)
    return edges
