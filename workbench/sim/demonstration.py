"""The thumb placement a demonstration gives the planner.

A motion-capture take of a thumb on an object (:mod:`workbench.geometry.body_frames`)
yields the thumb-pad point and thumb direction in the object frame; the
planner needs a point on the object's surface, its outward normal and a thumb
direction in the tangent plane (paper 003, Sec. 4.1 and 5.2). The rigid
bodies are found by their capture names (e.g. Motive's ``Thumb`` and
``Object``) in the recording's metadata (``extra["names"]``: column prefix
-> name), not by guessing column prefixes.

References
----------
.. [1] Paper 003, Sec. 4.1 (thumb position and direction ``u_h`` relative to
   the object) and 5.2 (OptiTrack capture of the thumb placement).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from numpy.typing import ArrayLike

from workbench.data import Recording
from workbench.geometry.body_frames import thumb_placement
from workbench.sim.surface import surface_points_normals

__all__ = ["DemonstratedPlacement", "body_prefix", "demonstrated_placement", "placement_errors"]


@dataclass(frozen=True)
class DemonstratedPlacement:
    """A thumb placement read from a demonstration, on the object's surface.

    Attributes
    ----------
    measured_m
        ``(3,)`` thumb-pad point as measured, object frame, m (NaN if never tracked).
    point_m
        ``(3,)`` closest point of the object's surface.
    normal
        ``(3,)`` outward unit normal there.
    direction
        ``(3,)`` measured thumb direction projected onto the tangent plane, unit.
    time_s
        The instant the placement was read.
    """

    measured_m: np.ndarray
    point_m: np.ndarray
    normal: np.ndarray
    direction: np.ndarray
    time_s: float

    @property
    def valid(self) -> bool:
        """Whether the take gave a placement with a usable (non-normal) direction."""
        return bool(np.all(np.isfinite(self.point_m)) and np.all(np.isfinite(self.direction)))


def body_prefix(recording: Recording, name: str) -> str:
    """Column prefix of the rigid body called ``name`` (case-insensitive) in the recording's metadata.

    Raises
    ------
    ValueError
        If no rigid body of that name is listed.
    """
    names = recording.meta.extra.get("names", {})
    for prefix, entry in names.items():
        if entry.get("type") == "Rigid Body" and str(entry.get("name", "")).lower() == name.lower():
            return prefix
    bodies = sorted(e.get("name") for e in names.values() if e.get("type") == "Rigid Body")
    raise ValueError(
        f"no rigid body named {name!r} in the recording metadata; rigid bodies: {bodies or 'none'}"
    )


def demonstrated_placement(
    recording: Recording,
    mesh: trimesh.Trimesh,
    *,
    thumb_body: str,
    object_body: str,
    contact_offset_m: ArrayLike,
    thumb_axis: ArrayLike,
    at_time_s: float | None = None,
) -> DemonstratedPlacement:
    """The thumb placement of one take, moved onto the object's surface.

    Parameters
    ----------
    recording
        Mocap recording with both rigid bodies.
    mesh
        The object's surface in its frame (the object body's frame), m.
    thumb_body, object_body
        Capture names of the rigid bodies (see :func:`body_prefix`).
    contact_offset_m, thumb_axis
        Thumb-body conventions (:func:`~workbench.geometry.body_frames.thumb_placement`).
    at_time_s
        Instant to read; None for the last sample where both are tracked.

    Returns
    -------
    DemonstratedPlacement
        NaN arrays where the bodies are never tracked together or the
        direction is parallel to the normal.
    """
    measured = thumb_placement(
        recording,
        body_prefix(recording, thumb_body),
        body_prefix(recording, object_body),
        at_time_s,
        contact_offset_m=contact_offset_m,
        thumb_axis=thumb_axis,
    )
    nan = np.full(3, np.nan)
    if not np.all(np.isfinite(measured.point_m)):
        return DemonstratedPlacement(measured.point_m, nan, nan.copy(), nan.copy(), measured.time_s)
    point, normal = surface_points_normals(mesh, measured.point_m)
    tangent = measured.direction - (measured.direction @ normal[0]) * normal[0]
    length = np.linalg.norm(tangent)
    direction = tangent / length if length > 1e-6 else nan
    return DemonstratedPlacement(measured.point_m, point[0], normal[0], direction, measured.time_s)


def placement_errors(
    measured_m: ArrayLike,
    point_m: ArrayLike,
    direction: ArrayLike,
    true_point_m: ArrayLike,
    true_direction: ArrayLike,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """How far recovered thumb placements lie from the true ones.

    Parameters
    ----------
    measured_m, point_m, direction : array_like, shape (n, 3)
        Recovered placements (:class:`DemonstratedPlacement`): measured point, point on the
        surface and thumb direction, object frame.
    true_point_m, true_direction : array_like, shape (n, 3)
        The true placements.

    Returns
    -------
    measured_error_mm, surface_error_mm, direction_error_deg : numpy.ndarray, shape (n,)
        Distances of the measured point and of the surface point to the true point, mm, and the
        angle between the directions, degrees.
    """
    true_point = np.asarray(true_point_m)
    measured_error = 1e3 * np.linalg.norm(np.asarray(measured_m) - true_point, axis=1)
    surface_error = 1e3 * np.linalg.norm(np.asarray(point_m) - true_point, axis=1)
    cosine = np.sum(np.asarray(direction) * np.asarray(true_direction), axis=1)
    return measured_error, surface_error, np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))
