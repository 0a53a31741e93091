"""Hand postures of the 12 grasp types in the 14 sensors of a 5DT Data Glove 14.

A posture is a vector of 14 bend values in :data:`~workbench.io.glove.GLOVE_14_SENSORS`
order, each the proportion of the sensor's range of motion (0 = the open, flat
hand with spread fingers; 1 = the fist with the fingers pressed together), as
the glove reports them (paper 003, Sec. 5.1). The final posture of a grasp is
built from the hand's geometry and the size of the part of the object the hand
closes on (its *grip size*: a diameter or a thickness):

* **wrap** (large, medium, small wrap, adducted thumb, power sphere): each finger
  curls around the object; the angle a finger of length ``L`` turns through when
  it lies on a circle of radius ``r + t`` (object radius plus half the finger's
  thickness), after the palm segment of length ``p`` that is tangent to it, is
  ``atan(p / (r + t)) + L / (r + t)``; the bend value is that angle over the
  finger's total flexion range (MCP + PIP + DIP), so a thin handle closes the
  hand more than a can;
* **precision** (four- to one-finger-thumb, tripod, precision sphere): the
  fingertips oppose the thumb tip at an aperture equal to the grip size; the
  flexion falls linearly from its value at pad-to-pad contact to 0 at the
  hand's largest functional aperture; fingers that take no part curl out of the
  way;
* **lateral pinch**: the fingers curl as in a fist and the thumb pad presses on
  the side of the index finger;
* spread: sphere and tripod grasps space the digits evenly around the object,
  so neighbouring fingertips are ``pi d / n_digits`` apart; the abduction angle
  that puts fingertips at that distance from MCP joints ``MCP_SPACING_M`` apart
  is ``2 asin((tip - mcp) / (2 L))``; prismatic grasps keep the fingers adducted.

Every length scales with the subject's hand size. Where the types differ on the
way rather than at the end (lateral pinch versus small wrap), the difference is
in :func:`preshape_posture` and the timing of the motion (``glove_motion``).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Final

import numpy as np

from workbench.io.glove import GLOVE_14_SENSORS

__all__ = [
    "FINGERS",
    "GRASPS",
    "OBJECTS",
    "GraspSpec",
    "GloveObject",
    "final_posture",
    "open_posture",
    "preshape_posture",
    "sensor_index",
]

#: The four fingers, in the glove's order.
FINGERS: Final[tuple[str, ...]] = ("index", "middle", "ring", "little")
_DIGITS = ("thumb",) + FINGERS

#: Length of the phalanges (proximal + middle + distal; thumb: proximal + distal), m,
#: adult hand of average size.
PHALANX_LENGTH_M: Final = MappingProxyType(
    {"thumb": 0.053, "index": 0.078, "middle": 0.088, "ring": 0.084, "little": 0.066}
)
#: Total flexion range, rad: fingers MCP 90 + PIP 110 + DIP 80 degrees; thumb MCP 60 + IP 80 degrees.
FLEXION_RANGE_RAD: Final = MappingProxyType(
    {"thumb": np.radians(140.0), **{f: np.radians(280.0) for f in FINGERS}}
)
#: Half the thickness of a finger, m: the finger's axis lies this far from the surface it touches.
FINGER_HALF_THICKNESS_M: Final[float] = 0.009
#: Length of the distal palm between the palm's contact with the object and the MCP joints, m.
PALM_TANGENT_M: Final[float] = 0.020
#: Largest functional aperture between the thumb tip and the fingertips, m.
MAX_APERTURE_M: Final[float] = 0.12
#: Distance between neighbouring MCP joints, m (the width of a finger).
MCP_SPACING_M: Final[float] = 0.020
#: Range of the abduction angle between neighbouring fingers, rad.
ABDUCTION_RANGE_RAD: Final[float] = np.radians(25.0)
#: MCP and PIP bend values of a finger at pad-to-pad contact with the thumb.
PINCH_FLEXION: Final[tuple[float, float]] = (0.45, 0.40)
#: Thumb MCP and IP bend values at pad-to-pad contact.
THUMB_PINCH_FLEXION: Final[tuple[float, float]] = (0.40, 0.30)
#: MCP and PIP bend values of an idle finger curled out of the way of a precision grasp.
TUCKED_FLEXION: Final[tuple[float, float]] = (0.55, 0.65)
#: MCP and PIP bend values of the index and of the other fingers in a lateral pinch.
LATERAL_INDEX_FLEXION: Final[tuple[float, float]] = (0.60, 0.75)
LATERAL_FINGER_FLEXION: Final[tuple[float, float]] = (0.75, 0.85)
#: Thumb MCP and IP bend values of a thumb pressing on the side of the index (lateral pinch)
#: and of a thumb laid along a handle (adducted thumb).
LATERAL_THUMB_FLEXION: Final[tuple[float, float]] = (0.45, 0.40)
ALONG_HANDLE_THUMB_FLEXION: Final[tuple[float, float]] = (0.15, 0.10)
#: Thumb-index abduction value of a thumb closed onto the index (1 - its angle over the range),
#: by how the thumb meets the object: wrapped around it, opposed to the fingertips, against the index.
THUMB_CLOSED_ABDUCTION: Final = MappingProxyType(
    {"wrap": 0.80, "precision": 0.60, "adducted": 0.95}
)
#: The relaxed open hand at the start of a demonstration: flexion and abduction values.
OPEN_FLEXION: Final[float] = 0.10
OPEN_ABDUCTION: Final[float] = 0.35
#: Pre-shape of a precision grasp: the flexion of the fingers taking part is multiplied by
#: this factor (they extend) and the digits spread to this abduction value.
PRESHAPE_EXTENSION: Final[float] = 0.3
PRESHAPE_SPREAD: Final[float] = 0.05


def sensor_index(name: str) -> int:
    """Column of a sensor in :data:`GLOVE_14_SENSORS`."""
    return GLOVE_14_SENSORS.index(name)


def _abduction_sensors(digits: tuple[str, ...]) -> list[int]:
    """The abduction sensors between neighbouring digits of ``digits`` (thumb-index included)."""
    pairs = zip(_DIGITS[:-1], _DIGITS[1:])
    return [
        sensor_index(f"{a}_{b}_abd" if a != "thumb" else "thumb_index_abd")
        for a, b in pairs
        if a in digits and b in digits
    ]


@dataclass(frozen=True)
class GraspSpec:
    """How a grasp type shapes the hand.

    Parameters
    ----------
    family
        ``"wrap"``, ``"precision"`` or ``"lateral"`` (module docstring).
    fingers
        The fingers that touch the object (the thumb always does).
    spread
        Whether the digits spread around the object (sphere, tripod).
    thumb
        How the thumb meets the object: ``"wrap"``, ``"precision"``, ``"adducted"``.
    """

    family: str
    fingers: tuple[str, ...]
    spread: bool
    thumb: str

    @property
    def preshapes(self) -> bool:
        """Precision grasps open wider before they close (the grip aperture of a reach overshoots the object)."""
        return self.family == "precision"


#: The 12 grasp types of paper 003, Fig. 10, by the ids of ``workbench.data.grasp_types``.
GRASPS: Final = MappingProxyType(
    {
        "large_wrap": GraspSpec("wrap", FINGERS, False, "wrap"),
        "medium_wrap": GraspSpec("wrap", FINGERS, False, "wrap"),
        "small_wrap": GraspSpec("wrap", FINGERS, False, "wrap"),
        "adducted_thumb": GraspSpec("wrap", FINGERS, False, "adducted"),
        "power_sphere": GraspSpec("wrap", FINGERS, True, "wrap"),
        "precision_sphere": GraspSpec("precision", FINGERS, True, "precision"),
        "tripod": GraspSpec("precision", ("index", "middle"), True, "precision"),
        "lateral_pinch": GraspSpec("lateral", FINGERS, False, "adducted"),
        "four_finger_thumb": GraspSpec("precision", FINGERS, False, "precision"),
        "three_finger_thumb": GraspSpec(
            "precision", ("index", "middle", "ring"), False, "precision"
        ),
        "two_finger_thumb": GraspSpec("precision", ("index", "middle"), False, "precision"),
        "one_finger_thumb": GraspSpec("precision", ("index",), False, "precision"),
    }
)


@dataclass(frozen=True)
class GloveObject:
    """An everyday object of the glove study.

    Parameters
    ----------
    name
        Id used as the ``object`` label.
    grip_size_m
        Diameter or thickness of the part the hand closes on, m.
    grasp_types
        The grasp types the subjects are asked to use on it.
    """

    name: str
    grip_size_m: float
    grasp_types: tuple[str, ...]


#: Eighteen everyday objects, each with the two grasp types people use on it;
#: every grasp type is used on three objects.
OBJECTS: Final[tuple[GloveObject, ...]] = (
    GloveObject("screwdriver", 0.030, ("small_wrap", "adducted_thumb")),
    GloveObject("dry_erase_marker", 0.019, ("small_wrap", "two_finger_thumb")),
    GloveObject("kitchen_knife", 0.022, ("adducted_thumb", "small_wrap")),
    GloveObject("hammer", 0.032, ("medium_wrap", "adducted_thumb")),
    GloveObject("water_bottle", 0.065, ("medium_wrap", "four_finger_thumb")),
    GloveObject("soda_can", 0.066, ("medium_wrap", "four_finger_thumb")),
    GloveObject("coffee_can", 0.100, ("large_wrap", "four_finger_thumb")),
    GloveObject("cereal_box", 0.085, ("large_wrap", "three_finger_thumb")),
    GloveObject("mug", 0.080, ("large_wrap", "three_finger_thumb")),
    GloveObject("tennis_ball", 0.067, ("power_sphere", "precision_sphere")),
    GloveObject("orange", 0.075, ("power_sphere", "precision_sphere")),
    GloveObject("light_bulb", 0.060, ("power_sphere", "precision_sphere")),
    GloveObject("golf_ball", 0.043, ("tripod", "three_finger_thumb")),
    GloveObject("pencil", 0.007, ("tripod", "one_finger_thumb")),
    GloveObject("bottle_cap", 0.030, ("tripod", "two_finger_thumb")),
    GloveObject("key", 0.003, ("lateral_pinch", "one_finger_thumb")),
    GloveObject("credit_card", 0.001, ("lateral_pinch", "two_finger_thumb")),
    GloveObject("spoon", 0.012, ("lateral_pinch", "one_finger_thumb")),
)


def _check(grasp_type: str, grip_size_m: float, hand_scale: float) -> GraspSpec:
    if grasp_type not in GRASPS:
        raise ValueError(f"unknown grasp type {grasp_type!r}; expected one of {', '.join(GRASPS)}")
    if not (np.isfinite(grip_size_m) and grip_size_m >= 0):
        raise ValueError(f"grip_size_m must be a non-negative length, got {grip_size_m!r}")
    if not (np.isfinite(hand_scale) and hand_scale > 0):
        raise ValueError(f"hand_scale must be positive, got {hand_scale!r}")
    return GRASPS[grasp_type]


def _wrap_flexion(digit: str, grip_size_m: float, hand_scale: float) -> float:
    radius = grip_size_m / 2.0 + FINGER_HALF_THICKNESS_M * hand_scale
    angle = (
        np.arctan(PALM_TANGENT_M * hand_scale / radius)
        + PHALANX_LENGTH_M[digit] * hand_scale / radius
    )
    return float(np.clip(angle / FLEXION_RANGE_RAD[digit], 0.0, 1.0))


def _opening(grip_size_m: float, hand_scale: float) -> float:
    """1 at pad-to-pad contact, 0 at the largest aperture (linear in between)."""
    return float(np.clip(1.0 - grip_size_m / (MAX_APERTURE_M * hand_scale), 0.0, 1.0))


def _spread_abduction(n_digits: int, grip_size_m: float, hand_scale: float) -> float:
    tip_gap = np.pi * grip_size_m / n_digits
    excess = max(tip_gap - MCP_SPACING_M * hand_scale, 0.0)
    chord = min(excess / (2.0 * PHALANX_LENGTH_M["middle"] * hand_scale), 1.0)
    return float(np.clip(1.0 - 2.0 * np.arcsin(chord) / ABDUCTION_RANGE_RAD, 0.0, 1.0))


def open_posture() -> np.ndarray:
    """The relaxed open hand every demonstration starts from, shape ``(14,)``."""
    posture = np.full(len(GLOVE_14_SENSORS), OPEN_FLEXION)
    posture[_abduction_sensors(_DIGITS)] = OPEN_ABDUCTION
    return posture


def final_posture(grasp_type: str, grip_size_m: float, hand_scale: float = 1.0) -> np.ndarray:
    """Bend values of the hand holding an object (module docstring).

    Parameters
    ----------
    grasp_type
        One of :data:`GRASPS` (the ids of ``workbench.data.grasp_types``).
    grip_size_m
        Diameter or thickness of the part the hand closes on, m.
    hand_scale
        Size of the hand relative to the average hand (lengths scale with it).

    Returns
    -------
    numpy.ndarray
        Shape ``(14,)``, values in [0, 1], :data:`GLOVE_14_SENSORS` order.

    Raises
    ------
    ValueError
        For an unknown grasp type, a negative size or a non-positive scale.

    References
    ----------
    Paper 003, Sec. 5.1 and Fig. 10 (the grasp types and the 0..1 bend values);
    Cutkosky (1989), the grasp taxonomy the types come from.
    """
    spec = _check(grasp_type, grip_size_m, hand_scale)
    posture = np.empty(len(GLOVE_14_SENSORS))
    opening = _opening(grip_size_m, hand_scale)
    for finger in FINGERS:
        if spec.family == "wrap":
            flexion = (_wrap_flexion(finger, grip_size_m, hand_scale),) * 2
        elif spec.family == "lateral":
            flexion = LATERAL_INDEX_FLEXION if finger == "index" else LATERAL_FINGER_FLEXION
        elif finger in spec.fingers:
            flexion = tuple(q * opening for q in PINCH_FLEXION)
        else:
            flexion = TUCKED_FLEXION
        posture[[sensor_index(f"{finger}_mcp"), sensor_index(f"{finger}_pip")]] = flexion
    if spec.thumb == "wrap":
        thumb = (_wrap_flexion("thumb", grip_size_m, hand_scale),) * 2
    elif spec.thumb == "precision":
        thumb = tuple(q * opening for q in THUMB_PINCH_FLEXION)
    else:
        thumb = LATERAL_THUMB_FLEXION if spec.family == "lateral" else ALONG_HANDLE_THUMB_FLEXION
    posture[[sensor_index("thumb_mcp"), sensor_index("thumb_ip")]] = thumb
    finger_gaps = _abduction_sensors(FINGERS)
    posture[finger_gaps] = 1.0
    if spec.spread:
        n_digits = len(spec.fingers) + 1
        posture[_abduction_sensors(("thumb",) + spec.fingers)[1:]] = _spread_abduction(
            n_digits, grip_size_m, hand_scale
        )
    thumb_closed = THUMB_CLOSED_ABDUCTION[spec.thumb]
    posture[sensor_index("thumb_index_abd")] = (
        thumb_closed if spec.thumb == "adducted" else thumb_closed * opening
    )
    return posture


def preshape_posture(grasp_type: str) -> np.ndarray:
    """The posture a grasp passes through on its way from the open hand, shape ``(14,)``.

    Precision grasps open wider first: the fingers that take part extend
    (flexion times :data:`PRESHAPE_EXTENSION`) and the digits spread
    (:data:`PRESHAPE_SPREAD`), as the grip aperture of a reach overshoots the
    object (Jeannerod 1984). In a lateral pinch the thumb alone swings out of
    the way while the fingers curl. Power grasps close directly: their
    pre-shape is the open hand.

    Parameters
    ----------
    grasp_type
        One of :data:`GRASPS`.

    Returns
    -------
    numpy.ndarray
        Values in [0, 1].
    """
    spec = _check(grasp_type, 0.0, 1.0)
    posture = open_posture()
    if spec.preshapes:
        joints = [sensor_index(f"{d}_{j}") for d in spec.fingers for j in ("mcp", "pip")]
        joints += [sensor_index("thumb_mcp"), sensor_index("thumb_ip")]
        posture[joints] *= PRESHAPE_EXTENSION
        posture[_abduction_sensors(("thumb",) + spec.fingers)] = PRESHAPE_SPREAD
    elif spec.family == "lateral":
        posture[[sensor_index("thumb_mcp"), sensor_index("thumb_ip")]] *= PRESHAPE_EXTENSION
        posture[sensor_index("thumb_index_abd")] = PRESHAPE_SPREAD
    return posture
