"""Coverage curves ``Q(k)`` of compared grasps, the pairs whose curves cross, and the curves drawn.

The grasp that covers the most of a task at the reference scale ``k0`` need
not cover the most at every scale: two curves ``Q(k)`` can cross (Lin and Sun,
[1]_, Fig. 5e). :func:`coverage_curves` evaluates ``Q(k)`` for the contacts of
several grasps, :func:`crossing_rows` lists every ordered pair that crosses
after ``k0`` and :func:`curve_labels` picks the curves a figure shows.

References
----------
.. [1] Y. Lin, Y. Sun, "Task-Oriented Grasp Planning Based on Disturbance
   Distribution", International Symposium on Robotics Research (ISRR), 2013,
   Sec. 2.3 and Fig. 5.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from .task import coverage_curve
from .task_selection import CoverageScore, first_reversal

__all__ = ["coverage_curves", "crossing_rows", "curve_labels"]


def coverage_curves(scorer: CoverageScore, contacts: Sequence, scales: np.ndarray) -> np.ndarray:
    """``Q(k)`` of each grasp's contacts at ``scales``, one row per grasp.

    Parameters
    ----------
    scorer : CoverageScore
        The task, its contact model and the torque origin.
    contacts : sequence
        Per grasp, its contacts (``points``, ``normals`` and a length, e.g.
        :class:`~workbench.sim.closing.Contacts`).
    scales : numpy.ndarray, shape (s,)
        Increasing scales ``k``.

    Returns
    -------
    numpy.ndarray, shape (len(contacts), s)
        Grasps of fewer than two contacts (no interior) cover nothing.
    """
    return np.array(
        [
            coverage_curve(scorer.hull(c.points, c.normals), scorer.task.wrenches, scales)[1]
            if len(c) >= 2
            else np.zeros(len(scales))
            for c in contacts
        ]
    )


def crossing_rows(
    search: str, task: str, scales: np.ndarray, q: np.ndarray, top: pd.DataFrame, k_0: float
) -> list[dict]:
    """Every ordered pair of compared grasps (a better at k0) whose curves cross later."""
    rows = []
    for a in range(len(q)):
        for b in range(len(q)):
            k_cross = first_reversal(scales, q[a], q[b], k_0) if a != b else float("nan")
            if np.isfinite(k_cross):
                at = int(np.searchsorted(scales, k_0, side="right")) - 1
                rows.append(
                    {
                        "search": search,
                        "task": task,
                        "candidate_a": int(top.candidate[a]),
                        "candidate_b": int(top.candidate[b]),
                        "q_a_k0": q[a, at],
                        "q_b_k0": q[b, at],
                        "k_cross": k_cross,
                        "gain_b_max": float(np.max(q[b] - q[a])),
                    }
                )
    return rows


def curve_labels(
    top: pd.DataFrame,
    q: np.ndarray,
    scales: np.ndarray,
    crossings: pd.DataFrame,
    search: str,
    task: str,
) -> dict:
    """The curves drawn: the best grasp by Q(G, k0) and, when there is one, the grasp that overtakes it most."""
    index = {int(c): i for i, c in enumerate(top.candidate)}
    shown = {f"candidate {top.candidate[0]} (best at k0)": (scales, q[0])}
    if not crossings.empty:
        pairs = crossings[(crossings.search == search) & (crossings.task == task)]
        if len(pairs):
            pair = pairs.sort_values("gain_b_max", ascending=False).iloc[0]
            a, b = index[int(pair.candidate_a)], index[int(pair.candidate_b)]
            if a != 0:
                shown[f"candidate {pair.candidate_a} (a)"] = (scales, q[a])
            shown[f"candidate {pair.candidate_b} (b, overtakes a at k = {pair.k_cross:.3g})"] = (
                scales,
                q[b],
            )
    last = len(q) - 1
    shown.setdefault(f"candidate {top.candidate[last]} (rank {last + 1})", (scales, q[last]))
    return shown
