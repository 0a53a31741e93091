"""Study: task wrench coverage from demonstrated disturbances (paper 000, Sec. 2.2-3; paper 001, Eq. 2).

Inputs
    ``datasets/haptic-default`` (tool poses and logged wrenches, 100 Hz),
    ``datasets/reference/task_coverage_000.csv`` (the paper's scales k and
    the pencil grasps' Q, Sec. 3 and Fig. 7-9).
Parameters
    :data:`PARAMETERS` below.
Outputs (``reports/task_wrench_coverage/``)
    ``task_wrenches.csv`` (the disturbance sample and k0 per task, beside the
    paper's k), ``candidates.csv`` (every valid candidate of every search with
    ``Q(G, k0)`` and epsilon), ``findings.csv`` (each finding of the paper,
    the numbers behind it and whether it holds), ``chosen.csv`` (best grasp
    per task by coverage and by epsilon), ``cross_task.csv`` (the knife's
    best cutting and spreading grasps on both tasks), ``curves_<task>.csv``
    (``Q(k)`` of compared grasps), ``crossings.csv`` (pairs whose ``Q(k)``
    curves cross, Fig. 5e), figures (Fig. 5, 7-9) and ``task_wrench_coverage.rrd``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from workbench.data import Dataset
from workbench.geometry import make_object
from workbench.geometry.placements import region_placements
from workbench.grasp import TaskWrenchSet, coverage_curve, k0
from workbench.grasp.disturbance import disturbance_sample
from workbench.grasp.task_selection import (
    CoverageScore,
    demonstration,
    first_reversal,
    rank_agreement,
    required_wrenches,
)
from workbench.report import Parameter
from workbench.sim import QualitySettings, SearchGrid, SimObject, thumb_constrained_search
from workbench.sim.replay import replay_grasps
from workbench.viz import task_figures as figures
from workbench.viz.rerun import log_markdown
from workbench.viz.task_rerun import log_contacts, log_tool_motion

PARAMETERS = {
    # paper 000, Sec. 3: "we set the friction coefficient mu to be 1 ... an eight-sided pyramid"
    "mu": Parameter(1.0, gt=0),
    "n_edges": Parameter(8, ge=3),
    # paper 000, Sec. 2.3, Eq. 9: eta_max = 20 N, the Barrett hand's largest finger force
    "eta_max": Parameter(20.0, gt=0),
    # paper 000, Sec. 3: "a smaller set of data points was randomly sampled" from the distribution
    "max_samples": Parameter(3000, ge=1),
    # paper 000, Sec. 2.2: the motion is taken as pseudo-static, gravity alone is compensated
    "include_inertia": False,
    # thumb-constrained search grid (paper 003 uses 5 degrees; 15 keeps the study to a few minutes)
    "step_deg": Parameter(15.0, gt=0, le=360),
    "n_around": Parameter(4, ge=1),
    # one search per tool and grasp type; each scores every task of its tool. band_m: the heights along the
    # tool's axis where the thumb may be placed, None for the tool's labelled thumb_region; working_end: the
    # feature whose distance to the thumb the findings use.
    "searches": {
        # paper 000 Fig. 7: a precision grasp of the pencil, thumb anywhere on the shaft (Fig. 7d-e compare
        # a grasp near the tip with one away from it)
        "pencil": {
            "tasks": ["writing"],
            "grasp_type": "precision",
            "thumb": "around",
            "band_m": (0.06, 0.16),
            "n_along": 5,
            "working_end": "tip",
        },
        # paper 000 Sec. 3: "the thumb placement is constrained to the handle"; "a precision grasp planning"
        "knife": {
            "tasks": ["cutting", "spreading"],
            "grasp_type": "precision",
            "thumb": "around",
            "band_m": None,
            "n_along": 3,
            "working_end": "tip",
        },
        # paper 000 Fig. 9: "a power grasp is searched", thumb along the whole handle
        "hammer": {
            "tasks": ["striking"],
            "grasp_type": "power",
            "thumb": "along",
            "band_m": (0.02, 0.29),
            "n_along": 5,
            "working_end": "head_face_center",
        },
        # the same handle with a precision grasp, for comparison (the Barrett model rarely meets the power
        # type's palm rule on a 12 mm handle)
        "hammer_precision": {
            "tool": "hammer",
            "tasks": ["striking"],
            "grasp_type": "precision",
            "thumb": "around",
            "band_m": (0.02, 0.29),
            "n_along": 5,
            "working_end": "head_face_center",
        },
    },
    # grasps whose Q(k) curves are compared for crossings (the best by Q(G, k0))
    "n_curves": Parameter(12, ge=1),
    # Q(k) is evaluated on this many scales from 0 to curve_span * k0
    "n_scales": Parameter(40, ge=2),
    "curve_span": Parameter(4.0, gt=0),
    # recording shown per task in the rerun file (every n-th sample)
    "rerun_stride": Parameter(2, ge=1),
}


def _disturbances(item: tuple[str, str, bool]) -> tuple[str, np.ndarray]:
    dataset_path, recording_id, include_inertia = item
    recording = Dataset.open(dataset_path).read(recording_id)
    tool = make_object(recording.meta.extra["tool"]["name"])
    demo = demonstration(
        recording.samples,
        recording.meta.extra,
        inertia_kgm2=np.array(tool.inertia),
        include_inertia=include_inertia,
    )
    return recording.meta.task, demo.disturbances[demo.contact]


def task_samples(
    per_recording: list[tuple[str, np.ndarray]],
    reference: pd.DataFrame,
    max_samples: int,
    seed: int,
) -> tuple[dict[str, np.ndarray], pd.DataFrame]:
    """The disturbance sample of each task (all recordings pooled) and its summary beside the paper's k."""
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
                **{
                    f"mean_{c}": v
                    for c, v in zip(
                        ("fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"), pooled.mean(axis=0)
                    )
                },
                "force_median_n": float(np.median(force)),
                "force_p95_n": float(np.percentile(force, 95)),
                "force_max_n": float(force.max()),
            }
        )
    table = pd.DataFrame(rows).join(reference.set_index("task")[["paper_k0"]], on="task")
    return samples, table


def run(ctx) -> None:
    ctx.title("Task wrench coverage from demonstrated disturbances (papers 000 and 001)")
    params = ctx.parameters(PARAMETERS)
    dataset = ctx.dataset("haptic-default")
    catalog = dataset.catalog
    reference = ctx.reference("task_coverage_000.csv")
    wanted = {t for s in params["searches"].values() for t in s["tasks"]}
    rows = catalog[catalog.task.isin(wanted)]
    per_recording = ctx.map(
        _disturbances,
        [(str(dataset.path), rid, params["include_inertia"]) for rid in rows.recording_id],
        desc="recordings",
    )
    samples, summary = task_samples(per_recording, reference, params["max_samples"], ctx.seed)
    ctx.figure(
        "fig7_9_task_wrenches",
        figures.wrench_projections(samples),
        "Fig. 7a-c, 8a-d, 9a-b: task wrenches (disturbances on the tool, tool frame, about the centre of "
        "mass) projected to Fx-Fy, Fx-Fz, Fx-Fy-Fz and Tx-Ty-Tz",
    )

    settings_by_tool, tasks_by_search, k0_by_task, task_sets = {}, {}, {}, {}
    all_candidates = []
    for name, search in params["searches"].items():
        tool = make_object(search.get("tool", name))
        lam = 1.0 / tool.max_radius
        settings = QualitySettings(mu=params["mu"], n_edges=params["n_edges"], torque_scale=lam)
        scores = {}
        for task in search["tasks"]:
            required = required_wrenches(samples[task], lam)
            task_sets[task] = TaskWrenchSet(required)
            k0_by_task[task] = k0(required, params["eta_max"])
            scores[f"q_{task}"] = CoverageScore(
                task_sets[task],
                k0_by_task[task],
                params["mu"],
                params["n_edges"],
                tuple(tool.center_mass),
                lam,
            )
        region = np.array(tool.features["thumb_region"])
        if search["band_m"] is not None:
            region[:, 2] = search["band_m"]
        points, directions = region_placements(
            region, search["n_along"], params["n_around"], thumb=search["thumb"]
        )
        result = thumb_constrained_search(
            SimObject.from_rigid(tool),
            search["grasp_type"],
            points,
            directions,
            grid=SearchGrid(step_deg=params["step_deg"]),
            settings=settings,
            extra_scores=scores,
            n_jobs=ctx.n_jobs,
            scheduler=ctx.scheduler,
        )
        valid = result.candidates[result.candidates.status == "ok"].reset_index(drop=True)
        end = tool.features[search["working_end"]][2]
        for task in search["tasks"]:
            all_candidates.append(
                valid.assign(
                    search=name,
                    task=task,
                    q_k0=valid[f"q_{task}"],
                    k0=k0_by_task[task],
                    distance_m=np.abs(end - valid.pz_m),
                    candidate=valid.index,
                )
            )
        settings_by_tool[name] = (tool, settings, search["grasp_type"])
        tasks_by_search[name] = search["tasks"]
    candidates = pd.concat(all_candidates, ignore_index=True)
    candidates["key"] = candidates.search + "/" + candidates.task
    keys = sorted(candidates.key.unique())
    keep = [
        "search",
        "task",
        "candidate",
        "placement",
        "px_m",
        "py_m",
        "pz_m",
        "distance_m",
        "theta33_deg",
        "theta3_deg",
        "n_contacts",
        "force_closure",
        "epsilon",
        "volume",
        "k0",
        "q_k0",
    ]
    ctx.table(
        "candidates",
        candidates[keep],
        "Every valid candidate: thumb placement, epsilon and Q(G, k0)",
    )
    summary["k0"] = summary.task.map(k0_by_task)
    ctx.table(
        "task_wrenches",
        summary,
        "Disturbance sample per task (contact samples of all recordings) and "
        "k0 = min(max ||w||, 20 N) (Eq. 9), beside the paper's k",
    )

    chosen = chosen_grasps(candidates)
    ctx.table(
        "chosen",
        chosen,
        "Best grasp per search and task by Q(G, k0) and by epsilon, with both measures",
    )
    agreement = rank_agreement(candidates[candidates.force_closure], ["q_k0", "epsilon"], by="key")
    ctx.table(
        "coverage_vs_epsilon",
        agreement,
        "Rank agreement of Q(G, k0) and epsilon over the force-closure candidates",
    )
    cross = (
        cross_task(candidates, "knife", ("cutting", "spreading"))
        if "knife" in params["searches"]
        else pd.DataFrame(columns=["best_for", "candidate", "q_cutting", "q_spreading", "pz_m"])
    )
    ctx.table(
        "cross_task",
        cross,
        "The knife's best cutting and best spreading grasp evaluated on both tasks",
    )

    curves, crossings = {}, []
    for name, (tool, settings, _) in settings_by_tool.items():
        for task in tasks_by_search[name]:
            rows = candidates[(candidates.search == name) & (candidates.task == task)]
            top = rows.sort_values("q_k0", ascending=False).drop_duplicates(
                ["placement", "n_contacts", "q_k0"]
            )
            top = top.head(params["n_curves"])
            replayed = replay_grasps(
                SimObject.from_rigid(tool), top.to_dict("records"), palm_tol=settings.palm_tol
            )
            contacts = [grasp.contacts for grasp in replayed]
            scales = np.linspace(0.0, params["curve_span"] * k0_by_task[task], params["n_scales"])
            scorer = CoverageScore(
                task_sets[task],
                k0_by_task[task],
                params["mu"],
                params["n_edges"],
                tuple(tool.center_mass),
                settings.torque_scale,
            )
            q = np.array(
                [
                    coverage_curve(
                        scorer.hull(c.points, c.normals), task_sets[task].wrenches, scales
                    )[1]
                    if len(c) >= 2
                    else np.zeros(len(scales))
                    for c in contacts
                ]
            )
            top = top.reset_index(drop=True)
            curves[(name, task)] = (scales, q, top, contacts)
            crossings.extend(crossing_rows(name, task, scales, q, top, k0_by_task[task]))
    crossings = pd.DataFrame(crossings)
    ctx.table(
        "crossings",
        crossings,
        "Pairs of grasps whose Q(k) curves cross: a is better at k0, b overtakes it at k_cross (Fig. 5e)",
    )
    for (name, task), (scales, q, top, _) in curves.items():
        frame = pd.DataFrame(q.T, columns=[f"candidate_{c}" for c in top.candidate])
        ctx.table(
            f"curves_{name}_{task}",
            frame.assign(k=scales)[["k", *frame.columns]],
            f"Q(k) of the best {len(top)} candidates by Q(G, k0), {name}, {task}",
        )
        shown = curve_labels(top, q, scales, crossings, name, task)
        ctx.figure(
            f"fig5_curves_{name}_{task}",
            figures.coverage_curves(shown, k0_by_task[task], f"{name}: {task}"),
            f"Q(k) of compared grasps, {name}, {task} (Fig. 5, 7f)",
        )
    by_key = candidates.assign(task=candidates.key)
    ctx.figure(
        "coverage_along_tool",
        figures.coverage_along_region(by_key, keys),
        "Best and mean Q(G, k0) per thumb placement, against its distance from the working end (tip or head)",
    )
    ctx.figure(
        "coverage_vs_epsilon",
        figures.coverage_vs_epsilon(by_key, keys),
        "Q(G, k0) against epsilon for the same candidates",
    )

    findings = findings_table(candidates, cross, crossings, reference)
    ctx.table(
        "findings",
        findings,
        "The papers' findings, the numbers behind them here, and whether each holds",
    )
    ctx.text(discussion(findings, summary, agreement))

    with ctx.rerun() as stream:
        log_markdown(stream, "notes", f"# Task wrench coverage\n\nParameters: `{params}`")
        shown = set()
        for name, (tool, _, _) in settings_by_tool.items():
            for task in tasks_by_search[name]:
                if task not in shown:
                    recording = dataset.read(catalog[catalog.task == task].recording_id.iloc[0])
                    demo = demonstration(recording.samples, recording.meta.extra)
                    step = params["rerun_stride"]
                    log_tool_motion(
                        stream,
                        f"world/{task}/tool",
                        tool.mesh.vertices,
                        tool.mesh.faces,
                        demo.time_s[::step],
                        demo.positions[::step],
                        demo.quaternions[::step],
                        tool.center_mass,
                        demo.disturbances[::step],
                        series=f"series/{task}/force",
                    )
                    shown.add(task)
                _, _, top, contacts = curves[(name, task)]
                if contacts and len(contacts[0]):
                    log_contacts(
                        stream,
                        f"world/{task}/tool/contacts_{name}",
                        contacts[0].points,
                        contacts[0].normals,
                        label=f"{name} best Q = {top.q_k0.iloc[0]:.2f}",
                    )


def chosen_grasps(candidates: pd.DataFrame) -> pd.DataFrame:
    """Per search and task: the candidate with the largest Q(G, k0) and the one with the largest epsilon."""
    rows = []
    for (search, task), group in candidates.groupby(["search", "task"], sort=False):
        for criterion in ("q_k0", "epsilon"):
            best = group.sort_values(
                [criterion, "q_k0" if criterion == "epsilon" else "epsilon"], ascending=False
            ).iloc[0]
            rows.append(
                {
                    "search": search,
                    "task": task,
                    "chosen_by": criterion,
                    "candidate": int(best.candidate),
                    "pz_m": best.pz_m,
                    "distance_m": best.distance_m,
                    "q_k0": best.q_k0,
                    "epsilon": best.epsilon,
                    "k0": best.k0,
                }
            )
    return pd.DataFrame(rows)


def cross_task(candidates: pd.DataFrame, search: str, tasks: tuple[str, str]) -> pd.DataFrame:
    """The best grasp for each task of one tool, with its coverage of every task of the tool."""
    rows = candidates[candidates.search == search]
    wide = rows.pivot_table(index="candidate", columns="task", values="q_k0")
    out = []
    for task in tasks:
        best = wide[task].idxmax()
        out.append(
            {
                "best_for": task,
                "candidate": int(best),
                **{f"q_{t}": float(wide.loc[best, t]) for t in tasks},
                "pz_m": float(rows.loc[rows.candidate == best, "pz_m"].iloc[0]),
            }
        )
    return pd.DataFrame(out)


def crossing_rows(
    search: str, task: str, scales: np.ndarray, q: np.ndarray, top: pd.DataFrame, k_0: float
) -> list[dict]:
    """Every ordered pair of compared grasps (a better at k0) whose curves cross later."""
    rows = []
    for a in range(len(q)):
        for b in range(len(q)):
            k_cross = first_reversal(scales, q[a], q[b], k_0) if a != b else float("nan")
            if np.isfinite(k_cross):
                at = int(np.searchsorted(scales, k_0, side="right")) - 1
                rows.append(
                    {
                        "search": search,
                        "task": task,
                        "candidate_a": int(top.candidate[a]),
                        "candidate_b": int(top.candidate[b]),
                        "q_a_k0": q[a, at],
                        "q_b_k0": q[b, at],
                        "k_cross": k_cross,
                        "gain_b_max": float(np.max(q[b] - q[a])),
                    }
                )
    return rows


def curve_labels(
    top: pd.DataFrame,
    q: np.ndarray,
    scales: np.ndarray,
    crossings: pd.DataFrame,
    search: str,
    task: str,
) -> dict:
    """The curves drawn: the best grasp by Q(G, k0) and, when there is one, the grasp that overtakes it most."""
    index = {int(c): i for i, c in enumerate(top.candidate)}
    shown = {f"candidate {top.candidate[0]} (best at k0)": (scales, q[0])}
    if not crossings.empty:
        pairs = crossings[(crossings.search == search) & (crossings.task == task)]
        if len(pairs):
            pair = pairs.sort_values("gain_b_max", ascending=False).iloc[0]
            a, b = index[int(pair.candidate_a)], index[int(pair.candidate_b)]
            if a != 0:
                shown[f"candidate {pair.candidate_a} (a)"] = (scales, q[a])
            shown[f"candidate {pair.candidate_b} (b, overtakes a at k = {pair.k_cross:.3g})"] = (
                scales,
                q[b],
            )
    last = len(q) - 1
    shown.setdefault(f"candidate {top.candidate[last]} (rank {last + 1})", (scales, q[last]))
    return shown


def _near_far(rows: pd.DataFrame) -> tuple[float, float]:
    """Best Q(G, k0) over the placements nearer and farther than the median distance to the working end."""
    middle = np.median(np.unique(rows.distance_m.round(4)))
    return float(rows.loc[rows.distance_m < middle, "q_k0"].max()), float(
        rows.loc[rows.distance_m > middle, "q_k0"].max()
    )


def findings_table(
    candidates: pd.DataFrame, cross: pd.DataFrame, crossings: pd.DataFrame, reference: pd.DataFrame
) -> pd.DataFrame:
    """One row per finding of paper 000 with the measured numbers and whether it holds."""
    paper = reference.set_index("task")["paper_finding"]
    rows = []
    for search, task in (
        ("pencil", "writing"),
        ("hammer", "striking"),
        ("hammer_precision", "striking"),
    ):
        group = candidates[(candidates.search == search) & (candidates.task == task)]
        if group.empty:
            continue
        near, far = _near_far(group)
        fc = group[group.force_closure]
        rho = (
            rank_agreement(
                fc.assign(closeness=-fc.distance_m), ["q_k0", "closeness"]
            ).spearman_rho.iloc[0]
            if len(fc) >= 3
            else np.nan
        )
        rows.append(
            {
                "finding": f"{search}/{task}: near the working end covers more",
                "paper": paper.get(task, ""),
                "value_a": near,
                "value_b": far,
                "value_c": rho,
                "meaning": "best Q near half / best Q far half / Spearman(Q, closeness) over force-closure grasps",
                "holds": bool(near > far),
            }
        )
    if len(cross) == 2:
        cut, spread = (
            cross.set_index("best_for").loc["cutting"],
            cross.set_index("best_for").loc["spreading"],
        )
        rows.append(
            {
                "finding": "knife: cutting and spreading prefer different grasps",
                "paper": paper.get("cutting", ""),
                "value_a": cut.q_cutting - spread.q_cutting,
                "value_b": spread.q_spreading - cut.q_spreading,
                "value_c": float(cut.candidate != spread.candidate),
                "meaning": "Q_cut(best cut) - Q_cut(best spread) / "
                "Q_spread(best spread) - Q_spread(best cut) / different grasps",
                "holds": bool(
                    cut.candidate != spread.candidate
                    and cut.q_cutting > spread.q_cutting
                    and spread.q_spreading > cut.q_spreading
                ),
            }
        )
    n_pairs = 0 if crossings.empty else len(crossings)
    rows.append(
        {
            "finding": "Q(k) curves of two grasps can cross (Fig. 5e)",
            "paper": "Fig. 5(e)",
            "value_a": float(n_pairs),
            "value_b": float(crossings.k_cross.min()) if n_pairs else np.nan,
            "value_c": float(crossings.gain_b_max.max()) if n_pairs else np.nan,
            "meaning": "crossing pairs among the compared grasps / smallest k_cross / largest lead of b after crossing",
            "holds": bool(n_pairs > 0),
        }
    )
    return pd.DataFrame(rows)


def discussion(findings: pd.DataFrame, summary: pd.DataFrame, agreement: pd.DataFrame) -> str:
    """The study's text, generated from the numbers."""
    lines = []
    for _, row in findings.iterrows():
        verdict = "holds" if row.holds else "does **not** hold"
        lines.append(
            f"- {row.finding}: {verdict} ({row.meaning}: {row.value_a:.3g} / {row.value_b:.3g} / {row.value_c:.3g})."
        )
    k_text = ", ".join(
        f"{r.task} {r.k0:.3g} N (paper {r.paper_k0:.3g})"
        for r in summary.itertuples()
        if np.isfinite(r.paper_k0)
    )
    rho = ", ".join(f"{r.key} {r.spearman_rho:.2f}" for r in agreement.itertuples())
    return (
        "Findings of paper 000 on these demonstrations:\n\n"
        + "\n".join(lines)
        + f"\n\nScales k0 = min(max ||w||, 20 N): {k_text}. "
        f"Spearman correlation of Q(G, k0) with the task-independent epsilon over force-closure candidates: {rho}."
    )
