"""The grasp each selection rule chooses per task: by coverage, by effort, two-stage, weighted sum.

Lin and Sun, "Task-based grasp quality measures for grasp synthesis" (Sec. II-D
and III), compare the grasp chosen by the task wrench coverage ``Q_w`` alone,
by the manipulator effort ``Q_e`` alone, and by the two ways of combining them
(:func:`~workbench.grasp.task_selection.two_stage_selection` and
:func:`~workbench.grasp.task_selection.weighted_selection`).
:func:`chosen_per_rule` puts the four choices of every task side by side.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

__all__ = ["chosen_per_rule"]


def chosen_per_rule(
    grasps: pd.DataFrame, two_stage: pd.DataFrame, weighted: pd.DataFrame
) -> pd.DataFrame:
    """Per task: the grasp chosen by Q_w alone, by Q_e alone (feasible), by the two-stage rule and the weighted sum.

    Parameters
    ----------
    grasps
        The candidates: ``task``, ``grasp`` (number), ``q_w``, ``q_e``, ``epsilon``, ``feasible``.
    two_stage, weighted
        The selections of the same candidates, with ``task``, ``grasp`` and ``chosen``.

    Returns
    -------
    pandas.DataFrame
        One row per task and rule (``q_w``, ``q_e``, ``two_stage``, ``weighted``): the chosen
        ``grasp`` and its ``q_w``, ``q_e``, ``epsilon`` (NaN where the rule chooses none), and the
        task's ``n_feasible`` and ``n_candidates``.
    """
    rows = []
    for task, group in grasps.groupby("task", sort=False):
        feasible = group[group.feasible]
        picks = {
            "q_w": group.sort_values("q_w", ascending=False).iloc[0],
            "q_e": feasible.sort_values("q_e").iloc[0] if len(feasible) else None,
            "two_stage": _chosen(two_stage, task),
            "weighted": _chosen(weighted, task),
        }
        for rule, row in picks.items():
            rows.append(
                {
                    "task": task,
                    "rule": rule,
                    "grasp": np.nan if row is None else int(row.grasp),
                    "q_w": np.nan if row is None else row.q_w,
                    "q_e": np.nan if row is None else row.q_e,
                    "epsilon": np.nan if row is None else row.epsilon,
                    "n_feasible": int(len(feasible)),
                    "n_candidates": int(len(group)),
                }
            )
    return pd.DataFrame(rows)


def _chosen(selection: pd.DataFrame, task: str) -> pd.Series | None:
    rows = selection[(selection.task == task) & selection.chosen]
    return rows.iloc[0] if len(rows) else None
