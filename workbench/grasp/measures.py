"""Grasp quality measures Q1-Q6 of paper 004 (Eq. 2-7).

Rules for degenerate input (each gives a value, never an exception):

* Q1 (largest minimum resisted wrench) is 0 and ``force_closure`` False when the
  origin is not strictly inside the grasp wrench space, including every wrench
  set without a 6-D interior (one contact, two hard contacts, all normals on
  one side, no contacts). See :class:`~workbench.grasp.hull.WrenchHull`.
* Q2 (6-D volume of the wrench space) is 0 for wrench sets of affine rank < 6,
  and NaN when it is skipped (``volume=False``).

Cost. Q1 and force closure never need the whole hull of the wrenches: with
``volume=False`` they come from the cutting-plane iteration of
:func:`~workbench.grasp.epsilon.epsilon_quality`, about a second for 1,000
contacts and a few for 10,000 (``benchmarks/bench_contact_count.py``). Q2
needs the whole hull, whose size grows quickly with the contacts; it is built
only for at most ``volume_budget`` wrenches (default :data:`VOLUME_BUDGET`,
after the shared-normal reduction) and a larger set raises
:class:`VolumeBudgetError` before any hull is built.
* Q3 (distance from the contacts' centroid to the centre of mass) is NaN for no
  contacts.
* Q4 (volume of the contacts' convex hull) is 0 for fewer than four contacts
  or coplanar contacts.
* Q5 (smallest singular value of the 6 x 3n grasp matrix) counts the missing
  singular values as 0, so it is 0 when ``3n < 6`` or ``G`` has rank < 6.
* Q6 (``sigma_min / sigma_max``) is 0 when Q5 is 0, NaN for no contacts.

References
----------
.. [1] Paper 004, Eq. 2-7 (Q1-Q6); paper 002, Eq. 9 (Q1 as eps_GWS).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from ..errors import WorkbenchError
from ._validation import as_points, as_vector, check_positive
from .epsilon import epsilon_quality
from .hull import WrenchHull
from .wrench_space import grasp_wrenches
from .wrenches import default_torque_scale, grasp_matrix

VOLUME_BUDGET = 2048
"""Most wrenches whose whole hull :func:`quality_measures` builds for Q2 (after the shared-normal reduction)."""


class VolumeBudgetError(WorkbenchError, ValueError):
    """Q2 was asked of a wrench set larger than the volume budget."""


@dataclass(frozen=True)
class QualityMeasures:
    """Quality measures of one grasp.

    Attributes
    ----------
    q1 : float
        Largest minimum resisted wrench (Eq. 2).
    q2 : float
        Volume of the grasp wrench space (Eq. 3).
    q3 : float
        Distance from the contacts' centroid to the centre of mass, m (Eq. 4).
    q4 : float
        Volume of the contacts' convex hull, m^3 (Eq. 5).
    q5 : float
        Smallest singular value of the grasp matrix (Eq. 6).
    q6 : float
        Isotropy index ``sigma_min / sigma_max`` (Eq. 7).
    force_closure : bool
        Origin strictly inside the grasp wrench space.
    n_contacts : int
        Number of contacts.
    torque_scale : float
        ``lambda`` used, 1 / m.
    """

    q1: float
    q2: float
    q3: float
    q4: float
    q5: float
    q6: float
    force_closure: bool
    n_contacts: int
    torque_scale: float

    def as_dict(self) -> dict:
        """The fields as a plain dictionary."""
        return asdict(self)


def centroid_distance(points, center_of_mass) -> float:
    """Q3: distance from the centroid of the contacts to the centre of mass (paper 004 Eq. 4).

    Returns NaN for no contacts.
    """
    p = as_points(points, "points")
    c = as_vector(center_of_mass, "center_of_mass")
    return float(np.linalg.norm(p.mean(axis=0) - c)) if len(p) else float("nan")


def contact_volume(points) -> float:
    """Q4: volume of the convex hull of the contact points (paper 004 Eq. 5).

    0 for fewer than four or coplanar contacts (affine rank < 3).
    """
    p = as_points(points, "points")
    return WrenchHull(p).volume if len(p) >= 4 else 0.0


def grasp_matrix_singular_values(
    points, *, center_of_mass, torque_scale: float | None = None
) -> np.ndarray:
    """The six singular values of the grasp matrix, largest first, missing ones as 0.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    center_of_mass : array_like, shape (3,)
    torque_scale : float, optional
        ``lambda`` of the torque rows (see :func:`grasp_matrix`).

    Returns
    -------
    numpy.ndarray, shape (6,)

    References
    ----------
    .. [1] Paper 004, Eq. 6-7.
    """
    g = grasp_matrix(points, center_of_mass=center_of_mass, torque_scale=torque_scale)
    values = np.zeros(6)
    if g.shape[1]:
        s = np.linalg.svd(g, compute_uv=False)
        values[: len(s)] = s
    return values


def quality_measures(
    points,
    normals,
    *,
    mu: float,
    n_edges: int = 8,
    center_of_mass,
    torque_scale: float | None = None,
    surface_points=None,
    model: str = "l1",
    unit_edges: bool = False,
    soft_finger: bool = False,
    torsional_friction: float | None = None,
    tangents=None,
    reduce: bool = True,
    rtol: float = 1e-9,
    volume: bool = True,
    volume_budget: int = VOLUME_BUDGET,
) -> QualityMeasures:
    """Q1-Q6 and force closure of one grasp.

    Parameters
    ----------
    points, normals : array_like, shape (n, 3)
        Contact points (m) and inward normals.
    mu : float
        Friction coefficient (paper 004 uses 0.4).
    n_edges : int, default 8
        Edges per linearised friction cone.
    center_of_mass : array_like, shape (3,)
    torque_scale : float, optional
        ``lambda``; default 1 / largest distance from the centre of mass to
        ``surface_points`` if given, else to the contacts.
    surface_points : array_like, shape (k, 3), optional
        Object surface samples for the default torque scale.
    model : {"l1", "linf"}
        Wrench space model for Q1 and Q2.
    unit_edges, soft_finger, torsional_friction, tangents
        See :func:`primitive_wrenches`.
    reduce : bool, default True
        Exact shared-normal reduction before the hull (L1 only).
    rtol : float
        Tolerance of the rank and boundary tests.
    volume : bool, default True
        Compute Q2, which needs the whole hull of the wrenches (Q1 and force
        closure are then read from it too). False: Q2 is NaN and Q1 and force
        closure come from cutting planes, exact and fast for any number of
        contacts.
    volume_budget : int, default ``VOLUME_BUDGET``
        Most wrenches (after the reduction) whose whole hull is built.

    Returns
    -------
    QualityMeasures
        Q5 and Q6 use the hard-finger grasp matrix in every case.

    Raises
    ------
    VolumeBudgetError
        ``volume`` is True and the grasp has more than ``volume_budget`` wrenches.

    References
    ----------
    .. [1] Paper 004, Eq. 2-7.
    """
    p = as_points(points, "points")
    c = as_vector(center_of_mass, "center_of_mass")
    if torque_scale is None:
        lam = (
            default_torque_scale(c, points=p, surface_points=surface_points)
            if len(p) or surface_points is not None
            else 1.0
        )
    else:
        lam = check_positive(torque_scale, "torque_scale")
    wrenches = grasp_wrenches(
        p,
        normals,
        mu=mu,
        n_edges=n_edges,
        center_of_mass=c,
        torque_scale=lam,
        model=model,
        reduce=reduce,
        rtol=rtol,
        unit_edges=unit_edges,
        soft_finger=soft_finger,
        torsional_friction=torsional_friction,
        tangents=tangents,
    )
    if volume:
        if len(wrenches) > volume_budget:
            raise VolumeBudgetError(
                f"Q2 needs the whole hull of {len(wrenches)} wrenches, more than the budget of "
                f"{volume_budget}; pass volume=False to skip Q2 (Q1 and force closure stay "
                f"exact) or a larger volume_budget",
                field="volume_budget",
            )
        hull = WrenchHull(wrenches, rtol=rtol)
        q1, q2, closure = hull.q1, hull.volume, hull.force_closure
    else:
        found = epsilon_quality(wrenches, rtol=rtol)
        q1, q2, closure = found.q1, float("nan"), found.force_closure
    s = grasp_matrix_singular_values(p, center_of_mass=c, torque_scale=lam)
    q6 = float(s[-1] / s[0]) if s[0] > 0.0 else float("nan")
    return QualityMeasures(
        q1=q1,
        q2=q2,
        q3=centroid_distance(p, c),
        q4=contact_volume(p),
        q5=float(s[-1]),
        q6=q6,
        force_closure=closure,
        n_contacts=len(p),
        torque_scale=lam,
    )


def quality_measures_batch(
    points, normals, *, center_of_mass, torque_scale=None, surface_points=None, **options
) -> pd.DataFrame:
    """Quality measures of many grasps (or tactile frames), one row per grasp.

    Grasps with identical contacts, centre of mass and torque scale are
    computed once: consecutive tactile frames usually press the same tactels,
    and the region measures depend only on which tactels are pressed.

    Parameters
    ----------
    points, normals : sequence of array_like, each shape (n_i, 3)
        Contacts of each grasp; ``n_i`` may differ between grasps.
    center_of_mass : array_like, shape (3,) or (g, 3)
        One centre of mass for all grasps or one per grasp.
    torque_scale : float or sequence of float, optional
        ``lambda`` for all grasps, one per grasp, or None for the default.
    surface_points : array_like, shape (k, 3), optional
        Shared object surface for the default torque scale.
    **options
        Passed to :func:`quality_measures` (``mu`` is required).

    Returns
    -------
    pandas.DataFrame
        Columns ``q1 ... q6``, ``force_closure``, ``n_contacts``, ``torque_scale``;
        index ``grasp`` (0 ... g - 1).
    """
    points, normals = list(points), list(normals)
    if len(points) != len(normals):
        raise ValueError(f"{len(points)} point sets but {len(normals)} normal sets")
    centres = np.asarray(center_of_mass, dtype=float)
    centres = np.broadcast_to(centres, (len(points), 3)) if centres.ndim == 1 else centres
    if centres.shape != (len(points), 3):
        raise ValueError(f"center_of_mass must have shape (3,) or ({len(points)}, 3)")
    scales = (
        [None] * len(points)
        if torque_scale is None
        else np.broadcast_to(np.asarray(torque_scale, dtype=float), (len(points),))
    )
    computed: dict[tuple, dict] = {}
    rows = []
    for p, n, c, lam in zip(points, normals, centres, scales):
        p, n = as_points(p, "points"), as_points(n, "normals")
        key = (p.tobytes(), n.tobytes(), c.tobytes(), lam)
        if key not in computed:
            computed[key] = quality_measures(
                p, n, center_of_mass=c, torque_scale=lam, surface_points=surface_points, **options
            ).as_dict()
        rows.append(computed[key])
    columns = list(QualityMeasures.__dataclass_fields__)
    frame = pd.DataFrame(rows, columns=columns)
    frame.index.name = "grasp"
    return frame
