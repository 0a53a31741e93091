"""Simulated grasp planning with pybullet (papers 003, 000 and 002).

Modules, from the description of the hand to the studies' building blocks:

* :mod:`~workbench.sim.hand_spec` - a hand as data (:data:`BARRETT_BH8`);
  :mod:`~workbench.sim.urdf` - its generated URDF;
  :mod:`~workbench.sim.kinematics` - finger and thumb-chain kinematics (003 Eq. 6-9).
* :mod:`~workbench.sim.engine` - pybullet, imported without its banner;
  :mod:`~workbench.sim.cache` - generated files, safe to build from many processes at once.
* :mod:`~workbench.sim.decomposition`, :mod:`~workbench.sim.world` - objects
  and hands in pybullet (DIRECT clients owned by the caller).
* :mod:`~workbench.sim.closing` - kinematic closing (with the BH8's breakaway
  clutch), contacts, approach;
  :mod:`~workbench.sim.dynamics` - motor closing (the same clutch) and the table world.
* :mod:`~workbench.sim.grasp_types`, :mod:`~workbench.sim.scoring`,
  :mod:`~workbench.sim.thumb_search` - the thumb-constrained search (003 Eq. 4-11);
  :mod:`~workbench.sim.baseline` - the unconstrained planner.
* :mod:`~workbench.sim.planned`, :mod:`~workbench.sim.robustness` - size and
  thumb-position errors (003 Sec. 5.4);
  :mod:`~workbench.sim.uncertainty` - pose uncertainty by dynamic sampling (002);
  :mod:`~workbench.sim.trace` - a dynamic simulation's states kept to be drawn later.
* :mod:`~workbench.sim.table_clearance`, :mod:`~workbench.sim.execution_clearance` - the hand
  above the table the object rests on, planned and executed; grasp descriptors (002);
  :mod:`~workbench.sim.grasp_selection` - grasps chosen by the criteria of 002 (Q1, skewness,
  the execution at the nominal pose).
"""

from workbench.sim.baseline import (
    UNCONSTRAINED,
    approach_directions,
    closes_same_fingers,
    unconstrained_search,
    with_palm_rule,
)
from workbench.sim.closing import (
    ClosedGrasp,
    Contacts,
    FingerClosure,
    approach_until_contact,
    close_finger,
    close_hand,
)
from workbench.sim.decomposition import convex_pieces, reduce_hull
from workbench.sim.dynamics import CoupledDriver, DynamicsSettings, DynamicWorld, dynamic_close
from workbench.sim.grasp_types import GRASP_TYPES, GraspType, grasp_type
from workbench.sim.hand_spec import BARRETT_BH8, FingerSpec, HandSpec
from workbench.sim.kinematics import (
    finger_frames,
    hand_link_poses,
    placement_frame,
    thumb_tip_transform,
    wrist_from_thumb,
)
from workbench.sim.planned import PlannedGrasp
from workbench.sim.robustness import size_robustness, thumb_position_robustness
from workbench.sim.scoring import QualitySettings, grasp_quality, grasp_record
from workbench.sim.surface import surface_points_normals
from workbench.sim.thumb_search import (
    SearchGrid,
    SearchResult,
    search_placement,
    thumb_constrained_search,
)
from workbench.sim.uncertainty import (
    DynamicGrasp,
    Thresholds,
    UncertaintyResult,
    pose_uncertainty,
    pose_uncertainty_sweep,
    simulate_grasp,
)
from workbench.sim.urdf import hand_urdf, hand_urdf_path
from workbench.sim.world import GraspWorld, SimObject

__all__ = [
    "BARRETT_BH8",
    "GRASP_TYPES",
    "UNCONSTRAINED",
    "ClosedGrasp",
    "Contacts",
    "FingerClosure",
    "CoupledDriver",
    "DynamicGrasp",
    "DynamicWorld",
    "DynamicsSettings",
    "FingerSpec",
    "GraspType",
    "GraspWorld",
    "HandSpec",
    "PlannedGrasp",
    "QualitySettings",
    "SearchGrid",
    "SearchResult",
    "SimObject",
    "Thresholds",
    "UncertaintyResult",
    "approach_directions",
    "approach_until_contact",
    "close_finger",
    "close_hand",
    "closes_same_fingers",
    "convex_pieces",
    "dynamic_close",
    "finger_frames",
    "grasp_quality",
    "grasp_record",
    "grasp_type",
    "hand_link_poses",
    "hand_urdf",
    "hand_urdf_path",
    "placement_frame",
    "pose_uncertainty",
    "pose_uncertainty_sweep",
    "reduce_hull",
    "search_placement",
    "simulate_grasp",
    "size_robustness",
    "surface_points_normals",
    "thumb_constrained_search",
    "thumb_position_robustness",
    "thumb_tip_transform",
    "unconstrained_search",
    "with_palm_rule",
    "wrist_from_thumb",
]
