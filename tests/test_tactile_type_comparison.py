"""Region and punctual measures by grasp type: per-recording means, tables beside the paper, correlations."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from workbench.data.grasp_types import IOBJECT_GRASP_TYPES
from workbench.tactile import (
    MEASURE_COLUMNS,
    MovementQuality,
    column_measure,
    measures_by_type,
    rating_correlations,
    recording_means,
    rise_times,
)


def _frames(rng) -> pd.DataFrame:
    rows = []
    for g, grasp in enumerate(IOBJECT_GRASP_TYPES):
        for r in range(3):
            for _ in range(2):
                values = {
                    m: (g + 1) * (1 + 0.1 * r) + rng.uniform(0, 0.01) for m in MEASURE_COLUMNS
                }
                values["q1_punctual"] = 0.5 * values["q1_region"]
                rows.append({"recording_id": f"{grasp.id}-{r}", "grasp_type": grasp.id, **values})
    return pd.DataFrame(rows)


def test_measure_columns_follow_the_registry():
    expected = "q1_region q1_punctual q2_region q2_punctual q3 q4 q5 q6"
    assert " ".join(MEASURE_COLUMNS) == expected
    assert column_measure("q2_punctual").name == "q2" and column_measure("q6").name == "q6"
    with pytest.raises(ValueError):
        column_measure("n_active")


def test_means_and_the_table_by_type():
    frames = _frames(np.random.default_rng(0))
    per_recording = recording_means(frames)
    assert len(per_recording) == 27 and list(per_recording.columns[2:]) == list(MEASURE_COLUMNS)
    first = frames[frames.recording_id == "side_5-0"]
    mean = per_recording.set_index("recording_id").q3["side_5-0"]
    assert mean == pytest.approx(first.q3.mean())
    reference = pd.DataFrame({"grasp_type": ["top_2", "side_5"], "q1_region": [0.01, 0.02]})
    shuffled = list(reversed(IOBJECT_GRASP_TYPES))
    table = measures_by_type(per_recording, reference, shuffled)
    assert list(table.grasp_type) == [g.id for g in shuffled]
    assert table.q1_underestimation_pct.to_numpy() == pytest.approx(50.0)
    assert table.set_index("grasp_type").paper_q1_region["side_5"] == 0.02
    assert np.isnan(table.set_index("grasp_type").paper_q1_region["top_4"])


def test_correlations_use_the_types_each_measure_is_valid_for():
    per_recording = recording_means(_frames(np.random.default_rng(1)))
    ratings = pd.DataFrame(
        {"grasp_type": [g.id for g in IOBJECT_GRASP_TYPES], "likert_mean": np.arange(9.0)}
    )
    published = pd.DataFrame({"measure": ["q1_region", "q4"], "pearson_r": [0.9, 0.1]})
    corr = rating_correlations(
        per_recording, ratings, published, IOBJECT_GRASP_TYPES, n_resamples=50, seed=0
    ).set_index("measure")
    assert list(corr.index) == list(MEASURE_COLUMNS)
    assert corr.n_types.to_dict() == {
        "q1_region": 9,
        "q1_punctual": 9,
        "q2_region": 9,
        "q2_punctual": 9,
        "q3": 9,
        "q4": 5,
        "q5": 7,
        "q6": 7,
    }
    assert corr.paper_pearson_r["q4"] == 0.1 and np.isnan(corr.paper_pearson_r["q3"])
    assert -1.0 <= corr.pearson_r["q3"] <= 1.0


def test_rise_times_and_concatenated_movements():
    time_s = np.linspace(0.0, 1.0, 101)
    evolution = pd.DataFrame(
        {
            "time_s": time_s,
            "q1_region": np.clip(time_s / 0.5, 0, 1),
            "q1_punctual": np.clip(time_s / 0.1, 0, 1),
        }
    )
    reference = pd.DataFrame({"contacts": ["punctual", "region"], "rise_time_s": [0.1, 0.5]})
    rises = rise_times(evolution, reference).set_index("contacts")
    assert rises.rise_time_s["region"] == pytest.approx(0.4, abs=0.011)
    assert rises.rise_time_s["punctual"] == pytest.approx(0.08, abs=0.011)
    assert rises.paper_rise_time_s.to_dict() == {"region": 0.5, "punctual": 0.1}
    pieces = [
        MovementQuality(evolution.iloc[:50], ["a"] * 50),
        MovementQuality(evolution.iloc[50:], ["b"] * 51),
    ]
    whole = MovementQuality.concat(pieces)
    assert whole.table.index.tolist() == list(range(101)) and whole.contacts[49:51] == ["a", "b"]
