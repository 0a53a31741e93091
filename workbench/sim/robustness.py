"""Robustness of a planned grasp to perception errors (paper 003, Sec. 5.4).

* Object size error: the object is scaled by ``1 + error`` (0-10 % in the
  paper) about the thumb placement, where the demonstrated thumb is put on
  the real object; the planned wrist pose and thumb posture are kept and the
  other fingers close anew from open. Every error is run once, as the
  simulation is deterministic (Fig. 18).
* Thumb position error: the thumb placement is shifted by ``error`` (0-10 mm)
  along a tangent direction and projected back onto the surface, and the
  planned hand posture (pitch, flexion, spread) is evaluated there with the
  thumb-constrained chain (Fig. 19-20).

Each returns one row per error with epsilon, the volume measure and whether
the grasp is still stable (epsilon >= 0.1).

References
----------
.. [1] Paper 003, Sec. 5.4 and Fig. 18-20.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import pandas as pd

from workbench.sim.closing import close_hand
from workbench.sim.grasp_types import GraspType, grasp_type
from workbench.sim.hand_spec import BARRETT_BH8, HandSpec
from workbench.sim.planned import PlannedGrasp
from workbench.sim.scoring import QualitySettings, grasp_record
from workbench.sim.surface import surface_points_normals
from workbench.sim.thumb_search import SearchGrid, search_placement
from workbench.sim.world import GraspWorld, SimObject

__all__ = ["size_robustness", "thumb_position_robustness"]

_COLUMNS = ["status", "epsilon", "volume", "stable", "n_contacts", "palm_contact"]


def size_robustness(
    obj: SimObject,
    plan: PlannedGrasp,
    errors: Sequence[float] = tuple(np.linspace(0, 0.1, 11)),
    *,
    hand: HandSpec = BARRETT_BH8,
    settings: QualitySettings = QualitySettings(),
) -> pd.DataFrame:
    """Epsilon of a planned grasp on the object scaled by ``1 + error`` about the thumb placement.

    Parameters
    ----------
    obj
        The object the grasp was planned for.
    plan
        The planned grasp.
    errors
        Relative size errors (0.1 = 10 % larger); negative values shrink.
    hand, settings
        Hand and quality parameters.

    Returns
    -------
    pandas.DataFrame
        Index ``size_error``; columns ``status, epsilon, volume, stable,
        n_contacts, palm_contact``.
    """
    rows = []
    for error in errors:
        if not 1.0 + error > 0:
            raise ValueError(f"size errors must be > -1, got {error}")
        scaled = obj.scaled(1.0 + float(error), about=plan.thumb_point)
        thumb = plan.gtype.thumb_finger(hand)
        with GraspWorld(hand, scaled) as world:
            closed = close_hand(
                world,
                plan.wrist,
                spread=plan.spread,
                preshape={thumb: plan.thetas[thumb]},
                closing=plan.gtype.closing_fingers(hand),
                palm_tol=settings.palm_tol,
                penetration_tol=settings.penetration_tol,
            )
        record = grasp_record(closed, plan.gtype, scaled, settings, thumb=thumb)
        rows.append({"size_error": float(error), **{k: record[k] for k in _COLUMNS}})
    return pd.DataFrame(rows).set_index("size_error")


def thumb_position_robustness(
    obj: SimObject,
    gtype: str | GraspType,
    record: pd.Series | dict,
    point,
    direction,
    errors_m: Sequence[float] = tuple(np.linspace(0, 0.01, 11)),
    *,
    shift_direction=None,
    hand: HandSpec = BARRETT_BH8,
    settings: QualitySettings = QualitySettings(),
) -> pd.DataFrame:
    """Epsilon of a planned hand posture with the thumb placement shifted by ``error``.

    Parameters
    ----------
    obj
        The object.
    gtype
        The grasp type the posture was planned for.
    record
        The planned candidate (a search row with ``theta33_deg``,
        ``theta3_deg`` and ``spread_deg``).
    point, direction
        The placement and allowed thumb direction the grasp was planned with.
    errors_m
        Shift distances, m.
    shift_direction
        Tangent direction of the shift (default: ``direction``).
    hand, settings
        Hand and quality parameters.

    Returns
    -------
    pandas.DataFrame
        Index ``thumb_error_m``; columns ``status, epsilon, volume, stable,
        n_contacts, palm_contact`` and ``shift_m`` (distance between the
        planned and the shifted placement on the surface).
    """
    fixed = replace(
        grasp_type(gtype), spread=float(np.radians(record["spread_deg"])), search_spread=False
    )
    grid = SearchGrid(
        pitch_deg=(float(record["theta33_deg"]),) * 2, theta3_deg=(float(record["theta3_deg"]),) * 2
    )
    base, normal = surface_points_normals(obj.mesh, point)
    tangent = np.asarray(direction if shift_direction is None else shift_direction, dtype=float)
    tangent = tangent - (tangent @ normal[0]) * normal[0]
    if np.linalg.norm(tangent) < 1e-9:
        raise ValueError("the shift direction must not be parallel to the surface normal")
    tangent /= np.linalg.norm(tangent)
    shifted, normals = surface_points_normals(
        obj.mesh, base[0] + np.outer(np.asarray(errors_m, float), tangent)
    )
    rows = []
    with GraspWorld(hand, obj) as world:
        for error, p, n in zip(errors_m, shifted, normals):
            row = search_placement(
                world, fixed, p, n, direction, grid=grid, settings=settings
            ).iloc[0]
            rows.append(
                {
                    "thumb_error_m": float(error),
                    "shift_m": float(np.linalg.norm(p - base[0])),
                    **{k: row[k] for k in _COLUMNS},
                }
            )
    return pd.DataFrame(rows).set_index("thumb_error_m")
