"""End to end: the pose-uncertainty study with a small workload (two objects, few samples, via overrides)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from workbench.report import run_study
from workbench.viz.rerun import read_rrd

ROOT = Path(__file__).resolve().parents[1]
OVERRIDES = {
    "objects": {"sphere": {"radius": 0.04}, "cylinder": {"radius": 0.035, "height": 0.12}},
    "n_directions": 12,
    "n_rolls": 2,
    "grasps_per_object": 2,
    "n_samples": 6,
    "n_recorded": 1,
}


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("project")
    (root / "analyses").symlink_to(ROOT / "analyses")
    (root / "datasets").mkdir()
    (root / "datasets" / "reference").symlink_to(ROOT / "datasets" / "reference")
    return run_study("pose_uncertainty", root=root, n_jobs=2, overrides=OVERRIDES)


@pytest.mark.slow
def test_grasps_clear_the_table_and_close(report):
    grasps = pd.read_csv(report / "grasps.csv")
    assert 1 <= len(grasps) <= 4 and set(grasps.object) <= {"sphere", "cylinder"}
    assert (grasps.groupby("object").size() <= 2).all()
    assert (grasps.table_clearance_m >= 0.002).all() and (grasps.static_epsilon > 0).all()
    planner = pd.read_csv(report / "planner.csv").set_index("object")
    assert (planner.n_force_closure <= planner.n_candidates).all()
    assert (planner.n_clear_of_table <= planner.n_force_closure).all()
    assert (planner.n_simulated == np.minimum(planner.n_directions_clear, 2)).all()
    assert planner.n_simulated.sum() == len(grasps)
    approach = grasps[["approach_x", "approach_y", "approach_z"]].to_numpy()
    assert np.allclose(np.linalg.norm(approach, axis=1), 1.0)


@pytest.mark.slow
def test_summary_matches_the_samples(report):
    samples = pd.read_csv(report / "samples.csv")
    summary = pd.read_csv(report / "summary.csv").set_index("label")
    assert (samples.groupby("label").size() == 6).all() and set(samples.label) == set(summary.index)
    by_label = samples.groupby("label")
    for column, source in (
        ("p_force_closure", "force_closure"),
        ("success_rate", "success"),
        ("mean_q1", "q1"),
        ("lift_rate", "lifted"),
        ("mean_skewness", "skewness"),
    ):
        assert np.allclose(summary.loc[by_label.size().index, column], by_label[source].mean())
    assert summary.nominal_success.isin([True, False]).all() and (summary.nominal_q1 >= 0).all()
    # a success needs force closure, a lift, and skewness within pi/8 (the default thresholds)
    success = samples[samples.success]
    assert (
        success.force_closure.all()
        and success.lifted.all()
        and (success.skewness <= np.pi / 8).all()
    )
    assert ((samples.skewness >= 0) & (samples.skewness <= np.pi / 4)).all()
    # pose errors: isotropic, sigma = 1 cm / sqrt(pi / 2); none beyond five sigma
    sigma = 0.01 / np.sqrt(np.pi / 2)
    assert (np.abs(samples[["x_m", "y_m"]]) < 5 * sigma).all().all()
    assert (np.abs(samples.phi_rad) < 5 * np.radians(5.0)).all()
    assert samples.x_m.nunique() == len(samples)


@pytest.mark.slow
def test_comparison_text_and_rerun(report):
    comparison = pd.read_csv(report / "success_vs_paper.csv")
    assert np.allclose(comparison.paper_thumb_constrained_real, 0.79)
    assert np.allclose(comparison.paper_graspit_real, 0.77)
    summary = pd.read_csv(report / "summary.csv")
    assert np.isclose(comparison.loc[0, "success_rate"], summary.success_rate.mean())
    manifest = json.loads((report / "manifest.json").read_text())
    assert manifest["parameters"]["n_samples"] == 6
    assert (
        f"{len(summary)} grasps on {summary.object.nunique()} objects were" in manifest["text"][0]
    )
    chunks = read_rrd(report / "pose_uncertainty.rrd")
    recorded = [e for e in chunks if e.startswith("/simulation/") and e.endswith("/object")]
    assert len(recorded) == len(summary)
    times = [t for batch in chunks[recorded[0]] for t in batch.column("time").to_pylist()]
    assert len(times) > 10 and times == sorted(times)
    assert any(e.startswith("/grasps/") and e.endswith("/hand/contacts/cones") for e in chunks)
