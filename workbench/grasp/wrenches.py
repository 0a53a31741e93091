"""Primitive contact wrenches, the grasp matrix and the torque scale.

A force ``f`` applied at ``p`` produces the wrench ``w = [f ; lambda (p - c) x f]``
about the object's centre of mass ``c``. The torque scale ``lambda`` (1 / m)
makes forces and torques commensurable; its default is the inverse of the
largest distance from ``c`` to the object's surface, so that the measures do not
depend on the object's size.

References
----------
.. [1] Paper 004, Sec. II-A (primitive wrenches, grasp matrix ``omega = G f``).
.. [2] Paper 000, Eq. 2 (``lambda`` as the inverse of the largest radius).
.. [3] Paper 002, Sec. 3.3 (``w = [f ; lambda m]``).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_points, as_vector, check_positive, unit_rows
from .cones import friction_cone_edges


def default_torque_scale(center_of_mass, points=None, surface_points=None) -> float:
    """Default torque scale: 1 / largest distance from the centre of mass.

    Parameters
    ----------
    center_of_mass : array_like, shape (3,)
        Centre of mass ``c`` (m).
    points : array_like, shape (n, 3), optional
        Contact points, used when no surface is given.
    surface_points : array_like, shape (k, 3), optional
        Points (e.g. mesh vertices) of the object's surface; preferred.

    Returns
    -------
    float
        ``1 / max ||x - c||`` over the surface points, or over the contacts
        without a surface (1 / m). When every point is at ``c`` any scale gives
        the same (zero) torques and 1.0 is returned.

    References
    ----------
    .. [1] Paper 000, Eq. 2: lambda is the inverse of the maximum radius from
       the torque origin.
    """
    c = as_vector(center_of_mass, "center_of_mass")
    source = surface_points if surface_points is not None else points
    if source is None:
        raise ValueError("default_torque_scale needs points or surface_points")
    name = "surface_points" if surface_points is not None else "points"
    x = as_points(source, name, allow_empty=False)
    radius = float(np.max(np.linalg.norm(x - c, axis=1)))
    return 1.0 / radius if radius > 0.0 else 1.0


def _torque_scale(center_of_mass, points, torque_scale) -> float:
    if torque_scale is None:
        return default_torque_scale(center_of_mass, points=points) if len(points) else 1.0
    return check_positive(torque_scale, "torque_scale")


def primitive_wrenches(
    points,
    normals,
    *,
    mu: float,
    n_edges: int = 8,
    center_of_mass,
    torque_scale: float | None = None,
    soft_finger: bool = False,
    torsional_friction: float | None = None,
    unit_edges: bool = False,
    tangents=None,
) -> np.ndarray:
    """Primitive wrenches of a set of frictional contacts.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Contact points (m).
    normals : array_like, shape (n, 3)
        Inward contact normals (normalised here).
    mu : float
        Coulomb friction coefficient.
    n_edges : int, default 8
        Edges ``m`` of each linearised cone.
    center_of_mass : array_like, shape (3,)
        Torque origin ``c`` (m).
    torque_scale : float, optional
        ``lambda`` (1 / m); default :func:`default_torque_scale` of the contacts.
    soft_finger : bool, default False
        Add torsional friction about the normal: each cone edge ``e_j`` (normal
        component 1, or ``1 / sqrt(1 + mu**2)`` with unit edges) is paired with
        a torque ``+- gamma f_n n`` about the normal, the vertices of the
        linearised soft-finger model ``{f in cone, |tau_n| <= gamma f_n}``.
    torsional_friction : float, optional
        ``gamma`` (m), torsional moment per unit normal force; required when
        ``soft_finger`` is True.
    unit_edges : bool, default False
        Scale cone edges to unit length (see :func:`friction_cone_edges`).
    tangents : array_like, shape (n, 3), optional
        First tangent direction per contact (see :func:`tangent_basis`).

    Returns
    -------
    numpy.ndarray, shape (n * m, 6) or (n * 2m, 6) for soft fingers
        Rows ``[f ; lambda (p - c) x f (+ lambda tau_n n)]``, contact-major: the
        wrenches of contact ``i`` are rows ``i * m ... (i + 1) * m - 1``
        (``2m`` rows per contact for soft fingers: all ``+gamma`` then all
        ``-gamma``).

    References
    ----------
    .. [1] Paper 004, Sec. II-A and Eq. 1; paper 002, Eq. 7-8.
    """
    p = as_points(points, "points")
    n = as_points(normals, "normals")
    if p.shape != n.shape:
        raise ValueError(f"points {p.shape} and normals {n.shape} must have the same shape")
    c = as_vector(center_of_mass, "center_of_mass")
    lam = _torque_scale(c, p, torque_scale)
    edges = friction_cone_edges(n, mu, n_edges, unit_edges, tangents=tangents)
    if soft_finger:
        if torsional_friction is None:
            raise ValueError("soft_finger=True needs torsional_friction (m)")
        gamma = check_positive(torsional_friction, "torsional_friction", allow_zero=True)
        scale = 1.0 / np.sqrt(1.0 + float(mu) ** 2) if unit_edges else 1.0
        twist = gamma * scale * unit_rows(n, "normals") if len(n) else np.empty((0, 3))
        forces = np.concatenate([edges, edges], axis=1)
        spin = np.concatenate(
            [
                np.repeat(twist[:, None, :], edges.shape[1], axis=1),
                np.repeat(-twist[:, None, :], edges.shape[1], axis=1),
            ],
            axis=1,
        )
    else:
        forces, spin = edges, 0.0
    torques = lam * (np.cross((p - c)[:, None, :], forces) + spin)
    return np.concatenate([forces, torques], axis=2).reshape(-1, 6)


def grasp_matrix(points, *, center_of_mass, torque_scale: float | None = None) -> np.ndarray:
    """Grasp matrix of hard-finger contacts, ``omega = G f``.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Contact points (m).
    center_of_mass : array_like, shape (3,)
        Torque origin (m).
    torque_scale : float, optional
        ``lambda`` applied to the torque rows; default as in
        :func:`default_torque_scale` of the contacts.

    Returns
    -------
    numpy.ndarray, shape (6, 3n)
        Block ``i`` is ``[I_3 ; lambda [p_i - c]_x]``, mapping the contact force
        ``f_i`` (world frame) to the wrench it exerts.

    References
    ----------
    .. [1] Paper 004, Sec. II-A and Eq. 6-7.
    """
    p = as_points(points, "points")
    c = as_vector(center_of_mass, "center_of_mass")
    lam = _torque_scale(c, p, torque_scale)
    r = lam * (p - c)
    skew = np.zeros((len(p), 3, 3))
    skew[:, 0, 1], skew[:, 0, 2], skew[:, 1, 2] = -r[:, 2], r[:, 1], -r[:, 0]
    skew -= skew.transpose(0, 2, 1)
    blocks = np.concatenate([np.broadcast_to(np.eye(3), skew.shape), skew], axis=1)
    return blocks.transpose(1, 0, 2).reshape(6, 3 * len(p))


def scale_torques(wrenches, torque_scale: float) -> np.ndarray:
    """Express measured wrenches ``[f ; tau]`` in the scaled space ``[f ; lambda tau]``.

    Task wrenches must be compared with a grasp wrench space in the same units;
    this applies the grasp's torque scale to their torque columns.

    Parameters
    ----------
    wrenches : array_like, shape (k, 6)
        Forces (N) and torques (N m) about the centre of mass.
    torque_scale : float
        ``lambda`` (1 / m) used for the grasp wrench space.

    Returns
    -------
    numpy.ndarray, shape (k, 6)
    """
    w = as_points(wrenches, "wrenches", dim=6).copy()
    w[:, 3:] *= check_positive(torque_scale, "torque_scale")
    return w
