"""Locality preserving projections (He & Niyogi 2003) as a scikit-learn transformer.

LPP looks for the linear map ``y = aᵀ(x - m)`` that keeps neighbouring points close: with the
adjacency graph ``W`` of the training points, its degree matrix ``D`` and Laplacian ``L = D - W``,
the projection vectors are the eigenvectors of the smallest eigenvalues of the generalised problem

    Xᵀ L X a = λ Xᵀ D X a,

so the embedding minimises ``Σ_ij W_ij (y_i - y_j)²`` under ``yᵀ D y = 1`` (the Laplacian-eigenmap
cost). The rows of ``X`` are centred on the degree-weighted mean ``m = Σ D_ii x_i / Σ D_ii`` first: that
makes every ``y`` D-orthogonal to the constant vector, the trivial solution of zero cost that the
eigenmap excludes, and makes the result invariant to translations of the data.

The eigenproblem is only ``D x D`` (or PCA-size), so the cost is that of the sparse neighbour graph;
``max_graph_points`` bounds it on large pooled trajectory data by building the graph on a seeded
random subset of the points.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from scipy.spatial import cKDTree
from sklearn.base import (
    BaseEstimator,
    ClassNamePrefixFeaturesOutMixin,
    TransformerMixin,
)
from sklearn.decomposition import PCA
from sklearn.utils import check_random_state
from sklearn.utils.validation import check_is_fitted, validate_data

from .hyperparameters import Integer, OneOf, Real, Seed, check_hyperparameters

__all__ = ["LocalityPreservingProjection", "adjacency_graph"]


def adjacency_graph(
    X: np.ndarray,
    *,
    n_neighbors: int = 10,
    radius: float | None = None,
    weight: str = "heat",
    kernel_width: float | None = None,
) -> sp.csr_matrix:
    """Symmetric weighted adjacency graph of LPP, step 1 and 2 of He & Niyogi (2003).

    Parameters
    ----------
    X : ndarray of shape (n, d)
        The points.
    n_neighbors : int, default 10
        ``i`` and ``j`` are joined when either is among the other's ``n_neighbors`` nearest points
        (clipped to ``n - 1``). Ignored when ``radius`` is given.
    radius : float, optional
        Join ``i`` and ``j`` when ``‖x_i - x_j‖ ≤ radius`` (the ε-ball graph) instead.
    weight : {"heat", "simple"}
        ``"heat"``: ``W_ij = exp(-‖x_i - x_j‖² / t)``; ``"simple"``: ``W_ij = 1`` on every edge.
    kernel_width : float, optional
        The heat-kernel parameter ``t``. Default: the mean squared length of the edges (1 when they
        all have length zero), which makes the weights invariant to the scale of the data.

    Returns
    -------
    scipy.sparse.csr_matrix of shape (n, n)
        Symmetric, non-negative, zero diagonal.

    References
    ----------
    X. He and P. Niyogi, "Locality preserving projections", NIPS 16, 2003, Section 2.2.
    """
    n = len(X)
    if n < 2:
        return sp.csr_matrix((n, n))
    tree = cKDTree(X)
    if radius is None:
        k = min(n_neighbors, n - 1)
        distance, neighbour = tree.query(X, k=k + 1)
        # drop each point itself; with duplicates it may come second, so drop by index, not by rank
        is_self = neighbour == np.arange(n)[:, None]
        drop = np.where(is_self.any(axis=1), np.argmax(is_self, axis=1), k)
        keep = np.arange(k + 1)[None, :] != drop[:, None]
        rows = np.repeat(np.arange(n), k)
        distance, neighbour = distance[keep], neighbour[keep]
    else:
        pairs = tree.query_pairs(radius, output_type="ndarray")
        rows, neighbour = pairs[:, 0], pairs[:, 1]
        distance = np.linalg.norm(X[rows] - X[neighbour], axis=1)
    if weight == "heat":
        width = kernel_width
        if width is None:
            mean_square = float(np.mean(distance**2)) if distance.size else 0.0
            width = mean_square if mean_square > 0 else 1.0
        values = np.exp(-(distance**2) / width)
    else:
        values = np.ones_like(distance)
    graph = sp.csr_matrix((values, (rows, neighbour)), shape=(n, n))
    return graph.maximum(graph.T).tocsr()


class LocalityPreservingProjection(
    ClassNamePrefixFeaturesOutMixin, TransformerMixin, BaseEstimator
):
    """Linear embedding that preserves the neighbourhood graph of the training points.

    Parameters
    ----------
    n_components : int, default 3
        Dimension of the embedding (at most the number of features, or of PCA components).
    n_neighbors : int, default 10
        Neighbours of the k-nearest-neighbour graph.
    radius : float, optional
        Use the ε-ball graph of this radius instead of the k-nearest-neighbour graph.
    weight : {"heat", "simple"}, default "heat"
        Edge weights: heat kernel ``exp(-‖x_i - x_j‖² / t)`` or 1.
    kernel_width : float, optional
        Heat-kernel ``t``; default the mean squared edge length (see :func:`adjacency_graph`).
    pca_components : int, optional
        Project on this many principal components first (He & Niyogi's step for singular ``XᵀDX``).
    regularization : float, default 1e-8
        Ridge added to ``XᵀDX``, relative to its mean eigenvalue: ``XᵀDX + regularization ·
        tr(XᵀDX)/d · I``. It keeps the problem definite when the data do not span every direction
        (constant sensors, duplicated points) and is negligible otherwise.
    max_graph_points : int, optional
        Build the graph on a random subset of at most this many training points (all by default).
    random_state : int, Generator, RandomState or None
        Seed of that subset.

    Attributes
    ----------
    components_ : ndarray of shape (n_components, n_features_in_)
        Projection vectors ``a`` in the input space (PCA folded in), sorted by increasing eigenvalue,
        each with its largest-magnitude entry positive, normalised so that ``aᵀ (XᵀDX + ridge) a = 1``.
    mean_ : ndarray of shape (n_features_in_,)
        Degree-weighted mean removed before projecting.
    eigenvalues_ : ndarray of shape (n_components,)
        The locality cost ``λ`` of each component (0 = perfectly smooth on the graph).
    pca_ : PCA or None
        The fitted PCA when ``pca_components`` is given.
    n_graph_points_ : int
        Points used for the graph.
    n_features_in_ : int

    References
    ----------
    X. He and P. Niyogi, "Locality preserving projections", NIPS 16, 2003, Section 2.2, Eq. (1).
    """

    _hyperparameters = {
        "n_components": Integer(1),
        "n_neighbors": Integer(1),
        "radius": Real(0, strict=True, optional=True),
        "weight": OneOf({"heat", "simple"}),
        "kernel_width": Real(0, strict=True, optional=True),
        "pca_components": Integer(1, optional=True),
        "regularization": Real(0),
        "max_graph_points": Integer(2, optional=True),
        "random_state": Seed(),
    }

    def __init__(
        self,
        n_components: int = 3,
        *,
        n_neighbors: int = 10,
        radius: float | None = None,
        weight: str = "heat",
        kernel_width: float | None = None,
        pca_components: int | None = None,
        regularization: float = 1e-8,
        max_graph_points: int | None = None,
        random_state=None,
    ):
        self.n_components = n_components
        self.n_neighbors = n_neighbors
        self.radius = radius
        self.weight = weight
        self.kernel_width = kernel_width
        self.pca_components = pca_components
        self.regularization = regularization
        self.max_graph_points = max_graph_points
        self.random_state = random_state

    def fit(self, X, y=None):
        """Fit the projection on the rows of ``X``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)
        y : ignored

        Returns
        -------
        self
        """
        check_hyperparameters(self, self._hyperparameters)
        X = validate_data(self, X, dtype=np.float64)
        if self.max_graph_points is not None and len(X) > self.max_graph_points:
            rng = check_random_state(self.random_state)
            X = X[np.sort(rng.choice(len(X), self.max_graph_points, replace=False))]
        self.n_graph_points_ = len(X)
        self.pca_ = None
        basis = None
        if self.pca_components is not None:
            if self.pca_components > min(X.shape):
                raise ValueError(
                    f"pca_components={self.pca_components} exceeds min(n_samples, n_features)={min(X.shape)}"
                )
            self.pca_ = PCA(n_components=self.pca_components).fit(X)
            X = self.pca_.transform(X)
            basis = self.pca_.components_
        if self.n_components > X.shape[1]:
            raise ValueError(
                f"n_components={self.n_components} exceeds the {X.shape[1]} dimensions available"
            )
        graph = adjacency_graph(
            X,
            n_neighbors=self.n_neighbors,
            radius=self.radius,
            weight=self.weight,
            kernel_width=self.kernel_width,
        )
        degree = np.asarray(graph.sum(axis=1)).ravel()
        mean = degree @ X / degree.sum() if degree.sum() > 0 else X.mean(axis=0)
        centred = X - mean
        laplacian = sp.diags(degree) - graph
        cost = centred.T @ (laplacian @ centred)
        scale = centred.T @ (degree[:, None] * centred)
        eigenvalues, vectors = scipy.linalg.eigh(
            (cost + cost.T) / 2,
            (scale + scale.T) / 2 + self._ridge(scale),
            subset_by_index=[0, self.n_components - 1],
        )
        if basis is None:
            components, self.mean_ = vectors.T, mean
        else:
            components, self.mean_ = vectors.T @ basis, self.pca_.mean_ + mean @ basis
        largest = components[np.arange(len(components)), np.argmax(np.abs(components), axis=1)]
        self.components_ = components * np.sign(largest)[:, None]
        self.eigenvalues_ = eigenvalues
        self._n_features_out = self.n_components
        return self

    def _ridge(self, scale: np.ndarray) -> np.ndarray:
        """The regulariser added to ``XᵀDX``: ``regularization · tr(XᵀDX)/d · I`` (``d = 1`` if zero)."""
        mean_eigenvalue = np.trace(scale) / len(scale)
        return (
            self.regularization
            * (mean_eigenvalue if mean_eigenvalue > 0 else 1.0)
            * np.eye(len(scale))
        )

    def transform(self, X):
        """Project the rows of ``X``: ``(X - mean_) @ components_.T``.

        Parameters
        ----------
        X : array-like of shape (n_samples, n_features)

        Returns
        -------
        ndarray of shape (n_samples, n_components)
        """
        check_is_fitted(self)
        X = validate_data(self, X, dtype=np.float64, reset=False)
        return (X - self.mean_) @ self.components_.T
