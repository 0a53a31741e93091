"""The task wrench samples of haptic demonstrations: disturbances per recording, pooled per task.

A haptic recording of a tool task gives the disturbances the environment put
on the tool (:func:`~workbench.grasp.task_selection.demonstration`);
:func:`recording_disturbances` reads them from one recording, and
:func:`task_samples` pools the recordings of each task into one task wrench
distribution, subsampled as Lin and Sun do ([1]_, Sec. 3: "a smaller set of data
points was randomly sampled"), with a summary row per task.

References
----------
.. [1] Y. Lin, Y. Sun, "Task-Oriented Grasp Planning Based on Disturbance
   Distribution", International Symposium on Robotics Research (ISRR), 2013,
   Sec. 2.2 and 3 (task wrenches of demonstrations).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from workbench.data import Recording
from workbench.geometry import make_object

from .disturbance import disturbance_sample
from .task_selection import demonstration

__all__ = ["recording_disturbances", "task_samples"]

_WRENCH_SUMMARY = ("fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm")


def recording_disturbances(
    recording: Recording, *, include_inertia: bool = False, include_gravity: bool = False
) -> np.ndarray:
    """The disturbances on the tool during one haptic recording, tool frame, about its centre of mass.

    Parameters
    ----------
    recording : Recording
        A haptic recording whose ``meta.extra`` names its tool.
    include_inertia : bool
        Also remove the tool's inertial wrench (its inertia from the tool model).
    include_gravity : bool
        Add the tool's weight back: the disturbance of a task without
        environment contact, kept at every sample.

    Returns
    -------
    numpy.ndarray, shape (T', 6)
        N and N·m: the samples in contact with the environment, or every
        sample with ``include_gravity``.
    """
    extra = recording.meta.extra
    inertia = np.array(make_object(extra["tool"]["name"]).inertia) if include_inertia else None
    demo = demonstration(
        recording.samples,
        extra,
        inertia_kgm2=inertia,
        include_inertia=include_inertia,
        include_gravity=include_gravity,
    )
    return demo.disturbances if include_gravity else demo.disturbances[demo.contact]


def task_samples(
    per_recording: Sequence[tuple[str, np.ndarray]],
    reference: pd.DataFrame,
    max_samples: int,
    seed: int,
) -> tuple[dict[str, np.ndarray], pd.DataFrame]:
    """The disturbance sample of each task (all recordings pooled) and its summary beside the paper's k.

    Parameters
    ----------
    per_recording : sequence of (task, disturbances)
        One entry per recording (:func:`recording_disturbances`).
    reference : pandas.DataFrame
        The paper's values per ``task``, with a ``paper_k0`` column.
    max_samples : int
        Most samples kept per task (:func:`~workbench.grasp.disturbance.disturbance_sample`).
    seed : int
        Seed of the first task (in sorted order); the next tasks take the next seeds.

    Returns
    -------
    samples : dict
        Task -> sampled disturbances, shape (k, 6).
    summary : pandas.DataFrame
        One row per task: ``task, n_contact_samples, n_sampled``, the mean of
        each wrench component, the median, 95th percentile and largest force,
        and ``paper_k0``.
    """
    tasks = sorted({task for task, _ in per_recording})
    samples, rows = {}, []
    for i, task in enumerate(tasks):
        pooled = np.vstack([w for t, w in per_recording if t == task])
        samples[task], _ = disturbance_sample(pooled, max_samples=max_samples, seed=seed + i)
        force = np.linalg.norm(pooled[:, :3], axis=1)
        rows.append(
            {
                "task": task,
                "n_contact_samples": len(pooled),
                "n_sampled": len(samples[task]),
                **{f"mean_{c}": v for c, v in zip(_WRENCH_SUMMARY, pooled.mean(axis=0))},
                "force_median_n": float(np.median(force)),
                "force_p95_n": float(np.percentile(force, 95)),
                "force_max_n": float(force.max()),
            }
        )
    table = pd.DataFrame(rows).join(reference.set_index("task")[["paper_k0"]], on="task")
    return samples, table
