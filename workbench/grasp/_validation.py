"""Argument checks shared by the grasp modules."""

from __future__ import annotations

import numpy as np


def as_points(values, name: str, dim: int = 3, *, allow_empty: bool = True) -> np.ndarray:
    """Return ``values`` as a finite float array of shape (n, dim).

    Parameters
    ----------
    values : array_like
        Input coordinates; a single point of shape (dim,) is promoted to (1, dim).
    name : str
        Argument name used in error messages.
    dim : int
        Required number of columns.
    allow_empty : bool
        Whether zero rows are accepted.

    Returns
    -------
    numpy.ndarray
        Array of shape (n, dim), dtype float64.
    """
    array = np.asarray(values, dtype=float)
    if array.ndim == 1 and array.size == dim:
        array = array.reshape(1, dim)
    if array.size == 0 and allow_empty:
        return np.empty((0, dim))
    if array.ndim != 2 or array.shape[1] != dim:
        raise ValueError(f"{name} must have shape (n, {dim}), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite")
    if array.shape[0] == 0 and not allow_empty:
        raise ValueError(f"{name} must not be empty")
    return array


def as_contacts(points, normals) -> tuple[np.ndarray, np.ndarray]:
    """Return contact points and normals as finite (n, 3) arrays of one shape.

    Parameters
    ----------
    points, normals : array_like, shape (n, 3)
        Contact points and their normals (not normalised here).

    Returns
    -------
    points, normals : numpy.ndarray, shape (n, 3)
    """
    p = as_points(points, "points")
    n = as_points(normals, "normals")
    if p.shape != n.shape:
        raise ValueError(f"points {p.shape} and normals {n.shape} must have the same shape")
    return p, n


def as_vector(values, name: str, dim: int = 3) -> np.ndarray:
    """Return ``values`` as a finite float vector of shape (dim,)."""
    array = np.asarray(values, dtype=float)
    if array.shape != (dim,):
        raise ValueError(f"{name} must have shape ({dim},), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite")
    return array


def unit_rows(vectors: np.ndarray, name: str) -> np.ndarray:
    """Normalise the rows of ``vectors``; a zero row is a ValueError."""
    norms = np.linalg.norm(vectors, axis=1, keepdims=True)
    if np.any(norms == 0.0):
        raise ValueError(f"{name} contains a zero vector")
    return vectors / norms


def check_positive(value: float, name: str, *, allow_zero: bool = False) -> float:
    """Return ``value`` as a float after checking its sign and finiteness."""
    value = float(value)
    if not np.isfinite(value) or value < 0.0 or (value == 0.0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} must be finite and {bound}, got {value}")
    return value
