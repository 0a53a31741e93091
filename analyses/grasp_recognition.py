"""Study: grasp-type recognition from glove trajectories (paper 003, Sec. 3 and 5.1).

Inputs
    ``datasets/glove-default`` (glove recordings, 14 sensors 0..1),
    ``datasets/reference/glove_recognition_table1.csv`` (Table 1 of the paper).
Parameters
    :data:`PARAMETERS` below.
Outputs (``reports/grasp_recognition/``)
    ``table1.csv`` (rates per protocol and method, 95 % cluster bootstrap over subjects, objects or
    subject x object pairs, beside the paper),
    ``baselines.csv`` (the same rates for the paper's methods and, with the ``baselines`` extra, 1-NN
    with dependent DTW and MiniRocket, with the seconds each took to fit and predict all folds),
    ``robot_type_rates.csv``, ``per_type_rates_<protocol>.csv`` (Fig. 12),
    ``confusion_<method>_<protocol>.csv``, figures (Fig. 2, 12, 13, ``confusion_<protocol>``: both
    methods' confusion matrices, and ``method_rates``: every method's rates) and
    ``grasp_recognition.rrd``.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from workbench.data.grasp_types import HUMAN_GRASP_TYPES, to_robot_types
from workbench.io.glove import GLOVE_14_SENSORS
from workbench.recognition import (
    BOOTSTRAP_CLUSTERS,
    METRICS,
    PROTOCOLS,
    DTWNeighborsClassifier,
    FinalPoseLDAClassifier,
    MiniRocketClassifier,
    TrajectoryClassifier,
    TrajectorySet,
    baselines_available,
    bootstrap_clusters,
    confusion_table,
    evaluate_protocol,
    per_class_rates,
    rate_table,
)
from workbench.report import Parameter
from workbench.report.claims import Above, Below, Claim, Measured, outcome_sentence
from workbench.report.replicates import Ablation
from workbench.viz import recognition_figures as figures
from workbench.viz import recognition_rerun
from workbench.viz.rerun import label_colors, log_line_strips, log_markdown, send_blueprint

PARAMETERS = {
    # paper 003, Sec. 5.1: k = 5 neighbours, trajectories reduced to three dimensions
    "n_components": Parameter(3, ge=1),
    "n_neighbors": Parameter(5, ge=1),
    "graph_neighbors": Parameter(10, ge=1),
    "metric": Parameter("hausdorff", choices=METRICS),
    "n_bootstrap": Parameter(2000, ge=1),
    # the time-series baselines (when sktime is installed), at their library's defaults
    # (Dempster et al. 2021: 10 000 kernels); they cost minutes, which repeated runs may skip
    "baselines": Parameter(True),
    "minirocket_kernels": Parameter(10_000, ge=84),
    # known objects are held out one trajectory at a time: MiniRocket is fitted again for each (144 fits,
    # about 4 minutes on the small datasets; 720 and about an hour on the full ones), so by default it
    # runs under the two grouped protocols only
    "minirocket_leave_one_out": Parameter(False),
    "n_examples": Parameter(3, ge=1, le=len(HUMAN_GRASP_TYPES)),
}

METHODS = {"trajectory": "LPP + Hausdorff kNN", "lda": "LDA on final poses"}
# what a reader would compare against, from sktime (the `baselines` extra)
BASELINES = {"dtw": "1-NN, dependent DTW", "minirocket": "MiniRocket + ridge"}

CLAIMS = (
    Claim(
        "trajectories_beat_lda_unknown_objects",
        paper="003",
        statement="For objects not in the training set, grasp trajectories recognise the grasp type better "
        "than final poses with LDA: 85 % against 74 % (Table 1)",
        measured="trajectory rate minus LDA rate, leave-one-object-out (table1.csv)",
        holds_if=Above(0.0),
    ),
    Claim(
        "trajectories_beat_lda_known_objects",
        paper="003",
        statement="For known objects, trajectories recognise better than final poses: 96 % against 94 % "
        "(Table 1)",
        measured="trajectory rate minus LDA rate, known objects (table1.csv)",
        holds_if=Above(0.0),
    ),
    Claim(
        "unknown_users_hardest",
        paper="003",
        statement="A user not in the training set is the hardest case: 61 %, against 96 % and 85 % for known "
        "and unknown objects (Table 1)",
        measured="trajectory rate for unknown users minus the lower of the two object protocols' rates "
        "(table1.csv)",
        holds_if=Below(0.0),
    ),
)

ABLATIONS = (
    Ablation(
        "subject_variation_2",
        "the glove generator's inter-subject variation (style bias and calibration spread) twice the "
        "default derived from glove repeatability: how much of the unknown-user rate is the generator's",
        generators={"glove-default": {"subject_variation": 2.0}},
    ),
    Ablation(
        "subject_variation_4",
        "the glove generator's inter-subject variation four times the derived default",
        generators={"glove-default": {"subject_variation": 4.0}},
    ),
    Ablation(
        "shared_approach",
        "the glove generator's grasp-type-specific approach paths switched off: every type closes as a "
        "power grasp does, so a trajectory carries only its final posture's information and the "
        "trajectory-over-LDA advantage that remains is not the generator's design",
        generators={"glove-default": {"approach_paths": False}},
    ),
)


def claim_values(table1: pd.DataFrame) -> dict[str, Measured]:
    """The value of each of :data:`CLAIMS` from Table 1 (indexed by protocol), beside the paper's."""
    gain = table1.trajectory_rate - table1.lda_rate
    paper_gain = table1.paper_trajectory_rate - table1.paper_lda_rate
    objects = ["known_objects", "unknown_objects"]
    return {
        "trajectories_beat_lda_unknown_objects": Measured(
            gain["unknown_objects"], paper=paper_gain["unknown_objects"]
        ),
        "trajectories_beat_lda_known_objects": Measured(
            gain["known_objects"], paper=paper_gain["known_objects"]
        ),
        "unknown_users_hardest": Measured(
            table1.trajectory_rate["unknown_users"] - table1.trajectory_rate[objects].min(),
            paper=table1.paper_trajectory_rate["unknown_users"]
            - table1.paper_trajectory_rate[objects].min(),
        ),
    }


def summary(table1: pd.DataFrame, claims: pd.DataFrame) -> str:
    """The study's findings in brief: Table 1's headline rates and how many claims hold."""
    rates = table1.trajectory_rate
    objects = rates[["known_objects", "unknown_objects"]].min()
    users = (
        "the hardest case"
        if rates["unknown_users"] < objects
        else "no harder than an unknown object"
    )
    row = table1.loc["unknown_objects"]
    return (
        f"Glove trajectories recognise the grasp type of an object not in the training set in "
        f"{row.trajectory_rate:.0%} of the grasps, against {row.lda_rate:.0%} for LDA on final "
        f"poses (paper: {row.paper_trajectory_rate:.0%} and {row.paper_lda_rate:.0%}); a user not "
        f"in the training set is {users} at {rates['unknown_users']:.0%}. "
        + outcome_sentence(claims)
    )


def estimators(params: dict, seed: int) -> dict:
    """The two methods compared in Table 1."""
    return {
        "trajectory": TrajectoryClassifier(
            params["n_components"],
            n_neighbors=params["n_neighbors"],
            graph_neighbors=params["graph_neighbors"],
            metric=params["metric"],
            random_state=seed,
        ),
        "lda": FinalPoseLDAClassifier(params["n_components"], n_neighbors=params["n_neighbors"]),
    }


def baseline_estimators(params: dict, seed: int, n_jobs: int | None = None) -> dict:
    """The time-series baselines, when asked for and sktime is installed (else none)."""
    if not (params["baselines"] and baselines_available()):
        return {}
    return {
        "dtw": DTWNeighborsClassifier(),
        # MiniRocket fits one fold at a time; its convolutions use the cores instead
        "minirocket": MiniRocketClassifier(
            params["minirocket_kernels"], random_state=seed, n_jobs=n_jobs or 1
        ),
    }


def baselines_text(rates: pd.DataFrame, params: dict) -> str:
    """The paragraph on the time-series baselines, from ``baselines.csv`` (or why they are missing)."""
    if not params["baselines"]:
        return "The time-series baselines (1-NN with dependent DTW, MiniRocket) were not run (baselines=false)."
    if not set(BASELINES) & set(rates.method):
        return (
            "The time-series baselines (1-NN with dependent DTW, MiniRocket) were skipped: they need "
            "sktime, installed with `pip install 'grasp-workbench[baselines]'`."
        )
    rows = rates.set_index(["protocol", "method"])

    def rate(protocol: str, method: str) -> str:
        row = rows.loc[(protocol, method)]
        return f"{row.rate:.0%} ({row.ci_low:.0%} to {row.ci_high:.0%})"

    seconds = rates.groupby("method").fit_predict_s.sum()
    return (
        "Under the same folds, what a reader would pick instead: with an unknown object 1-NN with "
        f"dependent DTW recognises {rate('unknown_objects', 'dtw')} and MiniRocket "
        f"{rate('unknown_objects', 'minirocket')}, against {rate('unknown_objects', 'trajectory')} for "
        f"LPP + Hausdorff kNN; with an unknown user {rate('unknown_users', 'dtw')}, "
        f"{rate('unknown_users', 'minirocket')} and {rate('unknown_users', 'trajectory')}. Fitting and "
        f"predicting every fold of the protocols took {seconds['dtw']:.0f} s, "
        f"{seconds['minirocket']:.0f} s and {seconds['trajectory']:.0f} s (baselines.csv)."
        + (
            ""
            if params["minirocket_leave_one_out"]
            else " MiniRocket was not run for known objects, where every trajectory is held out in "
            "turn and it would be fitted again for each (minirocket_leave_one_out=true runs it)."
        )
    )


def _trajectory(recording) -> tuple[np.ndarray, np.ndarray]:
    """A recording's trajectory (T x 14) and its times."""
    return recording.values(list(GLOVE_14_SENSORS)), recording.time_s


def examples(X: list[np.ndarray], catalog: pd.DataFrame, params: dict, seed: int) -> list[dict]:
    """Fig. 13: held-out trajectories of different types and their nearest neighbours in both spaces."""
    rng = np.random.default_rng(seed)
    types = rng.choice(sorted(set(catalog.grasp_type)), size=params["n_examples"], replace=False)
    panels = []
    for grasp_type in types:
        test = int(rng.choice(np.flatnonzero(catalog.grasp_type == grasp_type)))
        train = np.flatnonzero(catalog.object != catalog.object[test])  # an unknown object
        models = estimators(params, seed)
        for model in models.values():
            model.fit([X[i] for i in train], catalog.grasp_type[train])
        _, lpp_idx = models["trajectory"].kneighbors([X[test]])
        _, lda_idx = models["lda"].kneighbors([X[test]])
        panels.append(
            {
                "title": f"{catalog.recording_id[test]} ({grasp_type})",
                "test_index": test,
                "lpp_test": models["trajectory"].embed([X[test]])[0],
                "lpp_neighbours": [models["trajectory"].embedding_[i] for i in lpp_idx[0]],
                "lpp_labels": list(catalog.grasp_type[train[lpp_idx[0]]]),
                "lpp_neighbour_index": train[lpp_idx[0]],
                "lda_test": models["lda"].embed([X[test]])[0],
                "lda_neighbours": models["lda"].embedding_[lda_idx[0]],
                "lda_labels": list(catalog.grasp_type[train[lda_idx[0]]]),
            }
        )
    return panels


def run(ctx) -> None:
    ctx.title("Grasp-type recognition from glove trajectories (paper 003)")
    params = ctx.parameters(PARAMETERS)
    dataset = ctx.dataset("glove-default")
    catalog = dataset.catalog.reset_index(drop=True)
    X, times = map(
        list, zip(*ctx.map_recordings(_trajectory, dataset, catalog, desc="trajectories"))
    )
    y = catalog.grasp_type.to_numpy()
    groups = {
        "known_objects": None,
        "unknown_objects": catalog.object.to_numpy(),
        "unknown_users": catalog.subject.to_numpy(),
    }

    # a replicate or ablation keeps only the claims, which the baselines do not feed
    if ctx.replicate is not None:
        params = {**params, "baselines": False}
    # the run's workers (default: the CPUs) share the folds; joblib would read None as one thread
    n_jobs = ctx.workers
    compared = estimators(params, ctx.seed) | baseline_estimators(params, ctx.seed, n_jobs)
    results: dict[str, list] = {method: [] for method in compared}
    seconds: dict[str, list] = {method: [] for method in compared}
    # validated and pooled once: every protocol and method indexes the same set (and its resamplings)
    data = TrajectorySet(X)
    for protocol in PROTOCOLS:
        for method, estimator in compared.items():
            if method == "minirocket" and protocol == "known_objects":
                if not params["minirocket_leave_one_out"]:
                    continue
            start = time.perf_counter()
            results[method].append(
                evaluate_protocol(estimator, data, y, groups[protocol], protocol, n_jobs=n_jobs)
            )
            seconds[method].append(time.perf_counter() - start)

    # trajectories of one subject or one object are recognised alike: the intervals resample those
    clusters = {
        protocol: bootstrap_clusters(protocol, catalog.subject, catalog.object)
        for protocol in PROTOCOLS
    }
    table = rate_table(results, clusters=clusters, n_resamples=params["n_bootstrap"], seed=ctx.seed)
    # rate_table lists the results method by method, each in the order of PROTOCOLS
    table["fit_predict_s"] = np.concatenate([seconds[method] for method in results])
    order = {protocol: rank for rank, protocol in enumerate(PROTOCOLS)}
    every_method = table.assign(description=table.method.map(METHODS | BASELINES)).sort_values(
        "protocol", key=lambda protocol: protocol.map(order), kind="stable"
    )
    ctx.table(
        "baselines",
        every_method,
        "Recognition rate of every method per protocol (95 % cluster bootstrap as in Table 1) and the "
        "seconds it took to fit and predict all folds; dtw and minirocket (sktime) only with the "
        "baselines extra installed",
        kind="detail",
    )
    ctx.figure(
        "method_rates",
        figures.method_rates(every_method),
        "Recognition rate of every method per protocol, 95 % cluster bootstrap interval, and the "
        "seconds each took",
        look_for="Whether the intervals of the paper's two methods (and of the time-series baselines, "
        "where run) overlap under each protocol, and what each method's rate costs in seconds.",
    )
    table = table[table.method.isin(METHODS)]
    wide = table.pivot(index="protocol", columns="method", values=["rate", "ci_low", "ci_high"])
    wide.columns = [f"{method}_{stat}" for stat, method in wide.columns]
    resampled = pd.DataFrame(
        {
            "clusters": pd.Series(BOOTSTRAP_CLUSTERS),
            "n_clusters": table.groupby("protocol").n_clusters.first(),
        }
    )
    table1 = (
        wide.reindex(list(PROTOCOLS))
        .join(resampled)
        .join(ctx.reference("glove_recognition_table1.csv").set_index("protocol"))
    )
    ctx.table(
        "table1",
        table1,
        "Recognition rate per protocol, 95 % cluster bootstrap interval (resampling subjects for "
        "unknown users, objects for unknown objects, subject x object pairs for known objects), "
        "beside Table 1 of paper 003",
        index=True,
    )

    robot = {m: [r.relabel(to_robot_types) for r in results[m]] for m in METHODS}
    ctx.table(
        "robot_type_rates",
        rate_table(robot, clusters=clusters, n_resamples=params["n_bootstrap"], seed=ctx.seed),
        "Recognition rate of the Barrett grasp type (Table 2 mapping of the recognised human type), "
        "95 % cluster bootstrap as in Table 1",
        kind="detail",
    )

    labels = [t for t in HUMAN_GRASP_TYPES if t in set(y)]
    for index, protocol in enumerate(PROTOCOLS):
        rates = pd.DataFrame(
            {
                m: per_class_rates(results[m][index].y_true, results[m][index].y_pred, labels)[
                    "rate"
                ]
                for m in METHODS
            }
        )
        ctx.table(
            f"per_type_rates_{protocol}",
            rates,
            f"Recognition rate per grasp type, {protocol}",
            index=True,
            kind="detail",
        )
        if protocol == "unknown_objects":
            ctx.figure(
                "fig12_per_type_rates",
                figures.per_type_rates(rates),
                "Per-type recognition rates for unknown objects",
                paper_ref="Fig. 12 of paper 003",
                look_for="Which grasp types the trajectories recognise better than the final poses "
                "do, and which types both methods miss.",
            )
        confusions = {
            METHODS[method]: confusion_table(
                results[method][index].y_true, results[method][index].y_pred, labels
            )
            for method in METHODS
        }
        for method, confusion in zip(METHODS, confusions.values()):
            ctx.table(
                f"confusion_{method}_{protocol}",
                confusion,
                f"Confusion matrix, {METHODS[method]}, {protocol}",
                index=True,
                kind="data",
            )
        ctx.figure(
            f"confusion_{protocol}",
            figures.confusion_matrices(
                confusions, f"Confusion matrices, {protocol.replace('_', ' ')}"
            ),
            f"Share of the trajectories of each true grasp type recognised as each type, "
            f"{protocol.replace('_', ' ')} (counts in confusion_<method>_{protocol}.csv)",
            look_for="Off-diagonal cells: which grasp types each method takes for which.",
        )

    full = estimators(params, ctx.seed)["trajectory"].fit(X, y)
    embedded = full.embedding_
    ctx.figure(
        "fig2_lpp_embedding",
        figures.embedding_3d(embedded, y, "LPP embedding of all trajectories"),
        "Every trajectory in the 3-D LPP space, coloured by grasp type",
        paper_ref="Fig. 2 of paper 003",
        look_for="Trajectories of one grasp type running together, apart from those of other types.",
    )
    panels = examples(X, catalog, params, ctx.seed)
    ctx.figure(
        "fig13_neighbours",
        figures.neighbour_panels(panels),
        f"The {params['n_neighbors']} nearest neighbours of held-out trajectories (object not in "
        "training), in the LPP space (left) and among LDA final poses (right)",
        paper_ref="Fig. 13 of paper 003",
        look_for="Whether the neighbours share the held-out trajectory's grasp type (its colour) in "
        "each space.",
    )

    ctx.claims(CLAIMS, claim_values(table1))
    ctx.text(summary(table1, ctx.claims_frame))
    rate, users = table1.loc["unknown_objects"], table1.loc["unknown_users"]
    ctx.text(
        f"With an unknown object the trajectory method recognises **{rate.trajectory_rate:.0%}** of the grasps "
        f"({rate.trajectory_ci_low:.0%} to {rate.trajectory_ci_high:.0%}, 95 % cluster bootstrap over "
        f"{rate.n_clusters} objects) against **{rate.lda_rate:.0%}** for LDA on final poses "
        f"({rate.lda_ci_low:.0%} to {rate.lda_ci_high:.0%}; paper: {rate.paper_trajectory_rate:.0%} and "
        f"{rate.paper_lda_rate:.0%}). "
        f"Known objects: {table1.loc['known_objects', 'trajectory_rate']:.0%} against "
        f"{table1.loc['known_objects', 'lda_rate']:.0%}; unknown users: "
        f"{users.trajectory_rate:.0%} ({users.trajectory_ci_low:.0%} to {users.trajectory_ci_high:.0%}, "
        f"95 % cluster bootstrap over {users.n_clusters} subjects; "
        f"paper: {users.paper_trajectory_rate:.0%}). With so few subjects the resampled rates take few "
        f"values and stay within the range of the subjects' own rates, so that interval understates "
        f"the uncertainty of a rate on a new subject."
    )
    ctx.text(baselines_text(every_method, params))

    colors = label_colors(y)
    with ctx.rerun() as stream:
        log_markdown(stream, "notes", f"# Grasp recognition\n\nParameters: `{params}`")
        send_blueprint(stream, recognition_rerun.blueprint())
        log_line_strips(
            stream,
            "lpp/trajectories",
            embedded,
            labels=list(catalog.recording_id),
            colors=np.array([colors[t] for t in y]),
            radii=0.002,
            static=True,
        )
        for step, panel in enumerate(panels):
            stream.set_time("example", sequence=step)
            log_line_strips(
                stream,
                "lpp/test",
                [panel["lpp_test"]],
                labels=[panel["title"]],
                colors=np.array([[0, 0, 0]], dtype=np.uint8),
                radii=0.01,
            )
            log_line_strips(
                stream,
                "lpp/neighbours",
                panel["lpp_neighbours"],
                labels=panel["lpp_labels"],
                colors=np.array([colors[t] for t in panel["lpp_labels"]]),
                radii=0.006,
            )
        for rid, grasp_type, trajectory, time_s, lpp in zip(
            catalog.recording_id, y, X, times, embedded
        ):
            with stream.demonstration(rid) as shown:
                recognition_rerun.log_glove_recording(
                    shown,
                    time_s,
                    trajectory,
                    GLOVE_14_SENSORS,
                    lpp,
                    label=f"{rid} ({grasp_type})",
                    color=colors[grasp_type],
                )
