"""Time-series classifiers a reader would compare against (the ``baselines`` extra).

:class:`DTWNeighborsClassifier` is the nearest-neighbour vote under dependent dynamic time warping
(DTW_D: one warping path for all sensors, the cost of a pair of samples being their squared
Euclidean distance over the sensors), the reference method of the UEA multivariate archive; its
neighbours are found exactly, with lower-bound pruning (:mod:`workbench.recognition.dtw`), and are
those of sktime's ``KNeighborsTimeSeriesClassifier`` with the ``dtw`` distance.
:class:`MiniRocketClassifier` is MiniRocket: random dilated convolution kernels over all sensors,
the share of positive values of each convolution as features, and a ridge classifier with a
cross-validated penalty, the steps of sktime's ``RocketClassifier``. Both take, as the interface of
:mod:`workbench.recognition`, ``X`` as a list of ``(T_i, D)`` trajectories (or a
:class:`~workbench.recognition.TrajectorySet`), so :func:`~workbench.recognition.evaluate_protocol`
runs them under the same protocols and folds as the paper's methods.

DTW and MiniRocket compare series of one length, so every trajectory is resampled linearly in
normalised time to the length of the longest training trajectory (fitted in ``fit``). sktime is
optional: :func:`baselines_available` says whether it is installed, and MiniRocket's ``fit``
without it raises an ``ImportError`` naming the extra.
"""

from __future__ import annotations

import importlib.util
import threading
from collections.abc import Callable, Hashable

import numpy as np
from scipy.interpolate import make_interp_spline
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.linear_model import RidgeClassifierCV
from sklearn.preprocessing import StandardScaler
from sklearn.utils.validation import check_is_fitted

from .dtw import band_radius, dtw_envelopes, dtw_neighbors
from .hyperparameters import Integer, Real, check_hyperparameters
from .knn import neighbor_vote
from .trajectories import TrajectorySet, check_labels, check_trajectories

__all__ = [
    "DTWNeighborsClassifier",
    "MiniRocketClassifier",
    "baselines_available",
    "resample_trajectories",
]

_EXTRA = "the baselines need sktime: pip install 'grasp-workbench[baselines]'"
# held while a library method that draws from numpy's global generator, or sets numba's thread
# count, runs: folds fitted in threads would otherwise interleave their draws
_GLOBAL_STATE = threading.Lock()


def baselines_available() -> bool:
    """Whether sktime, which the baseline classifiers wrap, is installed."""
    return importlib.util.find_spec("sktime") is not None


def resample_trajectories(trajectories, n_samples: int) -> np.ndarray:
    """Trajectories resampled to one length, by linear interpolation in normalised time.

    Sample ``j`` of trajectory ``i`` is taken at the share ``j / (n_samples - 1)`` of its duration, so
    the first and last samples are kept and the samples are assumed equally spaced in time.

    Parameters
    ----------
    trajectories : sequence of array-like of shape (T_i, D)
        See :func:`~workbench.recognition.check_trajectories`.
    n_samples : int
        Samples of every resampled trajectory (at least 2).

    Returns
    -------
    ndarray of shape (n, D, n_samples)
        Sensors before time, the layout of sktime's ``numpy3D`` panels. A one-sample trajectory
        is repeated.
    """
    if isinstance(n_samples, bool) or not isinstance(n_samples, (int, np.integer)) or n_samples < 2:
        raise ValueError(f"n_samples must be an integer of at least 2; got {n_samples!r}")
    grid = np.linspace(0.0, 1.0, n_samples)
    out = []
    for trajectory in check_trajectories(trajectories):
        if len(trajectory) == 1:
            out.append(np.repeat(trajectory, n_samples, axis=0))
            continue
        spline = make_interp_spline(np.linspace(0.0, 1.0, len(trajectory)), trajectory, k=1)
        out.append(spline(grid))
    return np.stack(out).transpose(0, 2, 1)


class _Series:
    """Trajectories resampled to one length, and arrays derived from each resampled series; those of
    a :class:`~workbench.recognition.TrajectorySet` are computed once for its whole pool, for all its
    subsets (the folds of a protocol).

    Parameters
    ----------
    X : sequence of array-like of shape (T_i, D), or TrajectorySet
    trajectories : list of ndarray of shape (T_i, D)
        ``X`` validated (:func:`~workbench.recognition.check_trajectories`).
    n_samples : int

    Attributes
    ----------
    resampled : ndarray of shape (n, D, n_samples)
        :func:`resample_trajectories` of the trajectories.
    """

    def __init__(self, X, trajectories: list[np.ndarray], n_samples: int):
        self._X, self._n_samples = X, n_samples
        # every classifier reads the series: resampled (or looked up in the set) at once, so that
        # no lock but the set's is ever held around a resampling
        if isinstance(X, TrajectorySet):
            self.resampled = X.per_trajectory(
                ("resampled", n_samples), lambda every: resample_trajectories(every, n_samples)
            )
        else:
            self.resampled = resample_trajectories(trajectories, n_samples)

    def derived(self, key: Hashable, compute: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        """``compute`` of :attr:`resampled`: an array with one item per series, each a function of
        its series alone, kept under ``key``."""
        if isinstance(self._X, TrajectorySet):
            n_samples = self._n_samples
            return self._X.per_trajectory(
                (key, n_samples), lambda every: compute(_Series(every, [], n_samples).resampled)
            )
        return compute(self.resampled)


class _EqualLengthClassifier(ClassifierMixin, BaseEstimator):
    """Shared part of the baselines: resampling to the longest training trajectory."""

    _hyperparameters: dict = {}
    # shortest series the method takes
    _min_samples = 2

    def _fit_resampled(self, series: _Series, y: np.ndarray) -> None:
        """Fit on the training series, ``series.resampled`` of shape (n, D, n_samples_) (sktime's
        ``numpy3D``)."""
        raise NotImplementedError

    def _predict_resampled(self, series: _Series) -> np.ndarray:
        """Classes of the series, ``series.resampled`` of shape (n, D, n_samples_)."""
        raise NotImplementedError

    def fit(self, X, y):
        """Resample ``X`` to the length of its longest trajectory and fit on it.

        Parameters
        ----------
        X : sequence of array-like of shape (T_i, D), or TrajectorySet
        y : array-like of shape (len(X),)

        Returns
        -------
        self

        Raises
        ------
        ImportError
            MiniRocket without sktime (the ``baselines`` extra).
        """
        check_hyperparameters(self, self._hyperparameters)
        trajectories = check_trajectories(X)
        y = check_labels(y, len(trajectories))
        self.classes_ = np.unique(y)
        self.n_features_in_ = trajectories[0].shape[1]
        self.n_samples_ = max(self._min_samples, max(len(t) for t in trajectories))
        self._fit_resampled(_Series(X, trajectories, self.n_samples_), y)
        return self

    def predict(self, X) -> np.ndarray:
        """The class of each trajectory of ``X``, resampled to the training length.

        Parameters
        ----------
        X : sequence of array-like of shape (T_i, D), each with the training's ``D``

        Returns
        -------
        ndarray of shape (len(X),)
            One class of ``classes_`` per trajectory.
        """
        check_is_fitted(self)
        trajectories = check_trajectories(
            X, n_features=self.n_features_in_, estimator=type(self).__name__
        )
        return self._predict_resampled(_Series(X, trajectories, self.n_samples_))


class DTWNeighborsClassifier(_EqualLengthClassifier):
    """k-nearest-neighbour vote under dependent dynamic time warping.

    The neighbours are found exactly, with lower-bound pruning and early abandoning
    (:func:`~workbench.recognition.dtw.dtw_neighbors`); they and their distances are those of
    sktime's ``KNeighborsTimeSeriesClassifier(distance="dtw")`` on the resampled series, except
    that exactly equal distances (copies of one trajectory) are ranked by training index. The vote
    is :func:`~workbench.recognition.neighbor_vote` (for ``n_neighbors=1`` the nearest's class).

    Parameters
    ----------
    n_neighbors : int, default 1
        Trajectories that vote (1-NN-DTW, the archive's reference).
    window : float, optional
        Sakoe-Chiba band as a share of the series length (0 to 1); None lets the path warp freely.

    Attributes
    ----------
    references_ : ndarray of shape (n, n_samples_, D)
        The resampled training trajectories, time before sensors.
    labels_ : ndarray of shape (n,)
    n_samples_ : int
        Length every trajectory is resampled to (the longest training trajectory).
    classes_ : ndarray
    n_features_in_ : int

    References
    ----------
    H. Sakoe and S. Chiba, "Dynamic programming algorithm optimization for spoken word recognition",
    IEEE Transactions on Acoustics, Speech, and Signal Processing 26(1), 1978 (DTW, the band);
    M. Shokoohi-Yekta, B. Hu, H. Jin, J. Wang and E. Keogh, "Generalizing DTW to the
    multi-dimensional case requires an adaptive approach", Data Mining and Knowledge Discovery
    31(1), 2017 (dependent DTW); A. Bagnall et al., "The UEA multivariate time series classification
    archive, 2018", arXiv:1811.00075 (1-NN-DTW_D as the reference); T. Rakthanmanon et al.,
    "Searching and mining trillions of time series subsequences under dynamic time warping",
    Proc. 18th ACM SIGKDD, 2012 (the pruning).
    """

    _hyperparameters = {"n_neighbors": Integer(1), "window": Real(0, optional=True, high=1)}

    def __init__(self, n_neighbors: int = 1, *, window: float | None = None):
        self.n_neighbors = n_neighbors
        self.window = window

    def _fit_resampled(self, series: _Series, y: np.ndarray) -> None:
        self.references_ = np.ascontiguousarray(series.resampled.transpose(0, 2, 1))
        self.labels_ = y
        self._radius = radius = band_radius(self.n_samples_, self.window)
        # each reference's envelopes are its own: upper and lower side by side along axis 1
        envelopes = series.derived(
            ("envelopes", radius),
            lambda resampled: np.stack(
                dtw_envelopes(np.ascontiguousarray(resampled.transpose(0, 2, 1)), radius), axis=1
            ),
        )
        self._envelopes = tuple(np.ascontiguousarray(envelopes[:, side]) for side in range(2))

    def _predict_resampled(self, series: _Series) -> np.ndarray:
        distances, indices = dtw_neighbors(
            series.resampled.transpose(0, 2, 1),
            self.references_,
            min(self.n_neighbors, len(self.references_)),
            radius=self._radius,
            envelopes=self._envelopes,
        )
        return neighbor_vote(distances, self.labels_[indices])


class MiniRocketClassifier(_EqualLengthClassifier):
    """MiniRocket features and a ridge classifier (the pipeline of sktime's ``RocketClassifier``).

    The steps are those ``RocketClassifier(rocket_transform="minirocket", use_multivariate="yes")``
    chains: sktime's ``MiniRocketMultivariate`` transform, its features as float64, scikit-learn's
    ``StandardScaler(with_mean=False)`` and ``RidgeClassifierCV(alphas=logspace(-3, 3, 10))``, called
    here one after another, so the predictions are that classifier's without its conversions of the
    feature table between the steps.

    Parameters
    ----------
    n_kernels : int, default 10000
        Convolution features (rounded by MiniRocket to a multiple of 84).
    random_state : int or None, default 0
        Seed of the kernels' channel choice and of the training samples their biases come from.
    n_jobs : int, default 1
        Threads of the convolutions (numba; -1 for all cores). The results do not depend on it.

    Attributes
    ----------
    transform_ : sktime.transformations.rocket.MiniRocketMultivariate
        The fitted multivariate MiniRocket transform.
    scaler_ : sklearn.preprocessing.StandardScaler
        Scaling of its features (no centring), fitted on the training features.
    ridge_ : sklearn.linear_model.RidgeClassifierCV
        Over ``alphas = logspace(-3, 3, 10)``, on the scaled training features.
    n_samples_ : int
        Length every trajectory is resampled to (the longest training trajectory, at least 9, the
        length of MiniRocket's kernels).
    classes_ : ndarray
    n_features_in_ : int

    Notes
    -----
    sktime draws the kernels from numpy's global generator and sets numba's thread count around
    its convolutions, so the transform's fits and convolutions run one at a time even when folds
    run in threads (each may use ``n_jobs`` threads itself); that keeps them reproducible. The
    scaling and the ridge fits of folds in threads run side by side. The first fit in a new
    environment compiles sktime's numba kernels (tens of seconds); numba caches them on disk for
    later runs.

    References
    ----------
    A. Dempster, D. F. Schmidt and G. I. Webb, "MiniRocket: a very fast (almost) deterministic
    transform for time series classification", Proc. 27th ACM SIGKDD, 2021.
    """

    _hyperparameters = {
        "n_kernels": Integer(84),
        "random_state": Integer(0, optional=True),
        "n_jobs": Integer(),
    }
    _min_samples = 9

    def __init__(self, n_kernels: int = 10_000, *, random_state=0, n_jobs: int = 1):
        self.n_kernels = n_kernels
        self.random_state = random_state
        self.n_jobs = n_jobs

    def _fit_resampled(self, series: _Series, y: np.ndarray) -> None:
        if not baselines_available():
            raise ImportError(_EXTRA)
        from sktime.transformations.rocket import MiniRocketMultivariate

        transform = MiniRocketMultivariate(
            num_kernels=self.n_kernels, random_state=self.random_state, n_jobs=self.n_jobs
        )
        with _GLOBAL_STATE:
            self.transform_ = transform.fit(series.resampled)
        features = self._features(series.resampled)
        self.scaler_ = StandardScaler(with_mean=False).fit(features)
        self.ridge_ = RidgeClassifierCV(alphas=np.logspace(-3, 3, 10)).fit(
            self.scaler_.transform(features), y
        )

    def _features(self, resampled: np.ndarray) -> np.ndarray:
        """The MiniRocket features of the series, as the float64 array sktime's pipeline makes."""
        with _GLOBAL_STATE:
            table = self.transform_.transform(resampled)
        return table.to_numpy(dtype=float)

    def _predict_resampled(self, series: _Series) -> np.ndarray:
        return self.ridge_.predict(self.scaler_.transform(self._features(series.resampled)))
