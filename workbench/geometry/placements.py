"""Thumb placements on a tool's labelled region: a grid of heights and angles around its long axis.

The thumb-constrained planners take a set of thumb placements and the
direction the thumb must point at each (paper 000, Sec. 2.4 and Fig. 6: the
thumb may only be placed in a labelled area, with a direction given per
area). The tools of :mod:`workbench.geometry.tools` have their long axis
along ``z`` through the origin, so a region (a box feature such as
``thumb_region``) is swept by heights along ``z`` and angles about it. Each
placement is a point just outside the region's cross-section; the planner
moves it to the closest surface point.

References
----------
.. [1] Paper 000, Sec. 2.4 and Fig. 6 (labelled thumb areas and directions).
.. [2] Paper 003, Sec. 4.2 (thumb placements on the object surface).
"""

from __future__ import annotations

import numpy as np

__all__ = ["region_placements"]

THUMB_DIRECTIONS = ("around", "along")


def region_placements(
    region, n_along: int, n_around: int, *, thumb: str = "around", margin: float = 0.002
) -> tuple[np.ndarray, np.ndarray]:
    """Placements on a grid over a box region around the ``z`` axis.

    Parameters
    ----------
    region : array_like, shape (2, 3)
        Lower and upper corner of the region (object frame, m), e.g. a tool's
        ``thumb_region``.
    n_along : int
        Heights, evenly from the region's lower to its upper ``z`` (one: the middle).
    n_around : int
        Angles about ``z``, evenly over a full turn starting at ``+x``.
    thumb : {"around", "along"}
        Thumb direction: tangent to the circle about the axis (the fingers wrap
        the axis, as around a handle) or along ``+z``.
    margin : float
        Distance outside the region's cross-section at which the points are put, m.

    Returns
    -------
    points, directions : numpy.ndarray, shape (n_along * n_around, 3)
        Height-major order: all angles of the lowest height first.

    References
    ----------
    .. [1] Paper 000, Sec. 2.4 (thumb placement and direction constraints).
    """
    box = np.asarray(region, dtype=float)
    if box.shape != (2, 3) or not np.all(np.isfinite(box)) or np.any(box[0] > box[1]):
        raise ValueError(
            f"region must be a finite (2, 3) box with lower <= upper, got {box.tolist()}"
        )
    if n_along < 1 or n_around < 1:
        raise ValueError(f"n_along and n_around must be >= 1, got {n_along} and {n_around}")
    if thumb not in THUMB_DIRECTIONS:
        raise ValueError(f"thumb must be one of {THUMB_DIRECTIONS}, got {thumb!r}")
    if not margin >= 0:
        raise ValueError(f"margin must be >= 0, got {margin}")
    heights = (
        np.linspace(box[0, 2], box[1, 2], n_along) if n_along > 1 else np.array([box[:, 2].mean()])
    )
    angles = 2.0 * np.pi * np.arange(n_around) / n_around
    radius = float(np.max(np.abs(box[:, :2]))) + margin
    z, phi = np.meshgrid(heights, angles, indexing="ij")
    z, phi = z.ravel(), phi.ravel()
    points = np.column_stack([radius * np.cos(phi), radius * np.sin(phi), z])
    if thumb == "around":
        directions = np.column_stack([-np.sin(phi), np.cos(phi), np.zeros_like(phi)])
    else:
        directions = np.tile([0.0, 0.0, 1.0], (len(z), 1))
    return points, directions
