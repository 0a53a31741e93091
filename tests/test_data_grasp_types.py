"""The grasp-type tables: human and robot taxonomies, their mapping, and the iObject types."""

import numpy as np
import pytest

from workbench.data.grasp_types import (
    HUMAN_GRASP_NAMES,
    HUMAN_GRASP_TYPES,
    HUMAN_TO_ROBOT,
    IOBJECT_GRASP_TYPES,
    ROBOT_GRASP_NAMES,
    ROBOT_GRASP_TYPES,
    iobject_grasp_type,
    to_robot_types,
)
from workbench.sim import GRASP_TYPES


def test_taxonomy_table_2():
    assert len(HUMAN_GRASP_TYPES) == 12 and set(HUMAN_TO_ROBOT) == set(HUMAN_GRASP_TYPES)
    assert set(HUMAN_TO_ROBOT.values()) == set(ROBOT_GRASP_TYPES)
    robot = to_robot_types(list(HUMAN_GRASP_TYPES))
    counts = {t: int(np.sum(robot == t)) for t in ROBOT_GRASP_TYPES}
    assert counts == {
        "power": 4,
        "power_sphere": 2,
        "precision": 4,
        "precision_sphere": 1,
        "lateral_pinch": 1,
    }
    assert to_robot_types(["tripod"])[0] == "precision_sphere"
    assert to_robot_types(["lateral_pinch", "small_wrap"]).tolist() == ["lateral_pinch", "power"]
    assert to_robot_types(np.array([], dtype=str)).shape == (0,)
    with pytest.raises(ValueError, match="unknown"):
        to_robot_types(["fist"])
    with pytest.raises(TypeError):
        HUMAN_TO_ROBOT["fist"] = "power"


def test_names_cover_the_types():
    assert tuple(HUMAN_GRASP_NAMES) == HUMAN_GRASP_TYPES
    assert tuple(ROBOT_GRASP_NAMES) == ROBOT_GRASP_TYPES
    assert tuple(GRASP_TYPES) == ROBOT_GRASP_TYPES  # the simulated hand configures every robot type


def test_iobject_grasp_types():
    assert [g.id for g in IOBJECT_GRASP_TYPES] == [
        "side_5",
        "side_4",
        "side_3",
        "side_2",
        "side_power",
        "top_5",
        "top_4",
        "top_3",
        "top_2",
    ]
    assert iobject_grasp_type("side_power").n_contacts == 11
    assert iobject_grasp_type("top_3").n_contacts == 3
    assert iobject_grasp_type("top_3").placement == "top"
    with pytest.raises(ValueError, match="side_5"):
        iobject_grasp_type("side_6")
