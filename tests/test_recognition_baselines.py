"""The sktime baselines (1-NN dependent DTW, MiniRocket) and the public benchmark check of the trajectory method."""

import importlib.util
import threading
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from joblib import Parallel, delayed
from sklearn.base import clone
from sklearn.model_selection import LeaveOneGroupOut

from workbench.recognition import (
    DTWNeighborsClassifier,
    MiniRocketClassifier,
    TrajectoryClassifier,
    TrajectorySet,
    baselines,
    baselines_available,
    evaluate_protocol,
    resample_trajectories,
)
from workbench.recognition.dtw import dtw_neighbors

needs_sktime = pytest.mark.skipif(not baselines_available(), reason="the baselines extra (sktime)")


def test_resampling_keeps_the_ends_and_a_straight_path():
    line = np.linspace(0.0, 1.0, 7)[:, None] * np.array([[2.0, -1.0, 0.5]])
    resampled = resample_trajectories([line, line[:3], line[:1]], 11)
    assert resampled.shape == (3, 3, 11)  # sensors before time
    np.testing.assert_allclose(resampled[0].T, np.linspace(0.0, 1.0, 11)[:, None] * line[-1])
    np.testing.assert_allclose(resampled[1][:, [0, -1]].T, line[[0, 2]])
    np.testing.assert_array_equal(resampled[2], np.repeat(line[:1].T, 11, axis=1))
    with pytest.raises(ValueError, match="n_samples"):
        resample_trajectories([line], 1)


def test_without_sktime_minirocket_names_the_extra_and_dtw_needs_none(monkeypatch):
    monkeypatch.setattr(baselines, "baselines_available", lambda: False)
    with pytest.raises(ImportError, match=r"grasp-workbench\[baselines\]"):
        MiniRocketClassifier().fit([np.zeros((3, 2))] * 2, [0, 1])
    X, y, _ = paths(5)
    assert (DTWNeighborsClassifier().fit(X, y).predict(X) == y).all()


@pytest.mark.parametrize(
    ("estimator", "error", "name"),
    [
        (DTWNeighborsClassifier(n_neighbors=0), ValueError, "n_neighbors"),
        (DTWNeighborsClassifier(window=1.5), ValueError, "window"),
        (MiniRocketClassifier(n_kernels=10), ValueError, "n_kernels"),
        (MiniRocketClassifier(random_state=0.5), TypeError, "random_state"),
        (MiniRocketClassifier(n_jobs=None), TypeError, "n_jobs"),
    ],
)
def test_fit_names_the_bad_hyperparameter(estimator, error, name):
    with pytest.raises(error, match=name):
        estimator.fit([np.zeros((12, 2))] * 2, [0, 1])


def study():
    path = Path(__file__).resolve().parents[1] / "analyses" / "grasp_recognition.py"
    spec = importlib.util.spec_from_file_location("grasp_recognition_study", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_study_says_why_the_baselines_are_missing(monkeypatch):
    module = study()
    monkeypatch.setattr(module, "baselines_available", lambda: False)
    params = {"baselines": True, "minirocket_kernels": 840}
    assert module.baseline_estimators(params, 0) == {}
    paper_only = pd.DataFrame({"protocol": ["unknown_objects"], "method": ["trajectory"]})
    assert "skipped: they need sktime" in module.baselines_text(paper_only, params)
    assert "not run (baselines=false)" in module.baselines_text(
        paper_only, params | {"baselines": False}
    )


def test_the_study_text_reads_the_baseline_rates():
    rates = pd.DataFrame(
        [
            (protocol, method, 0.5 + 0.1 * rank, 0.4, 0.9, 2.0 * rank)
            for protocol in ("known_objects", "unknown_objects", "unknown_users")
            for rank, method in enumerate(("trajectory", "lda", "dtw", "minirocket"))
        ],
        columns=["protocol", "method", "rate", "ci_low", "ci_high", "fit_predict_s"],
    )
    text = study().baselines_text(rates, {"baselines": True, "minirocket_leave_one_out": True})
    assert "dependent DTW recognises 70% (40% to 90%) and MiniRocket 80% (40% to 90%)" in text
    assert "took 12 s, 18 s and 0 s" in text and "not run for known objects" not in text
    grouped = rates[~((rates.protocol == "known_objects") & (rates.method == "minirocket"))]
    text = study().baselines_text(grouped, {"baselines": True, "minirocket_leave_one_out": False})
    assert "took 12 s, 12 s and 0 s" in text and "not run for known objects" in text


def paths(seed: int, n_per_class: int = 6):
    """Two classes of 3-sensor paths of varying lengths: a rise, or a rise and fall, with noise."""
    rng = np.random.default_rng(seed)
    X, y, groups = [], [], []
    for label, shape in enumerate((lambda s: s, lambda s: np.sin(np.pi * s))):
        for i in range(n_per_class):
            s = np.linspace(0.0, 1.0, int(rng.integers(20, 40)))[:, None]
            X.append(shape(s) * np.array([1.0, 0.5, -0.8]) + rng.normal(0, 0.05, (len(s), 3)))
            y.append(label)
            groups.append(i % 3)
    return X, np.array(y), np.array(groups)


@needs_sktime
@pytest.mark.parametrize("estimator", [DTWNeighborsClassifier(), MiniRocketClassifier(840)])
def test_baselines_run_under_the_protocols(estimator):
    X, y, groups = paths(0)
    result = evaluate_protocol(estimator, X, y, groups, "unknown_objects")
    assert result.correct.all()
    fitted = clone(estimator).fit(X, y)
    assert fitted.n_samples_ == max(max(len(x) for x in X), 9) and fitted.n_features_in_ == 3
    with pytest.raises(ValueError, match="3 features"):
        fitted.predict([np.zeros((10, 2))])


@needs_sktime
def test_minirocket_fits_in_threads_are_those_of_one_thread():
    """sktime draws MiniRocket's kernels from numpy's global generator: threads must not interleave."""
    X, _, _ = paths(3, n_per_class=20)
    y = np.random.default_rng(0).integers(4, size=len(X))  # random labels: any other kernel shows
    test, _, _ = paths(4, n_per_class=20)

    def fit_predict(_):
        return MiniRocketClassifier(840).fit(X, y).predict(test)

    alone = fit_predict(0)
    together = Parallel(n_jobs=4, prefer="threads")(delayed(fit_predict)(i) for i in range(8))
    for predicted in together:
        np.testing.assert_array_equal(predicted, alone)


@needs_sktime
def test_minirocket_is_sktime_s_rocket_classifier_on_the_resampled_series():
    """The steps called one by one give the pipeline's ridge and predictions, bit for bit."""
    from sktime.classification.kernel_based import RocketClassifier

    X, _, _ = paths(5, n_per_class=20)
    y = np.random.default_rng(1).integers(3, size=len(X))  # random labels: the ridge decides
    test, _, _ = paths(6, n_per_class=20)
    ours = MiniRocketClassifier(840, random_state=3).fit(X, y)
    theirs = RocketClassifier(
        num_kernels=840, rocket_transform="minirocket", use_multivariate="yes", random_state=3
    ).fit(resample_trajectories(X, ours.n_samples_), y)
    ridge = theirs.estimator_.classifier_
    np.testing.assert_array_equal(ours.ridge_.coef_, ridge.coef_)
    assert ours.ridge_.alpha_ == ridge.alpha_
    predicted = ours.predict(test)
    np.testing.assert_array_equal(
        predicted, theirs.predict(resample_trajectories(test, ours.n_samples_))
    )
    assert len(set(predicted)) > 1


@needs_sktime
@pytest.mark.parametrize(("n_neighbors", "window"), [(1, None), (3, None), (1, 0.1), (3, 0.25)])
def test_dtw_baseline_is_sktime_s_dependent_dtw_on_the_resampled_series(n_neighbors, window):
    from sktime.classification.distance_based import KNeighborsTimeSeriesClassifier

    X, y, _ = paths(1)
    test, _, _ = paths(2)
    ours = DTWNeighborsClassifier(n_neighbors, window=window).fit(X, y)
    theirs = KNeighborsTimeSeriesClassifier(
        n_neighbors, distance="dtw", distance_params=None if window is None else {"window": window}
    ).fit(resample_trajectories(X, ours.n_samples_), y)
    resampled = resample_trajectories(test, ours.n_samples_)
    np.testing.assert_array_equal(ours.predict(test), theirs.predict(resampled))
    _, indices = theirs.kneighbors(resampled)
    np.testing.assert_array_equal(
        dtw_neighbors(
            resampled.transpose(0, 2, 1), ours.references_, n_neighbors, radius=ours._radius
        )[1],
        indices,
    )


def public_set(name: str) -> tuple[list, np.ndarray, list, np.ndarray]:
    """Train and test split of a UEA multivariate set shipped with sktime, as (T, D) trajectories."""
    from sktime import datasets

    loader = getattr(datasets, f"load_{name}")
    out = []
    for split in ("train", "test"):
        X, y = loader(split=split, return_type="df-list")
        out += [[frame.to_numpy(dtype=float) for frame in X], np.asarray(y)]
    return tuple(out)


# accuracy on the test split: paper defaults, 1-NN Hausdorff on standardised sensors without LPP,
# 1-NN dependent DTW, MiniRocket (BasicMotions: 40 test series; JapaneseVowels: 370)
PUBLIC_SETS = {
    "basic_motions": {"default": 0.9, "competitive": 0.975, "dtw": 0.975, "minirocket": 1.0},
    "japanese_vowels": {
        "default": 0.7297,
        "competitive": 0.9622,
        "dtw": 0.9595,
        "minirocket": 0.9865,
    },
}


@needs_sktime
@pytest.mark.parametrize("name", sorted(PUBLIC_SETS))
def test_trajectory_classifier_beside_dtw_on_a_public_multivariate_set(name):
    X, y, X_test, y_test = public_set(name)
    models = {
        "default": TrajectoryClassifier(),
        "competitive": TrajectoryClassifier(n_components=None, n_neighbors=1),
        "dtw": DTWNeighborsClassifier(),
        "minirocket": MiniRocketClassifier(),
    }
    accuracy = {key: np.mean(m.fit(X, y).predict(X_test) == y_test) for key, m in models.items()}
    one_series = 1 / len(y_test)
    for key, expected in PUBLIC_SETS[name].items():
        assert accuracy[key] == pytest.approx(expected, abs=one_series + 1e-4), key
    # without LPP the Hausdorff vote is as good as 1-NN-DTW; the paper's three LPP dimensions are not
    assert accuracy["competitive"] >= accuracy["dtw"] - one_series
    assert accuracy["default"] <= accuracy["competitive"] - 0.05


def test_the_rates_figure_names_a_method_missing_under_a_protocol():
    from workbench.viz.recognition_figures import method_rates

    rates = pd.DataFrame(
        [
            ("unknown_objects", "minirocket", "MiniRocket + ridge", 0.8, 0.7, 0.9, 3.0),
            ("known_objects", "dtw", "1-NN, dependent DTW", 0.9, 0.8, 1.0, 1.0),
            ("unknown_objects", "dtw", "1-NN, dependent DTW", 0.8, 0.7, 0.9, 1.0),
        ],
        columns=["protocol", "method", "description", "rate", "ci_low", "ci_high", "fit_predict_s"],
    )
    legend = method_rates(rates).axes[0].get_legend()
    assert [t.get_text() for t in legend.get_texts()] == [
        "MiniRocket + ridge (3 s)",
        "1-NN, dependent DTW (2 s)",
    ]


@needs_sktime
@pytest.mark.parametrize(
    "estimator",
    [DTWNeighborsClassifier(3), DTWNeighborsClassifier(1, window=0.2), MiniRocketClassifier(840)],
)
def test_folds_of_a_trajectory_set_resample_once_and_predict_as_lists(estimator, monkeypatch):
    X, y, groups = paths(7)
    data, pooled = TrajectorySet(X), []
    resample = baselines.resample_trajectories

    def counted(items, n_samples):
        if len(items) == len(X):
            pooled.append(n_samples)
        return resample(items, n_samples)

    monkeypatch.setattr(baselines, "resample_trajectories", counted)
    folds = list(LeaveOneGroupOut().split(X, y, groups))
    for train, test in folds:
        on_set = clone(estimator).fit(data[train], y[train])
        on_lists = clone(estimator).fit([X[i] for i in train], y[train])
        np.testing.assert_array_equal(
            on_set.predict(data[test]), on_lists.predict([X[i] for i in test])
        )
        if isinstance(estimator, DTWNeighborsClassifier):  # the envelopes taken from the pool's
            for ours, theirs in zip(on_set._envelopes, on_lists._envelopes):
                np.testing.assert_array_equal(ours, theirs)
    # the set resampled its whole pool once per training length, for fits and predictions alike
    lengths = {max(9, *(len(X[i]) for i in train)) for train, _ in folds}
    assert sorted(pooled) == sorted(lengths)


@needs_sktime
def test_folds_in_threads_share_a_trajectory_set_and_predict_as_one_thread():
    """Folds fitted in threads look up and compute the set's arrays at once without waiting forever."""
    X, y, _ = paths(8, n_per_class=60)
    data, found = TrajectorySet(X), []
    worker = threading.Thread(
        target=lambda: found.append(
            evaluate_protocol(DTWNeighborsClassifier(), data, y, None, "known_objects", n_jobs=4)
        ),
        daemon=True,
    )
    worker.start()
    worker.join(120)
    assert not worker.is_alive(), "the folds' threads wait on each other"
    alone = evaluate_protocol(DTWNeighborsClassifier(), X, y, None, "known_objects", n_jobs=1)
    np.testing.assert_array_equal(found[0].y_pred, alone.y_pred)
