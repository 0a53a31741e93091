"""Phases of a tactile movement: when the object is held, and how fast a signal rises.

The held part of a movement (paper 004 analyses the grasp while the object is
carried between the two marks) is found from the frame's total pressure by a
documented rule, :func:`held_frames`; :func:`rise_time` measures how fast a
measure such as Q1 builds up after contact onset (paper 004 Fig. 7).
"""

from __future__ import annotations

import numpy as np


def held_frames(total_pressure: np.ndarray, fraction: float = 0.8) -> np.ndarray:
    """Frames of the hold: the longest run with total pressure ≥ ``fraction`` of its maximum.

    Parameters
    ----------
    total_pressure
        Sum of the tactels' pressures in every frame, shape ``(T,)``.
    fraction
        Share of the maximum that counts as held, in (0, 1].

    Returns
    -------
    numpy.ndarray
        Indices of the frames of the longest contiguous run above the threshold
        (empty when no tactel is ever pressed).
    """
    if not 0 < fraction <= 1:
        raise ValueError(f"fraction must be in (0, 1], got {fraction}")
    total = np.asarray(total_pressure, dtype=float)
    peak = total.max(initial=0.0)
    if peak <= 0:
        return np.empty(0, dtype=int)
    above = np.concatenate([[0], (total >= fraction * peak).astype(np.int8), [0]])
    edges = np.flatnonzero(np.diff(above))
    starts, stops = edges[::2], edges[1::2]
    longest = int(np.argmax(stops - starts))
    return np.arange(starts[longest], stops[longest])


def rise_time(
    time_s: np.ndarray, values: np.ndarray, *, low: float = 0.1, high: float = 0.9
) -> float:
    """Time for ``values`` to rise from ``low`` to ``high`` of their plateau (10-90 % rise time).

    The plateau is the median of the values at or above half their maximum
    (robust to a brief overshoot); the rise runs from the first sample after
    the last one below ``low * plateau`` that precedes the first sample at or
    above ``high * plateau``, to that sample.

    Returns
    -------
    float
        Seconds; NaN when the values never rise above zero.
    """
    t = np.asarray(time_s, dtype=float)
    v = np.nan_to_num(np.asarray(values, dtype=float))
    peak = v.max(initial=0.0)
    if peak <= 0:
        return float("nan")
    plateau = float(np.median(v[v >= 0.5 * peak]))
    top = int(np.argmax(v >= high * plateau))
    below = np.flatnonzero(v[:top] < low * plateau)
    bottom = int(below[-1]) + 1 if below.size else 0
    return float(t[top] - t[bottom])
