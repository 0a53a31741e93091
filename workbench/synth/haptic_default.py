"""``haptic-default``: PHANTOM Omni logs of the tool-use tasks of papers 000 and 001.

Each file is one trial of one task (:mod:`workbench.synth.haptic_tasks`)
simulated by :mod:`workbench.synth.haptic_dynamics`: the tool's pose and the
wrench a sensor between hand and tool sees (contact + gravity + inertia, tool
frame, about the tool's centre of mass), 100 Hz, written by
:func:`workbench.io.haptic.write_haptic_csv` with the tool's name, mass and
centre of mass in the header. Ground truth beside the files:
``ground_truth.json`` (per file: task, tool, mass properties, friction
coefficient, phases) and ``ground_truth.parquet`` (per sample: the pure contact
wrench, the contact point, normal, normal and friction forces, slip and spin).
Parameters and their physical reasons: ``datasets/haptic-default/README.md``.
"""

from __future__ import annotations

import functools
import json
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from workbench.docstrings import fill_doc
from workbench.geometry import RigidObject, make_object
from workbench.io.haptic import write_haptic_csv
from workbench.parallel import parallel_map
from workbench.synth.generator import Generator
from workbench.synth.haptic_dynamics import HapticLog, TaskDesign, simulate
from workbench.synth.haptic_tasks import RATE_HZ, TASKS, draw_style

NAME = "haptic-default"
DEVICE = "PHANTOM Omni"
SUBJECTS = ("s01", "s02", "s03")
TRIALS = (1, 2, 3)
#: Ground-truth sample columns besides ``file`` and ``time_s``.
TRUTH_COLUMNS = (
    *(f"contact_{c}" for c in ("fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm")),
    "contact",
    *(f"point_tool_{a}_m" for a in "xyz"),
    *(f"point_world_{a}_m" for a in "xyz"),
    *(f"normal_{a}" for a in "xyz"),
    "normal_force_n",
    *(f"friction_{a}_n" for a in "xyz"),
    *(f"slip_{a}_m_s" for a in "xyz"),
    "spin_rad_s",
    "torsion_nm",
    "phase",
)


@functools.cache
def _tool(name: str) -> RigidObject:
    """The tool with its default dimensions, built once per process (objects are immutable)."""
    return make_object(name)


def _rng(seed: int, *key: object) -> np.random.Generator:
    """A generator for one named part of the dataset, whatever else is generated."""
    return np.random.default_rng(
        np.random.SeedSequence([seed, *(zlib.crc32(str(k).encode()) for k in key)])
    )


def phases(design: TaskDesign) -> list[list[Any]]:
    """The task's phases as ``[name, start_s, end_s]`` runs of equal labels."""
    labels = design.phase
    breaks = np.flatnonzero(labels[1:] != labels[:-1]) + 1
    starts = np.concatenate([[0], breaks])
    ends = np.concatenate([breaks, [len(labels)]]) - 1
    return [
        [str(labels[a]), float(design.time_s[a]), float(design.time_s[b])]
        for a, b in zip(starts, ends)
    ]


def truth_table(design: TaskDesign, log: HapticLog) -> pd.DataFrame:
    """Per-sample ground truth of one log (columns :data:`TRUTH_COLUMNS` after ``time_s``)."""
    values = np.column_stack(
        [
            log.contact_wrench,
            log.contact,
            design.contact_point_m,
            log.contact_point_world_m,
            design.normal,
            log.normal_force_n,
            log.tangential_force_n,
            log.slip_velocity_m_s,
            log.spin_rad_s,
            log.torsion_nm,
        ]
    )
    table = pd.DataFrame(values, columns=list(TRUTH_COLUMNS[:-1]))
    table["contact"] = table["contact"].astype(bool)
    table.insert(0, "time_s", log.time_s)
    table["phase"] = design.phase.astype(str)
    return table


def _make_file(item: tuple[Path, int, str, str, int]) -> tuple[dict[str, Any], pd.DataFrame]:
    """Simulate and write one trial; return its ground truth."""
    raw_dir, seed, subject, task, trial = item
    name = f"{subject}_{task}_t{trial}.csv"
    tool_name, design_task = TASKS[task]
    tool = _tool(tool_name)
    design = design_task(tool, draw_style(_rng(seed, "style", subject)), _rng(seed, name))
    log = simulate(design, tool)
    columns = {"time_s": log.time_s}
    for k, axis in enumerate("xyz"):
        columns[f"tool.{axis}_m"] = log.position_m[:, k]
    for k, q in enumerate(("qx", "qy", "qz", "qw")):
        columns[f"tool.{q}"] = log.quaternion[:, k]
    for k, c in enumerate(("fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm")):
        columns[c] = log.wrench[:, k]
    columns["contact"] = log.contact.astype(int)
    com = np.array(tool.center_mass).tolist()
    write_haptic_csv(
        columns,
        raw_dir / name,
        device=DEVICE,
        rate_hz=RATE_HZ,
        wrench_frame="tool",
        wrench_point_m=com,
        tool={"name": tool_name, "mass_kg": tool.mass, "com_m": com},
    )
    truth = {
        "file": name,
        "subject": subject,
        "task": task,
        "trial": trial,
        "object": tool_name,
        "tool_mass_kg": tool.mass,
        "tool_com_m": com,
        "tool_inertia_kg_m2": np.array(tool.inertia).tolist(),
        "mu": design.mu,
        "phases": phases(design),
        "wrench_frame": "tool",
        "wrench_point_m": com,
    }
    table = truth_table(design, log)
    table.insert(0, "file", name)
    return truth, table


@fill_doc
def generate(
    raw_dir: Path,
    seed: int,
    n_jobs: int | None = None,
    scheduler: str | None = None,
    *,
    subjects: tuple[str, ...] = SUBJECTS,
    tasks: tuple[str, ...] | None = None,
    trials: tuple[int, ...] = TRIALS,
) -> pd.DataFrame:
    """Write the logs and their ground truth into ``raw_dir``; return the manifest.

    Parameters
    ----------
    %(raw_dir)s
    %(seed)s
    %(n_jobs_scheduler)s
    subjects, tasks, trials
        Restrict the dataset (default: all of :data:`SUBJECTS`,
        :data:`~workbench.synth.haptic_tasks.TASKS`, :data:`TRIALS`).

    Returns
    -------
    pandas.DataFrame
        ``file``, ``subject``, ``object`` (the tool), ``task``, ``trial``.
    """
    unknown = sorted(set(tasks or ()) - set(TASKS))
    if unknown:
        raise ValueError(f"unknown tasks {unknown}; known: {sorted(TASKS)}")
    items = [
        (Path(raw_dir), seed, subject, task, trial)
        for task in (tasks or tuple(TASKS))
        for subject in subjects
        for trial in trials
    ]
    results = parallel_map(
        _make_file, items, n_jobs=n_jobs, scheduler=scheduler, desc="haptic logs"
    )
    truths = [truth for truth, _ in results]
    ground_truth = {"gravity_m_s2": [0.0, 0.0, -9.81], "files": {t["file"]: t for t in truths}}
    (Path(raw_dir) / "ground_truth.json").write_text(
        json.dumps(ground_truth, indent=1, sort_keys=True)
    )
    tables = [table for _, table in results] or [
        pd.DataFrame(columns=["file", "time_s", *TRUTH_COLUMNS])
    ]
    pd.concat(tables, ignore_index=True).to_parquet(
        Path(raw_dir) / "ground_truth.parquet", index=False
    )
    return pd.DataFrame(truths, columns=["file", "subject", "object", "task", "trial"])


GENERATOR = Generator(
    name=NAME,
    modality="haptic",
    description="Synthetic PHANTOM Omni logs of tool-use tasks: tool pose and hand-side wrench (papers 000, 001)",
    generate=generate,
    small={"subjects": ("s01",), "trials": (1,)},
)
