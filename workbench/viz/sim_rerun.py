"""Rerun logging of simulated grasps: object, hand links, contacts with friction cones.

One scene per search or simulation, each in a recording of its own
(:meth:`~workbench.viz.rerun.StudyStream.demonstration`) under the root entity
``<root>`` (the studies use ``world``, :mod:`workbench.viz.rerun`):

- ``<root>/object`` (transform) and ``<root>/object/mesh`` (static mesh, object frame);
- ``<root>/hand/<link>`` (transform per link: ``palm``, ``F1_proximal`` ...)
  with static geometry ``<root>/hand/<link>/geometry`` in the link frame
  (the palm a cylinder, each finger link a capsule along its ``z`` axis, as
  in the generated URDF, :mod:`workbench.sim.urdf`);
- ``<root>/hand/contacts`` (points), ``<root>/hand/contacts/normals``
  (arrows along the inward normals) and ``<root>/hand/contacts/cones`` (the
  linearised friction cones drawn outside the surface, apex at the contact:
  the forces the finger can push with, :func:`workbench.grasp.friction_cone_edges`);
- ``/series/<value>`` scalars (epsilon of each candidate).

Search candidates go on the ``step`` sequence timeline (:func:`log_search`), a
grasp closing from the open hand on the ``closing`` timeline (:func:`log_closing`),
dynamic simulations on the ``time`` timeline (:class:`SimulationRecorder`,
the ``recorder`` of :func:`workbench.sim.simulate_grasp`). The hand's link
poses come from its motor values through :func:`workbench.sim.hand_link_poses`
(the coupled joints of paper 003 Eq. 9).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import rerun as rr
import rerun.blueprint as rrb
import trimesh
from scipy.spatial.transform import Rotation

from workbench.grasp import friction_cone_edges
from workbench.sim import HandSpec, hand_link_poses
from workbench.sim.closing import Contacts
from workbench.sim.dynamics import DynamicWorld
from workbench.sim.replay import record_configuration, record_distals, replay_grasps
from workbench.sim.trace import SimulationFrame, SimulationTrace, snapshot
from workbench.sim.world import SimObject
from workbench.viz.rerun import log_arrows, log_mesh, log_points

__all__ = [
    "SimulationRecorder",
    "blueprint",
    "cone_strips",
    "log_closing",
    "log_contacts",
    "log_hand_geometry",
    "log_hand_pose",
    "log_object",
    "log_replayed_search",
    "log_search",
    "log_transform",
]

#: Height of a drawn friction cone and length of a drawn normal, m.
CONE_HEIGHT_M = 0.015
OBJECT_COLOR = (170, 170, 190, 200)
HAND_COLOR = (90, 120, 200, 255)
CONTACT_COLOR = np.array([[230, 60, 40]], dtype=np.uint8)


def blueprint() -> rrb.Container:
    """The planning studies' views: object and hand with contacts and friction cones, epsilon per step."""
    return rrb.Horizontal(
        rrb.Spatial3DView(origin="/world", name="object, hand, contacts and friction cones"),
        rrb.TimeSeriesView(origin="/series", name="epsilon over the search steps"),
        column_shares=[3, 1],
    )


def log_transform(
    stream: rr.RecordingStream, entity: str, pose: np.ndarray, *, static: bool = False
) -> None:
    """Log a 4 x 4 pose as the entity's transform (scalar-last quaternion)."""
    pose = np.asarray(pose, dtype=float)
    stream.log(
        entity,
        rr.Transform3D(
            translation=pose[:3, 3],
            quaternion=rr.Quaternion(xyzw=Rotation.from_matrix(pose[:3, :3]).as_quat()),
        ),
        static=static,
    )


def log_object(
    stream: rr.RecordingStream,
    root: str,
    mesh: trimesh.Trimesh,
    *,
    pose: np.ndarray | None = None,
    color: Sequence[int] = OBJECT_COLOR,
) -> None:
    """Log the object's mesh (static, object frame) and, if given, a static object pose."""
    log_mesh(
        stream,
        f"{root}/object/mesh",
        mesh.vertices,
        mesh.faces,
        vertex_normals=mesh.vertex_normals,
        color=color,
    )
    if pose is not None:
        log_transform(stream, f"{root}/object", pose, static=True)


def log_hand_geometry(
    stream: rr.RecordingStream, root: str, hand: HandSpec, color: Sequence[int] = HAND_COLOR
) -> None:
    """Log the static link shapes of the hand, each in its link frame."""
    h = hand.palm_height
    stream.log(
        f"{root}/hand/palm/geometry",
        rr.Cylinders3D(
            lengths=[h],
            radii=[hand.palm_radius],
            centers=[[0.0, 0.0, h / 2]],
            colors=[color],
            fill_mode="solid",
        ),
        static=True,
    )
    for finger in hand.fingers:
        for part, length in (
            ("proximal", finger.proximal_length),
            ("distal", finger.distal_length),
        ):
            stream.log(
                f"{root}/hand/{finger.name}_{part}/geometry",
                rr.Capsules3D(
                    lengths=[length], radii=[hand.link_radius], colors=[color], fill_mode="solid"
                ),
                static=True,
            )


def log_hand_pose(
    stream: rr.RecordingStream,
    root: str,
    hand: HandSpec,
    wrist: np.ndarray,
    *,
    spread: float,
    thetas: Mapping[str, float],
    distals: Mapping[str, float] | None = None,
) -> None:
    """Log the transform of every hand link for one configuration at the current time.

    ``distals``: distal joint angles of fingers that broke away (others coupled).
    """
    poses = hand_link_poses(hand, wrist, spread=spread, thetas=thetas, distals=distals)
    for link, pose in poses.items():
        log_transform(stream, f"{root}/hand/{link}", pose)


def cone_strips(
    points: np.ndarray,
    normals: np.ndarray,
    mu: float,
    n_edges: int = 8,
    height: float = CONE_HEIGHT_M,
) -> list[np.ndarray]:
    """Line strips drawing each contact's linearised friction cone.

    The cone of contact ``i`` has its apex at ``points[i]`` and opens away
    from the object (along ``-normals[i]``): edge ``j`` ends at
    ``p - height * e_ij``, with ``e_ij`` the edges of
    :func:`workbench.grasp.friction_cone_edges` (unit normal component), so
    each edge makes the angle ``arctan(mu)`` with the normal.

    Parameters
    ----------
    points, normals
        ``(n, 3)`` contacts and inward unit normals.
    mu, n_edges
        Friction coefficient and edges of the pyramid.
    height
        Height of the drawn cone along the normal, m.

    Returns
    -------
    list of numpy.ndarray
        Per contact: one strip around the base (``n_edges + 1`` points,
        closed), then one two-point strip per edge (apex to base).
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    edges = friction_cone_edges(np.asarray(normals, dtype=float).reshape(-1, 3), mu, n_edges)
    strips = []
    for apex, cone in zip(points, edges):
        base = apex - height * cone
        strips.append(np.vstack([base, base[:1]]))
        strips.extend(np.stack([np.broadcast_to(apex, base.shape), base], axis=1))
    return strips


def log_contacts(
    stream: rr.RecordingStream,
    root: str,
    contacts: Contacts | None,
    *,
    mu: float,
    n_edges: int = 8,
    pose: np.ndarray | None = None,
) -> None:
    """Log contact points, inward normals and friction cones at the current time.

    Parameters
    ----------
    contacts
        The contacts (in the frame ``pose`` maps to the world; default the
        world frame); None or empty clears the entities.
    mu, n_edges
        Friction coefficient and edges of the drawn cones.
    pose
        ``(4, 4)`` transform applied to the contacts first (e.g. ``T_world_object``).
    """
    entity = f"{root}/hand/contacts"
    if contacts is None or len(contacts) == 0:
        for path in (entity, f"{entity}/normals", f"{entity}/cones"):
            stream.log(path, rr.Clear(recursive=False))
        return
    points, normals = np.asarray(contacts.points, float), np.asarray(contacts.normals, float)
    if pose is not None:
        points = points @ pose[:3, :3].T + pose[:3, 3]
        normals = normals @ pose[:3, :3].T
    log_points(
        stream, entity, points, labels=list(contacts.links), colors=CONTACT_COLOR, radii=0.002
    )
    log_arrows(
        stream, f"{entity}/normals", points - CONE_HEIGHT_M * normals, CONE_HEIGHT_M * normals
    )
    stream.log(
        f"{entity}/cones",
        rr.LineStrips3D(
            [s.astype(np.float32) for s in cone_strips(points, normals, mu, n_edges)], radii=0.0004
        ),
    )


def log_search(
    stream: rr.RecordingStream,
    root: str,
    hand: HandSpec,
    mesh: trimesh.Trimesh,
    candidates: pd.DataFrame,
    contacts: Sequence[Contacts],
    *,
    mu: float,
    n_edges: int = 8,
    value: str = "epsilon",
    first_step: int = 0,
) -> int:
    """Log candidates of a search, one per step of the ``step`` timeline.

    Parameters
    ----------
    root
        Scene root of this search.
    hand, mesh
        The hand and the object's surface (object frame = world frame).
    candidates
        Planner rows in the order to show them.
    contacts
        Their contacts (``.contacts`` of :func:`workbench.sim.replay.replay_grasps`), one per row.
    mu, n_edges
        Friction cone drawn at each contact.
    value
        Column logged as a scalar series ``/series/<value>``.
    first_step
        Step of the first candidate.

    Returns
    -------
    int
        The step after the last one logged.
    """
    if len(contacts) != len(candidates):
        raise ValueError(f"{len(contacts)} contact sets for {len(candidates)} candidates")
    log_object(stream, root, mesh, pose=np.eye(4))
    log_hand_geometry(stream, root, hand)
    step = first_step
    for (_, record), touching in zip(candidates.iterrows(), contacts):
        stream.set_time("step", sequence=step)
        wrist, spread, thetas = record_configuration(record, hand)
        distals = record_distals(record, hand)
        log_hand_pose(stream, root, hand, wrist, spread=spread, thetas=thetas, distals=distals)
        log_contacts(stream, root, touching, mu=mu, n_edges=n_edges)
        stream.log(f"series/{value}", rr.Scalars([float(record[value])]))
        step += 1
    return step


def log_closing(
    stream: rr.RecordingStream,
    root: str,
    hand: HandSpec,
    record: pd.Series,
    contacts: Contacts | None,
    *,
    mu: float,
    n_edges: int = 8,
    n_steps: int = 12,
) -> None:
    """Log a grasp closing, step by step on the ``closing`` timeline, from the open hand to the planned one.

    The wrist and spread stay at the planned values; every finger's motor
    value rises from the open limit (``hand.theta_limits[0]``) at the same
    speed and stops at its planned value, where it touches the object.
    :func:`workbench.sim.closing.close_hand` closes the fingers one after
    another, but they do not collide with each other, so closing them together
    reaches the same configuration. The contacts, their normals and friction
    cones appear at the last step.

    Parameters
    ----------
    record
        The planner row (:func:`workbench.sim.replay.record_configuration`).
    contacts
        Its contacts (e.g. replayed, :func:`workbench.sim.replay.replay_grasps`).
    mu, n_edges
        Friction cone drawn at each contact.
    n_steps
        Steps from open to closed (the last one is the planned configuration).
    """
    wrist, spread, thetas = record_configuration(record, hand)
    start = hand.theta_limits[0]
    widest = max(theta - start for theta in thetas.values())
    for step, opened in enumerate(np.linspace(0.0, widest, n_steps)):
        stream.set_time("closing", sequence=step)
        closing = {f: min(start + opened, theta) for f, theta in thetas.items()}
        log_hand_pose(stream, root, hand, wrist, spread=spread, thetas=closing)
        log_contacts(
            stream, root, contacts if step == n_steps - 1 else None, mu=mu, n_edges=n_edges
        )


def log_replayed_search(
    stream: rr.RecordingStream,
    root: str,
    hand: HandSpec,
    obj: SimObject,
    candidates: pd.DataFrame,
    *,
    mu: float,
    n_edges: int = 8,
) -> int:
    """:func:`log_search` of planner rows whose contacts are found by replaying them on ``obj``.

    Parameters
    ----------
    root
        Scene root of this search.
    hand, obj
        The hand and the object the rows were planned on (object frame = world frame).
    candidates
        Planner rows in the order to show them (:func:`workbench.sim.replay.replay_grasps`).
    mu, n_edges
        Friction cone drawn at each contact.

    Returns
    -------
    int
        The step after the last one logged.
    """
    closed = replay_grasps(obj, [r for _, r in candidates.iterrows()], hand=hand)
    return log_search(
        stream,
        root,
        hand,
        obj.mesh,
        candidates,
        [g.contacts for g in closed],
        mu=mu,
        n_edges=n_edges,
    )


class SimulationRecorder:
    """Recorder for :func:`workbench.sim.simulate_grasp`: logs a dynamic simulation on the ``time`` timeline.

    At each call (or each frame of a :class:`~workbench.sim.trace.SimulationTrace`
    given to :meth:`replay`): the object's pose, every hand link's pose (from the
    measured motor values and spread) and the hand-object contacts with their
    friction cones, in the world frame (the table top is ``z = 0``).

    Parameters
    ----------
    stream
        The recording stream.
    root
        Scene root of this simulation.
    mu, n_edges
        Friction cone drawn at each contact.
    time_offset_s
        Added to the simulation time (to lay several runs end to end).
    """

    def __init__(
        self,
        stream: rr.RecordingStream,
        root: str,
        *,
        mu: float,
        n_edges: int = 8,
        time_offset_s: float = 0.0,
    ):
        self.stream, self.root, self.mu, self.n_edges = stream, root, mu, n_edges
        self.time_offset_s = float(time_offset_s)
        self.calls = 0

    def __call__(self, time_s: float, world: DynamicWorld) -> None:
        self.log(snapshot(time_s, world), world.hand.hand, world.obj_spec.mesh)

    def replay(self, trace: SimulationTrace, hand: HandSpec, mesh: trimesh.Trimesh) -> None:
        """Log every frame of a simulation traced elsewhere (``hand`` and ``mesh``: what it simulated)."""
        for frame in trace.frames:
            self.log(frame, hand, mesh)

    def log(self, frame: SimulationFrame, hand: HandSpec, mesh: trimesh.Trimesh) -> None:
        """Log one frame; the first also logs the object's mesh and the hand's link geometry."""
        stream = self.stream
        if self.calls == 0:
            log_object(stream, self.root, mesh)
            log_hand_geometry(stream, self.root, hand)
        self.calls += 1
        stream.set_time("time", duration=self.time_offset_s + frame.time_s)
        log_transform(stream, f"{self.root}/object", frame.object_pose)
        log_hand_pose(
            stream,
            self.root,
            hand,
            frame.hand_pose,
            spread=frame.spread,
            thetas=frame.thetas,
            distals=frame.distals,
        )
        points = frame.contact_points
        log_contacts(
            stream,
            self.root,
            Contacts(points, frame.contact_normals, ("hand",) * len(points), np.zeros(len(points))),
            mu=self.mu,
            n_edges=self.n_edges,
            pose=frame.object_pose,
        )
