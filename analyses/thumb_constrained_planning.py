"""Study: grasp planning constrained by the demonstrated grasp type and thumb placement (paper 003, Sec. 4-5).

Inputs
    ``datasets/mocap-default`` (Motive takes of a thumb on the planning
    objects; its card gives the thumb-body conventions and the object
    dimensions), ``datasets/mocap-default/raw/ground_truth.json`` (only to
    report how well the placements are recovered),
    ``datasets/reference/planning_robustness.csv`` (Sec. 5.4 of the paper).
Parameters
    :data:`PARAMETERS` below.
Outputs (``reports/thumb_constrained_planning/``)
    ``placement_recovery.csv`` (every take: recovered against true placement),
    ``best_grasps.csv`` (per object and robot grasp type: candidates evaluated,
    those at a thumb flexion where the palm touches among them, best epsilon,
    time and thumb distance to the demonstration, for the thumb-constrained
    search and the unconstrained baseline, and the best epsilon of the baseline
    of the pair's robot grasp type),
    ``stability_by_family.csv`` (per robot grasp family: the share of searches
    whose best grasp is stable, and why their candidates were rejected, with
    the penetrations of the preshaped hand apart),
    ``candidates.csv`` (every candidate of every search), ``epsilon_surface.csv``
    and ``volume_surface.csv`` (Fig. 21), ``robustness_size.csv`` and
    ``robustness_thumb.csv`` (Fig. 18 and 20, beside Sec. 5.4), figures, and
    ``thumb_constrained_planning.rrd`` (the Fig. 21 search candidate by
    candidate, the best grasps of every search, of the unconstrained baseline
    and of each pair's type baseline, on the ``step`` timeline).
"""

from __future__ import annotations

import json
from functools import partial
from pathlib import Path

import numpy as np
import pandas as pd

from workbench.data.grasp_types import HUMAN_TO_ROBOT, ROBOT_GRASP_TYPES
from workbench.geometry import make_object
from workbench.grasp import ContactModel
from workbench.report import Parameter
from workbench.report.claims import AtLeast, Claim, Measured, outcome_sentence
from workbench.report.replicates import Ablation
from workbench.sim import (
    BARRETT_BH8,
    UNCONSTRAINED,
    QualitySettings,
    SearchGrid,
    SearchResult,
    SimObject,
    closes_same_fingers,
    grasp_type,
    size_robustness,
    thumb_constrained_search,
    thumb_position_robustness,
    unconstrained_search,
    with_palm_rule,
)
from workbench.sim.closing import PALM_TOL
from workbench.sim.demonstration import body_prefix, demonstrated_placement, placement_errors
from workbench.sim.replay import planned_grasp, replay_grasps
from workbench.sim.scoring import thumb_offset
from workbench.sim.search_outcomes import REJECTIONS, stability_by_family
from workbench.stats import wilson_rate
from workbench.viz import mocap_rerun, sim_rerun
from workbench.viz import planning_figures as figures
from workbench.viz.rerun import log_markdown, send_blueprint

PARAMETERS = {
    # mocap-default card (Files): the rigid bodies are Motive's `Thumb` and `Object`; the object body's frame is
    # the object frame
    "thumb_body": "Thumb",
    "object_body": "Object",
    # mocap-default card (Model): x along the thumb from base to tip; pad contact (0, 0, -pad depth), the pad
    # depth uniform over 21-25 mm per subject and not recorded: its midpoint. The remaining error lies along
    # the surface normal and is removed by moving the point onto the surface.
    "thumb_axis": [1.0, 0.0, 0.0],
    "contact_offset_m": [0.0, 0.0, -0.023],
    # mocap-default card (Content): object dimensions, m (tools: the builders' defaults, as the card says)
    "objects": {
        "sphere": {"radius": 0.04},
        "box": {"extents": [0.06, 0.06, 0.10]},
        "cylinder": {"radius": 0.035, "height": 0.12},
        "torus": {"major_radius": 0.05, "minor_radius": 0.015},
        "cone": {"radius": 0.04, "height": 0.10},
        "hammer": {},
        "screwdriver": {},
        "knife": {},
        "light_bulb": {},
    },
    # the take of each (object, grasp type) whose placement constrains the search (one, for the time budget)
    "demonstration": {"subject": "s01", "trial": 1},
    # paper 003, Sec. 5.2: mu = 0.9, eight-sided pyramids, 5-degree steps, stable at epsilon >= 0.1
    "mu": Parameter(0.9, gt=0),
    "n_edges": Parameter(8, ge=3),
    "stable_epsilon": Parameter(0.1, ge=0),
    # the palm touches within this clearance (a power grasp must touch it, workbench/sim/closing.py); the
    # paper is silent
    "palm_tol_m": Parameter(PALM_TOL, gt=0),
    "step_deg": Parameter(5.0, gt=0, le=360),
    # thumb pitch from pointing into the surface to lying along it (workbench.sim.kinematics.placement_frame)
    "pitch_deg": [0.0, 90.0],
    # paper 003, Sec. 4: the spread of sphere types is searched for the best first-stage pairs
    "n_spread_seeds": Parameter(3, ge=1),
    # paper 002, Fig. 7: approach directions around the object; rolls of the hand about each
    "baseline_directions": Parameter(26, ge=1),
    "baseline_rolls": Parameter(8, ge=1),
    # paper 003, Sec. 5.4: precision grasps on five objects, size errors 0-10 %, thumb errors 0-10 mm
    "robustness_grasp_type": Parameter("precision", choices=ROBOT_GRASP_TYPES),
    "robustness_demonstrations": {
        "sphere": "precision_sphere",
        "box": "three_finger_thumb",
        "cylinder": "four_finger_thumb",
        "torus": "lateral_pinch",
        "cone": "tripod",
    },
    "size_errors": np.round(np.linspace(0.0, 0.10, 11), 4).tolist(),
    "thumb_errors_m": np.round(np.linspace(0.0, 0.010, 11), 5).tolist(),
    # paper 003, Fig. 21 is a precision grasp of an ashtray (not among the objects): a precision grasp of the box
    "surface": ["box", "precision"],
    # best candidates of each search drawn in the rerun recording
    "n_logged_best": Parameter(3, ge=0),
}


CLAIMS = (
    Claim(
        "stable_best_grasps",
        paper="003",
        statement="Grasp type and thumb placement confine the search but leave room to find a stable grasp "
        "(epsilon >= 0.1) adapted to the hand (Sec. 1, 5.2)",
        measured="share of the object / grasp-type pairs whose thumb-constrained best grasp is stable, 95 % "
        "Wilson interval (best_grasps.csv); 'leave room' read as at least 80 % of the pairs",
        holds_if=AtLeast(0.8),
    ),
    Claim(
        "close_to_unconstrained",
        paper="003",
        statement="Although the search space is confined by grasp type and thumb placement, the results are "
        "comparable with GraspIt!'s (Sec. 5.3: 79 % against 77 % success on a real hand)",
        measured="median over the pairs of the constrained best epsilon over the unconstrained baseline's on "
        "the same object (best_grasps.csv); comparable read as at least 80 %",
        holds_if=AtLeast(0.8),
    ),
    Claim(
        "size_errors_keep_stability",
        paper="003",
        statement="Under object size errors of 0-10 % the stability of the precision grasps did not change "
        "(Sec. 5.4, Fig. 18)",
        measured="share of the five objects whose grasp stays stable at every size error "
        "(robustness_size.csv)",
        holds_if=AtLeast(1.0),
        paper_value=1.0,
    ),
    Claim(
        "thumb_errors_some_robustness",
        paper="003",
        statement="The grasps present some robustness to thumb position errors of 0-10 mm (Sec. 5.4, Fig. 20)",
        measured="share of the five objects whose grasp stays stable at every thumb position error "
        "(robustness_thumb.csv); 'some robustness' read as at least half",
        holds_if=AtLeast(0.5),
    ),
)


ABLATIONS = (
    Ablation(
        "friction_0_5",
        "friction coefficient 0.5 instead of paper 003's 0.9 (a smoother hand or object)",
        parameters={"mu": 0.5},
    ),
    Ablation(
        "stable_epsilon_0_05",
        "a grasp counts as stable from epsilon 0.05, half paper 003's threshold",
        parameters={"stable_epsilon": 0.05},
    ),
    Ablation(
        "stable_epsilon_0_15",
        "a grasp counts as stable from epsilon 0.15",
        parameters={"stable_epsilon": 0.15},
    ),
    Ablation(
        "palm_tolerance_10_mm",
        "the palm touches within 10 mm instead of 5 mm (the paper gives no tolerance)",
        parameters={"palm_tol_m": 0.010},
    ),
)


def claim_values(
    best: pd.DataFrame, size: pd.DataFrame, thumb_errors: pd.DataFrame
) -> dict[str, Measured]:
    """The value of each of :data:`CLAIMS` from the best grasps and the two robustness sweeps."""
    stable = best["best_stable"].astype(bool)
    return {
        "stable_best_grasps": Measured(*wilson_rate(stable)) if len(stable) else Measured(np.nan),
        "close_to_unconstrained": Measured(
            float((best["best_epsilon"] / best["baseline_best_epsilon"]).median())
        ),
        "size_errors_keep_stability": Measured(
            float(size.groupby("object")["stable_throughout"].first().mean())
        ),
        "thumb_errors_some_robustness": Measured(
            float(thumb_errors.groupby("object")["stable_throughout"].first().mean())
        ),
    }


def _object(name: str, params: dict) -> SimObject:
    return SimObject.from_rigid(make_object(name, **params["objects"][name]))


def _settings(params: dict) -> QualitySettings:
    return QualitySettings(
        contact=ContactModel(params["mu"], params["n_edges"]),
        stable_epsilon=params["stable_epsilon"],
        palm_tol=params["palm_tol_m"],
    )


def _grid(params: dict) -> SearchGrid:
    return SearchGrid(
        step_deg=params["step_deg"],
        pitch_deg=tuple(params["pitch_deg"]),
        n_spread_seeds=params["n_spread_seeds"],
    )


def _placement(recording, params: dict) -> dict:
    mesh = make_object(recording.meta.object, **params["objects"][recording.meta.object]).mesh
    placement = demonstrated_placement(
        recording,
        mesh,
        thumb_body=params["thumb_body"],
        object_body=params["object_body"],
        contact_offset_m=params["contact_offset_m"],
        thumb_axis=params["thumb_axis"],
    )
    return {
        "source_file": Path(recording.meta.source_path).name,
        "valid": placement.valid,
        **{f"measured_{a}_m": v for a, v in zip("xyz", placement.measured_m)},
        **{f"p{a}_m": v for a, v in zip("xyz", placement.point_m)},
        **{f"d{a}": v for a, v in zip("xyz", placement.direction)},
    }


def _point(row: pd.Series) -> np.ndarray:
    return row[["px_m", "py_m", "pz_m"]].to_numpy(float)


def _direction(row: pd.Series) -> np.ndarray:
    return row[["dx", "dy", "dz"]].to_numpy(float)


def _search(item: tuple[str, str, np.ndarray, np.ndarray], params: dict):
    name, robot_type, point, direction = item
    return thumb_constrained_search(
        _object(name, params),
        robot_type,
        point,
        direction,
        grid=_grid(params),
        settings=_settings(params),
    )


def _baseline(item: tuple[str, str | None], params: dict) -> SearchResult:
    """The unconstrained baseline of an object (type None), or its baseline of one robot grasp type.

    A type's baseline closes the type's fingers from its spread preshape and keeps
    its palm rule, with the wrist placed as the unconstrained baseline places it
    (approach directions and rolls about them) instead of by the demonstrated thumb
    placement. Its grid is the baseline's, not the thumb-constrained search's, and
    the second-stage spread search of sphere types is not repeated.
    """
    name, robot_type = item
    gtype = UNCONSTRAINED if robot_type is None else grasp_type(robot_type)
    return unconstrained_search(
        _object(name, params),
        n_directions=params["baseline_directions"],
        n_rolls=params["baseline_rolls"],
        spreads_deg=(np.degrees(gtype.spread),),
        gtype=gtype,
        settings=_settings(params),
    )


def _judged(robot_type: str) -> bool:
    """Whether a type's baseline is the unconstrained one judged by its palm rule (:func:`with_palm_rule`).

    So it is for a type closing the same fingers from the same spread (power and
    precision: every finger from spread 0); the others are searched.
    """
    return closes_same_fingers(robot_type) and grasp_type(robot_type).spread == UNCONSTRAINED.spread


def _baselines(
    ctx, names: list[str], types: list[tuple[str, str]], params: dict, faces: dict[str, int]
) -> tuple[dict[str, SearchResult], dict[tuple[str, str], SearchResult]]:
    """The unconstrained baseline of every object and the baseline of every (object, robot type).

    A type's baseline is the unconstrained one judged by its palm rule where
    :func:`_judged`; the others (sphere types, lateral pinch) are searched, in one map
    with the unconstrained baselines, largest mesh first.
    """
    searched = [key for key in types if not _judged(key[1])]
    items = [(name, None) for name in names] + searched
    found = ctx.map(
        partial(_baseline, params=params),
        items,
        desc="baselines",
        costs=[faces[name] for name, _ in items],
    )
    unconstrained = dict(zip(names, found[: len(names)]))
    by_type = dict(zip(searched, found[len(names) :]))
    for name, robot_type in types:
        if (name, robot_type) not in by_type:
            by_type[name, robot_type] = with_palm_rule(unconstrained[name], robot_type)
    return unconstrained, by_type


def _robustness(
    item: tuple[str, dict, np.ndarray, np.ndarray], params: dict
) -> tuple[pd.DataFrame, pd.DataFrame]:
    name, record, point, direction = item
    obj, gtype = _object(name, params), params["robustness_grasp_type"]
    size = size_robustness(
        obj, planned_grasp(record, gtype), params["size_errors"], settings=_settings(params)
    )
    thumb = thumb_position_robustness(
        obj, gtype, record, point, direction, params["thumb_errors_m"], settings=_settings(params)
    )
    return size.reset_index().assign(object=name), thumb.reset_index().assign(object=name)


def recovery_table(placements: pd.DataFrame, catalog: pd.DataFrame, truth: dict) -> pd.DataFrame:
    """Recovered against true placements per take: point error (measured and on the surface) and direction error."""
    table = catalog[["recording_id", "subject", "object", "grasp_type", "trial"]].merge(
        placements, on="recording_id"
    )
    true = pd.DataFrame(
        [
            {
                "source_file": f,
                **{f"true_p{a}_m": v for a, v in zip("xyz", t["placement_point_m"])},
                **{f"true_d{a}": v for a, v in zip("xyz", t["thumb_direction"])},
            }
            for f, t in truth["files"].items()
        ]
    )
    table = table.merge(true, on="source_file", how="left")
    xyz = list("xyz")
    errors = placement_errors(
        *(
            table[[pattern.format(a) for a in xyz]].to_numpy()
            for pattern in ("measured_{}_m", "p{}_m", "d{}", "true_p{}_m", "true_d{}")
        )
    )
    names = ("measured_error_mm", "surface_error_mm", "direction_error_deg")
    return table.assign(**dict(zip(names, errors)))


def best_table(
    pairs: pd.DataFrame,
    results: list,
    baselines: dict,
    type_baselines: dict,
    baseline_offsets: list[float],
) -> pd.DataFrame:
    """Per object and grasp type: the thumb-constrained search beside the unconstrained and the type's baseline."""
    rows = []
    for (_, pair), result, baseline_offset in zip(pairs.iterrows(), results, baseline_offsets):
        base, typed = baselines[pair.object], type_baselines[pair.object, pair.robot_type]
        rows.append(
            {
                "object": pair.object,
                "human_grasp_type": pair.grasp_type,
                "robot_grasp_type": pair.robot_type,
                "recording_id": pair.recording_id,
                **result.summary(),
                "baseline_n_evaluated": base.n_evaluated,
                "baseline_s": base.elapsed_s,
                "baseline_best_epsilon": base.best_epsilon,
                "baseline_thumb_offset_mm": 1e3 * baseline_offset,
                "type_baseline_searched": not _judged(pair.robot_type),
                "type_baseline_n_valid": int((typed.candidates["status"] == "ok").sum()),
                "type_baseline_best_epsilon": typed.best_epsilon,
            }
        )
    table = pd.DataFrame(rows)
    table["label"] = (
        table["object"] + " / " + table["human_grasp_type"] + " → " + table["robot_grasp_type"]
    )
    return table


def robustness_table(
    frames: list[pd.DataFrame], error: str, reference: pd.DataFrame, experiment: str
) -> pd.DataFrame:
    """Long robustness table beside the paper's statement for the experiment."""
    table = pd.concat(frames, ignore_index=True)
    table = table.rename(columns={error: "error"})
    paper = reference[reference["experiment"] == experiment].set_index("object")[
        "paper_stable_throughout"
    ]
    stable_throughout = table.groupby("object")["stable"].transform("all")
    return table.assign(
        stable_throughout=stable_throughout, paper_stable_throughout=table["object"].map(paper)
    )


def _family_text(families: pd.DataFrame) -> str:
    """Per family: stable best grasps with their interval, and the most frequent rejection of its candidates."""
    parts = []
    for row in families.itertuples():
        causes = pd.Series({c: getattr(row, f"n_{c}") for c in REJECTIONS})
        parts.append(
            f"{row.family} {row.n_stable_best} of {row.n_searches} "
            f"({row.share_stable_best:.0%}, Wilson 95 % {row.share_low:.0%}-{row.share_high:.0%}; "
            f"its {row.n_candidates} candidates most often rejected for "
            f"{causes.idxmax().replace('_', ' ')}, {causes.max() / row.n_candidates:.0%})"
        )
    return "; ".join(parts)


def _stable_throughout(robustness: pd.DataFrame) -> pd.Series:
    """Per object of a robustness table: whether its grasp stays stable at every error."""
    return robustness.groupby("object")["stable_throughout"].first()


def summary(
    best: pd.DataFrame,
    size: pd.DataFrame,
    thumb: pd.DataFrame,
    params: dict,
    claims: pd.DataFrame,
) -> str:
    """The study's findings in brief: how often the constrained search plans a stable grasp, how robust it is."""
    size_objects, thumb_objects = _stable_throughout(size), _stable_throughout(thumb)
    return (
        f"Searching only grasps of the demonstrated type with the thumb at the demonstrated "
        f"placement, the planner finds a stable best grasp (ε ≥ {params['stable_epsilon']}) for "
        f"{int(best['best_stable'].sum())} of {len(best)} object / grasp-type pairs, evaluating a "
        f"median of {best['n_evaluated'].median():.0f} candidates per search against "
        f"{best['baseline_n_evaluated'].median():.0f} for the unconstrained baseline. The planned "
        f"precision grasp stays stable under every object size error for "
        f"{int(size_objects.sum())} of {len(size_objects)} objects and under every thumb position "
        f"error for {int(thumb_objects.sum())} of {len(thumb_objects)}. " + outcome_sentence(claims)
    )


def _at_least(best: pd.DataFrame, baseline: str, share: float = 0.8) -> pd.Series:
    """Per pair: a constrained best grasp whose epsilon is at least ``share`` of a baseline's (no valid grasp: 0)."""
    return best["best_epsilon"].notna() & (
        best["best_epsilon"] >= share * best[baseline].fillna(0.0)
    )


def _pairs(best: pd.DataFrame, mask: pd.Series) -> str:
    return f"{int(mask.sum())} ({', '.join(best.loc[mask, 'label'])})" if mask.any() else "none"


def baseline_split(best: pd.DataFrame) -> str:
    """How much of the gap to the unconstrained baseline is the grasp type and how much the thumb placement."""
    near_any = _at_least(best, "baseline_best_epsilon")
    near_type = _at_least(best, "type_baseline_best_epsilon")
    no_grasp = best["type_baseline_best_epsilon"].isna()
    return (
        f"The constrained best ε is at least 80 % of the unconstrained baseline's for {int(near_any.sum())} of "
        f"{len(best)} pairs, and at least 80 % of the baseline of the pair's own robot grasp type (its fingers, "
        f"spread preshape and palm rule, the wrist where the unconstrained baseline puts it) for "
        f"{int(near_type.sum())}. Of the pairs below 80 % of the unconstrained baseline, the grasp type "
        f"accounts for the gap in {_pairs(best, near_type & ~near_any)}, which reach 80 % of their type's baseline; "
        f"the thumb placement (with the search's own grid) costs ε in {_pairs(best, ~near_type & ~near_any)}."
        + (
            f" The type's baseline finds no valid grasp for {_pairs(best, no_grasp)}."
            if no_grasp.any()
            else ""
        )
    )


def discussion(
    best: pd.DataFrame,
    recovery: pd.DataFrame,
    size: pd.DataFrame,
    thumb: pd.DataFrame,
    params: dict,
    families: pd.DataFrame,
) -> str:
    """The study's text, every number from the results."""
    stable = best["best_stable"].mean()
    baseline_wins = (best["baseline_best_epsilon"] > best["best_epsilon"]).mean()
    size_objects, thumb_objects = _stable_throughout(size), _stable_throughout(thumb)
    return (
        f"Thumb placements are recovered from the takes with a median error of "
        f"**{recovery['surface_error_mm'].median():.1f} mm** once moved onto the surface "
        f"({recovery['measured_error_mm'].median():.1f} mm before) and a median direction error of "
        f"{recovery['direction_error_deg'].median():.1f}° over {len(recovery)} takes.\n\n"
        f"The thumb-constrained search evaluated **{best['n_evaluated'].median():.0f}** candidates per search "
        f"(median; {best['n_evaluated'].sum()} in all, {best['search_s'].sum():.0f} s of worker time) against "
        f"{best['baseline_n_evaluated'].median():.0f} for the unconstrained baseline; its best grasp is stable "
        f"(ε ≥ {params['stable_epsilon']}) for {stable:.0%} of the {len(best)} object / grasp-type pairs, "
        f"with a median best ε of {best['best_epsilon'].median():.3f} "
        f"against {best['baseline_best_epsilon'].median():.3f} "
        f"for the baseline, which finds the higher ε in {baseline_wins:.0%} of the pairs. The constrained best "
        f"grasp keeps its thumb {best['thumb_offset_mm'].median():.1f} mm (median) from the demonstrated "
        f"placement; the baseline's thumb lands {best['baseline_thumb_offset_mm'].median():.0f} mm away."
        f"\n\n{baseline_split(best)}\n\n"
        f"Stable best grasps per grasp family: {_family_text(families)}. Power types also close the hand at "
        f"the thumb flexions between grid values at which the palm touches "
        f"({best['n_palm_contact'].sum()} candidates); "
        f"{families['n_penetration_preshape'].sum() / max(families['n_penetration'].sum(), 1):.0%} of the "
        f"{families['n_penetration'].sum()} candidates rejected for penetration penetrate before any finger "
        f"closes, with the thumb on its placement and the other fingers open.\n\n"
        f"Under object size errors of 0-{100 * max(params['size_errors']):.0f} % the precision grasp stays "
        f"stable throughout for {int(size_objects.sum())} of {len(size_objects)} objects (paper: all five); "
        f"under thumb position errors of 0-{1e3 * max(params['thumb_errors_m']):.0f} mm for "
        f"{int(thumb_objects.sum())} of {len(thumb_objects)}."
    )


def run(ctx) -> None:
    ctx.title(
        "Planning robot grasps constrained by the demonstrated grasp type and thumb placement (paper 003)"
    )
    params = ctx.parameters(PARAMETERS)
    dataset = ctx.dataset("mocap-default")
    catalog = dataset.catalog
    found = ctx.map_recordings(_placement, dataset, catalog, params, desc="thumb placements")
    placements = pd.DataFrame(
        [{"recording_id": rid, **row} for rid, row in zip(catalog.recording_id, found)]
    )
    truth = json.loads((dataset.path / "raw" / "ground_truth.json").read_text())
    recovery = recovery_table(placements, catalog, truth)
    ctx.table(
        "placement_recovery",
        recovery.drop(columns=[c for c in recovery if c.startswith("true_")]),
        "Thumb placement of every take: measured point, point on the surface and direction, with the errors "
        "against the generator's ground truth",
        kind="data",
    )

    chosen = recovery[
        (recovery.subject == params["demonstration"]["subject"])
        & (recovery.trial == params["demonstration"]["trial"])
        & recovery.valid
    ]
    pairs = chosen.assign(robot_type=chosen.grasp_type.map(HUMAN_TO_ROBOT)).reset_index(drop=True)
    robust = pairs[
        pairs.grasp_type == pairs.object.map(params["robustness_demonstrations"])
    ].assign(robot_type=params["robustness_grasp_type"])
    keys = ["object", "grasp_type", "robot_type"]
    searches = pd.concat([pairs, robust]).drop_duplicates(keys).reset_index(drop=True)
    # the searches' contact queries grow with an object's faces: the costliest start first
    faces = {name: len(_object(name, params).mesh.faces) for name in set(searches.object)}
    found = ctx.map(
        partial(_search, params=params),
        [(r.object, r.robot_type, _point(r), _direction(r)) for _, r in searches.iterrows()],
        desc="thumb-constrained searches",
        costs=[faces[name] for name in searches.object],
    )
    by_key = {tuple(r[keys]): res for (_, r), res in zip(searches.iterrows(), found)}
    baselines, type_baselines = _baselines(
        ctx,
        sorted(set(pairs.object)),
        sorted(set(zip(pairs.object, pairs.robot_type))),
        params,
        faces,
    )

    thumb = BARRETT_BH8.thumb
    baseline_best = {
        n: replay_grasps(_object(n, params), [b.best])[0]
        for n, b in baselines.items()
        if b.best is not None
    }
    offsets = [
        thumb_offset(baseline_best[r.object], thumb, _point(r))
        if r.object in baseline_best
        else np.nan
        for _, r in pairs.iterrows()
    ]
    results = [by_key[tuple(r[keys])] for _, r in pairs.iterrows()]
    best = best_table(pairs, results, baselines, type_baselines, offsets)
    ctx.table(
        "best_grasps",
        best.drop(columns="label"),
        "Best grasp per object and robot grasp type (Table 2 of paper 003), thumb-constrained search beside "
        "the unconstrained baseline (candidates evaluated, best epsilon, time, thumb distance to the demonstration) "
        "and the baseline of the pair's robot grasp type (its fingers, spread preshape and palm rule, the wrist on "
        "the baseline's rays; searched, or the unconstrained baseline judged by the palm rule where the type "
        "closes the hand the same way)",
    )
    families = stability_by_family(
        best,
        pd.concat(
            [r.candidates.assign(robot_grasp_type=t) for r, t in zip(results, pairs.robot_type)],
            ignore_index=True,
        ),
    )
    ctx.table(
        "stability_by_family",
        families,
        f"Per robot grasp family: searches whose best grasp is stable (epsilon >= {params['stable_epsilon']}) "
        "with a Wilson 95 % interval, and the outcome of every candidate of those searches (penetration, "
        "palm rule, no force closure, epsilon below the threshold, stable), with the penetrations of the "
        "preshaped hand (thumb on its placement, the other fingers open) counted apart",
        kind="detail",
    )
    ctx.table(
        "candidates",
        pd.concat(
            [
                result.candidates.assign(object=k[0], human_grasp_type=k[1], robot_grasp_type=k[2])
                for k, result in by_key.items()
            ],
            ignore_index=True,
        ),
        "Every candidate of every thumb-constrained search, ranked within its search",
        kind="data",
    )
    ctx.figure(
        "planner_comparison",
        figures.planner_comparison(best),
        "Best epsilon and thumb distance to the demonstration, thumb-constrained search against the baseline",
        look_for="Whether constraining the thumb to the demonstrated placement costs epsilon against "
        "the unconstrained baseline, and how far the baseline's thumb lands from the demonstration.",
    )

    surface_result = next(
        res for k, res in by_key.items() if (k[0], k[2]) == tuple(params["surface"])
    )
    surfaces = {
        "epsilon": surface_result.surface(0, "epsilon"),
        "volume": surface_result.surface(0, "volume"),
    }
    for value, surface in surfaces.items():
        ctx.table(
            f"{value}_surface",
            surface,
            f"{value} over thumb pitch (rows) and flexion (columns), "
            f"{' '.join(params['surface'])} grasp (Fig. 21)",
            index=True,
            kind="data",
        )
    ctx.figure(
        "fig21_quality_surface",
        figures.quality_surfaces(surfaces, " / ".join(params["surface"])),
        "Epsilon and volume quality over thumb pitch and thumb flexion",
        paper_ref="Fig. 21 of paper 003",
        look_for="Where the two qualities peak over the thumb's two angles, and whether they peak "
        "at the same angles.",
    )

    plans = [
        (r.object, by_key[tuple(r[keys])].best, _point(r), _direction(r))
        for _, r in robust.iterrows()
    ]
    reference = ctx.reference("planning_robustness.csv")
    outcome = ctx.map(
        partial(_robustness, params=params),
        [(n, dict(b), p, d) for n, b, p, d in plans if b is not None],
        desc="robustness",
    )
    size = robustness_table([o[0] for o in outcome], "size_error", reference, "size")
    thumb_errors = robustness_table(
        [o[1] for o in outcome], "thumb_error_m", reference, "thumb_position"
    )
    ctx.table(
        "robustness_size",
        size,
        "Epsilon of the planned precision grasp under object size errors (Fig. 18), "
        "beside paper 003 Sec. 5.4",
        kind="detail",
    )
    ctx.table(
        "robustness_thumb",
        thumb_errors,
        "Epsilon of the planned precision grasp under thumb position errors "
        "(Fig. 20), beside paper 003 Sec. 5.4",
        kind="detail",
    )
    ctx.figure(
        "fig18_size_robustness",
        figures.robustness_curves(
            size,
            "error",
            "object size error (%)",
            scale=100,
            stable_epsilon=params["stable_epsilon"],
        ),
        "Epsilon of the planned precision grasp at object size errors of "
        f"0-{100 * max(params['size_errors']):.0f} %",
        paper_ref="Fig. 18 of paper 003",
        look_for="Whether each object's curve stays above the stability threshold (dashed) as the "
        "object grows or shrinks.",
    )
    ctx.figure(
        "fig20_thumb_robustness",
        figures.robustness_curves(
            thumb_errors,
            "error",
            "thumb position error (mm)",
            scale=1e3,
            stable_epsilon=params["stable_epsilon"],
        ),
        "Epsilon of the planned precision grasp at thumb position errors of "
        f"0-{1e3 * max(params['thumb_errors_m']):.0f} mm",
        paper_ref="Fig. 20 of paper 003",
        look_for="Whether each object's curve stays above the stability threshold (dashed) as the "
        "thumb moves away from the planned placement.",
    )
    ctx.claims(CLAIMS, claim_values(best, size, thumb_errors))
    ctx.text(summary(best, size, thumb_errors, params, ctx.claims_frame))
    ctx.text(discussion(best, recovery, size, thumb_errors, params, families))

    with ctx.rerun() as stream:
        log_markdown(stream, "notes", f"# Thumb-constrained planning\n\nParameters: `{params}`")
        send_blueprint(stream, sim_rerun.blueprint())
        for _, take in pairs.drop_duplicates("recording_id").iterrows():
            recording = dataset.read(take.recording_id)
            with stream.demonstration(f"take/{take.recording_id}") as shown:
                mocap_rerun.log_take(
                    shown,
                    recording,
                    make_object(take.object, **params["objects"][take.object]).mesh,
                    thumb_body=body_prefix(recording, params["thumb_body"]),
                    object_body=body_prefix(recording, params["object_body"]),
                    contact_offset_m=params["contact_offset_m"],
                    thumb_axis=params["thumb_axis"],
                    point_m=_point(take),
                    direction=_direction(take),
                )
        name, gtype = params["surface"]
        sweep = surface_result.candidates[surface_result.candidates["stage"] == 1].sort_values(
            ["theta33_deg", "theta3_deg"]
        )
        with stream.demonstration(f"search/{name}_{gtype}") as shown:
            sim_rerun.log_replayed_search(
                shown,
                "world",
                BARRETT_BH8,
                _object(name, params),
                sweep,
                mu=params["mu"],
                n_edges=params["n_edges"],
            )
        for (name, human, gtype), result in by_key.items():
            top = result.candidates[result.candidates["status"] == "ok"].head(
                params["n_logged_best"]
            )
            if top.empty:  # no candidate closed without error: nothing to show
                continue
            obj, rows = _object(name, params), [r for _, r in top.iterrows()]
            closed = replay_grasps(obj, rows, hand=BARRETT_BH8)
            with stream.demonstration(f"best/{name}_{human}_{gtype}") as shown:
                sim_rerun.log_search(
                    shown,
                    "world",
                    BARRETT_BH8,
                    obj.mesh,
                    top,
                    [g.contacts for g in closed],
                    mu=params["mu"],
                    n_edges=params["n_edges"],
                )
                sim_rerun.log_closing(
                    shown,
                    "world",
                    BARRETT_BH8,
                    rows[0],
                    closed[0].contacts,
                    mu=params["mu"],
                    n_edges=params["n_edges"],
                )
        best_of = [(f"baseline/{n}", n, b) for n, b in baselines.items()] + [
            (f"type_baseline/{n}_{t}", n, b) for (n, t), b in type_baselines.items()
        ]
        for path, name, result in best_of:
            if result.best is None:  # no valid grasp: nothing to show
                continue
            obj = _object(name, params)
            with stream.demonstration(path) as shown:
                sim_rerun.log_search(
                    shown,
                    "world",
                    BARRETT_BH8,
                    obj.mesh,
                    result.candidates.head(1),
                    [replay_grasps(obj, [result.best])[0].contacts],
                    mu=params["mu"],
                    n_edges=params["n_edges"],
                )
