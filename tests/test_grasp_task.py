"""Task wrench coverage, k0 / k_m, the coverage curve, task ball and ellipsoid."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.grasp import (
    ContactModel,
    TaskWrenchSet,
    WrenchHull,
    coverage_curve,
    grasp_wrench_space,
    k0,
    k_max,
    task_ball_quality,
    task_coverage,
    task_coverage_batch,
    task_ellipsoid_quality,
)


def grasp(rng, n=4, mu=1.0):
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    return grasp_wrench_space(0.04 * u, -u, ContactModel(mu), center_of_mass=np.zeros(3))


def force_closure_grasp(rng):
    while True:
        h = grasp(rng)
        if h.force_closure:
            return h


def test_k0_is_the_smaller_of_the_largest_wrench_and_eta_max():
    w = np.zeros((3, 6))
    w[0, 0], w[1, 3], w[2, :2] = 3.0, 4.0, [6.0, 8.0]
    assert k0(w) == pytest.approx(10.0)
    assert k0(w, eta_max=5.0) == 5.0
    assert k0(w * 10) == 20.0
    assert k0(np.empty((0, 6))) == 0.0
    with pytest.raises(ValueError):
        k0(w, eta_max=0.0)


def test_coverage_of_the_unit_cube():
    cube = WrenchHull(np.array(np.meshgrid(*[[-1.0, 1.0]] * 6)).reshape(6, -1).T)
    tasks = np.zeros((4, 6))
    tasks[:, 0] = [0.5, 1.5, 2.5, -3.5]
    assert task_coverage(cube, tasks, 1.0) == 0.25
    np.testing.assert_allclose(task_coverage(cube, tasks, [0.0, 2.0, 4.0]), [0.0, 0.5, 1.0])
    assert task_coverage(cube, tasks, 2.0, weights=[1, 1, 2, 0]) == 0.5
    assert k_max(cube, tasks) == pytest.approx(3.5)
    k, q = coverage_curve(cube, tasks)
    np.testing.assert_allclose(k, [0.0, 0.5, 1.5, 2.5, 3.5], rtol=1e-8)
    np.testing.assert_allclose(q, [0.0, 0.25, 0.5, 0.75, 1.0])
    assert task_ball_quality(cube, 2.0) == pytest.approx(0.5)


@settings(deadline=None, max_examples=10)
@given(seed=st.integers(0, 2**32 - 1), k=st.floats(0.0, 30.0))
def test_fast_coverage_equals_testing_every_facet(seed, k):
    rng = np.random.default_rng(seed)
    h = grasp(rng, n=int(rng.integers(2, 5)))
    tasks = rng.normal(size=(3000, 6)) * rng.uniform(0.5, 5.0, size=6)
    weights = rng.uniform(0.0, 2.0, size=3000)
    expected = np.sum(weights * h.contains(tasks, k)) / weights.sum()
    assert task_coverage(h, tasks, k, weights=weights) == pytest.approx(expected, abs=1e-12)
    assert task_coverage(h.points, tasks, k, weights=weights) == pytest.approx(expected, abs=1e-12)


@settings(deadline=None, max_examples=10)
@given(seed=st.integers(0, 2**32 - 1))
def test_curve_is_monotone_reaches_one_at_k_max_and_matches_coverage(seed):
    rng = np.random.default_rng(seed)
    h = force_closure_grasp(rng)
    tasks = rng.normal(size=(500, 6))
    k, q = coverage_curve(h, tasks)
    assert k[0] == 0.0 and np.all(np.diff(k) > 0) and np.all(np.diff(q) >= 0)
    top = k_max(h, tasks)
    assert k[-1] == top and q[-1] == 1.0
    assert top == pytest.approx(np.max(h.gauge(tasks)))
    assert task_coverage(h, tasks, top) == 1.0
    assert task_coverage(h, tasks, top * (1 - 1e-6)) < 1.0
    picks = rng.choice(len(k), 10)
    np.testing.assert_allclose(q[picks], task_coverage(h, tasks, k[picks]))
    grid = np.linspace(0.0, 1.2 * top, 7)
    np.testing.assert_allclose(coverage_curve(h, tasks, grid)[1], task_coverage(h, tasks, grid))


def test_grasp_without_force_closure():
    # a single contact: a flat octagon away from the origin; 0 W is the origin alone
    u = np.array([[1.0, 0.0, 0.0]])
    h = grasp_wrench_space(0.04 * u, -u, ContactModel(0.5), center_of_mass=np.zeros(3))
    tasks = np.vstack([np.zeros(6), h.points[:3] * 2.0, np.ones(6)])
    np.testing.assert_allclose(task_coverage(h, tasks, [0.0, 2.0]), [0.2, 0.6])
    assert np.isinf(k_max(h, tasks))
    assert task_ball_quality(h) == 0.0
    assert task_ellipsoid_quality(h, np.eye(6)) == 0.0
    _, q = coverage_curve(h, tasks, [0.0, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(q, [0.2, 0.0, 0.6, 0.0])


def test_ellipsoid_quality_generalises_the_ball():
    rng = np.random.default_rng(11)
    h = force_closure_grasp(rng)
    assert task_ball_quality(h, 3.0) == pytest.approx(h.q1 / 3.0)
    assert task_ellipsoid_quality(h, 3.0 * np.eye(6)) == pytest.approx(h.q1 / 3.0, rel=1e-6)
    a = rng.normal(size=(6, 6)) * 0.5
    c = rng.normal(size=6) * 0.3
    quality = task_ellipsoid_quality(h, a, center=c)
    u = rng.normal(size=(20000, 6))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    samples = c + u @ a.T
    # every sample is inside k_m W and the samples nearly reach its boundary
    gauges = h.gauge(samples)
    assert np.max(gauges) <= 1.0 / quality * (1 + 1e-9)
    assert np.max(gauges) >= 0.9 / quality
    assert task_ellipsoid_quality(h, np.zeros((6, 6))) == np.inf
    with pytest.raises(ValueError):
        task_ellipsoid_quality(h, np.eye(5))


def test_batch_and_shared_task_set():
    rng = np.random.default_rng(2)
    hulls = [grasp(rng, n) for n in (2, 3, 4, 4)]
    tasks = rng.normal(size=(2000, 6))
    shared = TaskWrenchSet(tasks)
    assert len(shared) == 2000
    single = [task_coverage(h, tasks, 4.0) for h in hulls]
    np.testing.assert_allclose(task_coverage_batch(hulls, shared, 4.0), single)
    np.testing.assert_allclose(
        task_coverage_batch([h.points for h in hulls], tasks, [4.0, 4.0, 4.0, 4.0]), single
    )
    assert task_coverage(hulls[0], np.empty((0, 6)), 1.0) == 0.0
    with pytest.raises(ValueError):
        task_coverage(hulls[0], tasks, -1.0)
    with pytest.raises(ValueError):
        TaskWrenchSet(tasks, weights=-np.ones(2000))


@settings(deadline=None, max_examples=8)
@given(seed=st.integers(0, 2**32 - 1), k=st.floats(0.5, 20.0))
def test_fan_coverage_is_exact_at_the_boundary(seed, k):
    # task wrenches on, just inside and just outside the boundary of k W, where the
    # certificates of the fan walk cannot decide and the float64 test must
    rng = np.random.default_rng(seed)
    h = force_closure_grasp(rng)
    vertices = h.points[h.vertices]
    mix = rng.dirichlet(np.full(len(vertices), 0.3), size=1500)
    boundary = mix @ vertices
    boundary /= h.gauge(boundary)[:, None]
    factors = 1.0 + rng.choice([-1e-6, -1e-9, 0.0, 1e-9, 1e-6, 0.1, -0.1], size=(1500, 1))
    tasks = np.vstack([k * boundary * factors, rng.normal(size=(1500, 6)) * k])
    expected = h.contains(tasks, k)
    assert 0 < expected.sum() < len(tasks)
    shared = TaskWrenchSet(tasks)
    assert np.array_equal(np.sort(shared.order), np.arange(len(tasks)))
    assert np.array_equal(shared.inside(h, k), expected[shared.order])
    assert task_coverage(h, shared, k) == expected.mean()
