"""Rerun logging of the task studies: the tool and its task wrenches over time, the hand's contacts, the arm.

Entity tree (one per task, under a root such as ``/world/<task>``):

- ``<root>/tool``: the tool's pose (a transform per sample on the ``time``
  timeline); ``<root>/tool/mesh`` its surface, logged once in the tool frame;
  ``<root>/tool/wrench`` the task force at the centre of mass as an arrow in
  the tool frame, per sample;
- ``<root>/tool/contacts``: a chosen grasp's contacts and inward normals, in
  the tool frame, so they move with the tool;
- ``<root>/arm/links``: the arm as a polyline through its link origins, per
  sample; ``<root>/arm/tool`` (and ``.../mesh``) the tool it carries.
- ``/series/<task>/force``: the task force components over time.
"""

from __future__ import annotations

import numpy as np
import rerun as rr

from workbench.viz.rerun import log_arrows, log_line_strips, log_mesh, log_points, log_time_series

#: Arrow length per newton of task force, m/N (a 10 N force draws a 5 cm arrow).
FORCE_ARROW_M_PER_N = 0.005


def _log_pose(
    stream: rr.RecordingStream, entity: str, position: np.ndarray, quaternion: np.ndarray
) -> None:
    stream.log(
        entity,
        rr.Transform3D(
            translation=np.asarray(position, dtype=np.float32),
            quaternion=rr.Quaternion(xyzw=np.asarray(quaternion, dtype=np.float32)),
        ),
    )


def log_tool_motion(
    stream: rr.RecordingStream,
    entity: str,
    vertices: np.ndarray,
    faces: np.ndarray,
    time_s: np.ndarray,
    positions: np.ndarray,
    quaternions: np.ndarray,
    center_of_mass: np.ndarray,
    wrenches: np.ndarray | None = None,
    *,
    arrow_m_per_n: float = FORCE_ARROW_M_PER_N,
    series: str | None = None,
) -> None:
    """Log the tool's mesh once and its pose (and task force) at every sample.

    Parameters
    ----------
    entity
        The tool's entity (``/world/<task>/tool``).
    vertices, faces
        The tool's mesh in the tool frame.
    time_s, positions, quaternions
        Samples, ``(T,)``, ``(T, 3)``, ``(T, 4)``.
    center_of_mass
        ``(3,)`` in the tool frame, where the force arrows start.
    wrenches
        ``(T, 6)`` task wrenches in the tool frame (N, N·m), or None.
    arrow_m_per_n
        Arrow length per newton.
    series
        Entity of the force series (default none).
    """
    log_mesh(stream, f"{entity}/mesh", vertices, faces, color=[170, 170, 190, 255])
    com = np.asarray(center_of_mass, dtype=float)[None, :]
    for i, t in enumerate(np.asarray(time_s, dtype=float)):
        stream.set_time("time", duration=float(t))
        _log_pose(stream, entity, positions[i], quaternions[i])
        if wrenches is not None:
            log_arrows(
                stream,
                f"{entity}/wrench",
                com,
                arrow_m_per_n * np.asarray(wrenches[i : i + 1, :3]),
                colors=np.array([[220, 60, 40]], dtype=np.uint8),
            )
    if wrenches is not None and series is not None:
        log_time_series(
            stream, series, time_s, np.asarray(wrenches)[:, :3], names=["Fx", "Fy", "Fz"]
        )


def log_task_demonstration(
    stream: rr.RecordingStream, task: str, tool, demo, stride: int = 1
) -> None:
    """Log one demonstration of a tool task: the tool at ``world/<task>/tool``, its force series.

    Parameters
    ----------
    task
        The task's name, the entity under ``world/`` and ``series/``.
    tool
        The tool, with ``mesh`` and ``center_mass`` (e.g. a
        :class:`~workbench.geometry.RigidObject`).
    demo
        The demonstration, with ``time_s``, ``positions``, ``quaternions`` and
        ``disturbances`` per sample (a task demonstration or a task motion).
    stride
        Log every ``stride``-th sample.
    """
    log_tool_motion(
        stream,
        f"world/{task}/tool",
        tool.mesh.vertices,
        tool.mesh.faces,
        demo.time_s[::stride],
        demo.positions[::stride],
        demo.quaternions[::stride],
        tool.center_mass,
        demo.disturbances[::stride],
        series=f"series/{task}/force",
    )


def log_contacts(
    stream: rr.RecordingStream,
    entity: str,
    points: np.ndarray,
    normals: np.ndarray,
    *,
    normal_length_m: float = 0.02,
    label: str | None = None,
) -> None:
    """Log a grasp's contacts and their inward normals (static, in the frame of the parent entity)."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    normals = np.asarray(normals, dtype=float).reshape(-1, 3)
    labels = None if label is None else [label] * len(points)
    log_points(
        stream,
        entity,
        points,
        labels=labels,
        radii=0.002,
        colors=np.array([[40, 120, 230]], dtype=np.uint8),
        static=True,
    )
    log_arrows(
        stream,
        f"{entity}/normals",
        points - normal_length_m * normals,
        normal_length_m * normals,
        static=True,
    )


def log_arm_motion(
    stream: rr.RecordingStream,
    entity: str,
    time_s: np.ndarray,
    link_positions: np.ndarray,
    tool_positions: np.ndarray,
    tool_quaternions: np.ndarray,
    vertices: np.ndarray,
    faces: np.ndarray,
) -> None:
    """Log the arm executing a tool motion: its link polyline and the carried tool per sample.

    Parameters
    ----------
    entity
        The arm's entity (``/world/<task>/arm/<grasp>``).
    time_s
        ``(T,)`` sample times.
    link_positions
        ``(T, n_links, 3)`` link origins (:func:`~workbench.sim.task_execution.arm_link_positions`).
    tool_positions, tool_quaternions
        The tool's poses in the arm's base frame.
    vertices, faces
        The tool's mesh in the tool frame.
    """
    log_mesh(stream, f"{entity}/tool/mesh", vertices, faces, color=[170, 170, 190, 255])
    for i, t in enumerate(np.asarray(time_s, dtype=float)):
        stream.set_time("time", duration=float(t))
        log_line_strips(
            stream,
            f"{entity}/links",
            [link_positions[i]],
            radii=0.01,
            colors=np.array([[90, 90, 90]], dtype=np.uint8),
        )
        _log_pose(stream, f"{entity}/tool", tool_positions[i], tool_quaternions[i])
