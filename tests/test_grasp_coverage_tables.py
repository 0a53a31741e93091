"""Tables of task-coverage searches: Q(k) curves and their crossings, chosen grasps, findings, task samples."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import pytest
from test_study_task_wrench_coverage import CONTACT, CUBE_NORMALS, CUBE_POINTS

from workbench.grasp import TaskWrenchSet, coverage_curve
from workbench.grasp.coverage_curves import coverage_curves, crossing_rows, curve_labels
from workbench.grasp.coverage_findings import chosen_grasps, cross_task, findings_table
from workbench.grasp.task_samples import task_samples
from workbench.grasp.task_selection import CoverageScore

SCALES = np.linspace(0.0, 3.0, 7)
# grasp 0 is better at k0 = 1, grasp 1 overtakes it at k = 2, grasp 2 never does
CURVES = np.array(
    [
        [0.0, 0.3, 0.5, 0.6, 0.7, 0.8, 0.9],
        [0.0, 0.1, 0.4, 0.6, 0.9, 1.0, 1.0],
        [0.0, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5],
    ]
)
TOP = pd.DataFrame({"candidate": [7, 3, 5]})


@dataclass
class _Contacts:
    points: np.ndarray
    normals: np.ndarray

    def __len__(self) -> int:
        return len(self.points)


def test_coverage_curves_of_contacts():
    required = np.random.default_rng(0).normal(size=(50, 6)) * 0.3
    scorer = CoverageScore(TaskWrenchSet(required), 1.0, CONTACT, (0.0, 0.0, 0.0))
    grasps = [_Contacts(CUBE_POINTS, CUBE_NORMALS), _Contacts(CUBE_POINTS[:1], CUBE_NORMALS[:1])]
    q = coverage_curves(scorer, grasps, SCALES)
    assert q.shape == (2, len(SCALES))
    expected = coverage_curve(scorer.hull(CUBE_POINTS, CUBE_NORMALS), required, SCALES)[1]
    np.testing.assert_array_equal(q[0], expected)
    assert np.all(np.diff(q[0]) >= 0) and q[0, -1] > 0
    np.testing.assert_array_equal(q[1], np.zeros(len(SCALES)))


def test_crossing_rows_and_the_curves_drawn():
    rows = crossing_rows("pencil", "writing", SCALES, CURVES, TOP, 1.0)
    assert [(r["candidate_a"], r["candidate_b"]) for r in rows] == [(7, 3)]
    row = rows[0]
    assert row["k_cross"] == 2.0 and row["q_a_k0"] == 0.5 and row["q_b_k0"] == 0.4
    assert row["gain_b_max"] == pytest.approx(0.2)
    shown = curve_labels(TOP, CURVES, SCALES, pd.DataFrame(rows), "pencil", "writing")
    assert list(shown) == [
        "candidate 7 (best at k0)",
        "candidate 3 (b, overtakes a at k = 2)",
        "candidate 5 (rank 3)",
    ]
    alone = curve_labels(TOP, CURVES, SCALES, pd.DataFrame(), "pencil", "writing")
    assert list(alone) == ["candidate 7 (best at k0)", "candidate 5 (rank 3)"]


def _candidates() -> pd.DataFrame:
    rows = []
    for search, task in (("pencil", "writing"), ("knife", "cutting"), ("knife", "spreading")):
        for c in range(4):
            q = {"writing": 0.1 * (4 - c), "cutting": 0.2 * c, "spreading": 0.2 * (3 - c)}[task]
            rows.append(
                {
                    "search": search,
                    "task": task,
                    "candidate": c,
                    "pz_m": 0.01 * c,
                    "distance_m": 0.01 * c,
                    "q_k0": q,
                    "epsilon": 0.05 * c,
                    "k0": 1.0,
                    "force_closure": True,
                }
            )
    return pd.DataFrame(rows)


def test_chosen_grasps_and_the_cross_task_table():
    candidates = _candidates()
    chosen = chosen_grasps(candidates)
    assert len(chosen) == 6
    by = chosen.set_index(["search", "task", "chosen_by"]).candidate
    assert by[("pencil", "writing", "q_k0")] == 0 and by[("pencil", "writing", "epsilon")] == 3
    cross = cross_task(candidates, "knife", ("cutting", "spreading"))
    assert list(cross.best_for) == ["cutting", "spreading"] and list(cross.candidate) == [3, 0]
    assert cross.q_cutting.tolist() == pytest.approx([0.6, 0.0])


def test_findings_hold_or_not_from_the_numbers():
    candidates = _candidates()
    cross = cross_task(candidates, "knife", ("cutting", "spreading"))
    crossings = pd.DataFrame(crossing_rows("pencil", "writing", SCALES, CURVES, TOP, 1.0))
    reference = pd.DataFrame(
        {"task": ["writing", "cutting"], "paper_finding": ["near the tip", "different grasps"]}
    )
    findings = findings_table(candidates, cross, crossings, reference).set_index("finding")
    near = findings.loc["pencil/writing: near the working end covers more"]
    assert near.holds and near.value_a == pytest.approx(0.4) and near.paper == "near the tip"
    assert findings.loc["knife: cutting and spreading prefer different grasps"].holds
    crossing = findings.loc["Q(k) curves of two grasps can cross (Fig. 5e)"]
    assert crossing.holds and crossing.value_a == 1.0 and crossing.value_b == 2.0
    none = findings_table(candidates, cross, pd.DataFrame(), reference).iloc[-1]
    assert not none.holds and np.isnan(none.value_b)


def test_task_samples_pool_recordings_per_task():
    rng = np.random.default_rng(1)
    per_recording = [
        ("writing", rng.normal(size=(30, 6))),
        ("cutting", rng.normal(size=(20, 6))),
        ("writing", rng.normal(size=(10, 6))),
    ]
    reference = pd.DataFrame({"task": ["cutting", "writing"], "paper_k0": [4.0, 2.0]})
    samples, summary = task_samples(per_recording, reference, 25, seed=3)
    assert list(summary.task) == ["cutting", "writing"] and set(samples) == {"cutting", "writing"}
    assert summary.n_contact_samples.tolist() == [20, 40]
    assert summary.n_sampled.tolist() == [20, 25] and len(samples["writing"]) == 25
    pooled = np.vstack([per_recording[0][1], per_recording[2][1]])
    assert summary.mean_fx_n.iloc[1] == pytest.approx(pooled[:, 0].mean())
    assert summary.force_max_n.iloc[1] == pytest.approx(np.linalg.norm(pooled[:, :3], axis=1).max())
    assert summary.paper_k0.tolist() == [4.0, 2.0]
    again, _ = task_samples(per_recording, reference, 25, seed=3)
    np.testing.assert_array_equal(again["writing"], samples["writing"])
