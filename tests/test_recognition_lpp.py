"""Locality preserving projections (He & Niyogi 2003)."""

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.distance import cdist
from scipy.stats import ortho_group
from sklearn.decomposition import PCA
from sklearn.linear_model import LinearRegression
from sklearn.utils.estimator_checks import check_estimator

from workbench.recognition import LocalityPreservingProjection, adjacency_graph


def dense_reference(X, k, regularization, n_components, weight="heat"):
    """The LPP eigenproblem built densely from its definition and solved by a general solver."""
    n = len(X)
    distance = cdist(X, X)
    np.fill_diagonal(distance, np.inf)
    neighbour = np.argsort(distance, axis=1)[:, :k]
    directed = np.zeros((n, n), dtype=bool)
    directed[np.repeat(np.arange(n), k), neighbour.ravel()] = True
    edges = directed | directed.T
    width = np.mean(np.take_along_axis(distance, neighbour, axis=1) ** 2)
    W = np.where(edges, np.exp(-(distance**2) / width) if weight == "heat" else 1.0, 0.0)
    degree = W.sum(axis=1)
    centred = X - degree @ X / degree.sum()
    A = centred.T @ (np.diag(degree) - W) @ centred
    B = centred.T @ np.diag(degree) @ centred
    B += regularization * np.trace(B) / len(B) * np.eye(len(B))
    values, vectors = scipy.linalg.eig(A, B)
    order = np.argsort(values.real)[:n_components]
    return values.real[order], vectors.real[:, order]


@settings(deadline=None, max_examples=15)
@given(
    seed=st.integers(0, 2**32 - 1), k=st.integers(2, 8), weight=st.sampled_from(["heat", "simple"])
)
def test_matches_dense_reference(seed, k, weight):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(60, 5)) * [3.0, 1.0, 1.0, 0.5, 0.2]
    model = LocalityPreservingProjection(3, n_neighbors=k, weight=weight, regularization=1e-6).fit(
        X
    )
    values, vectors = dense_reference(X, k, 1e-6, 3, weight)
    np.testing.assert_allclose(model.eigenvalues_, values, rtol=1e-7, atol=1e-10)
    for component, vector in zip(model.components_, vectors.T):
        cosine = abs(component @ vector) / np.linalg.norm(component) / np.linalg.norm(vector)
        assert cosine == pytest.approx(1.0, abs=1e-7)


def test_embedding_is_normalised_and_sorted():
    rng = np.random.default_rng(1)
    X = rng.normal(size=(200, 6))
    model = LocalityPreservingProjection(4).fit(X)
    assert np.all(np.diff(model.eigenvalues_) >= 0)
    graph = adjacency_graph(X)
    degree = np.asarray(graph.sum(axis=1)).ravel()
    Y = model.transform(X)
    np.testing.assert_allclose(
        Y.T @ (degree[:, None] * Y), np.eye(4), atol=1e-6
    )  # yᵀ D y = 1, D-orthogonal
    np.testing.assert_allclose(degree @ Y, 0.0, atol=1e-8)  # orthogonal to the trivial solution
    cost = [(y @ (np.diag(degree) - graph.toarray()) @ y) for y in Y.T]
    np.testing.assert_allclose(cost, model.eigenvalues_, rtol=1e-6)


def test_recovers_a_linear_manifold():
    """Points on a plane in 10-D plus off-plane noise: the two smoothest directions span the plane."""
    rng = np.random.default_rng(2)
    plane = rng.uniform(size=(500, 2))
    basis = ortho_group.rvs(10, random_state=3)
    X = np.hstack([plane, 0.05 * rng.normal(size=(500, 8))]) @ basis.T
    model = LocalityPreservingProjection(2, n_neighbors=8).fit(X)
    Y = model.transform(X)
    assert LinearRegression().fit(Y, plane).score(Y, plane) > 0.999
    assert model.eigenvalues_.max() < 0.2  # the noise directions cost about 1


def test_invariant_to_rotation_translation_and_scale():
    rng = np.random.default_rng(4)
    X = rng.normal(size=(150, 4)) * [2.0, 1.0, 0.5, 0.3]
    reference = LocalityPreservingProjection(2).fit_transform(X)
    rotation = ortho_group.rvs(4, random_state=5)
    for moved in (X @ rotation.T, X + [5.0, -1.0, 2.0, 0.0], 7.0 * X):
        embedded = LocalityPreservingProjection(2).fit_transform(moved)
        signs = np.sign(np.sum(embedded * reference, axis=0))
        np.testing.assert_allclose(embedded * signs, reference, atol=1e-6)


def test_pca_first_is_folded_into_the_components():
    rng = np.random.default_rng(6)
    X = rng.normal(size=(120, 6)) * [3, 2, 1, 0.5, 0.1, 0.05] + 4.0
    model = LocalityPreservingProjection(2, pca_components=3).fit(X)
    pca = PCA(3).fit(X)
    inner = LocalityPreservingProjection(2).fit(pca.transform(X))
    signs = np.sign(np.sum(model.transform(X) * inner.transform(pca.transform(X)), axis=0))
    np.testing.assert_allclose(
        model.transform(X) * signs, inner.transform(pca.transform(X)), atol=1e-8
    )


def test_graph_subsample_is_seeded():
    rng = np.random.default_rng(7)
    X = rng.normal(size=(1000, 5))
    first = LocalityPreservingProjection(2, max_graph_points=300, random_state=1).fit(X)
    again = LocalityPreservingProjection(2, max_graph_points=300, random_state=1).fit(X)
    other = LocalityPreservingProjection(2, max_graph_points=300, random_state=2).fit(X)
    assert first.n_graph_points_ == 300
    np.testing.assert_array_equal(first.components_, again.components_)
    assert not np.allclose(first.components_, other.components_)


def test_epsilon_ball_graph():
    X = np.array([[0.0], [0.5], [2.0], [2.4]])
    graph = adjacency_graph(X, radius=0.6, weight="simple").toarray()
    np.testing.assert_array_equal(graph, [[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1], [0, 0, 1, 0]])
    heat = adjacency_graph(X, radius=0.6, kernel_width=0.5).toarray()
    assert heat[0, 1] == pytest.approx(np.exp(-0.25 / 0.5))
    model = LocalityPreservingProjection(1, radius=0.6).fit(np.column_stack([X, X**2]))
    assert model.components_.shape == (1, 2)


def test_degenerate_data_give_a_defined_answer():
    constant = np.ones((10, 3))
    model = LocalityPreservingProjection(2).fit(constant)
    np.testing.assert_allclose(model.transform(constant), 0.0, atol=1e-12)
    single = LocalityPreservingProjection(1).fit(np.array([[1.0, 2.0]]))
    assert np.all(np.isfinite(single.transform([[0.0, 0.0]])))


def test_bad_arguments():
    X = np.random.default_rng(0).normal(size=(20, 3))
    with pytest.raises(ValueError, match="n_components"):
        LocalityPreservingProjection(4).fit(X)
    with pytest.raises(ValueError, match="pca_components"):
        LocalityPreservingProjection(2, pca_components=5).fit(X)
    with pytest.raises(ValueError):
        LocalityPreservingProjection(2, weight="gauss").fit(X)
    with pytest.raises(ValueError):
        LocalityPreservingProjection(2).fit(np.full((5, 3), np.nan))


def test_scikit_learn_estimator_checks():
    check_estimator(LocalityPreservingProjection(n_components=1))


@pytest.mark.parametrize(
    ("options", "error", "name"),
    [
        ({"radius": 0.0}, ValueError, "radius"),
        ({"regularization": -1e-3}, ValueError, "regularization"),
        ({"n_neighbors": "5"}, TypeError, "n_neighbors"),
        ({"pca_components": 0}, ValueError, "pca_components"),
        ({"kernel_width": float("nan")}, ValueError, "kernel_width"),
        ({"random_state": "seed"}, ValueError, "random_state"),
    ],
)
def test_fit_names_the_bad_hyperparameter(options, error, name):
    X = np.random.default_rng(0).normal(size=(20, 3))
    with pytest.raises(error, match=name):
        LocalityPreservingProjection(2, **options).fit(X)
    # None is allowed for both optional parameters
    LocalityPreservingProjection(2, radius=None, pca_components=None).fit(X)
