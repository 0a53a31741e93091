"""Study: grasps under planar object pose uncertainty, by dynamic simulation (paper 002).

Grasps are generated as paper 002 describes (Sec. 4, Fig. 7): approach
directions around each primitive object, the open hand moving in until it
touches and closing its fingers (the unconstrained planner of
:mod:`workbench.sim.baseline`, planning with the table the object rests on:
approach lines raised and approaches stopped so that the open hand clears the
table, closed hands below it rejected, and the hand backed off from where it
touched by a few standoffs so that fingers can wrap a low object above the
table). Per object the best force-closure grasp of each of the best approach
directions is kept if the hand, preshaped for execution, also clears the table
along the simulated approach. Each grasp is then executed in a dynamic simulation (object
on the table, approach, close, lift) for planar pose errors ``(x, y, phi)``
drawn from a distribution expressed with planar dual quaternions (Sec. 3.2).

Inputs
    None from ``datasets/`` (objects from :func:`workbench.geometry.make_object`),
    ``datasets/reference/planning_real_success.csv`` (paper 003 Table 4, the
    nearest published success rates: a real Barrett hand at about 1 cm position error).
Parameters
    :data:`PARAMETERS` below.
Outputs (``reports/pose_uncertainty/``)
    ``planner.csv`` (candidates per object, how many the planner rejected below the table, how
    many reach force closure, how many of those the execution preshape keeps clear of the table),
    ``grasps.csv`` (the grasp descriptors of Sec. 4 and their static epsilon),
    ``samples.csv`` (every simulated sample), ``summary.csv`` (per grasp: the
    outcome at the nominal pose, then over the samples the probability of force closure, mean Q1,
    mean skewness (Eq. 10), mean pose
    deviation scores (Eq. 11-12), lift and success rates), ``success_vs_paper.csv``,
    figures, and ``pose_uncertainty.rrd`` (the planned grasps on the ``step``
    timeline, and recorded simulations on the ``time`` timeline).
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pandas as pd

from workbench.geometry import PlanarPoseDistribution, make_object
from workbench.grasp import ContactModel
from workbench.report import Parameter
from workbench.sim import (
    BARRETT_BH8,
    UNCONSTRAINED,
    DynamicsSettings,
    QualitySettings,
    SimObject,
    Thresholds,
    pose_uncertainty,
    simulate_grasp,
    unconstrained_search,
)
from workbench.sim.execution_clearance import clear_grasps, grasp_descriptors
from workbench.sim.replay import planned_grasp
from workbench.viz import planning_figures as figures
from workbench.viz.rerun import log_markdown
from workbench.viz.sim_rerun import SimulationRecorder, log_replayed_search

PARAMETERS = {
    # paper 002, Sec. 3.1 and Fig. 7: primitive shapes (and a superquadric, the paper's object model, Eq. 1-3);
    # dimensions of the mocap-default card where the object is one of the planning objects, m
    "objects": {
        "sphere": {"radius": 0.04},
        "box": {"extents": [0.06, 0.06, 0.10]},
        "cylinder": {"radius": 0.035, "height": 0.12},
        "cone": {"radius": 0.04, "height": 0.10},
        "superquadric": {"semi_axes": [0.03, 0.03, 0.06], "beta1": 0.5, "beta2": 1.0},
    },
    # paper 002, Fig. 7: approach directions around the object and rolls of the hand about each
    "n_directions": Parameter(26, ge=1),
    "n_rolls": Parameter(8, ge=1),
    # grasps kept per object: the best of each of this many approach directions
    "grasps_per_object": Parameter(2, ge=1),
    # the hand (open on the approach, closed, and preshaped for execution) must stay this far above the table
    # the object rests on, m (paper 002 Sec. 3.2: the object on a supporting plane); the planner plans with it
    "min_table_clearance_m": Parameter(0.002, ge=0),
    # the hand is closed where it touched and backed off along the approach by these distances, m (start
    # poses, paper 002 Sec. 4): fingers closing from further out wrap a low object (the cone) above the table
    "standoffs_m": [0.0, 0.01, 0.02, 0.03, 0.04],
    # paper 003, Sec. 5.2 (the same hand and friction as the planning study): mu = 0.9, eight-sided pyramids
    "mu": Parameter(0.9, gt=0),
    "n_edges": Parameter(8, ge=3),
    # the pose errors: paper 002 gives no values; paper 003 Sec. 5.3 reports real position errors of "around
    # 1 cm on average", taken here as the mean distance of an isotropic Gaussian (sigma = mean / sqrt(pi / 2));
    # a rotation error of 5 degrees standard deviation
    "mean_position_error_m": Parameter(0.01, ge=0),
    "sigma_phi_deg": Parameter(5.0, ge=0),
    # samples per grasp (paper 002: "a discrete approximation of the object's pose uncertainty distribution")
    "n_samples": Parameter(25, ge=1),
    # fingers start this much more open than planned when the hand approaches, degrees
    "open_margin_deg": Parameter(20.0, ge=0),
    # simulations per grasp written to the rerun recording (the first samples)
    "n_recorded": Parameter(2, ge=0),
}


def _object(name: str, params: dict) -> SimObject:
    return SimObject.from_rigid(make_object(name, **params["objects"][name]))


def _quality(params: dict) -> QualitySettings:
    return QualitySettings(contact=ContactModel(params["mu"], params["n_edges"]))


def _plan(name: str, params: dict):
    return unconstrained_search(
        _object(name, params),
        n_directions=params["n_directions"],
        n_rolls=params["n_rolls"],
        standoffs_m=params["standoffs_m"],
        min_table_clearance_m=params["min_table_clearance_m"],
        settings=_quality(params),
    )


def distribution(params: dict) -> PlanarPoseDistribution:
    """The pose error distribution of the parameters (planar dual quaternions, paper 002 Sec. 3.2)."""
    sigma = params["mean_position_error_m"] / np.sqrt(np.pi / 2)
    return PlanarPoseDistribution.from_std(sigma, sigma, np.radians(params["sigma_phi_deg"]))


def select_grasps(name: str, candidates: pd.DataFrame, params: dict) -> tuple[pd.DataFrame, dict]:
    """The grasps of one object to simulate, and the planner's counts (:func:`clear_grasps`)."""
    best, counts = clear_grasps(
        _object(name, params),
        candidates,
        min_clearance_m=params["min_table_clearance_m"],
        n_grasps=params["grasps_per_object"],
        open_margin=np.radians(params["open_margin_deg"]),
    )
    return best.assign(object=name).reset_index(drop=True), {"object": name, **counts}


def success_vs_paper(summary: pd.DataFrame, reference: pd.DataFrame) -> pd.DataFrame:
    """Success rates of the sweep beside the real-robot rates of paper 003 Table 4."""
    overall = reference[reference["object"] == "Overall"].set_index("planner")["paper_success_rate"]
    best = summary.sort_values("success_rate", ascending=False).drop_duplicates("object")
    return pd.DataFrame(
        [
            {
                "what": "all simulated grasps",
                "success_rate": summary["success_rate"].mean(),
                "lift_rate": summary["lift_rate"].mean(),
                "paper_thumb_constrained_real": overall.get("thumb-constrained"),
                "paper_graspit_real": overall.get("GraspIt!"),
            },
            {
                "what": "best grasp per object",
                "success_rate": best["success_rate"].mean(),
                "lift_rate": best["lift_rate"].mean(),
                "paper_thumb_constrained_real": overall.get("thumb-constrained"),
                "paper_graspit_real": overall.get("GraspIt!"),
            },
        ]
    )


def discussion(
    summary: pd.DataFrame, comparison: pd.DataFrame, planner: pd.DataFrame, params: dict
) -> str:
    """The study's text, every number from the results."""
    best = summary.sort_values("success_rate", ascending=False).iloc[0]
    worst = summary.sort_values("success_rate").iloc[0]
    missing = planner[planner["n_simulated"] == 0]
    reasons = "; ".join(
        f"{row.object}: {row.n_below_table} of {row.n_candidates} candidates close below the table, and "
        f"{row.n_force_closure - row.n_clear_of_table} of the {row.n_force_closure} force-closure grasps left "
        f"reach below it when preshaped for execution"
        for row in missing.itertuples()
    )
    left_out = (
        f"The planner, which plans with the table the object rests on, finds no force-closure grasp "
        f"that keeps the hand (open on the approach, closed, and preshaped for execution) "
        f"{1e3 * params['min_table_clearance_m']:g} mm above the table for "
        f"{', '.join(missing['object'])} ({reasons}). "
        if len(missing)
        else ""
    )
    return (
        left_out
        + f"{len(summary)} grasps on {summary['object'].nunique()} objects were each simulated "
        f"under {params['n_samples']} "
        f"planar pose errors (mean position error {1e3 * params['mean_position_error_m']:.0f} mm, rotation "
        f"σ = {params['sigma_phi_deg']:g}°). Over all grasps, {summary['p_force_closure'].mean():.0%} of the "
        f"samples end in force closure, {summary['lift_rate'].mean():.0%} lift the object and "
        f"**{summary['success_rate'].mean():.0%}** meet every threshold (mean Q1 {summary['mean_q1'].mean():.3f}, "
        f"mean skewness {np.degrees(summary['mean_skewness'].mean()):.1f}°). The most robust grasp is "
        f"{best.label} ({best.success_rate:.0%}), the least {worst.label} ({worst.success_rate:.0%}); "
        f"{int(summary['nominal_success'].sum())} of the {len(summary)} grasps succeed at the nominal pose. "
        f"The best grasp per object succeeds in {comparison.loc[1, 'success_rate']:.0%} of the samples; paper 002 "
        f"gives no rates, and the nearest published ones are paper 003's real-robot "
        f"{comparison.loc[1, 'paper_thumb_constrained_real']:.0%} "
        f"(GraspIt!: {comparison.loc[1, 'paper_graspit_real']:.0%}) "
        f"at a similar position error on other objects."
    )


def run(ctx) -> None:
    ctx.title("Grasps under object pose uncertainty by dynamic simulation (paper 002)")
    params = ctx.parameters(PARAMETERS)
    names = list(params["objects"])
    plans = dict(
        zip(names, ctx.map(partial(_plan, params=params), names, desc="approach-direction planner"))
    )
    selected = [select_grasps(n, plans[n].candidates, params) for n in names]
    planner = pd.DataFrame([counts for _, counts in selected]).assign(
        n_simulated=[len(g) for g, _ in selected], planner_s=[plans[n].elapsed_s for n in names]
    )
    ctx.table(
        "planner",
        planner,
        "Approach-direction planner per object (paper 002 Fig. 7), planning with the "
        "table: candidates, rejected below the table, force closure, execution clear of the table, grasps "
        "simulated",
    )
    grasps = pd.concat([g for g, _ in selected], ignore_index=True)
    grasps["label"] = (
        grasps["object"] + " #" + (grasps.groupby("object").cumcount() + 1).astype(str)
    )
    ctx.table(
        "grasps",
        grasp_descriptors(grasps),
        "Grasp descriptors (paper 002 Sec. 4) of the simulated grasps, object frame",
    )
    if grasps.empty:
        ctx.text(
            "No planned grasp reaches force closure with the hand clear of the table: nothing to simulate."
        )
        return

    errors, quality, thresholds = distribution(params), _quality(params), Thresholds()
    margin = np.radians(params["open_margin_deg"])
    seeds = np.random.SeedSequence(ctx.seed).spawn(len(grasps))
    samples, rows = [], []
    for (_, g), seed in zip(grasps.iterrows(), seeds):
        dynamic = planned_grasp(g, UNCONSTRAINED).dynamic(BARRETT_BH8, margin)
        result = pose_uncertainty(
            _object(g.object, params),
            dynamic,
            errors,
            params["n_samples"],
            seed=np.random.default_rng(seed),
            quality=quality,
            thresholds=thresholds,
            n_jobs=ctx.n_jobs,
            scheduler=ctx.scheduler,
        )
        samples.append(result.samples.reset_index().assign(label=g.label, object=g.object))
        nominal = simulate_grasp(
            (0.0, 0.0, 0.0),
            hand=BARRETT_BH8,
            obj=_object(g.object, params),
            grasp=dynamic,
            quality=quality,
            thresholds=thresholds,
        )
        rows.append(
            {
                "label": g.label,
                "object": g.object,
                "static_epsilon": g.epsilon,
                **{f"nominal_{k}": nominal[k] for k in ("q1", "lifted", "success")},
                **result.summary(),
            }
        )
    samples = pd.concat(samples, ignore_index=True)
    summary = pd.DataFrame(rows)
    ctx.table(
        "samples",
        samples,
        "Every simulated sample: pose error, Q1, force closure, skewness, pose deviation "
        "and its scores (Eq. 9-12), lift, success",
    )
    ctx.table(
        "summary",
        summary,
        "Per grasp: the outcome at the nominal pose, then over the samples the probability "
        "of force closure, mean Q1, skewness, pose-deviation scores, lift and success rates (all thresholds met)",
    )
    comparison = success_vs_paper(summary, ctx.reference("planning_real_success.csv"))
    ctx.table(
        "success_vs_paper",
        comparison,
        "Success rates of the sweep beside paper 003 Table 4 (real robot, "
        "about 1 cm position error, other objects); paper 002 gives no rates",
    )
    ctx.figure(
        "success_rates",
        figures.success_rates(summary),
        "Per grasp: share of samples in force closure, lifted, and meeting every threshold",
    )
    ctx.figure(
        "pose_errors",
        figures.pose_error_outcomes(samples, list(summary["label"])),
        "Sampled pose errors of each grasp and their outcome",
    )
    ctx.text(discussion(summary, comparison, planner, params))

    settings = DynamicsSettings()
    with ctx.rerun() as stream:
        log_markdown(stream, "notes", f"# Pose uncertainty\n\nParameters: `{params}`")
        for name in names:
            chosen = grasps[grasps["object"] == name]
            log_replayed_search(
                stream,
                f"grasps/{name}",
                BARRETT_BH8,
                _object(name, params),
                chosen,
                mu=quality.contact.mu,
                n_edges=quality.contact.n_edges,
            )
        for _, g in grasps.iterrows():
            dynamic = planned_grasp(g, UNCONSTRAINED).dynamic(BARRETT_BH8, margin)
            logged = samples[samples["label"] == g.label].head(params["n_recorded"])
            for _, sample in logged.iterrows():
                root = f"simulation/{g.label.replace(' #', '_')}/sample_{int(sample['sample'])}"
                simulate_grasp(
                    (sample.x_m, sample.y_m, sample.phi_rad),
                    hand=BARRETT_BH8,
                    obj=_object(g.object, params),
                    grasp=dynamic,
                    settings=settings,
                    quality=quality,
                    thresholds=thresholds,
                    recorder=SimulationRecorder(
                        stream, root, mu=quality.contact.mu, n_edges=quality.contact.n_edges
                    ),
                )
