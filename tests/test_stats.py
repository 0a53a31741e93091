"""Correlation of group means with a stratified bootstrap interval."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.stats import group_mean_correlation


def test_perfectly_linear_group_means():
    rng = np.random.default_rng(0)
    samples = [level + rng.normal(0, 0.01, 20) for level in (1.0, 2.0, 3.0, 4.0)]
    r, low, high = group_mean_correlation(samples, [2.0, 4.0, 6.0, 8.0], n_resamples=300)
    assert r == pytest.approx(1.0, abs=1e-3)
    assert 0.99 < low <= r <= high <= 1.0


def test_anticorrelated_and_noisy_groups_have_wide_intervals():
    rng = np.random.default_rng(1)
    samples = [rng.normal(level, 2.0, 6) for level in (3.0, 2.0, 1.0)]
    r, low, high = group_mean_correlation(samples, [1.0, 2.0, 3.0], n_resamples=300, seed=3)
    means = [s.mean() for s in samples]
    assert r == pytest.approx(np.corrcoef(means, [1, 2, 3])[0, 1])
    assert low < high and high - low > 0.1
    assert group_mean_correlation(samples, [1.0, 2.0, 3.0], n_resamples=300, seed=3) == (
        r,
        low,
        high,
    )


def test_constant_means_give_nan_and_bad_shapes_raise():
    r, low, high = group_mean_correlation([np.ones(3)] * 3, [1, 2, 3], n_resamples=50)
    assert np.isnan(r) and np.isnan(low) and np.isnan(high)
    with pytest.raises(ValueError):
        group_mean_correlation([np.ones(3)] * 2, [1, 2], n_resamples=50)
