"""Geometry: frames over time, the iObject shell, superquadrics, planar dual quaternions, object meshes, the hand.

Pure functions and small dataclasses over arrays; SI units, scalar-last
quaternions through :mod:`scipy.spatial.transform`, meshes through trimesh.

Modules: :mod:`~workbench.geometry.frames` (rigid poses over time),
:mod:`~workbench.geometry.iobject` (the sensorised decagonal can),
:mod:`~workbench.geometry.superquadric` (paper 002, Eq. 1-3),
:mod:`~workbench.geometry.dual_quaternion` (paper 002, planar pose uncertainty),
:mod:`~workbench.geometry.primitives` (meshes),
:mod:`~workbench.geometry.mesh_proximity` (closest points on a mesh, many small queries),
:mod:`~workbench.geometry.rigid_object` (mass properties and features),
:mod:`~workbench.geometry.tools` (pencil, knife, hammer, ...),
:mod:`~workbench.geometry.objects` (the ``make_object`` registry),
:mod:`~workbench.geometry.body_frames` (tracked bodies in each other's frames, the
thumb on the object), :mod:`~workbench.geometry.hand_skeleton` (a kinematic hand posed
by joint angles or a 14-sensor glove) and :mod:`~workbench.geometry.vectors` (checked
unit vectors).
"""

from workbench.geometry.body_frames import ThumbPlacement, body_in_frame, thumb_placement
from workbench.geometry.dual_quaternion import (
    PlanarPoseDistribution,
    dq_apply,
    dq_compose,
    dq_from_planar,
    dq_identity,
    dq_inverse,
    dq_to_planar,
    dq_to_pose3d,
)
from workbench.geometry.frames import (
    compose_poses,
    continuous_quaternions,
    invert_pose,
    pose_is_valid,
    pose_matrix,
    pose_to_matrix,
    relative_pose,
    transform_directions,
    transform_points,
)
from workbench.geometry.hand_skeleton import HandSkeleton, glove_joint_angles, posture_line_strips
from workbench.geometry.iobject import iobject_layout, iobject_mesh, shell_point, shell_uv
from workbench.geometry.objects import make_object, object_names
from workbench.geometry.primitives import (
    box_mesh,
    cone_mesh,
    cylinder_mesh,
    hollow_sphere_mesh,
    revolved_mesh,
    sphere_mesh,
    torus_mesh,
    tube_mesh,
)
from workbench.geometry.rigid_object import Part, RigidObject
from workbench.geometry.superquadric import Superquadric
from workbench.geometry.vectors import unit_vector

__all__ = [
    "HandSkeleton",
    "Part",
    "PlanarPoseDistribution",
    "RigidObject",
    "Superquadric",
    "ThumbPlacement",
    "body_in_frame",
    "box_mesh",
    "compose_poses",
    "cone_mesh",
    "continuous_quaternions",
    "cylinder_mesh",
    "dq_apply",
    "dq_compose",
    "dq_from_planar",
    "dq_identity",
    "dq_inverse",
    "dq_to_planar",
    "dq_to_pose3d",
    "glove_joint_angles",
    "hollow_sphere_mesh",
    "invert_pose",
    "iobject_layout",
    "iobject_mesh",
    "make_object",
    "object_names",
    "pose_is_valid",
    "pose_matrix",
    "pose_to_matrix",
    "posture_line_strips",
    "relative_pose",
    "revolved_mesh",
    "shell_point",
    "shell_uv",
    "sphere_mesh",
    "thumb_placement",
    "torus_mesh",
    "transform_directions",
    "transform_points",
    "tube_mesh",
    "unit_vector",
]
