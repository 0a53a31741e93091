"""Kinematic description of a multi-fingered hand as data.

A :class:`HandSpec` lists the palm and the fingers; every finger is a chain of
an optional spread joint (about the palm normal), a proximal flexion joint and
a distal flexion joint driven by one motor variable ``theta`` through the
coupling of paper 003, Eq. 9::

    theta_proximal = a * theta,     theta_distal = b * theta.

The URDF (:mod:`workbench.sim.urdf`), the forward kinematics
(:mod:`workbench.sim.kinematics`) and the simulations read only this
description, so another hand of the same family is added by writing another
:class:`HandSpec`, not new code.

Breakaway. The coupling holds while nothing stops the proximal link. The BH8
finger drives both joints from one motor through a clutch (the
TorqueSwitch [4]_ [5]_): when a contact stops the proximal link with a torque
above the clutch's threshold (``breakaway_torque_nm``), the clutch slips, the
proximal link holds its angle and the motor goes on closing the distal joint
alone, at ``breakaway_rate`` radians of distal joint per radian of motor
value, until the distal link touches or reaches ``distal_limits``. A
finger's joint state is then ``(proximal, distal)`` rather than one motor
value; ``theta`` stays the motor value read from the proximal joint.

The manufacturer's motion ratios, motor shaft to proximal joint 125:1 and to
the distal drive 93.75:1 [5]_, make the distal drive turn ``125 / 93.75 = 4/3``
as fast as the proximal joint; with the distal cable running over the
proximal joint, the distal joint relative to the proximal link moves at
``4/3 - 1 = 1/3`` of the proximal rate while coupled (the ``b / a = 1/3`` of
the coupling below) and at ``4/3`` once the proximal link stops. (The
BH8-262 page of the same wiki lists the two ratios in the opposite order;
only the order above reproduces the 1/3 coupling of 48 over 140 degrees.) The
breakaway torque is set on the hand (properties ``IVEL, IOFF, IHIT, OT`` of
the manual's Sec. 9.3.1 [4]_) and given there as a curve, not a number; the
default ``2 N m`` is the order of the stalled fingertip force measured before
breakaway (about 20 N, manual Fig. 25) times the 0.1 m from the proximal joint
to the fingertip, and equals the joint torque limit of the simulation.

Spread. F1 and F2 turn together about the palm normal (0-180 degrees); the
spread is set before the fingers close and held while they close (papers 002
and 003 search it as a preshape parameter). The real spread joint is
backdrivable (manual Sec. 9.3.2 [4]_), so a grasp may change it; the
simulations, like the papers, hold it: the kinematic closing never moves it
and the dynamic one drives it to its target with the joint torque limit.

Frames. The hand frame is the wrist frame ``{n_w}`` of paper 003, Fig. 5: its
origin is on the wrist axis, ``z`` is the palm normal (the approach
direction) and the palm surface is the plane ``z = palm_height``. A finger's
knuckle frame has ``x`` pointing radially outwards and ``z`` along the palm
normal. Flexion turns a finger about the knuckle's ``-y`` axis, which swings
a link along ``+z`` towards ``-x`` (over the palm); the proximal link sits at
the fixed angle ``proximal_offset`` plus its joint angle (the Barrett's
``-90`` degrees lays the open finger flat and radially outwards, Phi2 of the
manual's convention shifted by the frame choice), the distal link at
``distal_offset`` (Phi3) plus its joint angle from the proximal one. The
distal link's free end is a hemisphere whose centre is the fingertip centre
(the point ``u_r`` of paper 003, Sec. 4).

References
----------
.. [1] Paper 003, Sec. 4, Fig. 5 and Eq. 5-9 (Barrett kinematics and coupling).
.. [2] Paper 002, Sec. 4 (the Barrett hand: F1 and F2 spread together 0-180
   degrees about the palm, F3 fixed; the distal link follows the proximal at
   a fixed rate).
.. [3] Barrett Technology, BH8-series user manual, Sec. 9.5 (kinematics:
   ``Aw = 25 mm``, ``A1 = 50 mm``, ``A2 = 70 mm``, ``A3 = 50 mm``,
   ``Dw = 84 mm``, ``Phi3 = 42 deg``; joint ranges spread 0-180 degrees,
   proximal 0-140 degrees, distal 0-48 degrees).
.. [4] Barrett Technology, BarrettHand BH8-262 user manual, Sec. 9.3.1 and
   Fig. 30 (TorqueSwitch operation: "Fingertip Continues to Close while the
   Inner Link Holds Position"; Fig. 25, stalled fingertip force before
   breakaway) and Sec. 9.3.2 (spread motion).
.. [5] Barrett Technology support wiki, "BarrettHand BH8-280/282 Kinematics,
   joint ranges, conversion factors" (motion ratios 125:1 proximal, 93.75:1
   distal; the clutch disengages above a threshold torque set when the finger
   opens against its stop), and "BarrettHand BH-262 Safety and Cautions"
   (non-backdrivable finger joints).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["BARRETT_BH8", "FingerSpec", "HandSpec"]


@dataclass(frozen=True)
class FingerSpec:
    """One finger of a hand.

    Parameters
    ----------
    name
        Finger name (``"F1"`` ...); also the prefix of its URDF links and joints.
    base
        ``(3,)`` point of the spread axis (or of the fixed finger base) in the
        hand frame, m.
    yaw
        Direction of the finger's outward radial axis at zero spread, rad,
        measured about the palm normal from the hand's ``x`` axis.
    spread_sign
        ``+1`` or ``-1``: the finger turns by ``spread_sign * spread`` about
        the palm normal; ``0``: fixed to the palm (the Barrett thumb F3).
    knuckle_offset
        Distance from the spread axis to the proximal flexion axis, m.
    proximal_length, distal_length
        Proximal joint to distal joint, and distal joint to fingertip centre, m.
    """

    name: str
    base: tuple[float, float, float]
    yaw: float
    spread_sign: int
    knuckle_offset: float
    proximal_length: float
    distal_length: float

    def __post_init__(self) -> None:
        if self.spread_sign not in (-1, 0, 1):
            raise ValueError(f"finger {self.name!r}: spread_sign must be -1, 0 or 1")
        for key in ("knuckle_offset", "proximal_length", "distal_length"):
            value = getattr(self, key)
            if not np.isfinite(value) or value < 0 or (key != "knuckle_offset" and value == 0):
                raise ValueError(
                    f"finger {self.name!r}: {key} must be a positive length, got {value!r}"
                )
        if len(self.base) != 3 or not np.all(np.isfinite(self.base)):
            raise ValueError(f"finger {self.name!r}: base must be three finite coordinates")

    @property
    def spreads(self) -> bool:
        """Whether the finger has a spread joint."""
        return self.spread_sign != 0


@dataclass(frozen=True)
class HandSpec:
    """A hand: palm, fingers, joint limits, coupling and actuation.

    Parameters
    ----------
    name
        Hand name (URDF robot name, cache key).
    fingers
        The fingers, in a fixed order.
    thumb
        Name of the finger that acts as the thumb by default.
    palm_radius, palm_height
        The palm is a cylinder of this radius about the hand's ``z`` axis from
        ``z = 0`` (wrist) to ``z = palm_height`` (palm surface), m.
    link_radius
        Radius of the capsule finger links and of the fingertip, m.
    coupling
        ``(a, b)`` of paper 003, Eq. 9.
    theta_limits
        Range of the motor variable ``theta``, rad.
    spread_limits
        Range of the spread angle, rad.
    distal_limits
        Range of the distal joint angle (relative to the proximal link), rad.
    proximal_offset
        Fixed angle of the proximal link at zero joint angle (from the palm
        normal, in the flexion sense), rad.
    distal_offset
        Fixed bend of the distal link relative to the proximal one, rad.
    palm_mass, link_mass
        kg.
    max_joint_force
        Motor torque limit of each joint in the dynamic simulation, N m.
    max_joint_velocity
        Joint speed used by the dynamic closing, rad/s.
    breakaway_torque_nm
        Proximal joint torque above which the clutch slips and the distal
        joint closes alone, N m; also the proximal motor's torque limit in
        the dynamic simulation.
    breakaway_rate
        Distal joint angle per unit motor value once the clutch has slipped.
    hold_torque_nm
        Torque with which the dynamic simulation holds a proximal joint whose
        clutch has slipped, N m. The finger joints' worm drives are not
        backdrivable [5]_; the default, five times the joint torque limit,
        exceeds what the distal motor presses back onto the proximal joint
        through a fingertip contact (its torque times the ratio of the
        distances of the contact from the two joints, about 3 for the BH8).
    """

    name: str
    fingers: tuple[FingerSpec, ...]
    thumb: str
    palm_radius: float
    palm_height: float
    link_radius: float
    coupling: tuple[float, float]
    theta_limits: tuple[float, float]
    spread_limits: tuple[float, float]
    distal_limits: tuple[float, float] = (0.0, np.radians(48.0))
    proximal_offset: float = 0.0
    distal_offset: float = 0.0
    palm_mass: float = 0.6
    link_mass: float = 0.08
    max_joint_force: float = 2.0
    max_joint_velocity: float = 1.5
    breakaway_torque_nm: float = 2.0
    breakaway_rate: float = 125.0 / 93.75
    hold_torque_nm: float = 10.0
    _index: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        names = [f.name for f in self.fingers]
        if not names or len(set(names)) != len(names):
            raise ValueError(
                f"hand {self.name!r}: finger names must be unique and non-empty, got {names}"
            )
        if self.thumb not in names:
            raise ValueError(
                f"hand {self.name!r}: thumb {self.thumb!r} is not one of its fingers {names}"
            )
        a, b = self.coupling
        if not (np.isfinite(a) and np.isfinite(b)) or a <= 0 or b < 0:
            raise ValueError(
                f"hand {self.name!r}: coupling must be (a > 0, b >= 0), got {self.coupling}"
            )
        for key in ("theta_limits", "spread_limits", "distal_limits"):
            lo, hi = getattr(self, key)
            if not lo < hi:
                raise ValueError(f"hand {self.name!r}: {key} must be (low < high), got {(lo, hi)}")
        for key in (
            "palm_radius",
            "palm_height",
            "link_radius",
            "palm_mass",
            "link_mass",
            "max_joint_force",
            "max_joint_velocity",
            "breakaway_torque_nm",
            "breakaway_rate",
            "hold_torque_nm",
        ):
            if not getattr(self, key) > 0:
                raise ValueError(f"hand {self.name!r}: {key} must be positive")
        object.__setattr__(self, "_index", {f.name: f for f in self.fingers})

    def finger(self, name: str) -> FingerSpec:
        """The finger called ``name``."""
        try:
            return self._index[name]
        except KeyError:
            raise ValueError(
                f"hand {self.name!r} has no finger {name!r}; fingers: {list(self._index)}"
            ) from None

    @property
    def finger_names(self) -> tuple[str, ...]:
        """Finger names in order."""
        return tuple(f.name for f in self.fingers)

    def joint_angles(self, theta: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Proximal and distal joint angles for motor values ``theta`` (paper 003, Eq. 9)."""
        theta = np.asarray(theta, dtype=float)
        a, b = self.coupling
        return a * theta, b * theta

    def check_theta(self, theta: float, what: str = "theta") -> float:
        """``theta`` as a float, or a ValueError outside :attr:`theta_limits` (1e-9 rad slack)."""
        return _within(theta, self.theta_limits, what)

    def check_spread(self, spread: float) -> float:
        """``spread`` as a float, or a ValueError outside :attr:`spread_limits`."""
        return _within(spread, self.spread_limits, "spread")

    @property
    def distal_range(self) -> tuple[float, float]:
        """Every distal joint angle the finger can take: the coupled range and :attr:`distal_limits`, rad."""
        coupled = self.joint_angles(np.array(self.theta_limits))[1]
        lo, hi = self.distal_limits
        return float(min(coupled[0], lo)), float(max(coupled[1], hi))

    def distal_angle(self, theta: float, distal: float | None = None) -> float:
        """The distal joint angle of a finger at motor value ``theta``, rad.

        ``distal`` None: the coupled ``b * theta`` (Eq. 9); otherwise ``distal``
        itself (a finger whose clutch has slipped), checked against
        :attr:`distal_range`.
        """
        if distal is None:
            return float(self.joint_angles(self.check_theta(theta))[1])
        return _within(distal, self.distal_range, "distal")


def _within(value: float, limits: tuple[float, float], what: str) -> float:
    # scalar arithmetic: the closing loops call this for every joint they set
    value = float(value)
    lo, hi = limits
    if not math.isfinite(value) or value < lo - 1e-9 or value > hi + 1e-9:
        raise ValueError(
            f"{what} = {np.degrees(value):.3f} deg is outside "
            f"[{np.degrees(lo):.1f}, {np.degrees(hi):.1f}] deg"
        )
    return float(min(max(value, lo), hi))


_AW, _A1, _A2, _A3, _DW = 0.025, 0.050, 0.070, 0.050, 0.084

#: A Barrett BH8-like hand from the published dimensions (module references).
#: F1 and F2 sit side by side at ``x = -/+ Aw`` and open their knuckles towards
#: ``+y``; spreading turns them outwards (F1 towards ``-x``, F2 towards ``+x``):
#: 90 degrees opposes F1 to F2, 180 degrees lays both beside the thumb. F3, the
#: thumb, is fixed on the palm axis opening towards ``-y``. The coupling
#: ``b / a = 1/3`` keeps the distal joint within its 48-degree range over the
#: 140-degree proximal range.
BARRETT_BH8 = HandSpec(
    name="barrett_bh8",
    fingers=(
        FingerSpec("F1", (-_AW, 0.0, _DW), np.pi / 2, +1, _A1, _A2, _A3),
        FingerSpec("F2", (+_AW, 0.0, _DW), np.pi / 2, -1, _A1, _A2, _A3),
        FingerSpec("F3", (0.0, 0.0, _DW), -np.pi / 2, 0, _A1, _A2, _A3),
    ),
    thumb="F3",
    palm_radius=0.062,
    palm_height=_DW,
    link_radius=0.0125,
    coupling=(1.0, 1.0 / 3.0),
    theta_limits=(0.0, np.radians(140.0)),
    spread_limits=(0.0, np.pi),
    proximal_offset=-np.pi / 2,
    distal_offset=np.radians(42.0),
)
