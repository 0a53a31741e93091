"""Wrench spaces and grasp quality measures.

Pure functions over arrays: the contact model (:mod:`.contact_model`: friction,
cone edges, torque scale, soft fingers, taken by every function that builds
wrenches), contacts and friction cones (:mod:`.cones`), primitive wrenches and
the grasp matrix (:mod:`.wrenches`), robust convex hulls of wrench sets
(:mod:`.hull`; compiled Quickhull or Qhull, ``$WORKBENCH_HULL``) and membership
in their facet inequalities (:mod:`.halfspaces`), Q1 and force closure without
the whole hull (:mod:`.epsilon`), the exact shared-normal reduction
(:mod:`.reduction`), L1 and L-infinity wrench spaces (:mod:`.wrench_space`),
Q1-Q6 and their registry (:mod:`.measures`), task wrench coverage
(:mod:`.task`), grasp choice for a task (:mod:`.task_selection`), the task
samples of demonstrations (:mod:`.task_samples`), coverage curves and the
tables of a search (:mod:`.coverage_curves`, :mod:`.coverage_findings`),
skewness (:mod:`.skewness`) and the pose-deviation score
(:mod:`.pose_deviation`).

Conventions: SI units; contact normals point into the object; wrenches are
``[fx, fy, fz, lambda tx, lambda ty, lambda tz]`` about the centre of mass with
the torque scale ``lambda`` explicit; quaternions are (x, y, z, w).
"""

from .cones import friction_cone_edges, tangent_basis
from .contact_model import ContactModel, default_torque_scale
from .epsilon import EpsilonQuality, epsilon_quality
from .hull import HULL_ENVIRONMENT, HULL_METHODS, WrenchHull, hull_method
from .measures import (
    QUALITY_MEASURES,
    VOLUME_BUDGET,
    QualityMeasure,
    QualityMeasures,
    VolumeBudgetError,
    centroid_distance,
    contact_volume,
    grasp_matrix_singular_values,
    quality_measure,
    quality_measures,
    quality_measures_batch,
)
from .pose_deviation import deviation_score, pose_deviation, pose_deviation_score
from .reduction import hull_contacts
from .skewness import principal_axis, skewness
from .task import (
    BARRETT_MAX_FORCE,
    TaskWrenchSet,
    coverage_curve,
    k0,
    k_max,
    task_ball_quality,
    task_coverage,
    task_coverage_batch,
    task_ellipsoid_quality,
)
from .wrench_space import (
    grasp_epsilon_quality,
    grasp_wrench_space,
    grasp_wrenches,
    minkowski_sum_vertices,
)
from .wrenches import grasp_matrix, primitive_wrenches, scale_torques

__all__ = [
    "BARRETT_MAX_FORCE",
    "HULL_ENVIRONMENT",
    "HULL_METHODS",
    "QUALITY_MEASURES",
    "VOLUME_BUDGET",
    "ContactModel",
    "EpsilonQuality",
    "QualityMeasure",
    "QualityMeasures",
    "TaskWrenchSet",
    "VolumeBudgetError",
    "WrenchHull",
    "centroid_distance",
    "contact_volume",
    "coverage_curve",
    "default_torque_scale",
    "deviation_score",
    "epsilon_quality",
    "friction_cone_edges",
    "grasp_epsilon_quality",
    "grasp_matrix",
    "grasp_matrix_singular_values",
    "grasp_wrench_space",
    "grasp_wrenches",
    "hull_contacts",
    "hull_method",
    "k0",
    "k_max",
    "minkowski_sum_vertices",
    "pose_deviation",
    "pose_deviation_score",
    "primitive_wrenches",
    "principal_axis",
    "quality_measure",
    "quality_measures",
    "quality_measures_batch",
    "scale_torques",
    "skewness",
    "tangent_basis",
    "task_ball_quality",
    "task_coverage",
    "task_coverage_batch",
    "task_ellipsoid_quality",
]
