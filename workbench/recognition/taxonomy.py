"""The grasp taxonomy of Lin & Sun (2015): 12 human grasp types and their Barrett-hand counterparts.

The human types are those of Fig. 10 (a subset of Cutkosky's taxonomy), in the paper's order. Table 2
groups them into the five types a Barrett hand can perform; in the extracted table each robot type
stands on the first row of the human types it covers:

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
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

__all__ = [
    "HUMAN_GRASP_NAMES",
    "HUMAN_GRASP_TYPES",
    "HUMAN_TO_ROBOT",
    "ROBOT_GRASP_NAMES",
    "ROBOT_GRASP_TYPES",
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
    """Map human grasp type ids to Barrett-hand grasp type ids (Table 2 of Lin & Sun 2015).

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
