"""Q1 by cutting planes: equal to the full hull on grasps, tactile regions and degenerate sets."""

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.stats import ortho_group

from workbench.grasp import (
    ContactModel,
    WrenchHull,
    epsilon_quality,
    grasp_epsilon_quality,
    grasp_wrench_space,
    grasp_wrenches,
    primitive_wrenches,
)


def cube(d, half=1.0, centre=0.0):
    return np.array(list(itertools.product([-half, half], repeat=d))) + centre


def sphere_contacts(rng, n, tilt=0.1):
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    normals = -u + tilt * rng.normal(size=(n, 3))
    return 0.04 * u, normals / np.linalg.norm(normals, axis=1, keepdims=True)


def shell_region(rng, n_faces, rows=11):
    """Tactels (2 columns x up to ``rows`` rows, 10 mm pitch) on faces of a decagonal shell."""
    apothem = 0.02 / (2 * np.tan(np.pi / 10))
    points, normals = [], []
    for face in rng.choice(10, n_faces, replace=False):
        phi = 2 * np.pi * face / 10
        out = np.array([np.cos(phi), np.sin(phi), 0.0])
        along = np.array([-np.sin(phi), np.cos(phi), 0.0])
        first = rng.integers(0, rows - 2)
        for row in range(first, rng.integers(first + 2, rows + 1)):
            for col in range(2):
                points.append(
                    apothem * out + (col - 0.5) * 0.01 * along + [0.0, 0.0, 0.01 * (row - 5)]
                )
                normals.append(-out)
    return np.array(points), np.array(normals)


def assert_same_as_hull(w, **kwargs):
    full = WrenchHull(w, **kwargs)
    fast = epsilon_quality(w, **kwargs)
    assert fast.force_closure == full.force_closure
    assert fast.q1 == pytest.approx(full.q1, rel=1e-9, abs=1e-12 * full.radius)
    if full.is_full_dimensional:
        if full.force_closure:
            assert fast.offset == pytest.approx(full.min_offset, rel=1e-9)
        else:  # a facet of conv(W) that leaves the origin outside or on the boundary
            assert full.min_offset - 1e-12 * full.radius <= fast.offset <= full.tol
        # the reported facet supports the whole set at the reported offset
        assert np.max(w @ fast.normal) == pytest.approx(fast.offset, abs=1e-11 * full.radius)
        assert np.linalg.norm(fast.normal) == pytest.approx(1.0)
    else:
        assert fast.offset == -np.inf and np.isnan(fast.normal).all()
    return fast, full


@pytest.mark.parametrize("d", [1, 2, 3, 6])
def test_cube_is_analytic(d):
    e = epsilon_quality(cube(d, 0.5, 0.1))
    assert e.force_closure and e.q1 == pytest.approx(0.4)
    # the nearest facets are those of the negative half-axes
    assert np.isclose(np.min(e.normal), -1.0) and np.isclose(np.sum(np.abs(e.normal)), 1.0)
    assert not epsilon_quality(cube(d, 0.5, 0.5)).force_closure  # origin on a facet


@settings(deadline=None, max_examples=30)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(2, 9),
    mu=st.floats(0.1, 1.2),
    tilt=st.floats(0.0, 1.0),
)
def test_random_grasps_match_the_full_hull(seed, n, mu, tilt):
    p, normals = sphere_contacts(np.random.default_rng(seed), n, tilt)
    w = primitive_wrenches(p, normals, ContactModel(mu), center_of_mass=np.zeros(3))
    full = WrenchHull(w)
    assume(not full.is_full_dimensional or abs(full.min_offset) > 1e-7)
    assert_same_as_hull(w)


@settings(deadline=None, max_examples=12)
@given(seed=st.integers(0, 2**32 - 1), n_faces=st.integers(1, 8), reduce=st.booleans())
def test_tactile_regions_match_the_full_hull(seed, n_faces, reduce):
    # many coplanar contacts per face, with and without the shared-normal reduction
    p, normals = shell_region(np.random.default_rng(seed), n_faces)
    contact = ContactModel(0.4, torque_scale=1.0 / 0.035)
    options = dict(center_of_mass=np.zeros(3), reduce=reduce)
    w = grasp_wrenches(p, normals, contact, **options)
    full = grasp_wrench_space(p, normals, contact, **options)
    assume(not full.is_full_dimensional or abs(full.min_offset) > 1e-7)
    fast, _ = assert_same_as_hull(w)
    region = grasp_epsilon_quality(p, normals, contact, **options)
    assert region.q1 == fast.q1 and region.force_closure == fast.force_closure
    if fast.force_closure and len(w) > 100:
        assert len(fast.subset) < len(full.vertices)


def test_a_large_region_needs_only_a_small_subset():
    p, normals = shell_region(np.random.default_rng(4), 8)
    w = grasp_wrenches(p, normals, ContactModel(0.4, torque_scale=1.0), center_of_mass=np.zeros(3))
    fast, full = assert_same_as_hull(w)
    assert fast.force_closure and len(w) >= 200
    assert len(fast.subset) < len(w) / 3
    # round trip: the subset's own hull has the same Q1
    sub = WrenchHull(w[fast.subset])
    assert sub.q1 == pytest.approx(full.q1, rel=1e-12)


@settings(deadline=None, max_examples=10)
@given(seed=st.integers(0, 2**32 - 1), scale=st.floats(1e-3, 1e3))
def test_invariant_under_rotation_permutation_and_scale(seed, scale):
    rng = np.random.default_rng(seed)
    p, normals = sphere_contacts(rng, 6, 0.3)
    w = primitive_wrenches(p, normals, ContactModel(0.6), center_of_mass=np.zeros(3))
    base = epsilon_quality(w)
    assume(base.force_closure and base.q1 > 1e-6)
    rotation = ortho_group.rvs(6, random_state=rng.integers(2**31))
    rotated = epsilon_quality(w @ rotation.T)
    assert rotated.q1 == pytest.approx(base.q1, rel=1e-9)
    np.testing.assert_allclose(rotated.normal, rotation @ base.normal, atol=1e-7)
    order = rng.permutation(len(w))
    assert epsilon_quality(w[order]).q1 == pytest.approx(base.q1, rel=1e-12)
    assert epsilon_quality(scale * w).q1 == pytest.approx(scale * base.q1, rel=1e-9)


def test_degenerate_sets_follow_the_full_hull():
    empty = epsilon_quality(np.empty((0, 6)))
    assert (empty.q1, empty.force_closure, empty.offset, len(empty.subset)) == (
        0.0,
        False,
        -np.inf,
        0,
    )
    # two hard contacts: rank 5
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    pair = primitive_wrenches(p, -p / 0.05, ContactModel(0.8), center_of_mass=np.zeros(3))
    assert_same_as_hull(pair)
    # one contact, duplicates, a sliver below the rank tolerance
    single = primitive_wrenches(p[:1], -p[:1] / 0.05, ContactModel(0.5), center_of_mass=np.zeros(3))
    assert_same_as_hull(np.vstack([single, single]))
    assert_same_as_hull(cube(6) * np.array([1, 1, 1, 1, 1, 1e-13]))
    # all normals on one side: full rank, the origin outside
    rng = np.random.default_rng(0)
    up = rng.normal(size=(12, 3))
    up[:, 2] = -np.abs(up[:, 2]) - 0.5
    up /= np.linalg.norm(up, axis=1, keepdims=True)
    one_side = primitive_wrenches(0.04 * -up, up, ContactModel(0.3), center_of_mass=np.zeros(3))
    fast, full = assert_same_as_hull(one_side)
    assert full.is_full_dimensional and not fast.force_closure and fast.offset <= 0.0
    # duplicates change nothing and the subset indexes the input
    w = np.vstack([cube(6), cube(6)[:10]])
    e = epsilon_quality(w)
    assert e.q1 == pytest.approx(1.0) and np.all(e.subset < len(cube(6)))


def test_tolerance_decides_an_origin_near_a_facet():
    w = cube(6, 0.5, 0.5 - 1e-6)
    assert epsilon_quality(w).force_closure
    assert not epsilon_quality(w, tol=1e-5).force_closure
    assert epsilon_quality(w, tol=1e-5).q1 == 0.0 == WrenchHull(w, tol=1e-5).q1


def test_qhull_failure_falls_back_to_the_full_hull(monkeypatch):
    """Subset hulls that neither the compiled Quickhull nor Qhull can build."""
    from scipy.spatial import QhullError

    import workbench.grasp.epsilon as epsilon_module

    def failing(points, qhull_options=None):
        raise QhullError("QH6271 precision error")

    p, normals = shell_region(np.random.default_rng(1), 5)
    w = grasp_wrenches(p, normals, ContactModel(0.4), center_of_mass=np.zeros(3))
    expected = epsilon_quality(w)
    monkeypatch.setattr(epsilon_module, "ConvexHull", failing)
    monkeypatch.setattr(epsilon_module, "quickhull", lambda points: None)
    fallback = epsilon_quality(w)
    assert fallback.q1 == pytest.approx(expected.q1, rel=1e-12)
    assert fallback.force_closure == expected.force_closure
    assert np.array_equal(fallback.subset, WrenchHull(w).vertices)


def test_bad_arguments():
    with pytest.raises(ValueError):
        epsilon_quality(np.zeros(6))
    with pytest.raises(ValueError):
        epsilon_quality([[np.inf, 0.0]])
    with pytest.raises(ValueError):
        epsilon_quality(cube(2), rtol=0.0)
    with pytest.raises(ValueError):
        epsilon_quality(cube(2), tol=-1.0)
    with pytest.raises(ValueError):
        grasp_epsilon_quality(
            np.zeros((2, 3)),
            np.ones((2, 3)),
            ContactModel(0.4),
            center_of_mass=np.zeros(3),
            model="l2",
        )


def test_subset_hulls_refused_by_quickhull_are_built_by_qhull(monkeypatch):
    import workbench.grasp.epsilon as epsilon_module

    p, normals = sphere_contacts(np.random.default_rng(4), 30)
    w = grasp_wrenches(p, normals, ContactModel(0.4), center_of_mass=np.zeros(3))
    expected = WrenchHull(w)
    monkeypatch.setattr(epsilon_module, "quickhull", lambda points: None)
    fallback = epsilon_quality(w)
    assert fallback.q1 == pytest.approx(expected.q1, rel=1e-12)
    assert fallback.force_closure == expected.force_closure
