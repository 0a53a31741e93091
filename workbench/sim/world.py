"""pybullet worlds: a hand, an object and (for dynamics) a table.

Everything here runs in a DIRECT (headless) pybullet client that the caller
owns: :class:`GraspWorld` connects on entry and always disconnects on exit, so
each worker process of a sweep builds its own; :func:`planning_world` keeps a
few static worlds open per thread for the work items that plan on the same
object. The object's frame is the world frame in the static worlds used for
planning, so poses returned there are object-frame poses.

* :class:`SimObject` is a picklable description of a rigid object for the
  engine (mesh, mass, centre of mass, principal inertia), built from a
  :class:`~workbench.geometry.RigidObject`. The engine body's frame is the
  principal frame (origin at the centre of mass, axes the principal axes),
  so pybullet's base pose, which is the inertial frame's, needs no offset.
* :class:`HandBody` loads the generated URDF and realises the couplings that
  pybullet ignores: the spreading fingers share one spread value and every
  distal joint is set (kinematics) or driven (dynamics) at ``b / a`` of its
  proximal joint (paper 003, Eq. 9).

Pitfalls handled: object and hand shapes get a zero collision margin
(pybullet's default inflates them by 1 mm); mesh files for multi-piece objects are named
by content hash (pybullet caches shapes by file name); default joint motors
are switched off before dynamic driving.

References
----------
.. [1] Paper 003, Eq. 9; paper 002, Sec. 4 (dynamic grasp simulation).
"""

from __future__ import annotations

import contextlib
import hashlib
import threading
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from workbench.geometry import RigidObject, pose_matrix
from workbench.geometry.mesh_proximity import MeshProximity
from workbench.sim.cache import cached_file
from workbench.sim.decomposition import convex_pieces, reduce_hull
from workbench.sim.engine import pybullet as p
from workbench.sim.hand_spec import HandSpec
from workbench.sim.urdf import hand_urdf_path, joint_name, link_name

__all__ = [
    "OPEN_WORLDS_KEPT",
    "GraspWorld",
    "HandBody",
    "ObjectBody",
    "SimObject",
    "close_planning_worlds",
    "matrix_to_pose",
    "planning_world",
]

PALM_LINK = -1


def matrix_to_pose(matrix: np.ndarray) -> tuple[list[float], list[float]]:
    """Position and (x, y, z, w) quaternion lists of a 4 x 4 transform (lists, as pybullet wants)."""
    return list(map(float, matrix[:3, 3])), list(
        map(float, Rotation.from_matrix(matrix[:3, :3]).as_quat())
    )


@dataclass(frozen=True, eq=False)
class SimObject:
    """A rigid object as the physics engine needs it (picklable).

    Attributes
    ----------
    name
        Object name.
    mesh
        Surface in the object frame, m.
    mass
        kg.
    center_mass
        ``(3,)`` m, object frame.
    principal_inertia
        ``(3,)`` principal moments, kg m^2.
    principal_axes
        ``(3, 3)``; row ``i`` is the axis of ``principal_inertia[i]`` (object frame).
    pieces
        Convex pieces in the object frame (:func:`convex_pieces`).
    """

    name: str
    mesh: trimesh.Trimesh
    mass: float
    center_mass: np.ndarray
    principal_inertia: np.ndarray
    principal_axes: np.ndarray
    pieces: tuple[trimesh.Trimesh, ...]

    @classmethod
    def from_rigid(
        cls,
        obj: RigidObject,
        *,
        method: str = "auto",
        sectors: int = 32,
        max_hull_vertices: int | None = None,
    ) -> SimObject:
        """Adapter from :class:`~workbench.geometry.RigidObject`.

        Parameters
        ----------
        obj
            The object.
        method, sectors
            Convex decomposition (:func:`convex_pieces`).
        max_hull_vertices
            Thin every piece to at most this many vertices
            (:func:`reduce_hull`) for faster collision queries; None keeps the
            pieces exact. The mesh used for normals and placements is not changed.
        """
        pieces = convex_pieces(obj.mesh, method=method, sectors=sectors)
        if max_hull_vertices is not None:
            pieces = [reduce_hull(piece, max_hull_vertices)[0] for piece in pieces]
        return cls(
            obj.name,
            obj.mesh,
            float(obj.mass),
            np.array(obj.center_mass),
            np.array(obj.principal_inertia),
            np.array(obj.principal_axes),
            tuple(pieces),
        )

    def scaled(self, factor: float, about=None) -> SimObject:
        """The object scaled by ``factor`` about a point (default its centre of mass), at the same density.

        Mass scales with ``factor**3`` and inertia with ``factor**5``; the
        centre of mass moves with the scaling.
        """
        factor = float(factor)
        if not np.isfinite(factor) or factor <= 0:
            raise ValueError(f"factor must be positive, got {factor!r}")
        fixed = self.center_mass if about is None else np.asarray(about, dtype=float)
        transform = np.eye(4)
        transform[:3, :3] *= factor
        transform[:3, 3] = (1 - factor) * fixed
        return replace(
            self,
            mesh=self.mesh.copy().apply_transform(transform),
            mass=self.mass * factor**3,
            center_mass=fixed + factor * (self.center_mass - fixed),
            principal_inertia=self.principal_inertia * factor**5,
            pieces=tuple(piece.copy().apply_transform(transform) for piece in self.pieces),
        )

    def __getstate__(self) -> dict:
        """The fields with the meshes copied without their caches.

        A trimesh cache holds an r-tree of the triangles once a proximity query
        has run, and an r-tree does not survive pickling: in the process that
        unpickles it, ``trimesh.proximity.closest_point`` finds no triangle and
        fails. Copies rebuild their caches where they are used (a worker process),
        and so does :attr:`proximity`, which holds the r-tree.
        """
        state = dict(self.__dict__)
        state.pop("proximity", None)
        state["mesh"] = self.mesh.copy()
        state["pieces"] = tuple(piece.copy() for piece in self.pieces)
        return state

    @property
    def body_from_object(self) -> np.ndarray:
        """``T_object_body``: the principal frame (engine body frame) in the object frame."""
        axes = self.principal_axes.T.copy()
        if np.linalg.det(axes) < 0:
            axes[:, 2] *= -1
        out = np.eye(4)
        out[:3, :3] = axes
        out[:3, 3] = self.center_mass
        return out

    @cached_property
    def fingerprint(self) -> str:
        """A digest of everything the engine is given: name, mesh, pieces and mass properties."""
        digest = hashlib.sha256(f"{self.name}|{len(self.pieces)}".encode())
        for mesh in (self.mesh, *self.pieces):
            digest.update(np.array([*mesh.vertices.shape, *mesh.faces.shape], np.int64).tobytes())
            digest.update(np.ascontiguousarray(mesh.vertices, dtype=float).tobytes())
            digest.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
        for values in (
            [self.mass],
            self.center_mass,
            self.principal_inertia,
            self.principal_axes,
        ):
            digest.update(np.ascontiguousarray(values, dtype=float).tobytes())
        return digest.hexdigest()

    @cached_property
    def proximity(self) -> MeshProximity:
        """Closest-point queries on :attr:`mesh`, built on first use (not pickled)."""
        return MeshProximity(self.mesh)

    @cached_property
    def max_radius(self) -> float:
        """Largest distance from the centre of mass to the surface, m."""
        return float(np.linalg.norm(self.mesh.vertices - self.center_mass, axis=1).max())


class ObjectBody:
    """A :class:`SimObject` in a pybullet client.

    Parameters
    ----------
    client
        pybullet client id.
    obj
        The object.
    static
        Mass 0 (immovable) instead of the object's mass.
    lateral_friction
        Coulomb friction coefficient of the body.
    """

    def __init__(
        self, client: int, obj: SimObject, *, static: bool = False, lateral_friction: float = 0.9
    ):
        self.client, self.obj = client, obj
        self._object_from_body = obj.body_from_object
        self._body_from_object = np.linalg.inv(self._object_from_body)
        local = [
            trimesh.transformations.transform_points(piece.vertices, self._body_from_object)
            for piece in obj.pieces
        ]
        if len(local) == 1:
            shape = p.createCollisionShape(
                p.GEOM_MESH, vertices=local[0].tolist(), physicsClientId=client
            )
        else:
            files = [self._piece_file(v) for v in local]
            shape = p.createCollisionShapeArray(
                [p.GEOM_MESH] * len(files), fileNames=files, physicsClientId=client
            )
        self.id = p.createMultiBody(0.0 if static else obj.mass, shape, physicsClientId=client)
        dynamics = dict(collisionMargin=0.0, lateralFriction=lateral_friction)
        if not static:
            dynamics["localInertiaDiagonal"] = list(map(float, obj.principal_inertia))
        p.changeDynamics(self.id, -1, physicsClientId=client, **dynamics)

    @staticmethod
    def _piece_file(vertices: np.ndarray) -> str:
        digest = hashlib.sha256(np.ascontiguousarray(vertices).tobytes()).hexdigest()[:20]

        def write(tmp: str) -> None:
            trimesh.convex.convex_hull(vertices).export(tmp, file_type="obj")

        return str(cached_file(f"piece_{digest}.obj", write))

    def set_pose(self, world_object: np.ndarray) -> None:
        """Place the object frame at ``world_object`` (4 x 4) and stop the body."""
        position, quaternion = matrix_to_pose(world_object @ self._object_from_body)
        p.resetBasePositionAndOrientation(
            self.id, position, quaternion, physicsClientId=self.client
        )
        p.resetBaseVelocity(self.id, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def pose(self) -> np.ndarray:
        """``T_world_object`` (4 x 4)."""
        position, quaternion = p.getBasePositionAndOrientation(self.id, physicsClientId=self.client)
        return pose_matrix(position, quaternion) @ self._body_from_object


class HandBody:
    """A :class:`HandSpec` hand loaded into a pybullet client.

    Parameters
    ----------
    client
        pybullet client id.
    hand
        The hand description.
    fixed_base
        Load with a fixed base (kinematic planning) or free (dynamics, moved
        by a constraint).

    Attributes
    ----------
    joints
        ``{(finger, part): joint index}`` for ``part`` in spread, proximal, distal.
    links
        ``{link index: (finger, part)}``; the palm is ``-1`` -> ``("palm", "palm")``.
    wrist_inertial
        ``T_wrist_inertial``: the palm's inertial frame (pybullet's base
        frame) in the wrist frame.
    """

    def __init__(
        self, client: int, hand: HandSpec, *, fixed_base: bool = True, lateral_friction: float = 0.9
    ):
        self.client, self.hand = client, hand
        self.id = p.loadURDF(
            str(hand_urdf_path(hand)), useFixedBase=fixed_base, physicsClientId=client
        )
        by_name = {}
        for index in range(p.getNumJoints(self.id, physicsClientId=client)):
            info = p.getJointInfo(self.id, index, physicsClientId=client)
            by_name[info[1].decode()] = index
            by_name[info[12].decode()] = index
        self.joints: dict[tuple[str, str], int] = {}
        self.links: dict[int, tuple[str, str]] = {PALM_LINK: ("palm", "palm")}
        for finger in hand.fingers:
            for part in ("spread", "proximal", "distal"):
                if part == "spread" and not finger.spreads:
                    continue
                self.joints[finger.name, part] = by_name[joint_name(finger.name, part)]
                if part != "spread":
                    self.links[by_name[link_name(finger.name, part)]] = (finger.name, part)
        # Separate calls: pybullet ignores the whole change of a capsule link (the fingers) that
        # sets its collision margin, whose margin is the capsule's radius.
        for link in self.links:
            p.changeDynamics(self.id, link, collisionMargin=0.0, physicsClientId=client)
            p.changeDynamics(
                self.id, link, lateralFriction=lateral_friction, physicsClientId=client
            )
        # pybullet's base pose is the palm's inertial frame, not its link (wrist) frame.
        info = p.getDynamicsInfo(self.id, PALM_LINK, physicsClientId=client)
        self.wrist_inertial = pose_matrix(info[3], info[4])
        self._inertial_wrist = np.linalg.inv(self.wrist_inertial)

    def finger_links(self, finger: str) -> tuple[int, int]:
        """Link indices of a finger's proximal and distal links."""
        return self.joints[finger, "proximal"], self.joints[finger, "distal"]

    def set_pose(self, world_wrist: np.ndarray) -> None:
        """Place the wrist frame (the base link) at ``world_wrist`` (4 x 4)."""
        position, quaternion = matrix_to_pose(world_wrist @ self.wrist_inertial)
        p.resetBasePositionAndOrientation(
            self.id, position, quaternion, physicsClientId=self.client
        )

    def pose(self) -> np.ndarray:
        """``T_world_wrist`` (4 x 4)."""
        position, quaternion = p.getBasePositionAndOrientation(self.id, physicsClientId=self.client)
        return pose_matrix(position, quaternion) @ self._inertial_wrist

    def set_spread(self, spread: float) -> None:
        """Set every spreading finger's spread joint to ``spread`` (the F1-F2 coupling)."""
        spread = self.hand.check_spread(spread)
        for (_finger, part), index in self.joints.items():
            if part == "spread":
                p.resetJointState(self.id, index, spread, physicsClientId=self.client)

    def set_theta(self, finger: str, theta: float, distal: float | None = None) -> None:
        """Set a finger's proximal and distal joints from its motor value (Eq. 9).

        ``distal`` sets the distal joint of a finger whose clutch has slipped
        (:meth:`HandSpec.distal_angle`); None keeps the coupling.
        """
        # Eq. 9 in scalar arithmetic (HandSpec.joint_angles takes arrays): the closing sets
        # a finger at every step
        theta = self.hand.check_theta(theta)
        a, b = self.hand.coupling
        p.resetJointState(
            self.id, self.joints[finger, "proximal"], a * theta, physicsClientId=self.client
        )
        self.set_distal(
            finger, b * theta if distal is None else self.hand.distal_angle(theta, distal)
        )

    def set_distal(self, finger: str, distal: float) -> None:
        """Set a finger's distal joint alone, rad (the proximal link holds its angle)."""
        p.resetJointState(
            self.id, self.joints[finger, "distal"], float(distal), physicsClientId=self.client
        )

    def set_configuration(
        self,
        spread: float,
        thetas: Mapping[str, float],
        distals: Mapping[str, float] | None = None,
    ) -> None:
        """Spread, motor values and (for fingers that broke away) distal angles.

        Fingers not in ``thetas`` are opened (theta = lower limit); fingers
        not in ``distals`` keep the coupling.
        """
        self.set_spread(spread)
        for finger in self.hand.finger_names:
            self.set_theta(
                finger,
                thetas.get(finger, self.hand.theta_limits[0]),
                (distals or {}).get(finger),
            )

    def joint_state(self, finger: str, part: str) -> float:
        """Current angle of one joint, rad."""
        return float(
            p.getJointState(self.id, self.joints[finger, part], physicsClientId=self.client)[0]
        )

    def theta(self, finger: str) -> float:
        """Motor value of a finger read back from its proximal joint."""
        return self.joint_state(finger, "proximal") / self.hand.coupling[0]


class PybulletClient:
    """A pybullet DIRECT client owned by one object: connected by :meth:`open`, disconnected by :meth:`close`.

    Subclasses load their bodies in ``_build``; a failure there disconnects the
    client before the error propagates. Use as a context manager.
    """

    client: int | None = None

    def _build(self) -> None:
        """Load the bodies into ``self.client`` (subclasses)."""

    def open(self):
        """Connect and build, unless already connected; return ``self``."""
        if self.client is None:
            self.client = p.connect(p.DIRECT)
            try:
                self._build()
            except Exception:
                self.close()
                raise
        return self

    def __enter__(self):
        return self.open()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Disconnect the client (idempotent)."""
        if self.client is not None:
            p.disconnect(self.client)
            self.client = None

    def __del__(self) -> None:
        # a client still connected when its owner is dropped (a thread's planning worlds, once
        # the thread has ended) is disconnected; at interpreter exit pybullet may be gone already
        with contextlib.suppress(Exception):
            self.close()


class GraspWorld(PybulletClient):
    """A static planning world: the object fixed with its frame at the origin, a fixed-base hand.

    The object is one static body per convex piece (:meth:`closest`).

    Use as a context manager; the pybullet client is disconnected on exit.

    Parameters
    ----------
    hand
        The hand description.
    obj
        The object.
    table_height
        Height (object frame ``z``, m) of a fixed plane the hand cannot pass, or None for none.
        A finger that closes onto it stops there, as on the table the object rests on
        (:mod:`workbench.sim.baseline`); contacts with it are not grasp contacts.
    """

    def __init__(self, hand: HandSpec, obj: SimObject, table_height: float | None = None):
        self.hand_spec, self.obj_spec, self.table_height = hand, obj, table_height

    def _build(self) -> None:
        self.hand = HandBody(self.client, self.hand_spec, fixed_base=True)
        self.pieces = tuple(
            ObjectBody(self.client, replace(self.obj_spec, pieces=(piece,)), static=True)
            for piece in self.obj_spec.pieces
        )
        for body in self.pieces:
            body.set_pose(np.eye(4))
        boxes = np.array([p.getAABB(body.id, physicsClientId=self.client) for body in self.pieces])
        self._piece_boxes = boxes[:, 0], boxes[:, 1]
        self.table = None
        if self.table_height is not None:
            half = [1.0, 1.0, 0.05]
            shape = p.createCollisionShape(
                p.GEOM_BOX, halfExtents=half, physicsClientId=self.client
            )
            self.table = p.createMultiBody(
                0.0,
                shape,
                basePosition=[0.0, 0.0, float(self.table_height) - half[2]],
                physicsClientId=self.client,
            )
            p.changeDynamics(self.table, -1, collisionMargin=0.0, physicsClientId=self.client)

    def _piece_gaps(self, links) -> np.ndarray | None:
        """Distance from each hand link's bounding box to each piece's, m (a lower bound of their distance).

        Returns
        -------
        numpy.ndarray or None
            ``(len(links), n_pieces)``; None for an object of one piece, which is
            always queried: the query returns nothing beyond its distance bound
            anyway, and the boxes' test costs more than the query it would save.
        """
        if len(self.pieces) == 1:
            return None
        boxes = np.array(
            [p.getAABB(self.hand.id, link, physicsClientId=self.client) for link in links]
        )
        piece_low, piece_high = self._piece_boxes
        gap = np.maximum(piece_low - boxes[:, None, 1], boxes[:, None, 0] - piece_high)
        np.maximum(gap, 0.0, out=gap)
        # the row norms, as numpy.linalg.norm computes them, without its dispatch
        return np.sqrt(np.add.reduce(gap * gap, axis=2))

    def _rows(self, link: int, body: int, max_distance: float) -> list[tuple]:
        """pybullet closest points within ``max_distance`` between one hand link and one body."""
        return p.getClosestPoints(
            self.hand.id,
            body,
            max_distance,
            linkIndexA=link,
            physicsClientId=self.client,
        )

    def closest(self, max_distance: float, link: int | None = None) -> list[tuple]:
        """pybullet closest points between the hand (or one link) and the object within ``max_distance``.

        Each convex piece is its own static body, queried on its own where its
        bounding box is within ``max_distance`` of the link's: with the pieces
        as the children of one compound shape pybullet leaves out closest
        points of some of them, penetrations of 20 mm included (a finger
        through a torus of 32 sector pieces, reported at +0.3 mm).
        """
        links = tuple(self.hand.links) if link is None else (link,)
        gaps = self._piece_gaps(links)
        within = (
            [range(1) if max_distance >= 0 else range(0)] * len(links)
            if gaps is None
            else [np.flatnonzero(row <= max_distance) for row in gaps]
        )
        return [
            row
            for index, pieces in zip(links, within)
            for piece in pieces
            for row in self._rows(index, self.pieces[piece].id, max_distance)
        ]

    def distance(self, max_distance: float, links=None, *, table: bool = True) -> float:
        """Smallest signed distance from the hand (or the given links) to the object and the table.

        Capped at ``max_distance``; with ``table`` False, or without a table, to the object
        alone. Pieces are queried nearest bounding box first, each within the
        smallest distance found so far, until no box is nearer than that
        (every overlapping box is queried once a penetration is found).
        """
        best = max_distance
        links = tuple(self.hand.links if links is None else links)
        gaps = self._piece_gaps(links)
        for i, index in enumerate(links):
            if table and self.table is not None:
                best = min([best, *(row[8] for row in self._rows(index, self.table, best))])
            order = range(1) if gaps is None else np.argsort(gaps[i], kind="stable")
            for piece in order:
                reach = max(best, 0.0)  # a penetration is not bounded by the boxes' gap
                if gaps is not None and gaps[i, piece] > reach:
                    break
                rows = self._rows(index, self.pieces[piece].id, reach)
                best = min([best, *(row[8] for row in rows)])
        return best


#: Planning worlds :func:`planning_world` keeps open in each thread of a process.
OPEN_WORLDS_KEPT = 4
_threads = threading.local()


def _open_worlds() -> OrderedDict[tuple, GraspWorld]:
    """This thread's open planning worlds, the most recently used last."""
    if not hasattr(_threads, "worlds"):
        _threads.worlds = OrderedDict()
    return _threads.worlds


def planning_world(hand: HandSpec, obj: SimObject, table_height: float | None = None) -> GraspWorld:
    """An open :class:`GraspWorld`, shared by the work items of a thread that plan on the same object.

    Building a world (connecting, loading the hand, making each piece's
    collision shape) takes as long as closing the hand a few dozen times, and
    every work item of a parallel map gets its own copy of the object. The
    world is therefore found by the hand, the object's
    :attr:`~SimObject.fingerprint` and the table height, and each thread keeps
    its last :data:`OPEN_WORLDS_KEPT` open (the least recently used are
    disconnected), so no two threads query one world. pybullet's closest
    points do not depend on what a world was asked before, so a search gives
    the same candidates in a shared world as in a new one (tested), provided
    every user keeps to the rules below.

    Rules for the caller: do not close the world (:func:`close_planning_worlds`
    closes them all) and do not step it (no dynamics, no motors); set the
    hand's pose, spread and fingers before a query that depends on them (as
    :func:`~workbench.sim.closing.close_hand` does); ask for no other world
    while using this one, since asking for :data:`OPEN_WORLDS_KEPT` others may
    close it.
    """
    worlds = _open_worlds()
    key = (hand, obj.fingerprint, table_height)
    world = worlds.pop(key, None)
    if world is None or world.client is None:
        world = GraspWorld(hand, obj, table_height).open()
    worlds[key] = world
    while len(worlds) > OPEN_WORLDS_KEPT:
        worlds.popitem(last=False)[1].close()
    return world


def close_planning_worlds() -> None:
    """Disconnect the planning worlds this thread keeps open (:func:`planning_world`)."""
    worlds = _open_worlds()
    while worlds:
        worlds.popitem()[1].close()
