"""Grasp-type tables: the human and robot taxonomies, their mapping, and the iObject grasp types.

Human and robot types
    The 12 human grasp types are those of Fig. 10 of Lin and Sun, "Robot grasp planning based on
    demonstrated grasp strategies", The International Journal of Robotics Research (2015), a subset of
    Cutkosky's taxonomy, in the paper's order. Its Table 2 groups them into the five types a Barrett hand
    can perform; in the extracted table each robot type stands on the first row of the human types it
    covers:

    =========================  ================
    human                      robot
    =========================  ================
    large, medium, small wrap  power
    adducted thumb             power
    power sphere               power sphere
    precision sphere           power sphere
    tripod                     precision sphere
    four- to one-finger-thumb  precision
    lateral pinch              lateral pinch
    =========================  ================

iObject types
    The nine grasp types of "Evaluation of grasp quality measures on human grasps with a sensorized
    object" (Sec. IV-C, Fig. 1): side and top precision grasps with 5, 4, 3 and 2 fingertips, and the
    side power grasp. Each type says how many contact regions k-means looks for (the number of fingers;
    11 for the power grasp, the paper's empirical choice); which measures are defined for that number
    of contacts (Sec. V-B and Table IV) is in the registry of quality measures,
    :data:`workbench.grasp.measures.QUALITY_MEASURES`.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Final

import numpy as np

__all__ = [
    "HUMAN_GRASP_NAMES",
    "HUMAN_GRASP_TYPES",
    "HUMAN_TO_ROBOT",
    "IOBJECT_GRASP_TYPES",
    "IObjectGraspType",
    "ROBOT_GRASP_NAMES",
    "ROBOT_GRASP_TYPES",
    "iobject_grasp_type",
    "to_robot_types",
]

#: Display names of the human grasp types (Fig. 10 (a)-(l)), keyed by their stable ids.
HUMAN_GRASP_NAMES = MappingProxyType(
    {
        "large_wrap": "Large wrap",
        "medium_wrap": "Medium wrap",
        "small_wrap": "Small wrap",
        "adducted_thumb": "Adducted thumb",
        "power_sphere": "Power sphere",
        "precision_sphere": "Precision sphere",
        "tripod": "Tripod",
        "lateral_pinch": "Lateral pinch",
        "four_finger_thumb": "Four-finger-thumb precision",
        "three_finger_thumb": "Three-finger-thumb precision",
        "two_finger_thumb": "Two-finger-thumb precision",
        "one_finger_thumb": "One-finger-thumb precision",
    }
)
#: The 12 human grasp type ids, in the order of Fig. 10.
HUMAN_GRASP_TYPES: tuple[str, ...] = tuple(HUMAN_GRASP_NAMES)

#: Display names of the Barrett-hand grasp types (Section 5.1), keyed by their ids.
ROBOT_GRASP_NAMES = MappingProxyType(
    {
        "power": "Power",
        "power_sphere": "Power sphere",
        "precision": "Precision",
        "precision_sphere": "Precision sphere",
        "lateral_pinch": "Lateral pinch",
    }
)
#: The 5 robot grasp type ids.
ROBOT_GRASP_TYPES: tuple[str, ...] = tuple(ROBOT_GRASP_NAMES)

#: Human-to-robot grasp type dictionary (Table 2).
HUMAN_TO_ROBOT = MappingProxyType(
    {
        "large_wrap": "power",
        "medium_wrap": "power",
        "small_wrap": "power",
        "adducted_thumb": "power",
        "power_sphere": "power_sphere",
        "precision_sphere": "power_sphere",
        "tripod": "precision_sphere",
        "four_finger_thumb": "precision",
        "three_finger_thumb": "precision",
        "two_finger_thumb": "precision",
        "one_finger_thumb": "precision",
        "lateral_pinch": "lateral_pinch",
    }
)


def to_robot_types(human_types) -> np.ndarray:
    """Map human grasp type ids to Barrett-hand grasp type ids (Table 2 of Lin and Sun, 2015).

    Parameters
    ----------
    human_types : array-like of str
        Ids from :data:`HUMAN_GRASP_TYPES`.

    Returns
    -------
    ndarray of str, same shape

    Raises
    ------
    ValueError
        If an id is not a human grasp type.
    """
    values = np.asarray(human_types, dtype=object)
    unknown = sorted({str(v) for v in values.ravel()} - set(HUMAN_TO_ROBOT))
    if unknown:
        raise ValueError(
            f"unknown human grasp types {unknown}; expected ids from {HUMAN_GRASP_TYPES}"
        )
    return np.vectorize(HUMAN_TO_ROBOT.__getitem__, otypes=[object])(values).astype(str)


@dataclass(frozen=True)
class IObjectGraspType:
    """One grasp type of the iObject experiment."""

    id: str
    label: str
    placement: str  # "side" or "top"
    n_fingers: int
    power: bool = False

    @property
    def n_contacts(self) -> int:
        """k of the k-means contact extraction: fingers, or 11 for the power grasp."""
        return 11 if self.power else self.n_fingers


IOBJECT_GRASP_TYPES: Final[tuple[IObjectGraspType, ...]] = (
    IObjectGraspType("side_5", "Side, 5 fingers", "side", 5),
    IObjectGraspType("side_4", "Side, 4 fingers", "side", 4),
    IObjectGraspType("side_3", "Side, 3 fingers", "side", 3),
    IObjectGraspType("side_2", "Side, 2 fingers", "side", 2),
    IObjectGraspType("side_power", "Side, power grasp", "side", 5, power=True),
    IObjectGraspType("top_5", "Top, 5 fingers", "top", 5),
    IObjectGraspType("top_4", "Top, 4 fingers", "top", 4),
    IObjectGraspType("top_3", "Top, 3 fingers", "top", 3),
    IObjectGraspType("top_2", "Top, 2 fingers", "top", 2),
)


def iobject_grasp_type(grasp_id: str) -> IObjectGraspType:
    """The grasp type with this id; ValueError naming the valid ids otherwise."""
    for grasp in IOBJECT_GRASP_TYPES:
        if grasp.id == grasp_id:
            return grasp
    raise ValueError(
        f"unknown iObject grasp type {grasp_id!r}; known: {', '.join(g.id for g in IOBJECT_GRASP_TYPES)}"
    )
