"""End to end: the thumb-constrained planning study on the small mocap dataset (workload shrunk by overrides)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from manifest_checks import check_manifest
from rrd_checks import check_study_rrd

from workbench.report import run_study
from workbench.synth import make_datasets

ROOT = Path(__file__).resolve().parents[1]
#: A 15-degree grid, a coarse baseline and three error levels keep the run near a minute.
OVERRIDES = {
    "step_deg": 15.0,
    "baseline_directions": 6,
    "baseline_rolls": 2,
    "size_errors": [0.0, 0.05, 0.1],
    "thumb_errors_m": [0.0, 0.005, 0.01],
    "n_logged_best": 1,
}


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("project")
    (root / "analyses").symlink_to(ROOT / "analyses")
    make_datasets(root / "datasets", small=True, only=["mocap-default"], n_jobs=2)
    (root / "datasets" / "reference").symlink_to(ROOT / "datasets" / "reference")
    return run_study("thumb_constrained_planning", root=root, n_jobs=2, overrides=OVERRIDES)


@pytest.mark.slow
def test_placements_recovered(report):
    recovery = pd.read_csv(report / "placement_recovery.csv")
    assert len(recovery) == 18 and recovery.valid.all()
    assert recovery.surface_error_mm.median() < 3.0 and recovery.direction_error_deg.median() < 5.0


@pytest.mark.slow
def test_best_grasps_and_counts(report):
    best = pd.read_csv(report / "best_grasps.csv")
    assert len(best) == 18
    assert set(best.robot_grasp_type) == {
        "power",
        "power_sphere",
        "precision",
        "precision_sphere",
        "lateral_pinch",
    }
    # 7 pitches x 10 flexions; sphere types add up to 3 seeds x 6 spreads; power types add the
    # flexions where the palm touches (and sphere types the spreads of as many of them)
    plain = ~best.robot_grasp_type.str.endswith("sphere")
    on_grid = best.n_evaluated - best.n_palm_contact
    assert (on_grid[plain] == 70).all()
    assert on_grid[~plain].between(71, 88).all()
    palm = best.robot_grasp_type.str.startswith("power")
    assert (best.loc[~palm, "n_palm_contact"] == 0).all()
    assert (best.loc[palm, "n_palm_contact"] > 0).all()
    assert (best.n_valid <= best.n_evaluated).all() and (best.n_stable <= best.n_valid).all()
    assert (best.baseline_n_evaluated <= 12).all()
    # each pair's type baseline is searched where the type closes the hand otherwise than the
    # unconstrained one; elsewhere it is that baseline under the palm rule, which it cannot beat
    spread_or_pinch = best.robot_grasp_type.str.endswith("sphere") | (
        best.robot_grasp_type == "lateral_pinch"
    )
    assert (best.type_baseline_searched == spread_or_pinch).all()
    judged = best[~spread_or_pinch]
    assert (
        judged.type_baseline_best_epsilon.fillna(0) <= judged.baseline_best_epsilon.fillna(0)
    ).all()
    assert (best.type_baseline_n_valid <= 12).all()
    # the constrained thumb stays on the demonstration; the unconstrained one does not
    assert best.thumb_offset_mm.median() < 1.0
    assert best.baseline_thumb_offset_mm.median() > 5 * best.thumb_offset_mm.median()
    assert (best.best_stable == (best.best_epsilon >= 0.1)).all()
    candidates = pd.read_csv(report / "candidates.csv")
    searched = candidates.groupby(["object", "human_grasp_type", "robot_grasp_type"]).size()
    for _, row in best.iterrows():
        assert searched[row.object, row.human_grasp_type, row.robot_grasp_type] == row.n_evaluated
        ok = candidates[
            (candidates.object == row.object)
            & (candidates.human_grasp_type == row.human_grasp_type)
            & (candidates.robot_grasp_type == row.robot_grasp_type)
            & (candidates.status == "ok")
        ]
        assert (
            np.isclose(ok.epsilon.max(), row.best_epsilon)
            if len(ok)
            else np.isnan(row.best_epsilon)
        )


@pytest.mark.slow
def test_stability_by_family_counts_the_searches_of_the_best_grasps(report):
    best = pd.read_csv(report / "best_grasps.csv")
    families = pd.read_csv(report / "stability_by_family.csv").set_index("family")
    assert families.index.tolist() == [
        "power",
        "power_sphere",
        "precision",
        "precision_sphere",
        "lateral_pinch",
    ]
    per_family = (
        best.groupby("robot_grasp_type")
        .agg(
            n_searches=("object", "size"),
            n_stable_best=("best_stable", "sum"),
            n_candidates=("n_evaluated", "sum"),
            n_stable=("n_stable", "sum"),
            n_valid=("n_valid", "sum"),
        )
        .reindex(families.index)
    )
    for column in ("n_searches", "n_stable_best", "n_candidates", "n_stable"):
        assert (families[column] == per_family[column]).all(), column
    outcomes = [
        "n_penetration",
        "n_palm_required",
        "n_palm_forbidden",
        "n_no_force_closure",
        "n_epsilon_below",
        "n_stable",
    ]
    assert (families[outcomes].sum(axis=1) == families.n_candidates).all()
    assert (families.n_candidates - families[outcomes[:3]].sum(axis=1) == per_family.n_valid).all()
    assert (families.n_penetration_preshape <= families.n_penetration).all()
    # power types need the palm, precision types must not touch it: each rule rejects only its own
    assert families.loc["power", "n_palm_forbidden"] == 0
    assert families.loc["precision", "n_palm_required"] == 0
    assert (families.share_low <= families.share_stable_best).all()
    assert (families.share_stable_best <= families.share_high).all()
    text = json.loads((report / "manifest.json").read_text())["text"][1]
    assert "Stable best grasps per grasp family: power" in text


@pytest.mark.slow
def test_surface_and_robustness(report):
    surface = pd.read_csv(report / "epsilon_surface.csv", index_col=0)
    assert surface.shape == (7, 10) and (surface.to_numpy() >= 0).all()
    best = pd.read_csv(report / "best_grasps.csv").set_index(["object", "robot_grasp_type"])
    assert np.isclose(surface.to_numpy().max(), best.loc[("box", "precision"), "best_epsilon"])
    size = pd.read_csv(report / "robustness_size.csv")
    thumb = pd.read_csv(report / "robustness_thumb.csv")
    assert set(size.object) == set(thumb.object) == {"sphere", "box", "cylinder", "torus", "cone"}
    assert size.paper_stable_throughout.all() and thumb.paper_stable_throughout.isna().all()
    # at zero error both re-evaluations give the planned grasp back
    for table in (size, thumb):
        at_zero = table[table.error == 0].set_index("object").epsilon
        assert np.isclose(at_zero["box"], best.loc[("box", "precision"), "best_epsilon"])
    assert np.allclose(thumb.groupby("object").shift_m.max().to_numpy(), 0.01, atol=2e-3)
    manifest = json.loads((report / "manifest.json").read_text())
    assert manifest["parameters"]["step_deg"] == 15.0
    assert f"over {18} takes" in manifest["text"][1]
    check_manifest(manifest)


@pytest.mark.slow
def test_rerun_recording(report):
    searched = {
        "/world/object/mesh": "Mesh3D",
        "/world/hand/palm": "Transform3D",
        "/world/hand/palm/geometry": "Cylinders3D",
        "/world/hand/contacts/cones": "LineStrips3D",
        "/series/epsilon": "Scalars",
    }
    recordings = check_study_rrd(
        report / "thumb_constrained_planning.rrd",
        "thumb_constrained_planning",
        {
            "search/*": searched,
            "best/*": searched,
            "baseline/*": searched,
            "type_baseline/*": searched,
            "take/*": {
                "/world/object": "Transform3D",
                "/world/object/mesh": "Mesh3D",
                "/world/object/thumb_placement": "Points3D",
                "/world/thumb": "Transform3D",
            },
        },
        {("3D", "/world"), ("TimeSeries", "/series")},
    )
    sweep = recordings["thumb_constrained_planning/search/box_precision"]
    steps = [s for batch in sweep["/world/hand/palm"] for s in batch.column("step").to_pylist()]
    assert steps == list(range(70))
    assert sum(i.startswith("thumb_constrained_planning/baseline/") for i in recordings) == 9
    # one per (object, robot type) whose type baseline found a valid grasp
    best = pd.read_csv(report / "best_grasps.csv")
    shown = best.dropna(subset="type_baseline_best_epsilon")[["object", "robot_grasp_type"]]
    assert {i for i in recordings if "/type_baseline/" in i} == {
        f"thumb_constrained_planning/type_baseline/{o}_{t}"
        for o, t in shown.itertuples(index=False)
    }
