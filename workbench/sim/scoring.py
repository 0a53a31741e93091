"""Scoring a closed grasp: epsilon (Q1), wrench-space volume, validity, one table row.

Epsilon and volume come from :func:`workbench.grasp.grasp_wrench_space`
(sum-of-forces model, linearised cones); this module only chooses the
parameters of paper 003 (mu = 0.9, 8-edge cones, stable when epsilon >= 0.1)
and turns a :class:`~workbench.sim.closing.ClosedGrasp` into a flat record.

References
----------
.. [1] Paper 003, Sec. 5.2 (epsilon and volume quality, mu = 0.9, epsilon >= 0.1).
.. [2] Paper 002, Eq. 9 (Q1 = eps_GWS).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np
from scipy.spatial.transform import Rotation

from workbench.grasp import ContactModel, grasp_wrench_space
from workbench.sim.closing import PALM_TOL, PENETRATION_TOL, ClosedGrasp
from workbench.sim.grasp_types import GraspType
from workbench.sim.world import SimObject

__all__ = [
    "REJECTED_QUALITY",
    "QualitySettings",
    "grasp_quality",
    "grasp_record",
    "grasp_status",
    "thumb_offset",
]

#: A task score plugged into the ranking: ``f(points, inward_normals) -> float``.
ExtraScore = Callable[[np.ndarray, np.ndarray], float]


@dataclass(frozen=True)
class QualitySettings:
    """Parameters of the grasp quality.

    Parameters
    ----------
    contact
        The contact model (paper 003: mu = 0.9, 8-edge cones, hard contacts).
        Without a fixed ``torque_scale``, ``lambda`` is 1 / the object's
        largest centre-of-mass-to-surface distance. With hard contacts two
        point contacts (a two-finger pinch) can never be force closure; a
        soft-finger model with a torsional friction ``gamma`` (m, moment per
        unit normal force) can be.
    stable_epsilon
        Epsilon at or above which a grasp counts as stable (0.1).
    penetration_tol
        Penetration beyond which a grasp is rejected, m.
    palm_tol
        Clearance within which the palm counts as touching, m
        (:mod:`workbench.sim.closing`).
    """

    contact: ContactModel = ContactModel(0.9, 8)
    stable_epsilon: float = 0.1
    penetration_tol: float = PENETRATION_TOL
    palm_tol: float = PALM_TOL

    def __post_init__(self) -> None:
        if not self.contact.mu > 0 or self.contact.n_edges < 3 or self.stable_epsilon < 0:
            raise ValueError("mu must be > 0, n_edges >= 3 and stable_epsilon >= 0")


def grasp_quality(
    points, normals, obj: SimObject, settings: QualitySettings
) -> tuple[float, float, bool]:
    """Epsilon, wrench-space volume and force closure of contacts on ``obj``.

    Fewer than two contacts cannot be force closure and give ``(0, 0, False)``
    without building a hull (one soft contact cannot either).

    Parameters
    ----------
    points, normals
        ``(n, 3)`` contact points (object frame, m) and inward normals.
    obj
        The object (its centre of mass is the torque origin).
    settings
        Quality parameters.

    Returns
    -------
    epsilon, volume : float
    force_closure : bool
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    if len(points) < 2:
        return 0.0, 0.0, False
    lam = settings.contact.torque_scale_of(obj.max_radius)
    contact = replace(settings.contact, torque_scale=lam)
    hull = grasp_wrench_space(points, normals, contact, center_of_mass=obj.center_mass)
    return float(hull.q1), float(hull.volume), bool(hull.force_closure)


#: Quality of a candidate that is not valid (its status not ``"ok"``): no quality, not stable.
REJECTED_QUALITY = MappingProxyType(
    {"epsilon": 0.0, "volume": 0.0, "force_closure": False, "stable": False}
)


def grasp_status(closed: ClosedGrasp, gtype: GraspType, settings: QualitySettings) -> str:
    """``"ok"``, ``"penetration"``, ``"palm_required"`` or ``"palm_forbidden"``."""
    if closed.penetration > settings.penetration_tol:
        return "penetration"
    if not gtype.palm_ok(closed.palm_contact):
        return gtype.palm_rejection
    return "ok"


def thumb_offset(closed: ClosedGrasp, thumb: str, point) -> float:
    """Distance from ``point`` to the nearest contact of the thumb's distal link, m (NaN if none)."""
    mask = np.array([name == f"{thumb}_distal" for name in closed.contacts.links], dtype=bool)
    if not mask.any():
        return float("nan")
    return float(
        np.min(np.linalg.norm(closed.contacts.points[mask] - np.asarray(point, float), axis=1))
    )


def grasp_record(
    closed: ClosedGrasp,
    gtype: GraspType,
    obj: SimObject,
    settings: QualitySettings,
    *,
    thumb: str,
    thumb_point=None,
    extra_scores: Mapping[str, ExtraScore] | None = None,
) -> dict:
    """One flat record of a closed grasp: status, quality, contacts, pose and joints.

    Quality is computed only for valid (``status == "ok"``) grasps; others
    get epsilon and volume 0. ``thumb_offset_m`` is the distance from
    ``thumb_point`` (a demonstrated or planned thumb placement) to the
    ``thumb`` finger's distal contact.

    Returns
    -------
    dict
        ``status, epsilon, volume, force_closure, stable, n_contacts,
        palm_contact, penetration_m, thumb_offset_m, x_m, y_m, z_m, qx, qy, qz,
        qw, spread_deg, theta_<finger>_deg, distal_<finger>_deg`` and one key
        per extra score.
    """
    status = grasp_status(closed, gtype, settings)
    contacts = closed.contacts
    if status == "ok":
        epsilon, volume, closure = grasp_quality(contacts.points, contacts.normals, obj, settings)
    else:
        epsilon, volume, closure = (
            REJECTED_QUALITY[k] for k in ("epsilon", "volume", "force_closure")
        )
    x, y, z = closed.wrist[:3, 3]
    qx, qy, qz, qw = Rotation.from_matrix(closed.wrist[:3, :3]).as_quat()
    record = {
        "status": status,
        "epsilon": epsilon,
        "volume": volume,
        "force_closure": closure,
        "stable": bool(status == "ok" and epsilon >= settings.stable_epsilon),
        "n_contacts": len(contacts),
        "palm_contact": closed.palm_contact,
        "penetration_m": closed.penetration,
        "thumb_offset_m": thumb_offset(closed, thumb, thumb_point)
        if thumb_point is not None
        else float("nan"),
        "x_m": x,
        "y_m": y,
        "z_m": z,
        "qx": qx,
        "qy": qy,
        "qz": qz,
        "qw": qw,
        "spread_deg": float(np.degrees(closed.spread)),
    }
    record.update({f"theta_{f}_deg": float(np.degrees(t)) for f, t in closed.thetas.items()})
    record.update({f"distal_{f}_deg": float(np.degrees(t)) for f, t in closed.distals.items()})
    for key, score in (extra_scores or {}).items():
        record[key] = (
            float(score(contacts.points, contacts.normals)) if status == "ok" else float("nan")
        )
    return record
