"""Study: grasps under planar object pose uncertainty, by dynamic simulation (paper 002).

Grasps are generated as paper 002 describes (Sec. 4, Fig. 7): approach
directions around each primitive object and along its principal axes (as
planners on shape primitives approach along and across an axis; a palm normal
along an axis has the lowest skewness, Eq. 10), F1 and F2 spread as a preshape
(Sec. 4), the open hand moving in until it touches and closing its fingers
(the unconstrained planner of
:mod:`workbench.sim.baseline`, planning with the table the object rests on:
approach lines raised and approaches stopped so that the open hand clears the
table, closed hands below it rejected, and the hand backed off from where it
touched by a few standoffs so that fingers can wrap a low object above the
table). Per object the best few force-closure grasps of each approach
direction (rolls and standoffs) are candidates if the hand, preshaped for
execution, also clears the table along the simulated approach: grasps of one
direction differ in where the fingers land, and the best by epsilon is not
always one that lifts the object. The grasps are then chosen by the criteria of
paper 002 Sec. 3.3 (:mod:`workbench.sim.grasp_selection`): ranked by Q1 =
epsilon (Eq. 9), kept when epsilon exceeds the threshold and the planned skewness
(Eq. 10) is low, and executed once at the nominal pose, where every measure,
the pose deviation in the hand (Eq. 11-12) included, must meet its threshold
(Sec. 4: the simulation removes grasps that "would fail if executed in
reality"); the best-ranked grasps that pass are kept, the best of each
approach direction before a second of any. Each is then executed
in a dynamic simulation (object on the table, approach, close, lift) for
planar pose errors ``(x, y, phi)`` drawn from a distribution expressed with
planar dual quaternions (Sec. 3.2). Skewness is undefined (NaN) for an object
without a unique axis of least inertia (the sphere): it neither selects nor
fails a grasp there.

Inputs
    None from ``datasets/`` (objects from :func:`workbench.geometry.make_object`),
    ``datasets/reference/planning_real_success.csv`` (paper 003 Table 4, the
    nearest published success rates: a real Barrett hand at about 1 cm position error).
Parameters
    :data:`PARAMETERS` below.
Outputs (``reports/pose_uncertainty/``)
    ``planner.csv`` (candidates per object, how many the planner rejected below the table, how
    many reach force closure, how many of those the execution preshape keeps clear of the table,
    how many candidates meet the planned criteria and how many of those lift the object and succeed
    at the nominal pose), ``selection.csv`` (per candidate grasp: epsilon, planned skewness, the nominal
    execution and whether chosen), ``grasps.csv`` (the grasp descriptors of Sec. 4 and their
    static epsilon), ``samples.csv`` (every simulated sample), ``summary.csv`` (per grasp: the
    outcome at the nominal pose, then over the samples the probability of force closure, mean
    Q1, mean skewness (Eq. 10), mean pose deviation scores (Eq. 11-12), lift and success rates,
    the rates with 95 % Wilson score intervals), ``success_vs_paper.csv``,
    ``success_by_error.csv`` (success and force-closure rates of the pooled samples in quartiles of
    the pose error's size, with 95 % Wilson intervals), figures, and ``pose_uncertainty.rrd`` (the
    planned grasps on the ``step`` timeline, and recorded simulations on the ``time`` timeline).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.geometry import PlanarPoseDistribution, make_object
from workbench.grasp import ContactModel
from workbench.report import Parameter
from workbench.report.claims import Below, Claim, Measured, outcome_sentence
from workbench.report.replicates import Ablation
from workbench.sim import (
    BARRETT_BH8,
    UNCONSTRAINED,
    QualitySettings,
    SimObject,
    Thresholds,
    pose_uncertainty_sweep,
    unconstrained_search,
)
from workbench.sim.execution_clearance import clear_grasps, grasp_descriptors
from workbench.sim.grasp_selection import NOMINAL_OUTCOMES, select_grasps
from workbench.sim.replay import planned_grasp
from workbench.sim.uncertainty import least_inertia_axis
from workbench.stats import spearman_interval, wilson_rate
from workbench.viz import planning_figures as figures
from workbench.viz import sim_rerun
from workbench.viz.rerun import log_markdown, send_blueprint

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
    # also approach along the object's principal axes (from above, from the sides: the palm normal of lowest
    # skewness, Eq. 10), as planners on shape primitives do
    "along_axes": True,
    # grasps kept per object: this many of the best-ranked candidates that meet the criteria of
    # paper 002 Sec. 3.3 (epsilon, skewness, and every threshold of the execution at the nominal pose)
    "grasps_per_object": Parameter(2, ge=1),
    # candidates per approach direction: its best force-closure grasps by epsilon (of n_rolls x standoffs_m),
    # each executed once at the nominal pose if it meets the planned criteria
    "grasps_per_direction": Parameter(8, ge=1),
    # the hand (open on the approach, closed, and preshaped for execution) must stay this far above the table
    # the object rests on, m (paper 002 Sec. 3.2: the object on a supporting plane); the planner plans with it
    "min_table_clearance_m": Parameter(0.002, ge=0),
    # spread preshapes of F1 and F2, degrees (paper 002 Sec. 4: the spread is a preshape parameter of a grasp;
    # paper 003 searches it): turned by 30 degrees the two fingers and the thumb close from three sides
    # instead of two, which holds a cone from above where the fingers side by side let it slip out
    "spreads_deg": [0.0, 30.0],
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

CLAIMS = (
    Claim(
        "pose_error_causes_failures",
        paper="002",
        statement="Even small errors in object pose may cause grasps to fail, such as dropping the object "
        "(Sec. 3.2)",
        measured="success rate under the pose-error distribution of the grasps that succeed at the nominal "
        "pose, with its 95 % Wilson interval (samples.csv)",
        holds_if=Below(1.0),
    ),
    Claim(
        "closure_falls_with_error",
        paper="002",
        statement="The larger the pose error, the less likely the planned grasp reaches force closure "
        "(Sec. 3.2, after Weisz and Allen's probability of force closure)",
        measured="Spearman correlation over the samples of the pose error's size (position and angle, each "
        "over its standard deviation) with force closure, 95 % paired bootstrap interval",
        holds_if=Below(0.0),
    ),
    Claim(
        "low_skewness_more_robust",
        paper="002",
        statement="Grasps with low skewness are more robust than grasps with a high one (Sec. 3.3, after "
        "Balasubramanian et al.)",
        measured="Spearman correlation over the simulated grasps with a defined skewness of the planned "
        "skewness with the success rate, 95 % bootstrap interval over the grasps",
        holds_if=Below(0.0),
    ),
)


ABLATIONS = (
    Ablation(
        "position_error_5_mm",
        "a mean position error of 5 mm instead of 1 cm (paper 002 gives no size of the pose error)",
        parameters={"mean_position_error_m": 0.005},
    ),
    Ablation(
        "position_error_20_mm",
        "a mean position error of 2 cm",
        parameters={"mean_position_error_m": 0.02},
    ),
    Ablation(
        "rotation_error_10_deg",
        "a rotation error of 10 degrees standard deviation instead of 5",
        parameters={"sigma_phi_deg": 10.0},
    ),
)


def claim_values(
    summary: pd.DataFrame, samples: pd.DataFrame, params: dict, seed: int
) -> dict[str, Measured]:
    """The value of each of :data:`CLAIMS` from the sweep (NaN where there is nothing to measure)."""
    nominal = samples[samples.label.isin(summary.label[summary.nominal_success.astype(bool)])]
    rate = wilson_rate(nominal.success) if len(nominal) else (float("nan"),) * 3
    size = error_size(samples, params)
    defined = summary.dropna(subset=["planned_skewness"])
    return {
        "pose_error_causes_failures": Measured(*rate),
        "closure_falls_with_error": Measured(
            *spearman_interval(size.to_numpy(), samples.force_closure.to_numpy(float), seed=seed)
        ),
        "low_skewness_more_robust": Measured(
            *spearman_interval(
                defined.planned_skewness.to_numpy(), defined.success_rate.to_numpy(), seed=seed
            )
        ),
    }


def error_size(samples: pd.DataFrame, params: dict) -> pd.Series:
    """Size of each sample's pose error: position and angle, each over its standard deviation (Mahalanobis)."""
    sigma = max(position_sigma(params), 1e-12)
    return np.sqrt(
        (samples.x_m**2 + samples.y_m**2) / sigma**2
        + (samples.phi_rad / max(np.radians(params["sigma_phi_deg"]), 1e-12)) ** 2
    )


def success_by_error(samples: pd.DataFrame, params: dict, n_bins: int = 4) -> pd.DataFrame:
    """Success and force-closure rates of the pooled samples against the size of the pose error.

    The samples are split at the quantiles of :func:`error_size` into ``n_bins``
    bins of about equal count (:func:`pandas.qcut`); each rate carries its 95 %
    Wilson score interval (:func:`~workbench.stats.wilson_rate`), the grasps held fixed.
    """
    bins, edges = pd.qcut(
        error_size(samples, params), n_bins, labels=False, retbins=True, duplicates="drop"
    )
    rows = []
    for k, chosen in samples.groupby(bins):
        success, low, high = wilson_rate(chosen["success"])
        closure, closure_low, closure_high = wilson_rate(chosen["force_closure"])
        rows.append(
            {
                "error_size_low": edges[k],
                "error_size_high": edges[k + 1],
                "mean_position_error_m": np.hypot(chosen.x_m, chosen.y_m).mean(),
                "mean_abs_phi_deg": np.degrees(chosen.phi_rad.abs().mean()),
                "n_samples": len(chosen),
                "success_rate": success,
                "success_rate_low": low,
                "success_rate_high": high,
                "p_force_closure": closure,
                "p_force_closure_low": closure_low,
                "p_force_closure_high": closure_high,
            }
        )
    return pd.DataFrame(rows)


def _object(name: str, params: dict) -> SimObject:
    return SimObject.from_rigid(make_object(name, **params["objects"][name]))


def _quality(params: dict) -> QualitySettings:
    return QualitySettings(contact=ContactModel(params["mu"], params["n_edges"]))


def _plan(obj: SimObject, params: dict, n_jobs: int | None, scheduler: str | None):
    return unconstrained_search(
        obj,
        n_directions=params["n_directions"],
        n_rolls=params["n_rolls"],
        spreads_deg=params["spreads_deg"],
        along_axes=params["along_axes"],
        standoffs_m=params["standoffs_m"],
        min_table_clearance_m=params["min_table_clearance_m"],
        settings=_quality(params),
        n_jobs=n_jobs,
        scheduler=scheduler,
    )


def distribution(params: dict) -> PlanarPoseDistribution:
    """The pose error distribution of the parameters (planar dual quaternions, paper 002 Sec. 3.2)."""
    sigma = position_sigma(params)
    return PlanarPoseDistribution.from_std(sigma, sigma, np.radians(params["sigma_phi_deg"]))


def position_sigma(params: dict) -> float:
    """Standard deviation of x and y whose isotropic Gaussian has the mean position error of the parameters, m."""
    return params["mean_position_error_m"] / np.sqrt(np.pi / 2)


def plan_and_select(
    name: str,
    obj: SimObject,
    params: dict,
    n_jobs: int | None = 1,
    scheduler: str | None = None,
) -> tuple[pd.DataFrame, dict]:
    """Plan one object, rank its candidates by the criteria of paper 002 and execute them at the nominal pose.

    ``obj`` is the object ``name`` of the parameters (:func:`_object`), built once by the caller.
    Returns the candidate grasps (:func:`workbench.sim.grasp_selection.select_grasps`,
    ``selected`` marks the grasps to simulate) and the planner's counts
    (:func:`~workbench.sim.execution_clearance.clear_grasps`, the planned criteria, the
    nominal executions). The search's approach directions and the nominal executions are
    the items of two parallel maps (``n_jobs``, ``scheduler``).
    """
    plan = _plan(obj, params, n_jobs, scheduler)
    margin = np.radians(params["open_margin_deg"])
    clear, counts = clear_grasps(
        obj,
        plan.candidates,
        min_clearance_m=params["min_table_clearance_m"],
        n_grasps=None,
        open_margin=margin,
        per_direction=params["grasps_per_direction"],
    )
    table = select_grasps(
        obj,
        clear,
        n_grasps=params["grasps_per_object"],
        open_margin=margin,
        quality=_quality(params),
        thresholds=Thresholds(),
        n_jobs=n_jobs,
        scheduler=scheduler,
    )
    counts = {
        "object": name,
        **counts,
        "n_meet_planned_criteria": int(table["meets_planned"].sum()),
        "n_nominal_lifted": int(table["nominal_lifted"].eq(True).sum()),
        "n_nominal_success": int(table["nominal_success"].eq(True).sum()),
        "n_simulated": int(table["selected"].sum()),
        "planner_s": plan.elapsed_s,
    }
    return table.assign(object=name), counts


def success_vs_paper(
    summary: pd.DataFrame, samples: pd.DataFrame, reference: pd.DataFrame
) -> pd.DataFrame:
    """Success rates of the sweep beside the real-robot rates of paper 003 Table 4.

    Rates are over the pooled samples of the grasps in each row, with 95 % Wilson
    score intervals (:func:`~workbench.sim.uncertainty.wilson_rate`); the interval
    is over the pose errors of these grasps, the grasps held fixed. The
    top-ranked grasp of an object is its first by the selection's ranking, not the one
    that did best in the sweep.
    """
    overall = reference[reference["object"] == "Overall"].set_index("planner")["paper_success_rate"]
    top = summary.drop_duplicates("object")["label"]
    rows = []
    for what, labels in (
        ("all simulated grasps", summary["label"]),
        ("top-ranked grasp per object", top),
    ):
        chosen = samples[samples["label"].isin(labels)]
        rate, low, high = wilson_rate(chosen["success"])
        rows.append(
            {
                "what": what,
                "n_grasps": len(labels),
                "n_samples": len(chosen),
                "success_rate": rate,
                "success_rate_low": low,
                "success_rate_high": high,
                "lift_rate": chosen["lifted"].mean(),
                "paper_success_rate": overall.get("thumb-constrained"),
                "paper_graspit_real": overall.get("GraspIt!"),
            }
        )
    return pd.DataFrame(rows)


def _interval(row, name: str) -> str:
    return f"{row[name]:.0%} [{row[f'{name}_low']:.0%}, {row[f'{name}_high']:.0%}]"


def _left_out(planner: pd.DataFrame, params: dict) -> str:
    """Sentences on the objects with fewer simulated grasps than asked for, and why."""
    wanted = params["grasps_per_object"]
    short = planner[planner["n_simulated"] < wanted]
    reasons = "; ".join(
        f"{row.object}: {row.n_below_table} of {row.n_candidates} candidates close below the table, "
        f"{row.n_clear_of_table} of the {row.n_force_closure} force-closure grasps keep the preshaped hand "
        f"above it, in {row.n_directions_clear} approach directions; of the best "
        f"{params['grasps_per_direction']} per direction {row.n_meet_planned_criteria} meet the planned "
        f"criteria, {row.n_nominal_lifted} of them lift the object at the nominal pose and "
        f"{row.n_nominal_success} succeed there"
        for row in short.itertuples()
    )
    if not len(short):
        return ""
    return (
        f"Fewer than {wanted} grasps meet the criteria of paper 002 (force closure with the hand "
        f"{1e3 * params['min_table_clearance_m']:g} mm above the table, ε ≥ "
        f"{Thresholds().q1_min:g}, skewness ≤ {np.degrees(Thresholds().skewness_max):g}°, and every "
        f"threshold at the nominal pose) for {', '.join(short['object'])} ({reasons}). "
    )


def overview(
    summary: pd.DataFrame, comparison: pd.DataFrame, params: dict, claims: pd.DataFrame
) -> str:
    """The study's findings in brief: how often the grasps survive the pose errors."""
    pooled, top = comparison.iloc[0], comparison.iloc[1]
    return (
        f"Under planar pose errors of {1e3 * params['mean_position_error_m']:.0f} mm mean position "
        f"error, the {len(summary)} planned grasps on {summary['object'].nunique()} objects meet "
        f"every threshold in {_interval(pooled, 'success_rate')} of the simulated samples, the "
        f"top-ranked grasp per object in {_interval(top, 'success_rate')} (paper 003, real robot: "
        f"{top['paper_success_rate']:.0%}). " + outcome_sentence(claims)
    )


def discussion(
    summary: pd.DataFrame,
    comparison: pd.DataFrame,
    planner: pd.DataFrame,
    undefined_skewness: list[str],
    params: dict,
) -> str:
    """The study's text, every number from the results."""
    best = summary.sort_values("success_rate", ascending=False).iloc[0]
    worst = summary.sort_values("success_rate").iloc[0]
    pooled, top = comparison.iloc[0], comparison.iloc[1]
    skew = (
        f"Skewness (Eq. 10) is undefined for {', '.join(undefined_skewness)}: the two smallest principal "
        f"moments differ by at most {100 * Thresholds().moment_rtol:g} % of the largest, so the axis of "
        f"least inertia is arbitrary; the skewness has no value there and neither selects nor fails a grasp. "
        if undefined_skewness
        else ""
    )
    return (
        _left_out(planner, params)
        + skew
        + f"{len(summary)} grasps on {summary['object'].nunique()} objects were each simulated "
        f"under {params['n_samples']} "
        f"planar pose errors (mean position error {1e3 * params['mean_position_error_m']:.0f} mm, rotation "
        f"σ = {params['sigma_phi_deg']:g}°); {int(summary['nominal_success'].sum())} of them succeed at the "
        f"nominal pose (the selection keeps only those), so the failures below come from the pose error. "
        f"Over all grasps, {summary['p_force_closure'].mean():.0%} of the "
        f"samples end in force closure, {summary['lift_rate'].mean():.0%} lift the object and "
        f"**{_interval(pooled, 'success_rate')}** (95 % Wilson interval over the samples) meet every "
        f"threshold (mean Q1 {summary['mean_q1'].mean():.3f}, "
        f"mean skewness {np.degrees(summary['mean_skewness'].mean()):.1f}° where defined). The most robust "
        f"grasp is {best.label} ({_interval(best, 'success_rate')}), the least {worst.label} "
        f"({_interval(worst, 'success_rate')}). "
        f"The top-ranked grasp per object succeeds in {_interval(top, 'success_rate')} of the samples; "
        f"paper 002 gives no rates, and the nearest published ones are paper 003's real-robot "
        f"{top['paper_success_rate']:.0%} "
        f"(GraspIt!: {top['paper_graspit_real']:.0%}) "
        f"at a similar position error on other objects."
    )


def run(ctx) -> None:
    ctx.title(
        "How often planned grasps still succeed under object pose errors, by dynamic simulation (paper 002)"
    )
    params = ctx.parameters(PARAMETERS)
    names = list(params["objects"])
    # one object after another, each spreading its approach directions and nominal executions over
    # the workers (an object's planning is a map: a whole object per worker left the largest mesh,
    # 17,664 faces, running alone)
    objects = {name: _object(name, params) for name in names}
    selected = [
        plan_and_select(name, objects[name], params, ctx.n_jobs, ctx.scheduler) for name in names
    ]
    planner = pd.DataFrame([counts for _, counts in selected])
    ctx.table(
        "planner",
        planner,
        "Approach-direction planner per object (paper 002 Fig. 7), planning with the "
        "table: candidates, rejected below the table, force closure, execution clear of the table, "
        "approach directions left, of their best candidates those meeting the planned criteria of paper "
        "002 Sec. 3.3 (ε at least the Q1 threshold, skewness within its threshold or undefined), those "
        "lifting the object and those succeeding at the nominal pose, grasps simulated",
        kind="detail",
    )
    candidates = pd.concat([table for table, _ in selected], ignore_index=True)
    ctx.table(
        "selection",
        candidates[
            ["object", "direction", "roll_deg", "standoff_m", "epsilon", "planned_skewness"]
            + ["meets_planned", *(f"nominal_{k}" for k in NOMINAL_OUTCOMES), "selected"]
        ],
        "Per object, the best candidates of each approach direction, best ε first: the planned criteria "
        "of paper 002 Sec. 3.3 (ε, skewness of the planned palm normal, NaN where the object has no unique "
        "axis of least inertia), the execution at the nominal pose (Sec. 4) of those meeting them, and the "
        "grasps chosen",
        kind="data",
    )
    grasps = candidates[candidates["selected"]].reset_index(drop=True)
    grasps["label"] = (
        grasps["object"] + " #" + (grasps.groupby("object").cumcount() + 1).astype(str)
    )
    ctx.table(
        "grasps",
        grasp_descriptors(grasps),
        "Grasp descriptors (paper 002 Sec. 4) of the simulated grasps, object frame",
        kind="detail",
    )
    if grasps.empty:
        ctx.claims(CLAIMS, dict.fromkeys((c.id for c in CLAIMS), float("nan")))
        ctx.text(
            _left_out(planner, params)
            + "Nothing to simulate. "
            + outcome_sentence(ctx.claims_frame)
        )
        return

    errors, quality, thresholds = distribution(params), _quality(params), Thresholds()
    margin = np.radians(params["open_margin_deg"])
    seeds = np.random.SeedSequence(ctx.seed).spawn(len(grasps))
    results = pose_uncertainty_sweep(
        [
            (
                objects[g.object],
                planned_grasp(g, UNCONSTRAINED).dynamic(BARRETT_BH8, margin),
            )
            for _, g in grasps.iterrows()
        ],
        errors,
        params["n_samples"],
        seeds=[np.random.default_rng(seed) for seed in seeds],
        quality=quality,
        thresholds=thresholds,
        # a dynamic simulation's contact work grows with the object's faces: the costliest first
        costs=[len(objects[name].mesh.faces) for name in grasps["object"]],
        n_traced=params["n_recorded"],
        n_jobs=ctx.n_jobs,
        scheduler=ctx.scheduler,
    )
    samples, rows = [], []
    for (_, g), result in zip(grasps.iterrows(), results):
        samples.append(result.samples.reset_index().assign(label=g.label, object=g.object))
        rows.append(
            {
                "label": g.label,
                "object": g.object,
                "static_epsilon": g.epsilon,
                "planned_skewness": g.planned_skewness,
                **{f"nominal_{k}": g[f"nominal_{k}"] for k in NOMINAL_OUTCOMES},
                **result.summary(),
            }
        )
    samples = pd.concat(samples, ignore_index=True)
    summary = pd.DataFrame(rows)
    ctx.table(
        "samples",
        samples,
        "Every simulated sample: pose error, Q1, force closure, skewness (NaN where undefined), pose "
        "deviation and its scores (Eq. 9-12), lift, success (an undefined skewness does not fail)",
        kind="data",
    )
    ctx.table(
        "summary",
        summary,
        "Per grasp: the execution at the nominal pose (zero pose error), then over the samples the "
        "probability of force closure, mean Q1, skewness (over the samples where defined), "
        "pose-deviation scores, lift and success rates (all thresholds met), each rate with its 95 % "
        "Wilson score interval (_low, _high)",
    )
    comparison = success_vs_paper(summary, samples, ctx.reference("planning_real_success.csv"))
    ctx.table(
        "success_vs_paper",
        comparison,
        "Success rates of the sweep over the pooled samples, with 95 % Wilson score intervals (grasps "
        "fixed), beside paper 003 Table 4 (real robot, about 1 cm position error, other objects); "
        "paper 002 gives no rates",
    )
    ctx.table(
        "success_by_error",
        success_by_error(samples, params),
        "Success and force-closure rates of the pooled samples of all simulated grasps against the size "
        "of the pose error (position and angle, each over its standard deviation), in quartiles of that "
        "size, with 95 % Wilson score intervals",
    )
    ctx.figure(
        "success_rates",
        figures.success_rates(summary),
        "Per grasp: share of samples in force closure, lifted, and meeting every threshold, with 95 % "
        "Wilson score intervals; grasps failing at the nominal pose are marked",
        look_for="How far the share meeting every threshold falls below the share in force closure: "
        "the pose errors that still close the hand but fail the lift or a pose-deviation score.",
    )
    ctx.figure(
        "pose_errors",
        figures.pose_error_outcomes(samples, list(summary["label"])),
        "Sampled pose errors of each grasp and their outcome",
        look_for="Whether the failures (red) gather at the larger position or rotation errors, or "
        "spread over all of them.",
    )
    undefined = [n for n in names if least_inertia_axis(objects[n]) is None]
    ctx.claims(CLAIMS, claim_values(summary, samples, params, ctx.seed))
    ctx.text(overview(summary, comparison, params, ctx.claims_frame))
    ctx.text(discussion(summary, comparison, planner, undefined, params))

    with ctx.rerun() as stream:
        log_markdown(stream, "notes", f"# Pose uncertainty\n\nParameters: `{params}`")
        send_blueprint(stream, sim_rerun.blueprint())
        for name in names:
            chosen = grasps[grasps["object"] == name]
            with stream.demonstration(f"grasps/{name}") as shown:
                sim_rerun.log_replayed_search(
                    shown,
                    "world",
                    BARRETT_BH8,
                    objects[name],
                    chosen,
                    mu=quality.contact.mu,
                    n_edges=quality.contact.n_edges,
                )
        # the first samples of every grasp were traced as they ran (the sweep's n_traced)
        for (_, g), result in zip(grasps.iterrows(), results):
            for sample, trace in enumerate(result.traces):
                simulation = f"simulation/{g.label.replace(' #', '_')}/sample_{sample}"
                with stream.demonstration(simulation) as shown:
                    sim_rerun.SimulationRecorder(
                        shown, "world", mu=quality.contact.mu, n_edges=quality.contact.n_edges
                    ).replay(trace, BARRETT_BH8, objects[g.object].mesh)
