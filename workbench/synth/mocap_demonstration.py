"""A thumb placing itself on an object, as an OptiTrack system sees it.

The model behind the ``mocap-default`` dataset (card: ``datasets/mocap-default/README.md``).
Lin & Sun (IJRR 2015, Sec. 5.2) capture the thumb relative to the object with
reflective markers on both; the thumb placement (contact point and thumb
direction in object coordinates) is what the robot grasp search is constrained
by. One demonstration here:

1. the object rests on a table in a world frame with ``+y`` up (Motive's
   convention), turned about the vertical;
2. the thumb body (a marker cluster on the thumbnail) starts away from the
   object and approaches along a minimum-jerk path (Flash & Hogan 1985) while
   its orientation slerps to the final one
   (:func:`workbench.synth.hand_motion.minimum_jerk`);
3. it comes to rest with the thumb pad on the surface at the placement, the
   pad normal against the surface normal, and holds;
4. the hand lifts the object (both bodies move rigidly together) and holds.

Observation: every marker's true position plus isotropic Gaussian noise;
occlusion bursts per marker (a two-state process: bursts start with a small
probability per frame, larger while the hand is at the object, and last a
geometric number of frames); a rigid body's pose is solved from its visible
markers by least squares (:meth:`scipy.spatial.transform.Rotation.align_vectors`,
the Kabsch fit), and is missing when fewer than three are visible, as Motive
reports it.

The thumb body's frame follows the convention of
:func:`workbench.geometry.body_frames.thumb_placement`: ``x`` points along the thumb (base
to tip, the thumb direction), ``z`` out of the thumbnail (dorsal), so the pad
normal is ``-z``; the pivot is the centroid of the cluster's markers and the
pad contact point is ``contact_offset_m`` in body coordinates.

References
----------
Lin, Y. and Sun, Y. (2015). Robot grasp planning based on demonstrated grasp
strategies. IJRR 34(1), 26-42, Sec. 4.1 and 5.2.
Flash, T. and Hogan, N. (1985). The coordination of arm movements.
J. Neurosci. 5(7), 1688-1703 (minimum-jerk profile).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation, Slerp

from workbench.geometry import RigidObject
from workbench.geometry.vectors import unit_vector
from workbench.synth.hand_motion import minimum_jerk, phase

__all__ = [
    "GRASP_THUMB_ANGLE_DEG",
    "UP",
    "Demonstration",
    "MocapObservation",
    "Placement",
    "ThumbBody",
    "demonstrate",
    "observe",
    "object_markers",
    "occlusion_mask",
    "rest_rotation",
    "sample_placement",
    "solve_body_poses",
    "thumb_rotation",
]

#: World up axis (Motive's default ``+y``).
UP = np.array([0.0, 1.0, 0.0])

#: Mean and standard deviation (degrees) of the thumb direction's angle from
#: the object's axis in the tangent plane, per grasp type (the ids of
#: ``workbench.data.grasp_types``): wraps put the thumb
#: round the object (90 deg), the adducted thumb and the lateral pinch lay it
#: along the axis (0 deg), precision grasps vary widely.
GRASP_THUMB_ANGLE_DEG: dict[str, tuple[float, float]] = {
    "large_wrap": (90.0, 10.0),
    "medium_wrap": (90.0, 10.0),
    "small_wrap": (90.0, 10.0),
    "adducted_thumb": (0.0, 10.0),
    "lateral_pinch": (0.0, 15.0),
    "power_sphere": (90.0, 30.0),
    "precision_sphere": (90.0, 30.0),
    "tripod": (90.0, 30.0),
    "four_finger_thumb": (90.0, 25.0),
    "three_finger_thumb": (90.0, 25.0),
    "two_finger_thumb": (90.0, 25.0),
    "one_finger_thumb": (90.0, 25.0),
}


@dataclass(frozen=True)
class ThumbBody:
    """The thumb's rigid body: marker cluster and pad, in body coordinates (m).

    Attributes
    ----------
    markers
        ``(k, 3)`` marker centres; their centroid is the pivot (the origin).
    contact_offset_m
        ``(3,)`` pad contact point (what :func:`~workbench.geometry.body_frames.thumb_placement`
        takes as ``contact_offset_m``).
    thumb_axis
        ``(3,)`` unit axis along the thumb (``thumb_axis`` there).
    pad_normal
        ``(3,)`` unit outward normal of the pad (``-z``).
    """

    markers: np.ndarray
    contact_offset_m: np.ndarray
    thumb_axis: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    pad_normal: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, -1.0]))

    @classmethod
    def for_thumb(cls, pad_depth_m: float, cluster_m: np.ndarray) -> ThumbBody:
        """A thumb whose pad lies ``pad_depth_m`` below the cluster's pivot.

        Parameters
        ----------
        pad_depth_m
            Distance from the pivot (marker centroid, above the nail) to the
            pad surface along ``-z``, m.
        cluster_m
            ``(k >= 3, 3)`` marker layout; it is re-centred on its centroid.
        """
        if not np.isfinite(pad_depth_m) or pad_depth_m <= 0:
            raise ValueError(f"pad_depth_m must be positive, got {pad_depth_m!r}")
        cluster = np.asarray(cluster_m, dtype=float)
        if cluster.ndim != 2 or cluster.shape[1] != 3 or len(cluster) < 3:
            raise ValueError(f"cluster_m must be (k >= 3, 3), got {cluster.shape}")
        return cls(
            markers=cluster - cluster.mean(axis=0),
            contact_offset_m=np.array([0.0, 0.0, -pad_depth_m]),
        )


@dataclass(frozen=True)
class Placement:
    """A thumb placement in object coordinates.

    Attributes
    ----------
    point_m
        ``(3,)`` contact point on the object surface, m.
    normal
        ``(3,)`` outward unit surface normal there.
    direction
        ``(3,)`` unit thumb direction, tangent to the surface.
    """

    point_m: np.ndarray
    normal: np.ndarray
    direction: np.ndarray


@dataclass(frozen=True)
class Demonstration:
    """True poses of a demonstration (world frame, ``+y`` up).

    Attributes
    ----------
    time_s
        ``(T,)`` sample times.
    thumb_position, object_position
        ``(T, 3)`` pivot positions, m.
    thumb_rotation, object_rotation
        :class:`~scipy.spatial.transform.Rotation` of length ``T`` (body to world).
    contact_start_s
        When the pad reaches the surface.
    lift_start_s
        When the hand starts lifting the object.
    """

    time_s: np.ndarray
    thumb_position: np.ndarray
    thumb_rotation: Rotation
    object_position: np.ndarray
    object_rotation: Rotation
    contact_start_s: float
    lift_start_s: float


@dataclass(frozen=True)
class MocapObservation:
    """What the cameras report: noisy markers with gaps and the solved body poses.

    Attributes
    ----------
    markers
        Body name -> ``(T, k, 3)`` marker positions, NaN where occluded, m.
    positions, quaternions
        Body name -> ``(T, 3)`` pivot positions and ``(T, 4)`` scalar-last
        quaternions, NaN where fewer than three markers are visible.
    marker_error_m
        Body name -> ``(T,)`` mean residual of the fit, m (NaN where untracked).
    """

    markers: dict[str, np.ndarray]
    positions: dict[str, np.ndarray]
    quaternions: dict[str, np.ndarray]
    marker_error_m: dict[str, np.ndarray]


def thumb_rotation(normal: np.ndarray, direction: np.ndarray, body: ThumbBody) -> Rotation:
    """Rotation (body to object frame) that lays the pad on a surface.

    The body's ``pad_normal`` is turned to ``-normal`` and its ``thumb_axis``
    to ``direction`` (which must be tangent: ``direction . normal = 0``).
    """
    normal = np.asarray(normal, dtype=float)
    direction = np.asarray(direction, dtype=float)
    rotation, _ = Rotation.align_vectors(
        np.stack([-normal, direction]),
        np.stack([body.pad_normal, body.thumb_axis]),
        weights=[np.inf, 1.0],
    )
    return rotation


def rest_rotation(up_axis: np.ndarray, yaw_rad: float) -> Rotation:
    """Object-to-world rotation that turns the object's ``up_axis`` to world up, then yaws it."""
    align, _ = Rotation.align_vectors(UP[None], np.asarray(up_axis, dtype=float)[None])
    return Rotation.from_rotvec(yaw_rad * UP) * align


def _tangent_reference(normal: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Unit projection of the object axis on the tangent plane (object ``x``, else ``y``, where the axis is normal).

    At most one of ``x`` and ``y`` can lie within 17 deg of a unit normal, so the fallback always has length.
    """
    for candidate in (axis, np.array([1.0, 0.0, 0.0])):
        projected = candidate - np.dot(candidate, normal) * normal
        if np.linalg.norm(projected) > 0.3:
            return projected / np.linalg.norm(projected)
    projected = np.array([0.0, 1.0, 0.0]) - normal[1] * normal
    return projected / np.linalg.norm(projected)


@functools.lru_cache(maxsize=64)
def _outward_area(obj: RigidObject) -> np.ndarray:
    """Face areas, zero on the inward-facing shells of hollow parts (connected pieces of negative volume)."""
    mesh = obj.mesh
    weight = mesh.area_faces.copy()
    for faces in trimesh.graph.connected_components(
        mesh.face_adjacency, nodes=np.arange(len(mesh.faces))
    ):
        if mesh.submesh([faces], append=True).volume < 0:
            weight[faces] = 0.0
    return weight


def _surface_samples(
    obj: RigidObject, count: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Uniform samples of the object's outward surface and their outward normals."""
    points, faces = obj.mesh.sample(
        count, return_index=True, face_weight=_outward_area(obj), seed=rng
    )
    return points, obj.mesh.face_normals[faces]


def _exposed(obj: RigidObject, point: np.ndarray, normal: np.ndarray) -> bool:
    """Whether a surface point faces the open air: a ray along its outward normal hits nothing else.

    Rejects surface enclosed by other parts (the inside of the bulb's base tube).
    """
    return not obj.mesh.ray.intersects_any((point + 1e-5 * normal)[None], normal[None])[0]


def _pick(
    obj: RigidObject,
    points: np.ndarray,
    normals: np.ndarray,
    keep: np.ndarray,
    rng: np.random.Generator,
) -> int:
    """The first exposed candidate among ``keep`` in random order (rays are cast one by one, lazily)."""
    for choice in rng.permutation(np.flatnonzero(keep)):
        if _exposed(obj, points[choice], normals[choice]):
            return int(choice)
    raise ValueError(f"object {obj.name!r} has no reachable surface for the thumb")


def sample_placement(
    obj: RigidObject,
    grasp_type: str,
    rest: Rotation,
    rng: np.random.Generator,
    *,
    clearance_m: float = 0.015,
    n_candidates: int = 4000,
) -> Placement:
    """Draw a thumb placement a hand can reach on an object resting on a table.

    Candidates are uniform surface samples (inside the object's
    ``thumb_region`` when it has one); those facing down, lower than
    ``clearance_m`` above the table, or not facing the open air (inner faces
    of hollow parts), where the thumb cannot get, are dropped.
    The thumb direction makes the grasp type's angle
    (:data:`GRASP_THUMB_ANGLE_DEG`) with the object's axis in the tangent plane.

    Parameters
    ----------
    obj
        The object.
    grasp_type
        A key of :data:`GRASP_THUMB_ANGLE_DEG`.
    rest
        Object-to-world rotation of the object on the table.
    rng
        Random generator.
    clearance_m
        Height above the table the thumb pad needs, m.
    n_candidates
        Surface samples to choose from.

    Returns
    -------
    Placement
        In object coordinates; the point lies on the mesh surface.
    """
    if grasp_type not in GRASP_THUMB_ANGLE_DEG:
        raise ValueError(
            f"unknown grasp type {grasp_type!r}; known: {sorted(GRASP_THUMB_ANGLE_DEG)}"
        )
    points, normals = _surface_samples(obj, n_candidates, rng)
    heights = rest.apply(points) @ UP - (rest.apply(obj.mesh.vertices) @ UP).min()
    keep = (rest.apply(normals) @ UP > -0.5) & (heights > clearance_m)
    if "thumb_region" in obj.features:
        keep &= obj.in_region("thumb_region", points)
    choice = _pick(obj, points, normals, keep, rng)
    point, normal = points[choice], normals[choice]
    mean, spread = GRASP_THUMB_ANGLE_DEG[grasp_type]
    angle = np.deg2rad(mean + spread * rng.standard_normal()) * rng.choice([-1.0, 1.0])
    reference = _tangent_reference(normal, np.asarray(obj.features.get("axis", [0.0, 0.0, 1.0])))
    direction = Rotation.from_rotvec(angle * normal).apply(reference)
    return Placement(point_m=point, normal=normal, direction=direction / np.linalg.norm(direction))


def demonstrate(
    placement: Placement,
    body: ThumbBody,
    rest: Rotation,
    object_position: np.ndarray,
    rng: np.random.Generator,
    *,
    rate_hz: float = 120.0,
) -> Demonstration:
    """True poses of the thumb and the object for one demonstration.

    Phases (durations drawn uniformly): still 0.3-0.5 s; approach 0.8-1.3 s
    from 12-18 cm out along the surface normal and 4-8 cm back along the thumb,
    turned 25-45 deg off the final orientation; hold 0.4-0.8 s; lift 8-15 cm in
    0.8-1.2 s with a tilt of up to 10 deg about the contact; hold 0.4-0.6 s.

    Parameters
    ----------
    placement
        Where the thumb ends, object coordinates.
    body
        The thumb's rigid body.
    rest
        Object-to-world rotation on the table.
    object_position
        ``(3,)`` object pivot on the table, world, m.
    rng
        Random generator.
    rate_hz
        Capture rate (Motive: 120 Hz).
    """
    durations = [
        rng.uniform(*bounds)
        for bounds in ((0.3, 0.5), (0.8, 1.3), (0.4, 0.8), (0.8, 1.2), (0.4, 0.6))
    ]
    ends = np.cumsum(durations)
    time = np.arange(int(ends[-1] * rate_hz) + 1) / rate_hz
    final_rotation = rest * thumb_rotation(placement.normal, placement.direction, body)
    contact = rest.apply(placement.point_m) + object_position
    final_position = contact - final_rotation.apply(body.contact_offset_m)
    away = rest.apply(placement.normal) * rng.uniform(0.12, 0.18)
    away = away - rest.apply(placement.direction) * rng.uniform(0.04, 0.08)
    tilt = Rotation.from_rotvec(
        rng.uniform(25.0, 45.0) * np.pi / 180 * unit_vector(rng.standard_normal(3), "tilt axis")
    )
    approach = minimum_jerk(phase(time, ends[0], durations[1]))
    slerp = Slerp([0.0, 1.0], Rotation.concatenate([tilt * final_rotation, final_rotation]))
    thumb_rotation_t = slerp(approach)
    thumb_position = final_position + np.outer(1.0 - approach, away)
    lift = minimum_jerk(phase(time, ends[2], durations[3]))
    lift_axis = np.cross(UP, rng.standard_normal(3))
    lift_rotation = Rotation.from_rotvec(
        np.outer(lift, unit_vector(lift_axis, "lift axis") * np.deg2rad(rng.uniform(0.0, 10.0)))
    )
    lift_offset = np.outer(lift, UP * rng.uniform(0.08, 0.15))
    object_rotation = lift_rotation * rest
    # The hand carries both bodies rigidly about the contact point.
    return Demonstration(
        time_s=time,
        thumb_position=contact + lift_rotation.apply(thumb_position - contact) + lift_offset,
        thumb_rotation=lift_rotation * thumb_rotation_t,
        object_position=contact + lift_rotation.apply(object_position - contact) + lift_offset,
        object_rotation=object_rotation,
        contact_start_s=float(ends[1]),
        lift_start_s=float(ends[2]),
    )


def object_markers(
    obj: RigidObject,
    rest: Rotation,
    rng: np.random.Generator,
    *,
    count: int = 4,
    avoid_m: np.ndarray | None = None,
    clearance_m: float = 0.02,
    marker_radius_m: float = 0.00475,
    max_stalk_m: float = 0.025,
) -> np.ndarray:
    """Marker centres on the object's upward-facing surface, spread apart.

    Surface samples facing up (normal within 78 deg of world up on the table)
    and open to the air, farther than ``clearance_m`` from ``avoid_m`` (the
    thumb placement), are thinned by farthest-point selection from a random start, so the
    cluster is wide and, being random, asymmetric. Each marker sits on a stalk
    of random length (0 to ``max_stalk_m``) along the surface normal, plus its
    radius (a 9.5 mm marker), so that the markers of a slender tool are not
    collinear.

    Returns
    -------
    numpy.ndarray
        ``(count, 3)`` marker centres in object coordinates, m.
    """
    points, normals = _surface_samples(obj, 2000, rng)
    keep = rest.apply(normals) @ UP > 0.2
    if avoid_m is not None:
        keep &= np.linalg.norm(points - avoid_m, axis=1) > clearance_m
    points, normals = points[keep], normals[keep]
    chosen: list[int] = []
    # Distance of every candidate to the markers chosen so far; -inf once ruled out.
    distance = np.full(len(points), np.inf)
    candidate = int(rng.integers(len(points))) if len(points) else None
    while candidate is not None and len(chosen) < count:
        if _exposed(obj, points[candidate], normals[candidate]):
            chosen.append(candidate)
            distance = np.minimum(distance, np.linalg.norm(points - points[candidate], axis=1))
        distance[candidate] = -np.inf
        best = int(np.argmax(distance))
        candidate = best if distance[best] > -np.inf else None
    if len(chosen) < count:
        raise ValueError(
            f"object {obj.name!r} has too little exposed upward surface for {count} markers"
        )
    stalks = marker_radius_m + rng.uniform(0.0, max_stalk_m, size=count)
    return points[chosen] + stalks[:, None] * normals[chosen]


def occlusion_mask(
    n_frames: int, onset_probability: np.ndarray, mean_burst_frames: float, rng: np.random.Generator
) -> np.ndarray:
    """Frames in which one marker is hidden: bursts with geometric lengths.

    Parameters
    ----------
    n_frames
        Frames in the take.
    onset_probability
        ``(n_frames,)`` probability that a burst starts at each frame.
    mean_burst_frames
        Mean burst length (geometric distribution), frames.
    rng
        Random generator.

    Returns
    -------
    numpy.ndarray
        Boolean ``(n_frames,)``, True where occluded.

    Raises
    ------
    ValueError
        If ``mean_burst_frames`` is below one frame.
    """
    if not mean_burst_frames >= 1:
        raise ValueError(f"mean_burst_frames must be at least 1, got {mean_burst_frames!r}")
    starts = np.flatnonzero(rng.random(n_frames) < onset_probability)
    lengths = rng.geometric(1.0 / mean_burst_frames, size=len(starts))
    hidden = np.zeros(n_frames, dtype=bool)
    for start, length in zip(starts, lengths):
        hidden[start : start + length] = True
    return hidden


def solve_body_poses(
    observed: np.ndarray, model: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rigid-body poses from observed markers: the least-squares (Kabsch) fit per frame.

    The solution of :meth:`scipy.spatial.transform.Rotation.align_vectors`
    (which fits one frame per call) computed for all frames at once: with the
    visible markers' centred model points ``b`` and observations ``a``, the
    rotation maximises ``trace(R^T sum a b^T)``, from the SVD of that
    ``3 x 3`` matrix with the sign of the last singular vector fixed so that
    ``det R = +1``.

    Parameters
    ----------
    observed
        ``(T, k, 3)`` marker positions, NaN where occluded.
    model
        ``(k, 3)`` marker positions in body coordinates.

    Returns
    -------
    positions, quaternions, mean_error
        ``(T, 3)`` pivot positions, ``(T, 4)`` scalar-last quaternions and
        ``(T,)`` mean marker residuals; NaN in frames with fewer than three
        visible markers.

    References
    ----------
    Kabsch, W. (1976). A solution for the best rotation to relate two sets of
    vectors. Acta Cryst. A32, 922-923.
    """
    visible = np.isfinite(observed).all(axis=2)
    weight = visible.astype(float)
    count = np.maximum(weight.sum(axis=1), 1.0)[:, None]
    points = np.where(visible[..., None], observed, 0.0)
    observed_center = (weight[..., None] * points).sum(axis=1) / count
    model_center = weight @ model / count
    a = (points - observed_center[:, None]) * weight[..., None]
    b = model[None] - model_center[:, None]
    u, _, vt = np.linalg.svd(np.einsum("tki,tkj->tij", a, b))
    sign = np.sign(np.linalg.det(u @ vt))
    u[:, :, 2] *= sign[:, None]
    rotation = Rotation.from_matrix(u @ vt)
    positions = observed_center - rotation.apply(model_center)
    tracked = visible.sum(axis=1) >= 3
    quaternions = rotation.as_quat(canonical=True)
    fitted = np.einsum("tij,kj->tki", rotation.as_matrix(), model) + positions[:, None]
    residual = (
        np.linalg.norm(np.where(visible[..., None], fitted - points, 0.0), axis=2).sum(axis=1)
        / count[:, 0]
    )
    positions[~tracked] = np.nan
    quaternions[~tracked] = np.nan
    residual[~tracked] = np.nan
    return positions, quaternions, residual


def observe(
    demonstration: Demonstration,
    marker_models: dict[str, np.ndarray],
    rng: np.random.Generator,
    *,
    noise_m: float,
    onset_free: float = 0.002,
    onset_at_object: float = 0.006,
    mean_burst_frames: float = 12.0,
) -> MocapObservation:
    """Noisy, gappy marker observations of a demonstration and the poses Motive would solve.

    Parameters
    ----------
    demonstration
        True poses.
    marker_models
        ``{"thumb": (k, 3), "object": (m, 3)}`` marker positions in body coordinates.
    rng
        Random generator.
    noise_m
        Standard deviation of each marker coordinate, m.
    onset_free, onset_at_object
        Per-frame probability that a marker's occlusion burst starts, before
        the thumb reaches the object and from then on (the hand hides markers).
    mean_burst_frames
        Mean occlusion burst length, frames.
    """
    poses = {
        "thumb": (demonstration.thumb_position, demonstration.thumb_rotation),
        "object": (demonstration.object_position, demonstration.object_rotation),
    }
    n_frames = len(demonstration.time_s)
    onset = np.where(
        demonstration.time_s >= demonstration.contact_start_s, onset_at_object, onset_free
    )
    observation = MocapObservation({}, {}, {}, {})
    for name, model in marker_models.items():
        position, rotation = poses[name]
        true = np.stack([rotation.apply(marker) + position for marker in model], axis=1)
        noisy = true + noise_m * rng.standard_normal(true.shape)
        for k in range(len(model)):
            noisy[occlusion_mask(n_frames, onset, mean_burst_frames, rng), k] = np.nan
        solved = solve_body_poses(noisy, model)
        observation.markers[name] = noisy
        (
            observation.positions[name],
            observation.quaternions[name],
            observation.marker_error_m[name],
        ) = solved
    return observation
