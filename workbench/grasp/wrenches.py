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

from ._validation import as_contacts, as_points, as_vector, check_positive, unit_rows
from .cones import friction_cone_edges
from .contact_model import ContactModel, resolve_torque_scale


def primitive_wrenches(
    points, normals, contact: ContactModel, *, center_of_mass, tangents=None
) -> np.ndarray:
    """Primitive wrenches of a set of frictional contacts.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        Contact points (m).
    normals : array_like, shape (n, 3)
        Inward contact normals (normalised here).
    contact : ContactModel
        Friction coefficient ``mu``, cone edges ``m``, edge convention, torque
        scale ``lambda`` (default: of the contacts) and soft fingers. With
        ``soft_finger``, each cone edge ``e_j`` (normal component 1, or
        ``1 / sqrt(1 + mu**2)`` with unit edges) is paired with a torque
        ``+- gamma f_n n`` about the normal, the vertices of the linearised
        soft-finger model ``{f in cone, |tau_n| <= gamma f_n}``.
    center_of_mass : array_like, shape (3,)
        Torque origin ``c`` (m).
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
    p, n = as_contacts(points, normals)
    c = as_vector(center_of_mass, "center_of_mass")
    lam = contact.torque_scale_for(c, p)
    mu = contact.mu
    edges = friction_cone_edges(n, mu, contact.n_edges, contact.unit_edges, tangents=tangents)
    if contact.soft_finger:
        gamma = check_positive(contact.torsional_friction, "torsional_friction", allow_zero=True)
        scale = 1.0 / np.sqrt(1.0 + float(mu) ** 2) if contact.unit_edges else 1.0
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
        ``lambda`` applied to the torque rows; default
        :func:`~workbench.grasp.contact_model.default_torque_scale` of the contacts.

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
    lam = resolve_torque_scale(torque_scale, c, p)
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
