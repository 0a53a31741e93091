"""Minimum-jerk profiles: how a hand closes and how it carries an object.

Point-to-point human movements follow the minimum-jerk profile of Flash and
Hogan (1985): a movement from 0 to 1 over a normalised time ``tau`` in [0, 1]
has position ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`` with zero velocity and
acceleration at both ends. The glove generator closes every joint along it;
the iObject generator lifts, carries and places the can along it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["minimum_jerk", "minimum_jerk_acceleration", "phase"]


def phase(
    time_s: np.ndarray, start_s: np.ndarray | float, duration_s: np.ndarray | float
) -> np.ndarray:
    """Normalised time of a movement: ``(t - start) / duration`` clipped to [0, 1].

    Parameters
    ----------
    time_s
        Sample times, s; broadcast against ``start_s`` and ``duration_s``.
    start_s, duration_s
        Start and (positive) duration of the movement, s.

    Returns
    -------
    numpy.ndarray
        0 before the movement, 1 after it.

    Raises
    ------
    ValueError
        If a duration is not positive.
    """
    duration = np.asarray(duration_s, dtype=float)
    if not (duration > 0).all():
        raise ValueError("movement durations must be positive")
    return np.clip((np.asarray(time_s, dtype=float) - start_s) / duration, 0.0, 1.0)


def minimum_jerk(tau: np.ndarray | float) -> np.ndarray:
    """Minimum-jerk position ``10 tau^3 - 15 tau^4 + 6 tau^5`` of a unit movement.

    Parameters
    ----------
    tau
        Normalised time; values outside [0, 1] are clipped (before: 0, after: 1).

    Returns
    -------
    numpy.ndarray
        Fraction of the movement done, in [0, 1].

    References
    ----------
    Flash, T. and Hogan, N. (1985), "The coordination of arm movements: an
    experimentally confirmed mathematical model", J. Neurosci. 5(7), Eq. 2.
    """
    t = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    return t**3 * (10.0 + t * (-15.0 + 6.0 * t))


def minimum_jerk_acceleration(tau: np.ndarray | float) -> np.ndarray:
    """Second derivative ``60 tau - 180 tau^2 + 120 tau^3`` of :func:`minimum_jerk`.

    Multiply by ``distance / duration**2`` for an acceleration in m/s^2; the
    peak magnitude is ``10 / sqrt(3)`` (about 5.77) at ``tau = 1/2 -+ sqrt(3)/6``.

    Parameters
    ----------
    tau
        Normalised time; 0 outside [0, 1] (the hand is at rest).

    Returns
    -------
    numpy.ndarray
    """
    t = np.asarray(tau, dtype=float)
    inside = (t >= 0.0) & (t <= 1.0)
    return np.where(inside, 60.0 * t - 180.0 * t**2 + 120.0 * t**3, 0.0)
