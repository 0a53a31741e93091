"""Grasp-type classifiers over whole trajectories (Lin & Sun 2015, Sections 3 and 5.1).

:class:`TrajectoryClassifier` is the paper's method: per-sensor standardisation and LPP, both fitted on
the pooled samples of the training trajectories only, then a k-nearest-neighbour vote under the
Hausdorff distance between the embedded trajectories. :class:`FinalPoseLDAClassifier` is the paper's
baseline: the final pose of each trajectory, LDA to 3-D, and the same vote under the Euclidean distance.

Both take ``X`` as a list of ``(T_i, D)`` trajectories of any lengths (see
:func:`~workbench.recognition.check_trajectories`; a plain ``(n, D)`` matrix is read as ``n``
one-sample trajectories), so they work with :mod:`sklearn.model_selection` splitters directly. A
:class:`~workbench.recognition.TrajectorySet` does the same without re-validating and re-pooling the
trajectories in every fold.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from scipy.spatial.distance import cdist
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.utils import check_random_state
from sklearn.utils.validation import check_is_fitted

from .hausdorff import METRICS, pairwise_hausdorff, pooled_hausdorff_neighbors
from .hyperparameters import Boolean, Integer, OneOf, Real, Seed, check_hyperparameters
from .knn import WEIGHTS, nearest_neighbors, neighbor_vote
from .lpp import LocalityPreservingProjection
from .trajectories import TrajectorySet, check_labels, check_trajectories, pool_trajectories

__all__ = ["FinalPoseLDAClassifier", "TrajectoryClassifier"]

# a sensor whose spread is below this share of its level is constant: it is not rescaled
_CONSTANT = 1e-12


class _NearestTrajectories(ClassifierMixin, BaseEstimator):
    """Shared k-nearest-neighbour machinery: subclasses embed trajectories and measure distances."""

    def _fit_labels(self, trajectories: Sequence[np.ndarray], y) -> np.ndarray:
        y = check_labels(y, len(trajectories))
        self.classes_, codes = np.unique(y, return_inverse=True)
        self.n_features_in_ = trajectories[0].shape[1]
        return codes

    def _embedded_neighbors(self, embedded, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Distances to and indices of the ``k`` nearest training items (default: from all distances)."""
        distances = self._distances(embedded)
        indices = nearest_neighbors(distances, k)
        return np.take_along_axis(distances, indices, axis=1), indices

    def embed(self, X):
        """The trajectories in the space where the neighbours are found.

        Parameters
        ----------
        X : sequence of array-like of shape (T_i, D)

        Returns
        -------
        list of ndarray of shape (T_i, n_components) (the LPP trajectories, time order kept; the
        standardised sensors, ``n_components = D``, without LPP) for
        :class:`TrajectoryClassifier`; ndarray of shape (len(X), n_components) (the LDA final poses)
        for :class:`FinalPoseLDAClassifier`.
        """
        check_is_fitted(self)
        return self._embed(
            check_trajectories(X, n_features=self.n_features_in_, estimator=type(self).__name__)
        )

    def kneighbors(self, X, n_neighbors: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Distances to and indices of the nearest training trajectories, nearest first.

        Parameters
        ----------
        X : sequence of array-like of shape (T_i, D)
        n_neighbors : int, optional
            Defaults to the estimator's ``n_neighbors``; clipped to the number of training trajectories.

        Returns
        -------
        distances, indices : ndarray of shape (len(X), n_neighbors)
            Equal distances are ordered by training index.
        """
        k = self.n_neighbors if n_neighbors is None else n_neighbors
        return self._embedded_neighbors(self.embed(X), k)

    def predict(self, X) -> np.ndarray:
        """Grasp type of each trajectory: majority of its ``n_neighbors`` nearest training trajectories.

        Parameters
        ----------
        X : sequence of array-like of shape (T_i, D)

        Returns
        -------
        ndarray of shape (len(X),)
            Votes are weighted as the estimator's ``weights`` says; ties follow the rule of
            :func:`~workbench.recognition.neighbor_vote`.
        """
        distances, indices = self.kneighbors(X)
        return neighbor_vote(distances, self.classes_[self.train_labels_][indices], self.weights)


class TrajectoryClassifier(_NearestTrajectories):
    """LPP embedding of glove trajectories and Hausdorff k-nearest-neighbour vote.

    The defaults are the settings of the paper. On other data, 1-NN under the plain Hausdorff distance
    between the standardised trajectories (``n_components=None, n_neighbors=1``) is often the stronger
    choice: LPP to three dimensions keeps what separates grasps on a glove and may discard what
    separates the classes of another recording. On the train/test splits of two sets of the UEA
    multivariate archive (Bagnall et al. 2018), BasicMotions (6 inertial channels) and JapaneseVowels
    (12 cepstral channels), the defaults recognise 90 % and 73 %, that choice 97.5 % and 96 %, as
    1-NN with dependent DTW does (97.5 % and 96 %; ``tests/test_recognition_baselines.py``).

    Parameters
    ----------
    n_components : int or None, default 3
        LPP dimension (3 in Section 5.1); at most the number of sensors. None skips LPP: the
        neighbours are found among the (standardised) trajectories themselves.
    n_neighbors : int, default 5
        Trajectories that vote (``k = 5`` in Section 5.1).
    weights : {"uniform", "distance"}, default "uniform"
        One vote per neighbour (the paper), or votes weighted by the inverse distance (see
        :func:`~workbench.recognition.neighbor_vote`).
    standardize : bool, default True
        Scale every sensor to zero mean and unit variance over the pooled samples of the training
        trajectories (fitted in ``fit``) before LPP or the distances; False keeps the sensors' own
        units.
    graph_neighbors : int, default 10
        Neighbours of the LPP graph over the pooled training samples.
    weight : {"heat", "simple"}, default "heat"
        LPP edge weights.
    kernel_width : float, optional
        Heat-kernel ``t``; default the mean squared edge length.
    metric : {"hausdorff", "directed_hausdorff", "modified_hausdorff", "mean_pairwise"}
        Trajectory distance (Eq. 3 by default); see :func:`~workbench.recognition.pairwise_hausdorff`.
    pca_components : int, optional
        PCA before LPP (not allowed without LPP).
    max_graph_points : int or None, default 2000
        Pooled training samples drawn (seeded) to build the LPP graph; None uses all of them.
    random_state : int, Generator, RandomState or None, default 0
        Seed of that draw.
    n_jobs : int, optional
        Threads for the distance computation.

    Attributes
    ----------
    sensor_mean_, sensor_scale_ : ndarray of shape (n_features_in_,)
        Per-sensor standardisation: mean and standard deviation of the pooled training samples
        (a constant sensor keeps scale 1); 0 and 1 when ``standardize`` is False.
    lpp_ : LocalityPreservingProjection or None
        Fitted on the standardised graph samples (all pooled training samples, or the seeded draw);
        None without LPP.
    projection_ : ndarray of shape (n_features_in_, n_components)
    offset_ : ndarray of shape (n_components,)
        The standardisation and LPP as one affine map: a sample ``x`` embeds as ``x @ projection_ + offset_``
        (``n_components = n_features_in_`` without LPP).
    embedding_ : list of ndarray of shape (T_i, n_components)
        The training trajectories in the embedding space.
    train_labels_ : ndarray of shape (n_train,)
        Index into ``classes_`` of each training trajectory.
    classes_ : ndarray
    n_features_in_ : int

    References
    ----------
    Y. Lin and Y. Sun, "Robot grasp planning based on demonstrated grasp strategies", IJRR 2015,
    Section 3 (LPP, Eqs. 1-3, kNN) and Section 5.1 (k = 5, three dimensions); A. Bagnall et al.,
    "The UEA multivariate time series classification archive, 2018", arXiv:1811.00075.
    """

    _hyperparameters = {
        "n_components": Integer(1, optional=True),
        "n_neighbors": Integer(1),
        "weights": OneOf(WEIGHTS),
        "standardize": Boolean(),
        "graph_neighbors": Integer(1),
        "weight": OneOf({"heat", "simple"}),
        "kernel_width": Real(0, strict=True, optional=True),
        "metric": OneOf(METRICS),
        "pca_components": Integer(1, optional=True),
        "max_graph_points": Integer(2, optional=True),
        "n_jobs": Integer(optional=True),
        "random_state": Seed(),
    }

    def __init__(
        self,
        n_components: int | None = 3,
        *,
        n_neighbors: int = 5,
        weights: str = "uniform",
        standardize: bool = True,
        graph_neighbors: int = 10,
        weight: str = "heat",
        kernel_width: float | None = None,
        metric: str = "hausdorff",
        pca_components: int | None = None,
        max_graph_points: int | None = 2000,
        random_state=0,
        n_jobs: int | None = None,
    ):
        self.n_components = n_components
        self.n_neighbors = n_neighbors
        self.weights = weights
        self.standardize = standardize
        self.graph_neighbors = graph_neighbors
        self.weight = weight
        self.kernel_width = kernel_width
        self.metric = metric
        self.pca_components = pca_components
        self.max_graph_points = max_graph_points
        self.random_state = random_state
        self.n_jobs = n_jobs

    def fit(self, X, y):
        """Fit the standardisation and LPP on the pooled samples of ``X``; keep the embedded trajectories.

        Parameters
        ----------
        X : sequence of array-like of shape (T_i, D), or TrajectorySet
        y : array-like of shape (len(X),)
            Grasp type of each trajectory.

        Returns
        -------
        self
        """
        check_hyperparameters(self, self._hyperparameters)
        if self.n_components is None and self.pca_components is not None:
            raise ValueError("pca_components needs LPP: give n_components, or leave PCA out")
        data = X if isinstance(X, TrajectorySet) else TrajectorySet(X)
        self.train_labels_ = self._fit_labels(data, y)
        pool = data.pooled()
        self.sensor_mean_, variance = data.sample_moments()
        scale = np.sqrt(variance)
        self.sensor_scale_ = np.where(
            scale > _CONSTANT * np.maximum(np.abs(self.sensor_mean_), 1.0), scale, 1.0
        )
        if not self.standardize:
            self.sensor_mean_, self.sensor_scale_ = np.zeros_like(scale), np.ones_like(scale)
        if self.n_components is None:
            self.lpp_ = None
            self.projection_ = np.diag(1.0 / self.sensor_scale_)
            self.offset_ = -self.sensor_mean_ / self.sensor_scale_
        else:
            self._fit_lpp(pool.points)
        # the references pooled as the neighbour search takes them, and one view per trajectory
        self._embedded_pool = replace(pool, points=pool.points @ self.projection_ + self.offset_)
        self.embedding_ = pool.split(self._embedded_pool.points)
        return self

    def _fit_lpp(self, points: np.ndarray) -> None:
        """LPP on the standardised ``points`` (or a seeded draw of them), folded into the affine map."""
        graph_points = points
        if self.max_graph_points is not None and len(graph_points) > self.max_graph_points:
            rng = check_random_state(self.random_state)
            graph_points = graph_points[
                np.sort(rng.choice(len(graph_points), self.max_graph_points, replace=False))
            ]
        n_dims = self.n_features_in_ if self.pca_components is None else self.pca_components
        self.lpp_ = LocalityPreservingProjection(
            min(self.n_components, n_dims),
            n_neighbors=self.graph_neighbors,
            weight=self.weight,
            kernel_width=self.kernel_width,
            pca_components=self.pca_components,
        ).fit((graph_points - self.sensor_mean_) / self.sensor_scale_)
        # standardisation and projection folded into one affine map: z = x @ projection_ + offset_
        self.projection_ = (self.lpp_.components_ / self.sensor_scale_).T
        self.offset_ = (
            -(self.sensor_mean_ / self.sensor_scale_ + self.lpp_.mean_) @ self.lpp_.components_.T
        )

    def _embed(self, trajectories: list[np.ndarray]) -> list[np.ndarray]:
        pool = pool_trajectories(trajectories)
        return pool.split(pool.points @ self.projection_ + self.offset_)

    def _distances(self, embedded: list[np.ndarray]) -> np.ndarray:
        return pairwise_hausdorff(embedded, self.embedding_, metric=self.metric, n_jobs=self.n_jobs)

    def _embedded_neighbors(self, embedded, k: int) -> tuple[np.ndarray, np.ndarray]:
        if self.metric == "hausdorff":  # exact neighbours without the whole distance matrix
            return pooled_hausdorff_neighbors(
                pool_trajectories(embedded), self._embedded_pool, k, n_jobs=self.n_jobs
            )
        return super()._embedded_neighbors(embedded, k)


class FinalPoseLDAClassifier(_NearestTrajectories):
    """Baseline of Lin & Sun (2015): final pose, LDA, Euclidean k-nearest-neighbour vote.

    Parameters
    ----------
    n_components : int, default 3
        LDA dimension; at most ``min(n_classes - 1, D)``.
    n_neighbors : int, default 5
        Poses that vote.
    weights : {"uniform", "distance"}, default "uniform"
        One vote per neighbour (the paper), or votes weighted by the inverse distance.

    Attributes
    ----------
    lda_ : LinearDiscriminantAnalysis or None
        Fitted on the final poses of the training trajectories (None for a single class).
    embedding_ : ndarray of shape (n_train, n_components)
        The training final poses in the LDA space.
    train_labels_ : ndarray of shape (n_train,)
    classes_ : ndarray
    n_features_in_ : int

    References
    ----------
    Y. Lin and Y. Sun, IJRR 2015, Section 5.1; R. A. Fisher, "The use of multiple measurements in
    taxonomic problems", Annals of Eugenics 7, 1936.
    """

    _hyperparameters = {
        "n_components": Integer(1),
        "n_neighbors": Integer(1),
        "weights": OneOf(WEIGHTS),
    }

    def __init__(self, n_components: int = 3, *, n_neighbors: int = 5, weights: str = "uniform"):
        self.n_components = n_components
        self.n_neighbors = n_neighbors
        self.weights = weights

    def fit(self, X, y):
        """Fit LDA on the final poses of ``X``.

        Parameters
        ----------
        X : sequence of array-like of shape (T_i, D)
        y : array-like of shape (len(X),)

        Returns
        -------
        self
        """
        check_hyperparameters(self, self._hyperparameters)
        trajectories = check_trajectories(X)
        self.train_labels_ = self._fit_labels(trajectories, y)
        poses = np.stack([t[-1] for t in trajectories])
        n_components = min(self.n_components, len(self.classes_) - 1, self.n_features_in_)
        self.lda_ = None
        if n_components > 0:
            self.lda_ = LinearDiscriminantAnalysis(n_components=n_components).fit(
                poses, self.train_labels_
            )
        self.embedding_ = self._embed(trajectories)
        return self

    def _embed(self, trajectories: list[np.ndarray]) -> np.ndarray:
        poses = np.stack([t[-1] for t in trajectories])
        return poses[:, :0] if self.lda_ is None else self.lda_.transform(poses)

    def _distances(self, embedded: np.ndarray) -> np.ndarray:
        return cdist(embedded, self.embedding_)
