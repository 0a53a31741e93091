"""The simulated Barrett hand's configuration of each robot grasp type, as data for the planners.

The robot grasp types and the human-to-robot mapping are the tables of
:mod:`workbench.data.grasp_types` (Table 2 of Lin and Sun, "Robot grasp
planning based on demonstrated grasp strategies", The International Journal of
Robotics Research, 2015). A :class:`GraspType` says how the simulated hand
performs one of them: which finger is the thumb, which fingers close against
it, the spread preshape and whether the spread is searched (sphere types only,
in a second stage), and the palm rule: power types must touch the object with
the palm, precision types must not (Sec. 5.1: "whether the grasp is a power
grasp or not determines whether the object should be in contact with the palm;
and whether the grasp is a sphere grasp or not determines whether the search
subspace of the spread angle can be rejected").

References
----------
.. [1] Lin and Sun (2015), Sec. 4 (Eq. 10-11), Sec. 5.1 and Table 2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["GRASP_TYPES", "GraspType", "grasp_type"]

PALM_RULES = ("required", "forbidden", "any")


@dataclass(frozen=True)
class GraspType:
    """A robot grasp type.

    Parameters
    ----------
    name
        Type name.
    palm
        ``"required"`` (power), ``"forbidden"`` (precision) or ``"any"``.
    spread
        Spread preshape, rad (the value of stage 1 for sphere types).
    search_spread
        Whether the spread is searched in a second stage (sphere types).
    spread_range
        Range of the second-stage spread search, rad.
    thumb
        Finger acting as the thumb; None for the hand's thumb.
    closing
        Fingers closed against the thumb; None for every other finger.
    """

    name: str
    palm: str
    spread: float = 0.0
    search_spread: bool = False
    spread_range: tuple[float, float] = (0.0, np.pi / 2)
    thumb: str | None = None
    closing: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        if self.palm not in PALM_RULES:
            raise ValueError(f"palm must be one of {PALM_RULES}, got {self.palm!r}")
        if not self.spread_range[0] <= self.spread_range[1]:
            raise ValueError("spread_range must be (low <= high)")

    def palm_ok(self, palm_contact: bool) -> bool:
        """Whether a grasp with (or without) palm contact obeys the palm rule."""
        return self.palm == "any" or (self.palm == "required") == bool(palm_contact)

    @property
    def palm_rejection(self) -> str | None:
        """Status of a grasp breaking the palm rule: ``"palm_required"``, ``"palm_forbidden"``, None for ``"any"``."""
        return {"required": "palm_required", "forbidden": "palm_forbidden"}.get(self.palm)

    def thumb_finger(self, hand) -> str:
        """The thumb finger on ``hand``."""
        return self.thumb or hand.thumb

    def closing_fingers(self, hand) -> tuple[str, ...]:
        """The fingers that close against the thumb on ``hand``."""
        thumb = self.thumb_finger(hand)
        return (
            self.closing
            if self.closing is not None
            else tuple(f for f in hand.finger_names if f != thumb)
        )


#: The five Barrett grasp types of paper 003, Table 2. Non-sphere types adduct
#: the fingers completely (spread 0); sphere types start from the symmetric
#: 60-degree preshape and search the spread from 0 to 90 degrees. The lateral
#: pinch opposes F1 (as the thumb) to F2 at a 90-degree spread, with F3 open.
GRASP_TYPES: dict[str, GraspType] = {
    "power": GraspType("power", palm="required"),
    "power_sphere": GraspType(
        "power_sphere", palm="required", spread=np.pi / 3, search_spread=True
    ),
    "precision": GraspType("precision", palm="forbidden"),
    "precision_sphere": GraspType(
        "precision_sphere", palm="forbidden", spread=np.pi / 3, search_spread=True
    ),
    "lateral_pinch": GraspType(
        "lateral_pinch", palm="forbidden", spread=np.pi / 2, thumb="F1", closing=("F2",)
    ),
}


def grasp_type(name: str | GraspType) -> GraspType:
    """A robot grasp type by name (or passed through)."""
    if isinstance(name, GraspType):
        return name
    if name not in GRASP_TYPES:
        raise ValueError(f"unknown grasp type {name!r}; known: {sorted(GRASP_TYPES)}")
    return GRASP_TYPES[name]
