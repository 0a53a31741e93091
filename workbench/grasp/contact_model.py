"""The contact model of a grasp analysis: friction, cone linearisation, torque scale, soft fingers.

Every function that turns contacts into wrenches (:mod:`.wrenches`,
:mod:`.wrench_space`, :mod:`.measures`, the tactile measures and the
simulation's scoring) takes one :class:`ContactModel` instead of loose
``mu``, ``n_edges`` and ``torque_scale`` arguments, so a study states its
model once and every measure uses the same one.

The torque scale ``lambda`` (1 / m) makes forces and torques commensurable:
``w = [f ; lambda (p - c) x f]``. Unless the model fixes it, ``lambda`` is the
inverse of the largest distance from the centre of mass ``c`` to the object's
surface (or to the contacts when no surface is known), so that the measures do
not depend on the object's size; that rule is :func:`torque_scale_of_radius`.

References
----------
.. [1] Y. Lin, Y. Sun, "Task-Oriented Grasp Planning Based on Disturbance
   Distribution", International Symposium on Robotics Research (ISRR), 2013,
   Eq. 2 (``lambda`` as the inverse of the largest radius from the torque origin).
.. [2] A. T. Miller, P. K. Allen, "GraspIt! A versatile simulator for robotic
   grasping", IEEE Robotics & Automation Magazine 11(4), 2004 (linearised
   cones with edges of unit normal component).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import as_points, as_vector, check_positive

__all__ = ["ContactModel", "default_torque_scale", "torque_scale_of_radius"]


def torque_scale_of_radius(radius: float) -> float:
    """The default torque scale ``1 / radius``, or 1.0 when ``radius`` is 0.

    With every point at the torque origin any scale gives the same (zero)
    torques, and 1.0 is returned.
    """
    return 1.0 / radius if radius > 0.0 else 1.0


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
        :func:`torque_scale_of_radius` of ``max ||x - c||`` over the surface
        points, or over the contacts without a surface (1 / m).
    """
    c = as_vector(center_of_mass, "center_of_mass")
    source = surface_points if surface_points is not None else points
    if source is None:
        raise ValueError("default_torque_scale needs points or surface_points")
    name = "surface_points" if surface_points is not None else "points"
    x = as_points(source, name, allow_empty=False)
    return torque_scale_of_radius(float(np.max(np.linalg.norm(x - c, axis=1))))


def resolve_torque_scale(
    torque_scale: float | None, center_of_mass, points: np.ndarray, surface_points=None
) -> float:
    """``torque_scale`` checked, or the default rule over the surface or the contacts.

    Parameters
    ----------
    torque_scale : float or None
        A fixed ``lambda`` (> 0), or None for :func:`default_torque_scale`.
    center_of_mass : array_like, shape (3,)
    points : numpy.ndarray, shape (n, 3)
        Contact points; with none and no surface the scale is 1.0.
    surface_points : array_like, shape (k, 3), optional
        Object surface samples, preferred over the contacts.

    Returns
    -------
    float
    """
    if torque_scale is not None:
        return check_positive(torque_scale, "torque_scale")
    if len(points) == 0 and surface_points is None:
        return 1.0
    return default_torque_scale(center_of_mass, points=points, surface_points=surface_points)


@dataclass(frozen=True)
class ContactModel:
    """Point contacts with Coulomb friction, linearised, and how their torques are scaled.

    Parameters
    ----------
    mu : float
        Coulomb friction coefficient (>= 0).
    n_edges : int, default 8
        Edges ``m`` of each linearised friction cone.
    unit_edges : bool, default False
        Edge convention: False, edges of unit normal component (length
        ``sqrt(1 + mu**2)``); True, edges of unit length (see
        :func:`~workbench.grasp.cones.friction_cone_edges`).
    torque_scale : float, optional
        A fixed ``lambda`` (1 / m); None for the default rule, 1 / the largest
        distance from the centre of mass to the object's surface (or to the
        contacts when no surface is given).
    soft_finger : bool, default False
        Add torsional friction about each normal (the linearised soft-finger
        model of :func:`~workbench.grasp.wrenches.primitive_wrenches`).
    torsional_friction : float, optional
        ``gamma`` (m), torsional moment per unit normal force; required when
        ``soft_finger`` is True.
    """

    mu: float
    n_edges: int = 8
    unit_edges: bool = False
    torque_scale: float | None = None
    soft_finger: bool = False
    torsional_friction: float | None = None

    def __post_init__(self) -> None:
        check_positive(self.mu, "mu", allow_zero=True)
        if int(self.n_edges) != self.n_edges or self.n_edges < 1:
            raise ValueError(f"n_edges must be a positive integer, got {self.n_edges}")
        if self.torque_scale is not None:
            check_positive(self.torque_scale, "torque_scale")
        if self.soft_finger and self.torsional_friction is None:
            raise ValueError("soft_finger=True needs torsional_friction (m)")
        if self.torsional_friction is not None:
            check_positive(self.torsional_friction, "torsional_friction", allow_zero=True)

    def torque_scale_for(self, center_of_mass, points: np.ndarray, surface_points=None) -> float:
        """``lambda`` for contacts ``points`` on an object (see :func:`resolve_torque_scale`)."""
        return resolve_torque_scale(self.torque_scale, center_of_mass, points, surface_points)

    def torque_scale_of(self, radius: float) -> float:
        """``lambda`` for an object whose largest centre-of-mass-to-surface distance is ``radius``."""
        if self.torque_scale is not None:
            return check_positive(self.torque_scale, "torque_scale")
        return torque_scale_of_radius(radius)
