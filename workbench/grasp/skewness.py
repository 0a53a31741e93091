"""Skewness: misalignment of the palm with the object's principal axis (paper 002 Eq. 10).

References
----------
.. [1] Paper 002, Eq. 10 (after Balasubramanian et al., "Physical human
   interactive guidance", 2012).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_points, unit_rows


def principal_axis(inertia) -> np.ndarray:
    """Principal axis of inertia with the smallest moment (the long axis of an elongated body).

    Parameters
    ----------
    inertia : array_like, shape (3, 3)
        Symmetric inertia tensor.

    Returns
    -------
    numpy.ndarray, shape (3,)
        Unit eigenvector (its sign is arbitrary; skewness does not depend on it).
    """
    tensor = np.asarray(inertia, dtype=float)
    if tensor.shape != (3, 3) or not np.all(np.isfinite(tensor)):
        raise ValueError(f"inertia must be a finite (3, 3) matrix, got {tensor.shape}")
    if not np.allclose(tensor, tensor.T, rtol=1e-9, atol=1e-12 * np.abs(tensor).max()):
        raise ValueError("inertia must be symmetric")
    _, vectors = np.linalg.eigh(tensor)
    return vectors[:, 0]


def skewness(palm_normal, axis) -> float | np.ndarray:
    """Skewness ``Q2`` of paper 002 Eq. 10.

    With ``gamma = arccos(u . v)`` the angle between the palm normal ``v`` and
    the principal axis ``u``, the skewness is the distance from ``gamma`` to the
    nearest of 0, pi/2 and pi: ``gamma`` up to pi/4, ``pi/2 - gamma`` up to
    pi/2, ``gamma - pi/2`` up to 3 pi/4, ``pi - gamma`` beyond. It lies in
    [0, pi/4]; 0 is a hand aligned with, or square to, the axis.

    Parameters
    ----------
    palm_normal : array_like, shape (3,) or (n, 3)
        Unit vector perpendicular to the palm (normalised here).
    axis : array_like, shape (3,) or (n, 3)
        Object principal axis of inertia (normalised here), e.g. from
        :func:`principal_axis`.

    Returns
    -------
    float or numpy.ndarray
        Radians; an array for batched input.

    References
    ----------
    .. [1] Paper 002, Eq. 10.
    """
    single = np.ndim(palm_normal) == 1 and np.ndim(axis) == 1
    v = unit_rows(as_points(palm_normal, "palm_normal", allow_empty=False), "palm_normal")
    u = unit_rows(as_points(axis, "axis", allow_empty=False), "axis")
    v, u = np.broadcast_arrays(v, u)
    gamma = np.arccos(np.clip(np.sum(u * v, axis=1), -1.0, 1.0))
    quarter = np.pi / 4.0
    q = np.select(
        [gamma <= quarter, gamma <= 2 * quarter, gamma <= 3 * quarter],
        [gamma, np.pi / 2.0 - gamma, gamma - np.pi / 2.0],
        np.pi - gamma,
    )
    return float(q[0]) if single else q
