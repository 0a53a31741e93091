"""Pose-deviation score of a grasped object (paper 002 Eq. 11-12).

After a simulated or real grasp the object's pose relative to the hand is
compared with a reference (e.g. the pose before closing). The deviations are

    delta_p = ||p - p_ref||,      delta_o = arccos |q_ref . q|,

with ``delta_o`` in [0, pi/2] (half the angle of the relative rotation), and each
is turned into a score ``1 - delta / Delta`` below the user's limit ``Delta`` and 0
beyond it.

References
----------
.. [1] Paper 002, Eq. 11-12 (after Kim et al., 2012).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from ._validation import as_points, check_positive


def pose_deviation(
    position, orientation, reference_position, reference_orientation
) -> tuple[np.ndarray, np.ndarray]:
    """Position and orientation deviations ``(delta_p, delta_o)`` of paper 002 Eq. 12.

    Parameters
    ----------
    position, reference_position : array_like, shape (3,) or (n, 3)
        Object positions relative to the hand, m.
    orientation, reference_orientation : array_like, shape (4,) or (n, 4)
        Unit quaternions (x, y, z, w) of the object relative to the hand
        (normalised here).

    Returns
    -------
    delta_p, delta_o : numpy.ndarray, shape (n,)
        Metres and radians; ``delta_o = arccos |q_ref . q|``, computed as half
        the magnitude of the relative rotation, which is the same angle and is
        accurate near zero.
    """
    p = as_points(position, "position", allow_empty=False)
    p_ref = as_points(reference_position, "reference_position", allow_empty=False)
    q = as_points(orientation, "orientation", dim=4, allow_empty=False)
    q_ref = as_points(reference_orientation, "reference_orientation", dim=4, allow_empty=False)
    if np.any(np.linalg.norm(q, axis=1) == 0) or np.any(np.linalg.norm(q_ref, axis=1) == 0):
        raise ValueError("orientations must be non-zero quaternions")
    count = max(len(p), len(p_ref), len(q), len(q_ref))
    try:
        p, p_ref, q, q_ref = (np.broadcast_to(x, (count, x.shape[1])) for x in (p, p_ref, q, q_ref))
    except ValueError as error:
        raise ValueError(
            "positions and orientations must have 1 or the same number of rows"
        ) from error
    delta_p = np.linalg.norm(p - p_ref, axis=1)
    delta_o = np.atleast_1d(
        (Rotation.from_quat(q_ref).inv() * Rotation.from_quat(q)).magnitude() / 2.0
    )
    return delta_p, delta_o


def deviation_score(deviation, limit: float) -> np.ndarray:
    """Score ``1 - delta / Delta`` for ``delta < Delta`` and 0 otherwise (paper 002 Eq. 11).

    Parameters
    ----------
    deviation : array_like
        Non-negative deviations ``delta``.
    limit : float
        ``Delta > 0``, in the units of ``deviation``.
    """
    d = np.asarray(deviation, dtype=float)
    if np.any(d < 0.0) or not np.all(np.isfinite(d)):
        raise ValueError("deviation must be finite and >= 0")
    limit = check_positive(limit, "limit")
    return np.clip(1.0 - d / limit, 0.0, None)


def pose_deviation_score(
    position,
    orientation,
    reference_position,
    reference_orientation,
    *,
    position_limit: float,
    orientation_limit: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Position and orientation scores of paper 002 Eq. 11-12.

    Parameters
    ----------
    position, orientation, reference_position, reference_orientation
        See :func:`pose_deviation`.
    position_limit : float
        ``Delta_p``, m.
    orientation_limit : float
        ``Delta_o``, rad (at most pi/2 is meaningful).

    Returns
    -------
    score_p, score_o : numpy.ndarray, shape (n,)
        In [0, 1]; 1 is no deviation.
    """
    delta_p, delta_o = pose_deviation(
        position, orientation, reference_position, reference_orientation
    )
    return deviation_score(delta_p, position_limit), deviation_score(delta_o, orientation_limit)
