"""Trajectory collections: validation, pooling and the TrajectorySet used across folds."""

import pickle

import numpy as np
import pandas as pd
import pytest
from joblib import Parallel, delayed
from sklearn.model_selection import LeaveOneGroupOut
from sklearn.utils import _safe_indexing

from workbench.recognition import TrajectorySet, check_trajectories, pool_trajectories


def trajectories(seed=0, n=9, dim=4):
    rng = np.random.default_rng(seed)
    return [rng.uniform(size=(int(rng.integers(1, 30)), dim)) for _ in range(n)]


def test_inputs_of_every_accepted_form():
    assert [t.shape for t in check_trajectories(np.zeros((3, 2)))] == [(1, 2)] * 3
    assert [t.shape for t in check_trajectories(np.zeros((3, 5, 2)))] == [(5, 2)] * 3
    assert [t.shape for t in check_trajectories([[0, 1], [2, 3]])] == [(1, 2)] * 2
    assert [t.shape for t in check_trajectories(pd.DataFrame(np.zeros((2, 3))))] == [(1, 3)] * 2
    mixed = check_trajectories([np.zeros((2, 3), dtype=np.float32), np.ones((4, 3), dtype=int)])
    assert all(t.dtype == np.float64 and t.flags.c_contiguous for t in mixed)
    with pytest.raises(ValueError, match="Reshape"):
        check_trajectories(np.zeros(3))
    with pytest.raises(ValueError, match="2-D"):
        check_trajectories([np.zeros((2, 2, 2))])
    with pytest.raises(ValueError, match="infinity"):
        check_trajectories([np.array([[np.inf]])])


def test_pooling_round_trip():
    sets = trajectories()
    pool = pool_trajectories(sets)
    assert pool.n_sets == len(sets) and len(pool.points) == sum(map(len, sets))
    for original, back in zip(sets, pool.split(pool.points)):
        np.testing.assert_array_equal(original, back)
    np.testing.assert_array_equal(np.bincount(pool.owner), [len(s) for s in sets])


def test_trajectory_set_moments_equal_those_of_the_pooled_samples():
    sets = trajectories(1)
    data = TrajectorySet(sets)
    for index in (np.arange(len(sets)), np.array([0, 3, 4]), np.array([8])):
        pooled = np.concatenate([sets[i] for i in index])
        mean, variance = data[index].sample_moments()
        np.testing.assert_allclose(mean, pooled.mean(axis=0), rtol=1e-12)
        np.testing.assert_allclose(variance, pooled.var(axis=0), rtol=1e-10, atol=1e-15)
        np.testing.assert_array_equal(data[index].pooled().points, pooled)


def test_trajectory_set_indexing_shares_the_pool_and_works_with_scikit_learn():
    sets = trajectories(2)
    data = TrajectorySet(sets)
    assert len(data) == len(sets) and data.shape == (len(sets),) and data.n_features == 4
    np.testing.assert_array_equal(data[3], sets[3])
    assert np.shares_memory(data[3], data[np.array([2, 3])][1])
    groups = np.arange(len(sets)) % 3
    for train, _test in LeaveOneGroupOut().split(data, groups=groups):
        subset = _safe_indexing(data, train)
        assert isinstance(subset, TrajectorySet) and len(subset) == len(train)
        for position, i in enumerate(train):
            np.testing.assert_array_equal(subset[position], sets[i])
    with pytest.raises(IndexError):
        data[np.array([], dtype=int)]
    with pytest.raises(IndexError):
        data[len(sets)]
    with pytest.raises(ValueError, match="features"):
        check_trajectories(data, n_features=3)


def final_samples(items, calls):
    calls.append(len(items))
    return np.stack([item[-1] for item in items])


def test_per_trajectory_arrays_are_computed_once_and_equal_those_of_the_subset():
    sets = trajectories(3)
    data, calls = TrajectorySet(sets), []
    for index in (np.array([4, 0, 4]), np.arange(len(sets)), np.array([8])):
        np.testing.assert_array_equal(
            data[index].per_trajectory("final", lambda items: final_samples(items, calls)),
            np.stack([sets[i][-1] for i in index]),
        )
    assert calls == [len(sets)]  # the pool's, once
    copied = pickle.loads(pickle.dumps(data[np.array([2])]))  # a set with its arrays pickles
    np.testing.assert_array_equal(copied.per_trajectory("final", None), [sets[2][-1]])
    threaded, calls = TrajectorySet(sets), []
    together = Parallel(n_jobs=4, prefer="threads")(
        delayed(threaded[np.array([i])].per_trajectory)(
            "final", lambda items: final_samples(items, calls)
        )
        for i in range(len(sets))
    )
    assert calls == [len(sets)]
    np.testing.assert_array_equal(np.concatenate(together), [s[-1] for s in sets])
