"""Rigid frames over time: poses as positions and scalar-last quaternions, with gaps.

A pose is a position ``(3,)`` and a unit quaternion ``(4,)`` in scalar-last order
``(x, y, z, w)`` (the convention of :class:`scipy.spatial.transform.Rotation`); it
maps body coordinates to reference coordinates, ``p_ref = R p_body + t``. A pose
time series is a pair of arrays ``(T, 3)`` and ``(T, 4)``, as a motion-capture
rigid body gives. A sample whose position or quaternion is not finite, or whose
quaternion is zero (how some exporters mark an occluded body), is *missing*:
every result computed from it is NaN, and the other samples are unaffected.

Shapes: a single pose is ``(3,), (4,)``; a batch is ``(T, 3), (T, 4)``; two
operands broadcast (a single pose against a batch). For point and direction
transforms, with a batch of ``T`` poses, points of shape ``(3,)`` or ``(N, 3)``
are body-fixed and transformed by every pose (giving ``(T, 3)`` or
``(T, N, 3)``), while points of shape ``(T, N, 3)`` are paired with the poses
sample by sample (use ``(T, 1, 3)`` for one point per sample).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import RigidTransform, Rotation

__all__ = [
    "compose_poses",
    "continuous_quaternions",
    "invert_pose",
    "pose_is_valid",
    "pose_matrix",
    "pose_to_matrix",
    "relative_pose",
    "transform_directions",
    "transform_points",
]


def _as_pose(position: np.ndarray, quaternion: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
    """Return ``(T, 3)`` positions, ``(T, 4)`` quaternions and whether the input was a single pose."""
    position = np.asarray(position, dtype=float)
    quaternion = np.asarray(quaternion, dtype=float)
    single = position.ndim == 1 and quaternion.ndim == 1
    position, quaternion = np.atleast_2d(position), np.atleast_2d(quaternion)
    if position.ndim != 2 or position.shape[1] != 3:
        raise ValueError(f"positions must have shape (3,) or (T, 3), got {position.shape}")
    if quaternion.ndim != 2 or quaternion.shape[1] != 4:
        raise ValueError(f"quaternions must have shape (4,) or (T, 4), got {quaternion.shape}")
    n = max(len(position), len(quaternion))
    if len(position) not in (1, n) or len(quaternion) not in (1, n):
        raise ValueError(f"{len(position)} positions do not match {len(quaternion)} quaternions")
    position, quaternion = np.broadcast_to(position, (n, 3)), np.broadcast_to(quaternion, (n, 4))
    return position, quaternion, single


def pose_is_valid(position: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """Which samples are present (finite position, finite non-zero quaternion).

    Parameters
    ----------
    position
        ``(3,)`` or ``(T, 3)``.
    quaternion
        ``(4,)`` or ``(T, 4)``, scalar last.

    Returns
    -------
    numpy.ndarray
        Boolean, ``()`` for a single pose or ``(T,)``.
    """
    position, quaternion, single = _as_pose(position, quaternion)
    valid = np.all(np.isfinite(position), axis=1) & np.all(np.isfinite(quaternion), axis=1)
    valid &= np.linalg.norm(np.where(np.isfinite(quaternion), quaternion, 0.0), axis=1) > 0
    return valid[0] if single else valid


def _transforms(position: np.ndarray, quaternion: np.ndarray) -> tuple[RigidTransform, np.ndarray]:
    """RigidTransform of the valid rows (identity elsewhere) and the validity mask."""
    valid = pose_is_valid(position, quaternion).reshape(-1)
    safe_q = np.where(valid[:, None], quaternion, [0.0, 0.0, 0.0, 1.0])
    safe_p = np.where(valid[:, None], position, 0.0)
    return RigidTransform.from_components(safe_p, Rotation.from_quat(safe_q)), valid


def _components(
    transform: RigidTransform, valid: np.ndarray, single: bool
) -> tuple[np.ndarray, np.ndarray]:
    translation, rotation = transform.as_components()
    position = np.where(valid[:, None], np.atleast_2d(translation), np.nan)
    quaternion = np.where(valid[:, None], np.atleast_2d(rotation.as_quat()), np.nan)
    return (position[0], quaternion[0]) if single else (position, quaternion)


def _broadcast_pair(
    pose_a: tuple[np.ndarray, np.ndarray], pose_b: tuple[np.ndarray, np.ndarray]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
    pa, qa, single_a = _as_pose(*pose_a)
    pb, qb, single_b = _as_pose(*pose_b)
    n = max(len(pa), len(pb))
    if len(pa) not in (1, n) or len(pb) not in (1, n):
        raise ValueError(f"pose batches of {len(pa)} and {len(pb)} samples do not broadcast")
    return (
        np.broadcast_to(pa, (n, 3)),
        np.broadcast_to(qa, (n, 4)),
        np.broadcast_to(pb, (n, 3)),
        np.broadcast_to(qb, (n, 4)),
        single_a and single_b,
    )


def invert_pose(position: np.ndarray, quaternion: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverse poses: the reference frame expressed in the body frame.

    Parameters
    ----------
    position
        ``(3,)`` or ``(T, 3)``, m.
    quaternion
        ``(4,)`` or ``(T, 4)``, scalar last.

    Returns
    -------
    position, quaternion : numpy.ndarray
        Same shapes; NaN for missing samples.
    """
    position, quaternion, single = _as_pose(position, quaternion)
    transform, valid = _transforms(position, quaternion)
    return _components(transform.inv(), valid, single)


def compose_poses(
    position_a: np.ndarray,
    quaternion_a: np.ndarray,
    position_b: np.ndarray,
    quaternion_b: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Composition ``T_a T_b``: pose ``b`` (given in frame ``a``) expressed in ``a``'s reference.

    Parameters
    ----------
    position_a, quaternion_a
        Pose of frame ``a`` in the reference frame.
    position_b, quaternion_b
        Pose of ``b`` in frame ``a``. Single poses broadcast against batches.

    Returns
    -------
    position, quaternion : numpy.ndarray
        Pose of ``b`` in the reference frame; NaN where either input is missing.
    """
    pa, qa, pb, qb, single = _broadcast_pair((position_a, quaternion_a), (position_b, quaternion_b))
    ta, valid_a = _transforms(pa, qa)
    tb, valid_b = _transforms(pb, qb)
    return _components(ta * tb, valid_a & valid_b, single)


def relative_pose(
    position_a: np.ndarray,
    quaternion_a: np.ndarray,
    position_b: np.ndarray,
    quaternion_b: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Pose of body A in the frame of body B, ``T_b^-1 T_a``, sample by sample.

    Both poses are given in a common reference frame (e.g. the motion-capture
    world); the result is e.g. the thumb's pose in the object frame.

    Parameters
    ----------
    position_a, quaternion_a
        ``(3,), (4,)`` or ``(T, 3), (T, 4)``: pose of A.
    position_b, quaternion_b
        Pose of B, same conventions; single poses broadcast against batches.

    Returns
    -------
    position, quaternion : numpy.ndarray
        ``(T, 3), (T, 4)`` (or single); NaN where either A or B is missing.
    """
    pa, qa, pb, qb, single = _broadcast_pair((position_a, quaternion_a), (position_b, quaternion_b))
    ta, valid_a = _transforms(pa, qa)
    tb, valid_b = _transforms(pb, qb)
    return _components(tb.inv() * ta, valid_a & valid_b, single)


def pose_to_matrix(position: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """Homogeneous matrices ``(4, 4)`` or ``(T, 4, 4)``; all NaN for missing samples."""
    position, quaternion, single = _as_pose(position, quaternion)
    transform, valid = _transforms(position, quaternion)
    matrix = np.where(valid[:, None, None], np.reshape(transform.as_matrix(), (-1, 4, 4)), np.nan)
    return matrix[0] if single else matrix


def pose_matrix(position, quaternion) -> np.ndarray:
    """The 4 x 4 transform of one pose: a position and an (x, y, z, w) unit quaternion.

    The single-pose form of :func:`pose_to_matrix` for code that converts one
    pose at a time many times over (the simulation's bodies at every step):
    about 20 times faster, with no check of missing samples. Its rotation comes
    from ``Rotation.as_matrix`` rather than ``RigidTransform.as_matrix``, so
    the two may differ in the last bit (about 1e-16).
    """
    out = np.eye(4)
    out[:3, :3] = Rotation.from_quat(quaternion).as_matrix()
    out[:3, 3] = position
    return out


def _apply(
    position: np.ndarray,
    quaternion: np.ndarray,
    vectors: np.ndarray,
    inverse: bool,
    translate: bool,
) -> np.ndarray:
    vectors = np.asarray(vectors, dtype=float)
    if vectors.ndim == 0 or vectors.shape[-1] != 3:
        raise ValueError(f"points and directions must have shape (..., 3), got {vectors.shape}")
    matrix = pose_to_matrix(position, quaternion)
    single = matrix.ndim == 2
    matrix = matrix.reshape(-1, 4, 4)
    rotation, translation = matrix[:, :3, :3], matrix[:, :3, 3]
    if not translate:
        translation = np.where(np.isnan(translation), np.nan, 0.0)
    if single:
        paired = vectors.reshape(1, -1, 3)
    elif vectors.ndim == 3:
        if len(vectors) != len(matrix):
            raise ValueError(f"{len(vectors)} point sets do not match {len(matrix)} poses")
        paired = vectors
    elif vectors.ndim in (1, 2):
        paired = np.broadcast_to(
            vectors.reshape(1, -1, 3), (len(matrix), vectors.reshape(-1, 3).shape[0], 3)
        )
    else:
        raise ValueError(
            f"with a pose batch, points must be (3,), (N, 3) or (T, N, 3), got {vectors.shape}"
        )
    if inverse:
        moved = np.einsum("tji,tnj->tni", rotation, paired - translation[:, None, :])
    else:
        moved = np.einsum("tij,tnj->tni", rotation, paired) + translation[:, None, :]
    if single:
        return moved.reshape(vectors.shape)
    if vectors.ndim == 1:
        return moved[:, 0, :]
    return moved


def transform_points(
    position: np.ndarray, quaternion: np.ndarray, points: np.ndarray, inverse: bool = False
) -> np.ndarray:
    """Map points from the body frame to the reference frame (or back).

    Parameters
    ----------
    position, quaternion
        Body pose(s) in the reference frame.
    points
        Points, m; shapes as in the module docstring.
    inverse
        If true, map reference-frame points into the body frame,
        ``R^T (p - t)``.

    Returns
    -------
    numpy.ndarray
        Transformed points; NaN for missing samples.
    """
    return _apply(position, quaternion, points, inverse=inverse, translate=True)


def transform_directions(
    position: np.ndarray, quaternion: np.ndarray, directions: np.ndarray, inverse: bool = False
) -> np.ndarray:
    """Rotate directions (normals, axes, forces) from the body to the reference frame (or back).

    Parameters
    ----------
    position, quaternion
        Body pose(s); the position only marks missing samples.
    directions
        Vectors; shapes as in the module docstring.
    inverse
        If true, rotate reference-frame vectors into the body frame.

    Returns
    -------
    numpy.ndarray
        Rotated vectors, lengths unchanged; NaN for missing samples.
    """
    return _apply(position, quaternion, directions, inverse=inverse, translate=False)


def continuous_quaternions(quaternion: np.ndarray) -> np.ndarray:
    """Flip quaternion signs so consecutive present samples lie in the same hemisphere.

    ``q`` and ``-q`` are the same rotation; recorders may switch between them,
    which breaks filtering and interpolation of the components. Missing (NaN)
    samples are kept and skipped: each present sample is compared with the
    previous present one.

    Parameters
    ----------
    quaternion
        ``(T, 4)`` scalar-last quaternions.

    Returns
    -------
    numpy.ndarray
        ``(T, 4)``, ``q[i] · q[j] >= 0`` for consecutive present ``i < j``,
        the first present sample unchanged.
    """
    quaternion = np.asarray(quaternion, dtype=float)
    if quaternion.ndim != 2 or quaternion.shape[1] != 4:
        raise ValueError(f"quaternions must have shape (T, 4), got {quaternion.shape}")
    present = np.flatnonzero(np.all(np.isfinite(quaternion), axis=1))
    out = quaternion.copy()
    if present.size < 2:
        return out
    kept = quaternion[present]
    opposite = np.einsum("ij,ij->i", kept[1:], kept[:-1]) < 0
    sign = np.where(np.concatenate([[False], np.cumsum(opposite) % 2 == 1]), -1.0, 1.0)
    out[present] = kept * sign[:, None]
    return out
