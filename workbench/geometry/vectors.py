"""Checked operations on single 3-vectors."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["unit_vector"]


def unit_vector(vector: ArrayLike, name: str = "vector") -> np.ndarray:
    """The direction of a 3-vector: ``vector / |vector|``.

    Parameters
    ----------
    vector
        Three numbers.
    name
        What the vector is, for the error messages (``"thumb_axis"``, ``"normal"``).

    Returns
    -------
    numpy.ndarray
        ``(3,)`` float array of unit length.

    Raises
    ------
    ValueError
        If ``vector`` is not three finite numbers, or is the zero vector.
    """
    v = np.asarray(vector, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be three finite numbers, got {vector!r}")
    norm = np.linalg.norm(v)
    if norm == 0:
        raise ValueError(f"{name} must not be the zero vector")
    return v / norm
