"""The nine grasp types of the iObject experiment (paper 004, Sec. IV-C, Fig. 1).

Side and top precision grasps with 5, 4, 3 and 2 fingertips, and the side
power grasp. Each type says how many contact regions k-means looks for (the
number of fingers; 11 for the power grasp, the paper's empirical choice) and
which measures are defined for it (paper 004, Sec. V-B and Table IV): Q4, the
volume of the contact polyhedron, needs at least four contacts; Q5 and Q6 are
not used for two-finger grasps, whose punctual approximation is too coarse at
the iObject's resolution.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final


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
