"""Thumb-constrained grasp search (paper 003, Sec. 4, Eq. 4-11).

For each thumb placement (a surface point and the allowed thumb direction)
the search runs over the thumb pitch ``theta33`` and the thumb flexion
``theta3`` on a grid of ``step_deg`` (5 degrees in the paper). For each pair
the wrist follows from the thumb chain (:func:`~workbench.sim.kinematics.wrist_from_thumb`,
Eq. 8-9), so the thumb's contact stays on the placement; the other fingers
close until contact or their limit (their ``theta1, theta2`` "commanded to
conform to the surface", Eq. 10-11); candidates that penetrate the object or
break the grasp type's palm rule are rejected; the rest are scored with
epsilon and the wrench-space volume (:mod:`workbench.sim.scoring`). Sphere
types add a second stage that searches the spread ``theta4`` for the best
first-stage pairs, which keeps the work O(n^2) (Sec. 4).

On the grid the palm lands within the palm tolerance only by chance, so for
grasp types that require palm contact the first stage adds, for each pitch,
the flexions between grid values at which the palm touches the object
(:mod:`workbench.sim.palm_contact`: the flexion is continuous in Eq. 9, the
grid a sampling of it) and closes the fingers there. The grid candidates are
kept, so the quality surface over the grid (Fig. 21) stays whole and the
search only adds about one candidate per pitch (19 to the 551 of a 5-degree
grid), and for sphere types the spread of as many palm-contact seeds as grid
seeds; ``flexion`` tells the two apart. Every grid candidate of the search
without palm contact is among them, so its best grasp can only improve. Every candidate records the palm's
clearance (``palm_clearance_m``) and whether the preshaped hand, thumb on its
placement and the other fingers open, already penetrates the object
(``preshape_penetrates``; such a candidate is not closed).

Placements are independent and go through :func:`workbench.parallel.parallel_map`,
one work item each, planned in the worker's open world of the object
(:func:`~workbench.sim.world.planning_world`).

References
----------
.. [1] Paper 003, Sec. 4 (Eq. 4-11, Fig. 6-7), Sec. 4.2 (labelled areas),
   Sec. 5.2 and Fig. 21 (epsilon surface over pitch and flexion).
.. [2] Paper 000, Sec. 2.4 and Fig. 6 (thumb-placement constrained search).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial

import numpy as np
import pandas as pd

from workbench.parallel import parallel_map
from workbench.sim.closing import close_hand
from workbench.sim.grasp_types import GraspType, grasp_type
from workbench.sim.hand_spec import BARRETT_BH8, HandSpec
from workbench.sim.kinematics import wrist_from_thumb
from workbench.sim.palm_contact import palm_clearance, touching_flexions
from workbench.sim.scoring import ExtraScore, QualitySettings, grasp_record
from workbench.sim.surface import surface_points_normals
from workbench.sim.world import GraspWorld, SimObject, planning_world

__all__ = [
    "SearchGrid",
    "SearchResult",
    "rank_candidates",
    "search_placement",
    "thumb_constrained_search",
]


@dataclass(frozen=True)
class SearchGrid:
    """The search grid, in degrees.

    Parameters
    ----------
    step_deg
        Step of pitch, flexion and spread (paper 003: 5 degrees).
    pitch_deg
        Range of the thumb pitch ``theta33``.
    theta3_deg
        Range of the thumb flexion ``theta3``; None for the hand's limits.
    n_spread_seeds
        First-stage candidates (best epsilon) whose spread is searched in the
        second stage of sphere types, of the grid and as many of the palm-contact
        flexions (so the grid's seeds do not depend on ``palm_contact``).
    palm_contact
        Whether grasp types that require palm contact also search, per pitch,
        the flexions between grid values at which the palm touches
        (:func:`~workbench.sim.palm_contact.touching_flexions`).
    """

    step_deg: float = 5.0
    pitch_deg: tuple[float, float] = (0.0, 90.0)
    theta3_deg: tuple[float, float] | None = None
    n_spread_seeds: int = 3
    palm_contact: bool = True

    def __post_init__(self) -> None:
        if not self.step_deg > 0:
            raise ValueError(f"step_deg must be positive, got {self.step_deg}")
        if self.n_spread_seeds < 0:
            raise ValueError("n_spread_seeds must be >= 0")

    def axis(self, lo: float, hi: float) -> np.ndarray:
        """Grid values from ``lo`` to ``hi`` inclusive, radians."""
        count = int(np.floor((hi - lo) / self.step_deg + 1e-9)) + 1
        return np.radians(lo + self.step_deg * np.arange(count))

    def pitches(self) -> np.ndarray:
        """Pitch values, rad."""
        return self.axis(*self.pitch_deg)

    def thetas(self, hand: HandSpec) -> np.ndarray:
        """Thumb flexion values, rad."""
        lo, hi = self.theta3_deg or tuple(np.degrees(hand.theta_limits))
        return self.axis(lo, hi)


def _evaluate(
    world: GraspWorld,
    hand: HandSpec,
    gtype: GraspType,
    obj: SimObject,
    settings: QualitySettings,
    point,
    normal,
    direction,
    theta33: float,
    theta3: float,
    spread: float,
    extra_scores: Mapping[str, ExtraScore] | None,
) -> dict:
    thumb = gtype.thumb_finger(hand)
    wrist = wrist_from_thumb(
        hand, point, normal, direction, theta33=theta33, theta3=theta3, spread=spread, thumb=thumb
    )
    closed = close_hand(
        world,
        wrist,
        spread=spread,
        preshape={thumb: theta3},
        closing=gtype.closing_fingers(hand),
        palm_tol=settings.palm_tol,
        penetration_tol=settings.penetration_tol,
    )
    # the palm does not move while the fingers close
    clearance = palm_clearance(world)
    record = grasp_record(
        closed, gtype, obj, settings, thumb=thumb, thumb_point=point, extra_scores=extra_scores
    )
    record.update(
        theta33_deg=float(np.degrees(theta33)),
        theta3_deg=float(np.degrees(theta3)),
        palm_clearance_m=clearance,
        preshape_penetrates=closed.preshape_penetrates,
    )
    return record


def search_placement(
    world: GraspWorld,
    gtype: str | GraspType,
    point,
    normal,
    direction,
    *,
    grid: SearchGrid = SearchGrid(),
    settings: QualitySettings = QualitySettings(),
    extra_scores: Mapping[str, ExtraScore] | None = None,
) -> pd.DataFrame:
    """Search one placement in an open planning world.

    Parameters
    ----------
    world
        Static world with the hand and the object.
    gtype
        Robot grasp type (name or :class:`GraspType`).
    point, normal, direction
        Placement: surface point (object frame, m), outward normal, thumb direction.
    grid
        Search grid.
    settings
        Quality parameters.
    extra_scores
        Further scores ``f(points, normals)`` added as columns (e.g. task coverage).

    Returns
    -------
    pandas.DataFrame
        One row per candidate (:func:`~workbench.sim.scoring.grasp_record`
        columns plus ``theta33_deg``, ``theta3_deg``, ``palm_clearance_m``,
        ``preshape_penetrates``, ``stage`` and ``flexion``: ``"grid"``, or
        ``"palm_contact"`` for a flexion at which the palm touches).
    """
    gtype = grasp_type(gtype)
    hand = world.hand_spec
    args = (world, hand, gtype, world.obj_spec, settings, point, normal, direction)
    thetas = grid.thetas(hand)
    seek_palm = grid.palm_contact and gtype.palm == "required"
    rows = []
    for theta33 in grid.pitches():
        pitch_rows = [
            {
                **_evaluate(*args, theta33, theta3, gtype.spread, extra_scores),
                "stage": 1,
                "flexion": "grid",
            }
            for theta3 in thetas
        ]
        rows.extend(pitch_rows)
        if not seek_palm:
            continue

        def clearance(theta3: float, theta33: float = theta33) -> float:
            thumb = gtype.thumb_finger(hand)
            world.hand.set_pose(
                wrist_from_thumb(
                    hand,
                    point,
                    normal,
                    direction,
                    theta33=theta33,
                    theta3=theta3,
                    spread=gtype.spread,
                    thumb=thumb,
                )
            )
            return palm_clearance(world)

        touching = touching_flexions(
            clearance, thetas, [row["palm_clearance_m"] for row in pitch_rows]
        )
        rows.extend(
            {
                **_evaluate(*args, theta33, theta3, gtype.spread, extra_scores),
                "stage": 1,
                "flexion": "palm_contact",
            }
            for theta3 in touching
        )
    if gtype.search_spread and grid.n_spread_seeds:
        first = rank_candidates(pd.DataFrame(rows))
        seeds = (
            first[first["status"] == "ok"].groupby("flexion", sort=False).head(grid.n_spread_seeds)
        )
        spreads = grid.axis(*np.degrees(gtype.spread_range))
        spreads = spreads[~np.isclose(spreads, gtype.spread)]
        for _, seed in seeds.iterrows():
            for spread in spreads:
                rows.append(
                    {
                        **_evaluate(
                            *args,
                            np.radians(seed["theta33_deg"]),
                            np.radians(seed["theta3_deg"]),
                            spread,
                            extra_scores,
                        ),
                        "stage": 2,
                        "flexion": seed["flexion"],
                    }
                )
    return pd.DataFrame(rows)


def rank_candidates(candidates: pd.DataFrame) -> pd.DataFrame:
    """Valid candidates first, by epsilon then volume (both descending); adds ``rank`` (1 = best, NaN if invalid)."""
    ordered = (
        candidates.assign(_valid=candidates["status"] == "ok")
        .sort_values(["_valid", "epsilon", "volume"], ascending=False, kind="stable")
        .drop(columns="_valid")
    )
    valid = (ordered["status"] == "ok").to_numpy()
    ordered["rank"] = np.where(valid, np.cumsum(valid), np.nan)
    return ordered.reset_index(drop=True)


def _search_item(
    item,
    *,
    hand: HandSpec,
    obj: SimObject,
    gtype: GraspType,
    grid: SearchGrid,
    settings: QualitySettings,
    extra_scores,
) -> pd.DataFrame:
    index, point, normal, direction = item
    frame = search_placement(
        planning_world(hand, obj),
        gtype,
        point,
        normal,
        direction,
        grid=grid,
        settings=settings,
        extra_scores=extra_scores,
    )
    return frame.assign(placement=index, px_m=point[0], py_m=point[1], pz_m=point[2])


@dataclass(frozen=True)
class SearchResult:
    """Result of a thumb-constrained search.

    Attributes
    ----------
    candidates
        Every evaluated candidate, ranked (:func:`rank_candidates`), with the
        placement index and point.
    grasp_type
        Name of the grasp type searched.
    elapsed_s
        Wall-clock time of the search, s.
    """

    candidates: pd.DataFrame
    grasp_type: str
    elapsed_s: float

    @property
    def n_evaluated(self) -> int:
        """Number of candidates evaluated."""
        return len(self.candidates)

    @property
    def best(self) -> pd.Series | None:
        """The best valid candidate, or None if no candidate is valid."""
        valid = self.candidates[self.candidates["status"] == "ok"]
        return valid.iloc[0] if len(valid) else None

    @property
    def best_epsilon(self) -> float:
        """Epsilon of the best valid candidate, NaN if no candidate is valid."""
        best = self.best
        return np.nan if best is None else float(best["epsilon"])

    def summary(self) -> dict[str, float | int | bool]:
        """The search in one row: candidates evaluated, valid and stable, time, and the best candidate.

        Returns
        -------
        dict
            ``n_evaluated``, ``n_palm_contact`` (candidates at a flexion where the palm
            touches), ``n_valid``, ``n_stable``, ``search_s``, then of the best candidate
            ``best_epsilon``, ``best_volume``, ``best_stable``, ``best_theta33_deg``,
            ``best_theta3_deg``, ``best_spread_deg`` and ``thumb_offset_mm`` (its thumb's
            distance to the placement); NaN (``best_stable`` False) when no candidate is valid.
        """
        best = self.best
        return {
            "n_evaluated": self.n_evaluated,
            "n_palm_contact": int((self.candidates["flexion"] == "palm_contact").sum()),
            "n_valid": int((self.candidates["status"] == "ok").sum()),
            "n_stable": int(self.candidates["stable"].sum()),
            "search_s": self.elapsed_s,
            "best_epsilon": self.best_epsilon,
            "best_volume": np.nan if best is None else best["volume"],
            "best_stable": False if best is None else bool(best["stable"]),
            "best_theta33_deg": np.nan if best is None else best["theta33_deg"],
            "best_theta3_deg": np.nan if best is None else best["theta3_deg"],
            "best_spread_deg": np.nan if best is None else best["spread_deg"],
            "thumb_offset_mm": np.nan if best is None else 1e3 * best["thumb_offset_m"],
        }

    def surface(self, placement: int = 0, value: str = "epsilon") -> pd.DataFrame:
        """A quality surface over pitch (rows) and flexion (columns) for one placement (Fig. 21).

        Stage-1 candidates on the grid only; rejected candidates count as 0.
        """
        c = self.candidates
        rows = c[(c["placement"] == placement) & (c["stage"] == 1) & (c["flexion"] == "grid")]
        if rows.empty:
            raise ValueError(f"no stage-1 candidates for placement {placement}")
        values = rows[value].where(rows["status"] == "ok", 0.0)
        return (
            rows.assign(_v=values)
            .pivot_table(index="theta33_deg", columns="theta3_deg", values="_v")
            .sort_index()
            .sort_index(axis=1)
        )


def thumb_constrained_search(
    obj: SimObject,
    gtype: str | GraspType,
    points,
    directions,
    *,
    hand: HandSpec = BARRETT_BH8,
    grid: SearchGrid = SearchGrid(),
    settings: QualitySettings = QualitySettings(),
    extra_scores: Mapping[str, ExtraScore] | None = None,
    n_jobs: int | None = 1,
    scheduler: str | None = None,
) -> SearchResult:
    """Thumb-constrained search over one or many placements (paper 003, Eq. 4-11).

    Parameters
    ----------
    obj
        The object (:meth:`SimObject.from_rigid`).
    gtype
        Robot grasp type: ``power``, ``power_sphere``, ``precision``,
        ``precision_sphere`` or ``lateral_pinch``.
    points
        ``(m, 3)`` or ``(3,)`` thumb placements in the object frame, m; each
        is moved to the closest surface point.
    directions
        ``(m, 3)`` or ``(3,)`` allowed thumb direction per placement (one for all if ``(3,)``);
        it must not be parallel to the surface normal at its placement.
    hand
        The hand.
    grid
        Search grid.
    settings
        Quality parameters (mu = 0.9, 8 edges, stable at 0.1).
    extra_scores
        Further scores (picklable callables when run in parallel).
    n_jobs, scheduler
        Passed to :func:`~workbench.parallel.parallel_map` (one item per placement).

    Returns
    -------
    SearchResult

    Raises
    ------
    ValueError
        For a direction parallel to the normal, naming the placements.
    """
    gtype = grasp_type(gtype)
    surface, normals = surface_points_normals(obj.mesh, points)
    directions = np.broadcast_to(np.asarray(directions, dtype=float), surface.shape)
    tangential = directions - np.sum(directions * normals, axis=1, keepdims=True) * normals
    length = np.linalg.norm(directions, axis=1)
    bad = np.flatnonzero(np.linalg.norm(tangential, axis=1) <= 1e-6 * length)
    if len(bad):
        raise ValueError(
            f"placements {bad.tolist()}: the thumb direction is parallel to the surface normal "
            "(or zero) there"
        )
    items = [(i, surface[i], normals[i], directions[i]) for i in range(len(surface))]
    work = partial(
        _search_item,
        hand=hand,
        obj=obj,
        gtype=gtype,
        grid=grid,
        settings=settings,
        extra_scores=extra_scores,
    )
    start = time.perf_counter()
    frames = parallel_map(
        work, items, n_jobs=n_jobs, scheduler=scheduler, desc="thumb-constrained search"
    )
    elapsed = time.perf_counter() - start
    return SearchResult(rank_candidates(pd.concat(frames, ignore_index=True)), gtype.name, elapsed)
