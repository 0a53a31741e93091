"""End to end: the pose-uncertainty study with a small workload (three objects, few samples, via overrides)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from manifest_checks import check_manifest
from rrd_checks import check_study_rrd
from scipy.stats import binomtest

from workbench.report import run_study

ROOT = Path(__file__).resolve().parents[1]
OVERRIDES = {
    "objects": {
        "sphere": {"radius": 0.04},
        "cylinder": {"radius": 0.035, "height": 0.12},
        "cone": {"radius": 0.04, "height": 0.10},
    },
    "n_directions": 26,
    "n_rolls": 8,
    "grasps_per_object": 2,
    "grasps_per_direction": 8,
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
    # two grasps of each object lift it and meet every threshold at the nominal pose, the cone's
    # from above along its axis with F1 and F2 spread
    assert len(grasps) == 6 and set(grasps.object) == {"sphere", "cylinder", "cone"}
    cone = grasps[grasps.object == "cone"]
    assert np.allclose(cone[["approach_x", "approach_y", "approach_z"]], [0.0, 0.0, -1.0])
    assert np.allclose(cone.spread_deg, 30.0)
    assert (grasps.groupby("object").size() == 2).all()
    assert (grasps.table_clearance_m >= 0.002).all() and (grasps.static_epsilon >= 0.05).all()
    planner = pd.read_csv(report / "planner.csv").set_index("object")
    assert (planner.n_force_closure <= planner.n_candidates).all()
    assert (planner.n_clear_of_table <= planner.n_force_closure).all()
    assert (planner.n_meet_planned_criteria <= planner.n_clear_of_table).all()
    assert (planner.n_nominal_lifted <= planner.n_meet_planned_criteria).all()
    assert (planner.n_nominal_success <= planner.n_nominal_lifted).all()
    assert (planner.n_simulated == np.minimum(planner.n_nominal_success, 2)).all()
    assert planner.n_simulated.sum() == len(grasps)
    approach = grasps[["approach_x", "approach_y", "approach_z"]].to_numpy()
    assert np.allclose(np.linalg.norm(approach, axis=1), 1.0)


@pytest.mark.slow
def test_the_selection_follows_the_criteria_of_paper_002(report):
    selection = pd.read_csv(report / "selection.csv")
    planner = pd.read_csv(report / "planner.csv").set_index("object")
    by_object = selection.groupby("object")
    per_direction = selection.groupby(["object", "direction"]).size()
    assert (per_direction <= OVERRIDES["grasps_per_direction"]).all()
    objects = by_object.size().index
    assert (per_direction.groupby("object").size() == planner.n_directions_clear[objects]).all()
    assert (by_object.size() <= planner.n_clear_of_table[objects]).all()
    assert (
        by_object["nominal_lifted"].apply(lambda s: (s == True).sum())  # noqa: E712
        == planner.n_nominal_lifted[objects]
    ).all()
    assert (by_object["meets_planned"].sum() == planner.n_meet_planned_criteria[objects]).all()
    for _, rows in by_object:
        assert rows.epsilon.is_monotonic_decreasing
    # the planned criteria: epsilon at least 0.05, skewness within pi/8 or undefined (the sphere only)
    skew_ok = selection.planned_skewness.isna() | (selection.planned_skewness <= np.pi / 8)
    assert (selection.meets_planned == ((selection.epsilon >= 0.05) & skew_ok)).all()
    assert (selection.planned_skewness.isna() == (selection.object == "sphere")).all()
    # only candidates meeting them are executed at the nominal pose, and only successes are chosen
    assert (selection.nominal_success.notna() == selection.meets_planned).all()
    chosen = selection[selection.selected]
    assert (chosen.nominal_success == True).all()  # noqa: E712 (read as objects)
    # the best-ranked successes, the best of each direction before a second of one
    for _, rows in selection.groupby("object"):
        successes = rows[rows.nominal_success == True]  # noqa: E712
        rounds = successes.groupby("direction").cumcount()
        first = [i for r in sorted(set(rounds)) for i in successes.index[rounds == r]][:2]
        assert sorted(rows.index[rows.selected]) == sorted(first)
    summary = pd.read_csv(report / "summary.csv")
    assert np.allclose(summary.static_epsilon, chosen.epsilon)
    assert summary.nominal_success.all()


@pytest.mark.slow
def test_success_against_the_pose_error_matches_the_samples(report):
    samples = pd.read_csv(report / "samples.csv")
    table = pd.read_csv(report / "success_by_error.csv")
    sigma = 0.01 / np.sqrt(np.pi / 2)  # the default mean position error of 1 cm, 5 degrees in phi
    size = np.hypot(np.hypot(samples.x_m, samples.y_m) / sigma, samples.phi_rad / np.radians(5.0))
    edges = np.quantile(size, [0.0, 0.25, 0.5, 0.75, 1.0])
    # the files hold six significant digits
    np.testing.assert_allclose(table.error_size_low, edges[:-1], rtol=1e-4)
    np.testing.assert_allclose(table.error_size_high, edges[1:], rtol=1e-4)
    assert table.n_samples.sum() == len(samples)
    low = edges.copy()
    low[0] = -np.inf  # the first bin holds its lower edge
    for row, above, high in zip(table.itertuples(), low[:-1], edges[1:]):
        inside = samples[(size > above) & (size <= high)]
        assert len(inside) == row.n_samples
        assert row.success_rate == pytest.approx(inside.success.mean(), abs=1e-6)
        assert row.p_force_closure == pytest.approx(inside.force_closure.mean(), abs=1e-6)
        interval = binomtest(int(inside.success.sum()), len(inside)).proportion_ci(method="wilson")
        assert (row.success_rate_low, row.success_rate_high) == pytest.approx(
            (interval.low, interval.high), abs=1e-6
        )
        position = np.hypot(inside.x_m, inside.y_m).mean()
        assert row.mean_position_error_m == pytest.approx(position, rel=1e-4)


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
        assert np.allclose(
            summary.loc[by_label.size().index, column], by_label[source].mean(), equal_nan=True
        )
    for column, source in (
        ("p_force_closure", "force_closure"),
        ("lift_rate", "lifted"),
        ("success_rate", "success"),
    ):  # Wilson score intervals of the rates over the samples
        for label, rows in by_label:
            interval = binomtest(int(rows[source].sum()), len(rows)).proportion_ci(method="wilson")
            assert summary.loc[label, f"{column}_low"] == pytest.approx(interval.low, abs=1e-6)
            assert summary.loc[label, f"{column}_high"] == pytest.approx(interval.high, abs=1e-6)
    assert (summary.nominal_q1 >= 0.05).all()
    # a success needs force closure, a lift, and skewness within pi/8 (the default thresholds) or undefined
    success = samples[samples.success]
    assert (
        success.force_closure.all()
        and success.lifted.all()
        and (success.skewness.isna() | (success.skewness <= np.pi / 8)).all()
    )
    # skewness is undefined exactly on the sphere (isotropic) and within [0, pi/4] elsewhere
    assert (samples.skewness.isna() == (samples.object == "sphere")).all()
    defined = samples.skewness.dropna()
    assert ((defined >= 0) & (defined <= np.pi / 4)).all()
    # pose errors: isotropic, sigma = 1 cm / sqrt(pi / 2); none beyond five sigma
    sigma = 0.01 / np.sqrt(np.pi / 2)
    assert (np.abs(samples[["x_m", "y_m"]]) < 5 * sigma).all().all()
    assert (np.abs(samples.phi_rad) < 5 * np.radians(5.0)).all()
    assert samples.x_m.nunique() == len(samples)


@pytest.mark.slow
def test_comparison_text_and_rerun(report):
    comparison = pd.read_csv(report / "success_vs_paper.csv")
    assert np.allclose(comparison.paper_success_rate, 0.79)
    assert np.allclose(comparison.paper_graspit_real, 0.77)
    summary = pd.read_csv(report / "summary.csv")
    samples = pd.read_csv(report / "samples.csv")
    assert np.isclose(comparison.loc[0, "success_rate"], summary.success_rate.mean())
    assert comparison.loc[0, "n_samples"] == len(samples)
    top = summary.drop_duplicates("object").label
    assert np.isclose(
        comparison.loc[1, "success_rate"], samples[samples.label.isin(top)].success.mean()
    )
    interval = binomtest(int(samples.success.sum()), len(samples)).proportion_ci(method="wilson")
    assert comparison.loc[0, "success_rate_low"] == pytest.approx(interval.low, abs=1e-6)
    assert comparison.loc[0, "success_rate_high"] == pytest.approx(interval.high, abs=1e-6)
    manifest = json.loads((report / "manifest.json").read_text())
    assert manifest["parameters"]["n_samples"] == 6
    assert (
        f"{len(summary)} grasps on {summary.object.nunique()} objects were" in manifest["text"][1]
    )
    check_manifest(manifest)
    assert manifest["text"][0].startswith("Under planar pose errors of")
    recordings = check_study_rrd(
        report / "pose_uncertainty.rrd",
        "pose_uncertainty",
        {
            "grasps/*": {
                "/world/object/mesh": "Mesh3D",
                "/world/hand/contacts/cones": "LineStrips3D",
                "/series/epsilon": "Scalars",
            },
            "simulation/*": {"/world/object": "Transform3D", "/world/hand/palm": "Transform3D"},
        },
        {("3D", "/world"), ("TimeSeries", "/series")},
    )
    recorded = [i for i in recordings if i.startswith("pose_uncertainty/simulation/")]
    assert len(recorded) == len(summary)
    batches = recordings[recorded[0]]["/world/object"]
    times = [t for batch in batches for t in batch.column("time").to_pylist()]
    assert len(times) > 10 and times == sorted(times)
