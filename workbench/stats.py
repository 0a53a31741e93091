"""Statistics shared by the studies: correlations with bootstrap intervals over recordings."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.stats


def group_mean_correlation(
    samples: Sequence[np.ndarray],
    reference: Sequence[float],
    *,
    n_resamples: int = 2000,
    confidence: float = 0.95,
    seed: int = 0,
) -> tuple[float, float, float]:
    """Pearson correlation of the groups' means with reference values, with a bootstrap interval.

    Each group (e.g. the recordings of one grasp type) is resampled on its own
    (a stratified bootstrap, ``scipy.stats.bootstrap`` with independent
    samples), its mean recomputed, and the correlation of the means with the
    reference values recomputed.

    Parameters
    ----------
    samples
        One array of per-recording values per group (at least 3 groups).
    reference
        One reference value per group (e.g. the mean Likert rating).
    n_resamples, confidence, seed
        Bootstrap settings (percentile interval).

    Returns
    -------
    r, low, high : float
        The correlation of the observed means and its interval; NaN where the
        means (or the reference) do not vary.
    """
    samples = [np.asarray(s, dtype=float) for s in samples]
    reference = np.asarray(reference, dtype=float)
    if len(samples) != len(reference) or len(samples) < 3:
        raise ValueError("need one reference value per group and at least 3 groups")

    def statistic(*groups: np.ndarray) -> float:
        means = np.array([g.mean() for g in groups])
        if np.ptp(means) == 0 or np.ptp(reference) == 0:
            return float("nan")
        return float(np.corrcoef(means, reference)[0, 1])

    r = statistic(*samples)
    if np.isnan(r) or any(s.size < 2 for s in samples):
        return r, float("nan"), float("nan")
    result = scipy.stats.bootstrap(
        tuple(samples),
        statistic,
        n_resamples=n_resamples,
        confidence_level=confidence,
        method="percentile",
        vectorized=False,
        random_state=np.random.default_rng(seed),
    )
    return r, float(result.confidence_interval.low), float(result.confidence_interval.high)
