"""Grasp wrench spaces under the sum-of-forces (L1) and max-force (L-infinity) models.

L1: the contact forces' magnitudes sum to at most 1, and the wrench space is the
convex hull of the union of all primitive wrenches (paper 002 Eq. 8).
L-infinity: each contact force has magnitude at most 1, and the space is the
Minkowski sum over contacts of ``conv({0} u {w_i1 ... w_im})``.

References
----------
.. [1] Paper 002, Eq. 7-8; paper 000, Eq. 3; paper 004, Sec. II.
.. [2] C. Ferrari, J. Canny, "Planning optimal grasps", ICRA 1992.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_points, as_vector
from .epsilon import EpsilonQuality, epsilon_quality
from .hull import WrenchHull
from .reduction import hull_contacts
from .wrenches import _torque_scale, primitive_wrenches

MODELS = ("l1", "linf")


def minkowski_sum_vertices(point_sets, *, rtol: float = 1e-9) -> np.ndarray:
    """Points whose convex hull is the Minkowski sum of the hulls of ``point_sets``.

    The sum is built one set at a time, keeping only the vertices of each
    partial sum (every vertex of a Minkowski sum is a sum of vertices).

    Parameters
    ----------
    point_sets : sequence of array_like, each shape (k_i, d)
    rtol : float
        Rank tolerance passed to :class:`WrenchHull`.

    Returns
    -------
    numpy.ndarray, shape (v, d)
    """
    sets = [np.asarray(s, dtype=float) for s in point_sets]
    if not sets:
        raise ValueError("point_sets must not be empty")
    total = sets[0]
    for s in sets[1:]:
        total = (total[:, None, :] + s[None, :, :]).reshape(-1, total.shape[1])
        total = total[WrenchHull(total, rtol=rtol).vertices]
    return total


def grasp_wrenches(
    points,
    normals,
    *,
    mu: float,
    n_edges: int = 8,
    center_of_mass,
    torque_scale: float | None = None,
    model: str = "l1",
    reduce: bool = True,
    rtol: float = 1e-9,
    **wrench_options,
) -> np.ndarray:
    """Points whose convex hull is the grasp wrench space of a set of contacts.

    Parameters are those of :func:`grasp_wrench_space`.

    Returns
    -------
    numpy.ndarray, shape (k, 6)
        L1: the primitive wrenches of the contacts kept by the shared-normal
        reduction (all contacts when ``reduce`` is False). L-infinity: the
        vertices of the Minkowski sum.
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    p = as_points(points, "points")
    n = as_points(normals, "normals")
    if p.shape != n.shape:
        raise ValueError(f"points {p.shape} and normals {n.shape} must have the same shape")
    c = as_vector(center_of_mass, "center_of_mass")
    lam = _torque_scale(c, p, torque_scale)
    tangents = wrench_options.pop("tangents", None)
    if model == "l1" and reduce and len(p) > 2:
        keep = hull_contacts(p, n, tangents)
        p, n = p[keep], n[keep]
        tangents = None if tangents is None else as_points(tangents, "tangents")[keep]
    wrenches = primitive_wrenches(
        p,
        n,
        mu=mu,
        n_edges=n_edges,
        center_of_mass=c,
        torque_scale=lam,
        tangents=tangents,
        **wrench_options,
    )
    if model == "linf" and len(p):
        per_contact = wrenches.reshape(len(p), -1, 6)
        zero = np.zeros((1, 6))
        wrenches = minkowski_sum_vertices([np.vstack([zero, w]) for w in per_contact], rtol=rtol)
    return wrenches


def grasp_wrench_space(
    points,
    normals,
    *,
    mu: float,
    n_edges: int = 8,
    center_of_mass,
    torque_scale: float | None = None,
    model: str = "l1",
    reduce: bool = True,
    rtol: float = 1e-9,
    **wrench_options,
) -> WrenchHull:
    """Grasp wrench space of a set of contacts.

    Parameters
    ----------
    points, normals : array_like, shape (n, 3)
        Contact points (m) and inward normals.
    mu : float
        Friction coefficient.
    n_edges : int, default 8
        Cone edges per contact.
    center_of_mass : array_like, shape (3,)
    torque_scale : float, optional
        ``lambda``; default 1 / largest distance from the centre of mass to the
        contacts (pass :func:`default_torque_scale` of the surface when known).
    model : {"l1", "linf"}
        Sum-of-forces (convex hull of the union) or max-force (Minkowski sum;
        its vertex count, and so its cost, grows quickly with the contacts).
    reduce : bool, default True
        Apply the exact shared-normal reduction (:func:`hull_contacts`, L1 only).
    rtol : float
        Tolerance of :class:`WrenchHull`.
    **wrench_options
        ``unit_edges``, ``soft_finger``, ``torsional_friction``, ``tangents``
        of :func:`primitive_wrenches`.

    Returns
    -------
    WrenchHull
        The hull of :func:`grasp_wrenches`.
    """
    return WrenchHull(
        grasp_wrenches(
            points,
            normals,
            mu=mu,
            n_edges=n_edges,
            center_of_mass=center_of_mass,
            torque_scale=torque_scale,
            model=model,
            reduce=reduce,
            rtol=rtol,
            **wrench_options,
        ),
        rtol=rtol,
    )


def grasp_epsilon_quality(
    points,
    normals,
    *,
    mu: float,
    n_edges: int = 8,
    center_of_mass,
    torque_scale: float | None = None,
    model: str = "l1",
    reduce: bool = True,
    rtol: float = 1e-9,
    **wrench_options,
) -> EpsilonQuality:
    """Q1 and force closure of a set of contacts without building the whole wrench space.

    Equal to ``grasp_wrench_space(...).q1`` and ``.force_closure`` (see
    :func:`~workbench.grasp.epsilon.epsilon_quality`); for contact regions of
    many tactels it is several times faster. Parameters are those of
    :func:`grasp_wrench_space`.

    Returns
    -------
    EpsilonQuality

    References
    ----------
    .. [1] Paper 004, Eq. 2 (Q1 of a contact region); paper 002, Eq. 9.
    """
    return epsilon_quality(
        grasp_wrenches(
            points,
            normals,
            mu=mu,
            n_edges=n_edges,
            center_of_mass=center_of_mass,
            torque_scale=torque_scale,
            model=model,
            reduce=reduce,
            rtol=rtol,
            **wrench_options,
        ),
        rtol=rtol,
    )
