"""Tables of a grasp search for tasks: the chosen grasps, the cross-task comparison and the findings.

From the candidates of thumb-constrained searches scored by task coverage
``Q(G, k0)`` and by epsilon: the best grasp per search and task by each
measure (:func:`chosen_grasps`), the best grasp of each task of one tool on
every task of that tool (:func:`cross_task`), and one row per finding of Lin
and Sun [1]_ with the numbers behind it and whether it holds here
(:func:`findings_table`).

References
----------
.. [1] Y. Lin, Y. Sun, "Task-Oriented Grasp Planning Based on Disturbance
   Distribution", International Symposium on Robotics Research (ISRR), 2013,
   Sec. 3 and Fig. 5, 7-9.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .task_selection import rank_agreement

__all__ = ["chosen_grasps", "cross_task", "findings_table"]


def chosen_grasps(candidates: pd.DataFrame) -> pd.DataFrame:
    """Per search and task: the candidate with the largest Q(G, k0) and the one with the largest epsilon."""
    rows = []
    for (search, task), group in candidates.groupby(["search", "task"], sort=False):
        for criterion in ("q_k0", "epsilon"):
            best = group.sort_values(
                [criterion, "q_k0" if criterion == "epsilon" else "epsilon"], ascending=False
            ).iloc[0]
            rows.append(
                {
                    "search": search,
                    "task": task,
                    "chosen_by": criterion,
                    "candidate": int(best.candidate),
                    "pz_m": best.pz_m,
                    "distance_m": best.distance_m,
                    "q_k0": best.q_k0,
                    "epsilon": best.epsilon,
                    "k0": best.k0,
                }
            )
    return pd.DataFrame(rows)


def cross_task(candidates: pd.DataFrame, search: str, tasks: tuple[str, str]) -> pd.DataFrame:
    """The best grasp for each task of one tool, with its coverage of every task of the tool."""
    rows = candidates[candidates.search == search]
    wide = rows.pivot_table(index="candidate", columns="task", values="q_k0")
    out = []
    for task in tasks:
        best = wide[task].idxmax()
        out.append(
            {
                "best_for": task,
                "candidate": int(best),
                **{f"q_{t}": float(wide.loc[best, t]) for t in tasks},
                "pz_m": float(rows.loc[rows.candidate == best, "pz_m"].iloc[0]),
            }
        )
    return pd.DataFrame(out)


def _near_far(rows: pd.DataFrame) -> tuple[float, float]:
    """Best Q(G, k0) over the placements nearer and farther than the median distance to the working end."""
    middle = np.median(np.unique(rows.distance_m.round(4)))
    return float(rows.loc[rows.distance_m < middle, "q_k0"].max()), float(
        rows.loc[rows.distance_m > middle, "q_k0"].max()
    )


def findings_table(
    candidates: pd.DataFrame, cross: pd.DataFrame, crossings: pd.DataFrame, reference: pd.DataFrame
) -> pd.DataFrame:
    """One row per finding of Lin and Sun (ISRR 2013) with the measured numbers and whether it holds."""
    paper = reference.set_index("task")["paper_finding"]
    rows = []
    for search, task in (
        ("pencil", "writing"),
        ("hammer", "striking"),
        ("hammer_precision", "striking"),
    ):
        group = candidates[(candidates.search == search) & (candidates.task == task)]
        if group.empty:
            continue
        near, far = _near_far(group)
        fc = group[group.force_closure]
        rho = (
            rank_agreement(
                fc.assign(closeness=-fc.distance_m), ["q_k0", "closeness"]
            ).spearman_rho.iloc[0]
            if len(fc) >= 3
            else np.nan
        )
        rows.append(
            {
                "finding": f"{search}/{task}: near the working end covers more",
                "paper": paper.get(task, ""),
                "value_a": near,
                "value_b": far,
                "value_c": rho,
                "meaning": "best Q near half / best Q far half / Spearman(Q, closeness) over force-closure grasps",
                "holds": bool(near > far),
            }
        )
    if len(cross) == 2:
        cut, spread = (
            cross.set_index("best_for").loc["cutting"],
            cross.set_index("best_for").loc["spreading"],
        )
        rows.append(
            {
                "finding": "knife: cutting and spreading prefer different grasps",
                "paper": paper.get("cutting", ""),
                "value_a": cut.q_cutting - spread.q_cutting,
                "value_b": spread.q_spreading - cut.q_spreading,
                "value_c": float(cut.candidate != spread.candidate),
                "meaning": "Q_cut(best cut) - Q_cut(best spread) / "
                "Q_spread(best spread) - Q_spread(best cut) / different grasps",
                "holds": bool(
                    cut.candidate != spread.candidate
                    and cut.q_cutting > spread.q_cutting
                    and spread.q_spreading > cut.q_spreading
                ),
            }
        )
    n_pairs = 0 if crossings.empty else len(crossings)
    rows.append(
        {
            "finding": "Q(k) curves of two grasps can cross (Fig. 5e)",
            "paper": "Fig. 5(e)",
            "value_a": float(n_pairs),
            "value_b": float(crossings.k_cross.min()) if n_pairs else np.nan,
            "value_c": float(crossings.gain_b_max.max()) if n_pairs else np.nan,
            "meaning": "crossing pairs among the compared grasps / smallest k_cross / largest lead of b after crossing",
            "holds": bool(n_pairs > 0),
        }
    )
    return pd.DataFrame(rows)
