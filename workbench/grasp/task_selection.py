"""Choosing a grasp for a task: the coverage score, the two-stage rule, the weighted sum, rank agreement.

The task wrench space of a demonstration is the set of disturbances the
environment puts on the tool (paper 000, Eq. 6): :func:`demonstration` reads
them from a haptic recording's samples (the logged load with the tool's
weight, and optionally its inertia, removed; :func:`gravity_wrenches` adds
the weight back for a task without environment contact). A grasp resists a
disturbance ``d`` by applying ``-d`` (paper 000, Sec. 2.2: "the grasp wrench
space should be able to apply the opposite force to resist the disturbance").
:func:`required_wrenches` turns disturbances into the wrenches the grasp must
apply, in wrench-space units ``[f ; lambda tau]``, which is what the coverage
of :mod:`workbench.grasp.task` tests. :class:`CoverageScore` is the coverage
``Q(G, k)`` of contacts, in the form the planners' ``extra_scores`` hook takes.

Paper 001 (Sec. II-D) combines the task wrench coverage ``Q_w`` and the
manipulator effort ``Q_e`` in two ways: sequentially (the best candidates by
``Q_w``, those the arm cannot execute rejected, the least effort chosen;
:func:`two_stage_selection`) or as a weighted sum (:func:`weighted_selection`).
:func:`rank_agreement` measures how far two measures order the same grasps
alike (paper 001, Fig. 5-6: they do not).

References
----------
.. [1] Paper 000, Sec. 2.2-2.3, Eq. 6-9 (Lin & Sun, ISRR 2013).
.. [2] Paper 001, Eq. 2 and Sec. II-D, III (Lin & Sun, task-based grasp quality measures).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation
from scipy.stats import kendalltau, spearmanr

from workbench.geometry.rigid_motion import GRAVITY

from .contact_model import ContactModel
from .disturbance import contact_wrenches
from .task import TaskWrenchSet
from .wrench_space import grasp_wrench_space
from .wrenches import scale_torques

__all__ = [
    "CoverageScore",
    "Demonstration",
    "demonstration",
    "first_reversal",
    "gravity_wrenches",
    "rank_agreement",
    "required_wrenches",
    "two_stage_selection",
    "weighted_selection",
]


def gravity_wrenches(quaternions: np.ndarray, mass_kg: float) -> np.ndarray:
    """The tool's weight as a wrench in the tool frame about its centre of mass, ``[R^T m g ; 0]``.

    For a task without environment contact the disturbance is the weight
    alone, whose direction in the tool frame turns with the tool (paper 000,
    Sec. 2.2, the book lifted on an open palm and rotated).

    Parameters
    ----------
    quaternions : array_like, shape (T, 4)
        Tool-to-world orientation per sample, scalar last.
    mass_kg : float
        Tool mass, kg (>= 0).

    Returns
    -------
    numpy.ndarray, shape (T, 6)
        N and N·m (the torque is zero about the centre of mass).

    References
    ----------
    .. [1] Paper 000, Sec. 2.2 (gravity acts at the centre of mass).
    """
    if not np.isfinite(mass_kg) or mass_kg < 0:
        raise ValueError(f"mass_kg must be finite and >= 0, got {mass_kg}")
    q = np.asarray(quaternions, dtype=float).reshape(-1, 4)
    if len(q) == 0:
        return np.empty((0, 6))
    force = Rotation.from_quat(q).inv().apply(mass_kg * GRAVITY)
    return np.hstack([np.atleast_2d(force), np.zeros((len(q), 3))])


@dataclass(frozen=True)
class Demonstration:
    """A tool demonstration: the tool's motion and the disturbances on it.

    Attributes
    ----------
    time_s, positions, quaternions
        ``(T,)``, ``(T, 3)``, ``(T, 4)``: sample times and the tool frame's pose.
    disturbances
        ``(T, 6)`` wrench the environment applies to the tool, tool frame, about
        its centre of mass (N, N·m), with the tool's weight added when asked.
    contact
        ``(T,)`` whether the tool touched the environment.
    """

    time_s: np.ndarray
    positions: np.ndarray
    quaternions: np.ndarray
    disturbances: np.ndarray
    contact: np.ndarray


_POSE = ["tool.x_m", "tool.y_m", "tool.z_m"], ["tool.qx", "tool.qy", "tool.qz", "tool.qw"]
_WRENCH = ["fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"]


def demonstration(
    samples: pd.DataFrame,
    extra: dict,
    *,
    inertia_kgm2: np.ndarray | None = None,
    include_inertia: bool = False,
    include_gravity: bool = False,
) -> Demonstration:
    """The disturbances of one haptic recording (paper 000 Eq. 6 with ``w_n`` compensated).

    Parameters
    ----------
    samples : pandas.DataFrame
        A haptic recording's samples: ``time_s``, ``tool.x_m .. tool.qw``,
        ``fx_n .. tz_nm`` and ``contact``.
    extra : dict
        The recording's ``meta.extra``: ``wrench_frame``, ``wrench_point_m``
        and ``tool`` (``mass_kg``, ``com_m``).
    inertia_kgm2 : array_like, shape (3, 3), optional
        The tool's inertia about its centre of mass (needed with ``include_inertia``).
    include_inertia : bool
        Also remove the tool's inertial wrench (from smoothed pose derivatives).
    include_gravity : bool
        Add the tool's weight back (:func:`gravity_wrenches`): the disturbance
        of a task without environment contact, such as carrying a cup.

    Returns
    -------
    Demonstration

    References
    ----------
    .. [1] Paper 000, Sec. 2.2 and Eq. 6.
    """
    missing = [
        c for c in ["time_s", *_POSE[0], *_POSE[1], *_WRENCH, "contact"] if c not in samples.columns
    ]
    if missing:
        raise ValueError(f"samples lack the columns {missing}")
    tool = extra["tool"]
    time_s = samples["time_s"].to_numpy(dtype=float)
    positions, quaternions = (
        samples[_POSE[0]].to_numpy(dtype=float),
        samples[_POSE[1]].to_numpy(dtype=float),
    )
    disturbances = contact_wrenches(
        time_s,
        positions,
        quaternions,
        samples[_WRENCH].to_numpy(dtype=float),
        wrench_frame=extra["wrench_frame"],
        wrench_point_m=np.asarray(extra["wrench_point_m"], dtype=float),
        mass_kg=float(tool["mass_kg"]),
        center_of_mass_m=np.asarray(tool["com_m"], dtype=float),
        inertia_kgm2=inertia_kgm2,
        include_inertia=include_inertia,
    )
    if include_gravity:
        disturbances = disturbances + gravity_wrenches(quaternions, float(tool["mass_kg"]))
    return Demonstration(
        time_s, positions, quaternions, disturbances, samples["contact"].to_numpy() > 0
    )


def required_wrenches(disturbances: np.ndarray, torque_scale: float) -> np.ndarray:
    """Wrenches a grasp must apply to balance the disturbances, in wrench-space units.

    Parameters
    ----------
    disturbances : array_like, shape (T, 6)
        Wrenches the environment applies to the tool, ``[F, N]`` about the
        centre of mass, tool frame, N and N·m.
    torque_scale : float
        ``lambda`` of the grasp wrench space, 1/m.

    Returns
    -------
    numpy.ndarray, shape (T, 6)
        ``[-F ; -lambda N]``.

    References
    ----------
    .. [1] Paper 000, Sec. 2.1 (Eq. 2, torque scale) and 2.2.
    """
    w = np.asarray(disturbances, dtype=float).reshape(-1, 6)
    return scale_torques(-w, torque_scale)


@dataclass(frozen=True)
class CoverageScore:
    """``Q(G, k)`` of a grasp's contacts for one task, as a planner's extra score.

    Calling it with contact points and inward normals builds the grasp
    wrench space (:func:`~workbench.grasp.grasp_wrench_space`, hard contacts,
    linearised cones) and returns the share of the task's required wrenches
    inside ``k W(G)`` (paper 000 Eq. 7-8, paper 001 Eq. 2). Fewer than two
    contacts give 0 (their wrench space has no interior). Picklable, so it
    can go to worker processes.

    Parameters
    ----------
    task : TaskWrenchSet
        Required wrenches (:func:`required_wrenches`) and their weights.
    k : float
        Scale, e.g. ``k0`` of Eq. 9.
    contact : ContactModel
        Friction coefficient and cone edges (paper 000, Sec. 3: 1 and 8), and
        the torque scale ``lambda`` (1/m) fixed to the task's.
    center_of_mass : array_like, shape (3,)
        Torque origin, m.
    """

    task: TaskWrenchSet
    k: float
    contact: ContactModel
    center_of_mass: tuple[float, float, float]

    def __post_init__(self) -> None:
        if self.contact.torque_scale is None:
            raise ValueError("CoverageScore needs a contact model with the task's torque_scale")

    def hull(self, points: np.ndarray, normals: np.ndarray):
        """The grasp wrench space of the contacts (:class:`~workbench.grasp.hull.WrenchHull`)."""
        return grasp_wrench_space(
            np.asarray(points, dtype=float).reshape(-1, 3),
            np.asarray(normals, dtype=float).reshape(-1, 3),
            self.contact,
            center_of_mass=np.asarray(self.center_of_mass, dtype=float),
        )

    def __call__(self, points: np.ndarray, normals: np.ndarray) -> float:
        if len(np.asarray(points).reshape(-1, 3)) < 2:
            return 0.0
        return self.task.coverage(self.hull(points, normals), self.k)


def _check_columns(candidates: pd.DataFrame, columns: Sequence[str]) -> None:
    missing = [c for c in columns if c not in candidates.columns]
    if missing:
        raise ValueError(f"candidates lack the columns {missing}")


def two_stage_selection(
    candidates: pd.DataFrame,
    n_candidates: int,
    *,
    coverage: str = "q_w",
    effort: str = "q_e",
    feasible: str = "feasible",
) -> pd.DataFrame:
    """Paper 001's sequential rule: the best ``n_candidates`` by coverage, the feasible ones, least effort.

    Parameters
    ----------
    candidates : pandas.DataFrame
        One row per grasp with the coverage, the effort and whether the arm
        can execute the motion with it.
    n_candidates : int
        Size of the first-stage set (the preliminary candidates by ``Q_w``).
    coverage, effort, feasible : str
        Column names.

    Returns
    -------
    pandas.DataFrame
        The candidates with ``coverage_rank`` (1 = largest coverage),
        ``stage1`` (in the first-stage set), ``effort_rank`` (1 = least effort
        among the feasible first-stage candidates, NaN elsewhere) and
        ``chosen`` (the single selected grasp; none when no first-stage
        candidate is feasible), ordered by coverage rank.

    References
    ----------
    .. [1] Paper 001, Sec. II-D.
    """
    if n_candidates < 1:
        raise ValueError(f"n_candidates must be >= 1, got {n_candidates}")
    _check_columns(candidates, (coverage, effort, feasible))
    table = candidates.sort_values(coverage, ascending=False, kind="stable").reset_index(drop=True)
    table["coverage_rank"] = np.arange(1, len(table) + 1)
    table["stage1"] = table["coverage_rank"] <= n_candidates
    eligible = (
        table["stage1"] & table[feasible].astype(bool) & np.isfinite(table[effort].astype(float))
    )
    table["effort_rank"] = table[effort].where(eligible).rank(method="first")
    table["chosen"] = table["effort_rank"] == 1
    return table


def weighted_selection(
    candidates: pd.DataFrame,
    weight: float,
    *,
    coverage: str = "q_w",
    effort: str = "q_e",
    feasible: str = "feasible",
) -> pd.DataFrame:
    """The weighted sum of paper 001: ``S = weight * Q_w' + (1 - weight) * (1 - Q_e')``.

    ``Q_w'`` and ``Q_e'`` are min-max normalised over the feasible candidates
    (both 0 when all are equal), so ``weight = 1`` ranks by coverage alone and
    ``weight = 0`` by effort alone. Infeasible candidates get ``S = NaN``.

    Parameters
    ----------
    candidates : pandas.DataFrame
    weight : float
        In [0, 1]; the share given to the coverage.
    coverage, effort, feasible : str
        Column names.

    Returns
    -------
    pandas.DataFrame
        The candidates with ``score`` and ``chosen`` (largest score), ordered by score.

    References
    ----------
    .. [1] Paper 001, Sec. III ("combined as one global measure using weighted sum").
    """
    if not 0.0 <= weight <= 1.0:
        raise ValueError(f"weight must be in [0, 1], got {weight}")
    _check_columns(candidates, (coverage, effort, feasible))
    table = candidates.reset_index(drop=True)
    ok = table[feasible].astype(bool) & np.isfinite(table[effort].astype(float))

    def normalised(column: str) -> pd.Series:
        values = table[column].astype(float).where(ok)
        span = values.max() - values.min()
        return (values - values.min()) / span if span > 0 else values * 0.0

    table["score"] = weight * normalised(coverage) + (1.0 - weight) * (1.0 - normalised(effort))
    table = table.sort_values(
        "score", ascending=False, kind="stable", na_position="last"
    ).reset_index(drop=True)
    table["chosen"] = False
    if ok.any():
        table.loc[0, "chosen"] = True
    return table


def rank_agreement(
    frame: pd.DataFrame,
    measures: Sequence[str],
    *,
    by: str | None = None,
    lower_is_better: Sequence[str] = (),
) -> pd.DataFrame:
    """Spearman and Kendall rank correlation of each pair of measures over the same grasps.

    Measures listed in ``lower_is_better`` (an effort) are negated first, so a
    positive correlation always means the two measures prefer the same grasps.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per grasp.
    measures : sequence of str
        Columns to compare (at least two).
    by : str, optional
        Group column (e.g. the task); one row per group and pair.
    lower_is_better : sequence of str
        Measures for which a smaller value is the better grasp.

    Returns
    -------
    pandas.DataFrame
        ``[by,] measure_a, measure_b, n, spearman_rho, spearman_p, kendall_tau, kendall_p``;
        NaN where fewer than three grasps have both values or one is constant.

    References
    ----------
    .. [1] Paper 001, Sec. III and Fig. 5 (no correlation between Q_w and Q_e).
    """
    if len(measures) < 2:
        raise ValueError("rank_agreement needs at least two measures")
    _check_columns(frame, list(measures) + ([by] if by else []))
    groups = frame.groupby(by, sort=False) if by else [(None, frame)]
    rows = []
    for key, group in groups:
        for a, b in combinations(measures, 2):
            x = group[a].astype(float) * (-1.0 if a in lower_is_better else 1.0)
            y = group[b].astype(float) * (-1.0 if b in lower_is_better else 1.0)
            both = np.isfinite(x) & np.isfinite(y)
            x, y = x[both].to_numpy(), y[both].to_numpy()
            row = {"measure_a": a, "measure_b": b, "n": int(len(x))}
            if len(x) >= 3 and np.ptp(x) > 0 and np.ptp(y) > 0:
                rho, rho_p = spearmanr(x, y)
                tau, tau_p = kendalltau(x, y)
                row.update(
                    spearman_rho=float(rho),
                    spearman_p=float(rho_p),
                    kendall_tau=float(tau),
                    kendall_p=float(tau_p),
                )
            else:
                row.update(
                    spearman_rho=np.nan, spearman_p=np.nan, kendall_tau=np.nan, kendall_p=np.nan
                )
            rows.append({by: key, **row} if by else row)
    return pd.DataFrame(rows)


def first_reversal(k: np.ndarray, q_a: np.ndarray, q_b: np.ndarray, start: float) -> float:
    """The smallest scale above ``start`` at which grasp b covers more than grasp a, when a covers more at ``start``.

    Two coverage curves may cross before both reach 1 (paper 000, Fig. 5e):
    the grasp that is better at ``k0`` is not better at every scale.

    Parameters
    ----------
    k : array_like, shape (n,)
        Increasing scales at which both curves are given.
    q_a, q_b : array_like, shape (n,)
        ``Q(k)`` of the two grasps.
    start : float
        The reference scale (``k0``); the curves are compared at the last
        ``k <= start``.

    Returns
    -------
    float
        The first such scale; NaN when a is not strictly better at ``start``
        or b never overtakes it.

    References
    ----------
    .. [1] Paper 000, Sec. 2.3 and Fig. 5(e).
    """
    k, q_a, q_b = (np.asarray(v, dtype=float) for v in (k, q_a, q_b))
    if not (k.shape == q_a.shape == q_b.shape) or k.ndim != 1:
        raise ValueError("k, q_a and q_b must be 1-D arrays of one length")
    if np.any(np.diff(k) <= 0):
        raise ValueError("k must be strictly increasing")
    at = int(np.searchsorted(k, start, side="right")) - 1
    if at < 0 or not q_a[at] > q_b[at]:
        return float("nan")
    later = np.flatnonzero(q_b[at + 1 :] > q_a[at + 1 :])
    return float(k[at + 1 + later[0]]) if len(later) else float("nan")
