"""Grasps chosen by the criteria of paper 002: force closure, Q1, skewness, then the simulated execution.

Szynkiewicz, "Robot grasp synthesis under object pose uncertainty" (Sec. 3.3)
ranks grasps by ``Q1 = epsilon_GWS`` (Eq. 9: its magnitude "allows to rank
grasps by their resistance to external disturbances"), keeps only those with
``epsilon_GWS`` above a threshold ``varrho``, selects among them grasps "distinguished by
relatively high value of the epsilon_GWS and simultaneously by a low skewness"
(Eq. 10), and calls a grasp stable when all three measures, the pose
deviation of the object in the hand (Eq. 11-12) included, are within their
thresholds. The pose deviation needs the dynamic simulation, whose use is "to
remove grasps that might seem analytically promising but would fail if
executed in reality" (Sec. 4).

:func:`planned_criteria` ranks the candidates by epsilon and checks the two
planned measures (epsilon and the skewness of the planned palm normal; an
undefined skewness passes, :func:`~workbench.sim.uncertainty.object_skewness`);
:func:`select_grasps` executes those that pass once at the nominal pose
(:func:`~workbench.sim.uncertainty.simulate_grasp`, zero pose error) and keeps
the best-ranked ones whose execution meets every threshold of
:class:`~workbench.sim.uncertainty.Thresholds`, the best of each approach
direction before a second of any: grasps of one direction that differ only in
roll or standoff are near copies, and a pose error that defeats one often
defeats the other.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pandas as pd

from workbench.parallel import parallel_map
from workbench.sim.baseline import UNCONSTRAINED
from workbench.sim.dynamics import DynamicsSettings
from workbench.sim.grasp_types import GraspType
from workbench.sim.hand_spec import BARRETT_BH8, HandSpec
from workbench.sim.replay import planned_grasp
from workbench.sim.scoring import QualitySettings
from workbench.sim.uncertainty import DynamicGrasp, Thresholds, object_skewness, simulate_grasp
from workbench.sim.world import SimObject

__all__ = ["NOMINAL_OUTCOMES", "planned_criteria", "select_grasps"]

#: Outcomes of the execution at the nominal pose kept per candidate (``nominal_<name>``).
NOMINAL_OUTCOMES = ("force_closure", "q1", "skewness", "score_p", "score_o", "lifted", "success")


def planned_criteria(
    obj: SimObject,
    candidates: pd.DataFrame,
    thresholds: Thresholds,
    *,
    grasp: GraspType = UNCONSTRAINED,
) -> pd.DataFrame:
    """Force-closure candidates ranked by epsilon, with their planned skewness and the planned criteria.

    Parameters
    ----------
    obj
        The object.
    candidates
        Force-closure candidates of a planner (``epsilon`` and the pose columns).
    thresholds
        ``q1_min`` (``varrho``), ``skewness_max`` and ``moment_rtol``.
    grasp
        The grasp type the candidates were planned with.

    Returns
    -------
    pandas.DataFrame
        The candidates, best epsilon first, with ``planned_skewness`` (rad, of
        the planned palm normal, the wrist's ``z`` axis, in the object frame; NaN
        where undefined) and ``meets_planned`` (epsilon at least ``q1_min`` and
        the skewness within ``skewness_max``).
    """
    skew = [
        object_skewness(obj, planned_grasp(record, grasp).wrist[:3, 2], thresholds.moment_rtol)
        for _, record in candidates.iterrows()
    ]
    ranked = candidates.assign(planned_skewness=np.asarray(skew, dtype=float))
    ranked["meets_planned"] = (ranked["epsilon"] >= thresholds.q1_min) & np.array(
        [thresholds.skewness_ok(value) for value in skew], dtype=bool
    )
    return ranked.sort_values("epsilon", ascending=False, kind="stable")


def _nominal(grasp: DynamicGrasp, **kwargs) -> dict:
    return simulate_grasp((0.0, 0.0, 0.0), grasp=grasp, **kwargs)


def select_grasps(
    obj: SimObject,
    candidates: pd.DataFrame,
    *,
    n_grasps: int,
    open_margin: float,
    quality: QualitySettings,
    thresholds: Thresholds,
    hand: HandSpec = BARRETT_BH8,
    grasp: GraspType = UNCONSTRAINED,
    settings: DynamicsSettings = DynamicsSettings(),
    n_jobs: int | None = 1,
    scheduler: str | None = None,
) -> pd.DataFrame:
    """Rank candidates by the planned criteria, execute those that meet them at the nominal pose, keep the best.

    Parameters
    ----------
    obj, candidates
        The object and its force-closure candidates whose execution clears the table (e.g. the
        best few of each approach direction, :func:`~workbench.sim.execution_clearance.clear_grasps`).
    n_grasps
        Grasps chosen: the best-ranked whose nominal execution meets every threshold,
        taking the best such grasp of each ``direction`` (by epsilon) before a second
        one of any direction.
    open_margin
        How much more open than planned the fingers start, rad
        (:meth:`~workbench.sim.planned.PlannedGrasp.dynamic`).
    quality, thresholds, hand, grasp, settings
        As for :func:`~workbench.sim.uncertainty.simulate_grasp`; ``grasp`` is the
        grasp type the candidates were planned with.
    n_jobs, scheduler
        Passed to :func:`~workbench.parallel.parallel_map` (one item per execution).

    Returns
    -------
    pandas.DataFrame
        :func:`planned_criteria`'s table with ``nominal_<outcome>`` for every
        :data:`NOMINAL_OUTCOMES` (NaN where the candidate fails the planned criteria and
        is not executed) and ``selected``.
    """
    ranked = planned_criteria(obj, candidates, thresholds, grasp=grasp)
    tried = ranked[ranked["meets_planned"]]
    outcomes = parallel_map(
        partial(
            _nominal, hand=hand, obj=obj, settings=settings, quality=quality, thresholds=thresholds
        ),
        [planned_grasp(record, grasp).dynamic(hand, open_margin) for _, record in tried.iterrows()],
        n_jobs=n_jobs,
        scheduler=scheduler,
        desc="nominal executions",
    )
    columns = [f"nominal_{name}" for name in NOMINAL_OUTCOMES]
    nominal = pd.DataFrame(
        [[outcome[name] for name in NOMINAL_OUTCOMES] for outcome in outcomes],
        index=tried.index,
        columns=columns,
    )
    ranked = ranked.join(nominal)
    stable = ranked[ranked["nominal_success"].eq(True)]
    order = stable.groupby("direction").cumcount().sort_values(kind="stable")
    return ranked.assign(selected=ranked.index.isin(order.index[:n_grasps]))
