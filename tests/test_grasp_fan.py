"""The central fan of a hull: certified membership by a walk, degenerate simplices, inverses."""

import pickle

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from workbench.grasp import ContactModel, WrenchHull, grasp_wrench_space
from workbench.grasp.fan import INSIDE, OUTSIDE, UNDECIDED, CentralFan


def force_closure_grasp(rng, mu=1.0):
    while True:
        u = rng.normal(size=(int(rng.integers(3, 5)), 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        h = grasp_wrench_space(0.04 * u, -u, ContactModel(mu), center_of_mass=np.zeros(3))
        if h.force_closure:
            return h


def cross_polytope(dim=6):
    return WrenchHull(np.vstack([np.eye(dim), -np.eye(dim)]))


def test_cross_polytope_fan_has_one_simplex_per_orthant_and_exact_answers():
    h = cross_polytope()
    fan = h.central_fan
    assert len(fan.vertices) == 2**6 and not fan.degenerate.any()
    # the gauge of the cross-polytope is the L1 norm
    rng = np.random.default_rng(0)
    x = rng.normal(size=(4000, 6))
    l1 = np.abs(x).sum(axis=1)
    for k in (0.5, 2.0, 5.0):
        state = fan.locate(x, np.linalg.norm(x, axis=1), k)
        decided = state != UNDECIDED
        assert decided.mean() > 0.99
        np.testing.assert_array_equal(state[decided] == INSIDE, l1[decided] <= k)


def test_no_fan_without_force_closure_or_full_dimension():
    assert WrenchHull(np.vstack([np.eye(6), -np.eye(6)]) + 3.0).central_fan is None
    assert WrenchHull(np.vstack([np.eye(6)[:5], -np.eye(6)[:5]])).central_fan is None
    rng = np.random.default_rng(1)
    pair = grasp_wrench_space(
        np.array([[0.04, 0, 0], [-0.04, 0, 0]]),
        np.array([[-1.0, 0, 0], [1.0, 0, 0]]),
        ContactModel(0.5),
        center_of_mass=np.zeros(3),
    )
    assert pair.central_fan is None
    assert force_closure_grasp(rng).central_fan is not None


def test_inverses_agree_with_numpy_and_singular_simplices_are_degenerate():
    rng = np.random.default_rng(2)
    vertices = rng.normal(size=(50, 6, 6))
    vertices[7, :, 5] = vertices[7, :, 0] + vertices[7, :, 1]  # dependent columns
    vertices[9, :, 3] = 0.0
    fan = CentralFan(
        vertices,
        np.zeros((50, 6), dtype=int),
        np.ones((50, 6)) / np.sqrt(6),
        np.ones(50),
        eps=1.0,
        tol=0.0,
    )
    singular = np.zeros(50, dtype=bool)
    singular[[7, 9]] = True
    np.testing.assert_array_equal(fan.degenerate, singular)
    np.testing.assert_allclose(
        fan.inverses[~singular], np.linalg.inv(vertices[~singular]), rtol=1e-9, atol=1e-9
    )
    assert np.all(np.isinf(fan.residual[singular]))
    assert np.all(fan.residual[~singular] < 1e-10)


@settings(deadline=None, max_examples=15)
@given(seed=st.integers(0, 2**32 - 1), k=st.floats(0.2, 20.0), spread=st.floats(0.1, 10.0))
def test_every_decided_point_is_right_and_nearly_all_are_decided(seed, k, spread):
    # grasp wrench spaces are full of coplanar facets, which Qhull triangulates with
    # zero-volume simplices: the walk must cross them and never certify wrongly
    rng = np.random.default_rng(seed)
    h = force_closure_grasp(rng, mu=float(rng.uniform(0.3, 1.2)))
    x = rng.normal(size=(3000, 6)) * spread
    state = h.central_fan.locate(x, np.linalg.norm(x, axis=1), k)
    truth = h.contains(x, k)
    assert np.all(truth[state == INSIDE]) and not np.any(truth[state == OUTSIDE])
    assert np.mean(state == UNDECIDED) < 0.05


def test_points_on_the_boundary_are_left_to_the_exact_test():
    rng = np.random.default_rng(3)
    h = force_closure_grasp(rng)
    mix = rng.dirichlet(np.full(len(h.vertices), 0.3), size=500) @ h.points[h.vertices]
    boundary = 2.0 * mix / h.gauge(mix)[:, None]
    state = h.central_fan.locate(boundary, np.linalg.norm(boundary, axis=1), 2.0)
    assert np.all(state == UNDECIDED)
    inside = boundary * (1 - 1e-6)
    outside = boundary * (1 + 1e-6)
    for points, expected in ((inside, INSIDE), (outside, OUTSIDE)):
        state = h.central_fan.locate(points, np.linalg.norm(points, axis=1), 2.0)
        assert np.all((state == expected) | (state == UNDECIDED))
        assert np.mean(state == expected) > 0.9


def test_the_origin_and_the_inscribed_ball_are_inside():
    h = cross_polytope()
    x = np.vstack([np.zeros(6), np.full(6, 0.4 / np.sqrt(6) / np.sqrt(6))])
    assert np.all(h.central_fan.locate(x, np.linalg.norm(x, axis=1), 1.0) == INSIDE)


def test_a_pickled_hull_leaves_its_fan_behind_and_rebuilds_it():
    h = cross_polytope()
    fan = h.central_fan
    copy = pickle.loads(pickle.dumps(h))
    assert "central_fan" not in copy.__dict__ and len(pickle.dumps(h)) < fan.inverses.nbytes
    np.testing.assert_array_equal(copy.central_fan.inverses, fan.inverses)
