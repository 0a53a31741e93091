"""Unconstrained baseline planner: approach directions around the object, keep the best epsilon.

As general planners do (GraspIt!-style, paper 002 Fig. 7), the wrist is
placed on rays around the object: for each approach direction ``u`` (evenly
spread on the sphere by a Fibonacci lattice) and each roll of the hand about
``u``, the open hand starts outside the object's reach, moves along ``u``
until it touches the object (:func:`~workbench.sim.closing.approach_until_contact`),
and closes every finger, the thumb included. Each candidate is scored with
the same epsilon and volume as the thumb-constrained search; the distance of
its thumb contact to a demonstrated placement, if one is given, shows how far
the baseline's choice is from what the person did.

By default the planner plans on the object alone. Given
``min_table_clearance_m`` it plans with the table the object rests on (the
plane ``z = min z`` of its surface, paper 002 Sec. 3.2) and keeps every point
of the hand at least that far above it, by the analytic clearance of
:func:`~workbench.sim.table_clearance.table_clearance`:

* the approach line is raised along the table normal just enough for the open
  hand to clear the table at the start (so a low object is approached along
  the table rather than through it);
* the approach stops before the open hand would come closer to the table
  than the clearance (a translation changes the clearance linearly, so the
  whole path is then clear); a hand that reaches that point without touching
  the object has missed it;
* the fingers close onto the table as onto an obstacle
  (:class:`~workbench.sim.world.GraspWorld`'s ``table_height``, the clearance
  above the table top): a finger that meets it stops there (a proximal link
  stopped by it breaks away), as a hand's fingers are stopped by the table
  under the object, and its contacts with the object are the grasp's; a
  candidate whose closed hand is still below the clearance (beyond the touch
  tolerance) gets the status ``"table"``.

Each touching pose is closed as it is and backed off along the approach by
each of ``standoffs_m`` (GraspIt!-style approach distances): on an object
that is low beside the palm, fingers closing from further away wrap it
higher up, above the table.

References
----------
.. [1] Paper 002, Sec. 4 and Fig. 7 (approach directions, start poses).
.. [2] Paper 003, Sec. 5.2 (comparison with GraspIt!).
.. [3] A. T. Miller, S. Knoop, H. I. Christensen, P. K. Allen, "Automatic grasp
   planning using shape primitives", ICRA 2003 (approaches along and across a
   primitive's axis).
"""

from __future__ import annotations

import time
from functools import partial

import numpy as np
import pandas as pd

from workbench.parallel import parallel_map
from workbench.sim.closing import TOUCH_TOL, approach_until_contact, close_hand
from workbench.sim.grasp_types import GraspType, grasp_type
from workbench.sim.hand_spec import BARRETT_BH8, HandSpec
from workbench.sim.kinematics import finger_frames
from workbench.sim.scoring import REJECTED_QUALITY, QualitySettings, grasp_record
from workbench.sim.table_clearance import table_clearance, table_top
from workbench.sim.thumb_search import SearchResult, rank_candidates
from workbench.sim.world import SimObject, planning_world

__all__ = [
    "UNCONSTRAINED",
    "approach_directions",
    "approach_start",
    "closes_same_fingers",
    "principal_directions",
    "unconstrained_search",
    "with_palm_rule",
]

#: Grasp type of the baseline: the hand's thumb, every finger closing, no palm rule.
UNCONSTRAINED = GraspType("unconstrained", palm="any")


def approach_directions(n: int) -> np.ndarray:
    """``n`` unit approach directions spread evenly over the sphere (Fibonacci lattice).

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        Direction ``u`` along which the hand moves (towards the object).
    """
    if int(n) != n or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (1.0 + 5.0**0.5) * k
    r = np.sqrt(1.0 - z**2)
    return -np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def principal_directions(obj: SimObject) -> np.ndarray:
    """The six approach directions along the object's principal axes, both senses.

    Planners that grasp shape primitives approach a cylinder or a cone along
    its axis and perpendicular to it (Miller et al. [3]_); a palm normal along
    a principal axis also has the lowest skewness of paper 002 (Eq. 10), which
    a lattice of directions reaches only by chance.

    Returns
    -------
    numpy.ndarray, shape (6, 3)
        ``+a_0, -a_0, +a_1, ...`` for the rows ``a_i`` of ``obj.principal_axes``.
    """
    axes = np.asarray(obj.principal_axes, dtype=float)
    axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    return np.stack([axes, -axes], axis=1).reshape(-1, 3)


def _reach(hand: HandSpec) -> float:
    """Radius of a ball about the wrist containing the open hand, m."""
    tips = [
        np.linalg.norm(finger_frames(hand, f.name, theta=hand.theta_limits[0]).tip[:3, 3])
        for f in hand.fingers
    ]
    return max(max(tips), np.hypot(hand.palm_radius, hand.palm_height)) + hand.link_radius


def approach_start(hand: HandSpec, obj: SimObject, direction, roll: float) -> np.ndarray:
    """Wrist pose on the ray ``center_mass - s u`` far enough out that the open hand clears the object.

    The wrist's ``z`` axis is ``u`` and its ``x`` axis is turned by ``roll`` about ``u``.
    """
    u = np.asarray(direction, dtype=float)
    u = u / np.linalg.norm(u)
    helper = np.eye(3)[np.argmin(np.abs(u))]
    x0 = np.cross(helper, u)
    x0 /= np.linalg.norm(x0)
    y0 = np.cross(u, x0)
    x = np.cos(roll) * x0 + np.sin(roll) * y0
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, np.cross(u, x), u])
    pose[:3, 3] = obj.center_mass - (obj.max_radius + _reach(hand) + 0.01) * u
    return pose


def _table_start(
    hand: HandSpec,
    obj: SimObject,
    start: np.ndarray,
    spread: float,
    clearance: float,
    max_travel: float,
) -> tuple[np.ndarray, float]:
    """Start pose raised until the open hand clears the table, and the travel that keeps it clear.

    Returns the start and the longest travel along the wrist's ``z`` axis
    after which the open hand is still ``clearance`` above the table (0 if it
    cannot move at all).
    """
    start = start.copy()
    start[2, 3] += max(
        0.0, clearance - table_clearance(obj, start, spread=spread, thetas={}, hand=hand)
    )
    descent = -start[2, 2]
    if descent > 0:
        margin = table_clearance(obj, start, spread=spread, thetas={}, hand=hand) - clearance
        max_travel = min(max_travel, max(0.0, margin) / descent)
    return start, max_travel


def _baseline_item(
    item,
    *,
    hand: HandSpec,
    obj: SimObject,
    gtype: GraspType,
    rolls: np.ndarray,
    spreads: np.ndarray,
    standoffs: np.ndarray,
    settings: QualitySettings,
    thumb_point,
    min_clearance: float | None,
) -> pd.DataFrame:
    index, direction = item
    rows = []
    thumb = gtype.thumb_finger(hand)
    table = None if min_clearance is None else table_top(obj) + min_clearance
    world = planning_world(hand, obj, table_height=table)
    for roll in rolls:
        for spread in spreads:
            start = approach_start(hand, obj, direction, roll)
            travel = 2.0 * float(np.linalg.norm(start[:3, 3] - obj.center_mass))
            if min_clearance is not None:
                start, travel = _table_start(hand, obj, start, spread, min_clearance, travel)
            world.hand.set_configuration(spread, {})
            touching, touched = approach_until_contact(world, start, max_travel=travel)
            if not touched:
                continue
            for standoff in standoffs:
                wrist = touching.copy()
                wrist[:3, 3] -= standoff * wrist[:3, 2]
                closed = close_hand(
                    world,
                    wrist,
                    spread=spread,
                    preshape={},
                    closing=(thumb, *gtype.closing_fingers(hand)),
                    palm_tol=settings.palm_tol,
                    penetration_tol=settings.penetration_tol,
                )
                record = grasp_record(
                    closed, gtype, obj, settings, thumb=thumb, thumb_point=thumb_point
                )
                if min_clearance is not None:
                    clearance = table_clearance(
                        obj,
                        wrist,
                        spread=spread,
                        thetas=closed.thetas,
                        distals=closed.distals,
                        hand=hand,
                    )
                    record["table_clearance_m"] = clearance
                    if clearance < min_clearance - TOUCH_TOL:
                        record.update(status="table", **REJECTED_QUALITY)
                rows.append(
                    {
                        **record,
                        "direction": index,
                        "roll_deg": float(np.degrees(roll)),
                        "standoff_m": float(standoff),
                    }
                )
    return pd.DataFrame(rows)


def unconstrained_search(
    obj: SimObject,
    *,
    hand: HandSpec = BARRETT_BH8,
    n_directions: int = 26,
    n_rolls: int = 8,
    spreads_deg=(0.0,),
    standoffs_m=(0.0,),
    min_table_clearance_m: float | None = None,
    along_axes: bool = False,
    gtype: str | GraspType = UNCONSTRAINED,
    thumb_point=None,
    settings: QualitySettings = QualitySettings(),
    n_jobs: int | None = 1,
    scheduler: str | None = None,
) -> SearchResult:
    """Baseline search over approach directions and rolls; the best epsilon wins.

    Parameters
    ----------
    obj
        The object.
    hand
        The hand.
    n_directions, n_rolls
        Approach directions (Fibonacci lattice) and rolls per direction.
    spreads_deg
        Spread preshapes tried per pose, degrees.
    standoffs_m
        Distances the hand is backed off along the approach from where it
        touched before the fingers close, m (0: close where it touched).
    min_table_clearance_m
        Plan with the table the object rests on, keeping the hand at least
        this far above it, m (module docstring); None plans on the object alone.
    along_axes
        Also approach along the object's principal axes (:func:`principal_directions`),
        numbered after the lattice's ``n_directions``.
    gtype
        Grasp type whose palm rule applies (default: none).
    thumb_point
        ``(3,)`` demonstrated thumb placement; adds its distance to each
        candidate's thumb contact (``thumb_offset_m``).
    settings
        Quality parameters.
    n_jobs, scheduler
        Passed to :func:`~workbench.parallel.parallel_map` (one item per direction).

    Returns
    -------
    SearchResult
        Candidates with ``direction``, ``roll_deg`` and ``standoff_m`` (and,
        with a table, ``table_clearance_m`` of the closed hand); poses where
        the hand missed the object are not candidates.
    """
    if min_table_clearance_m is not None and not np.isfinite(min_table_clearance_m):
        raise ValueError(
            f"min_table_clearance_m must be finite or None, got {min_table_clearance_m!r}"
        )
    standoffs = np.asarray(standoffs_m, dtype=float).reshape(-1)
    if not len(standoffs) or not np.all(np.isfinite(standoffs)) or (standoffs < 0).any():
        raise ValueError(f"standoffs_m must be non-empty, finite and >= 0, got {standoffs_m!r}")
    gtype = grasp_type(gtype)
    rolls = np.radians(np.arange(n_rolls) * 360.0 / n_rolls)
    work = partial(
        _baseline_item,
        hand=hand,
        obj=obj,
        gtype=gtype,
        rolls=rolls,
        spreads=np.radians(np.asarray(spreads_deg, dtype=float)),
        standoffs=standoffs,
        settings=settings,
        thumb_point=None if thumb_point is None else np.asarray(thumb_point, dtype=float),
        min_clearance=None if min_table_clearance_m is None else float(min_table_clearance_m),
    )
    directions = approach_directions(n_directions)
    if along_axes:
        directions = np.vstack([directions, principal_directions(obj)])
    start = time.perf_counter()
    frames = parallel_map(
        work,
        list(enumerate(directions)),
        n_jobs=n_jobs,
        scheduler=scheduler,
        desc="unconstrained search",
    )
    elapsed = time.perf_counter() - start
    frame = pd.concat(frames, ignore_index=True)
    return SearchResult(rank_candidates(frame), gtype.name, elapsed)


def closes_same_fingers(gtype: str | GraspType, hand: HandSpec = BARRETT_BH8) -> bool:
    """Whether a grasp type closes the same fingers against the same thumb as :data:`UNCONSTRAINED`.

    That is the hand's thumb and every other finger (every type of
    :data:`~workbench.sim.grasp_types.GRASP_TYPES` but the lateral pinch).
    :func:`unconstrained_search` with such a type closes every candidate as the
    unconstrained search with the same ``spreads_deg`` does and differs only by the
    palm rule (:func:`with_palm_rule`).
    """
    gtype = grasp_type(gtype)
    thumb = gtype.thumb_finger(hand)
    others = {f for f in hand.finger_names if f != thumb}
    return thumb == hand.thumb and set(gtype.closing_fingers(hand)) == others


def with_palm_rule(result: SearchResult, gtype: str | GraspType) -> SearchResult:
    """An unconstrained baseline's candidates judged by a grasp type's palm rule, ranked again.

    A power type must touch the palm, a precision type must not (paper 003,
    Sec. 5.1); valid candidates that break the rule get the status and the zero
    quality :func:`~workbench.sim.scoring.grasp_record` gives them. For a type that
    :func:`closes_same_fingers`, the valid candidates and their ranks are those of
    ``unconstrained_search(..., gtype=gtype)`` on the same object, grid and spreads
    (ties kept in the search's order), without closing the hand again.

    Parameters
    ----------
    result
        Result of :func:`unconstrained_search` with the default :data:`UNCONSTRAINED` type.
    gtype
        The grasp type whose palm rule applies.

    Returns
    -------
    SearchResult
        The candidates ranked (the rejected ones after the valid ones), ``elapsed_s`` 0:
        no search of its own.
    """
    if result.grasp_type != UNCONSTRAINED.name:
        raise ValueError(
            f"with_palm_rule judges an unconstrained search, got one of type {result.grasp_type!r}"
        )
    gtype = grasp_type(gtype)
    candidates = result.candidates.drop(columns="rank")
    broken = (candidates["status"] == "ok") & ~candidates["palm_contact"].map(gtype.palm_ok)
    candidates.loc[broken, "status"] = gtype.palm_rejection
    for column, value in REJECTED_QUALITY.items():
        candidates.loc[broken, column] = value
    return SearchResult(rank_candidates(candidates), gtype.name, 0.0)
